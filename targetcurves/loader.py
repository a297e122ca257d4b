"""Documents to the data model: building Tables from syntax, and following includes.

`include "path"` splices the entries of another file into the enclosing table where it stands
(positional entries continue the numbering; later keys override earlier ones). Paths resolve
against the including file's folder, then the include roots in order, and must stay inside the
allowed roots (the project root and the include roots) unless that is switched off. Each load
records the places it looked in without finding a file (`Loaded.probes`), so that the lint cache
can tell when a new file would shadow the one included.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .diagnostics import Diagnostic, ParseError
from .gcpause import gc_paused
from .lexer import MAX_DEPTH
from .model import Key, Table
from .parser import parse
from .syntax import (
    Boolean,
    Document,
    Include,
    Keyed,
    Nil,
    Node,
    Number,
    NumberTable,
    Positional,
    String,
)

INCLUDE_ERROR = "TC002"
DUPLICATE_KEY = "TC003"
#: Includes nested deeper than this are an error (docs/format.md#includes).
MAX_INCLUDE_DEPTH = 64
PROJECT_MARKERS = ("targetcurves.toml", "pyproject.toml", ".git")
#: At most this many lines of an include chain are shown under a message.
_CHAIN_SHOWN = 8


def find_project_root(start: Path) -> Path:
    """The nearest folder upward holding targetcurves.toml, pyproject.toml or .git; else `start`."""
    start = start.resolve()
    for folder in (start, *start.parents):
        if any((folder / marker).exists() for marker in PROJECT_MARKERS):
            return folder
    return start


@dataclass
class Loaded:
    """What loading a file gives: the table, and everything found on the way."""

    table: Table
    #: errors: the file or an include could not be read (TC001, TC002)
    errors: list[Diagnostic] = field(default_factory=list)
    #: findings that do not stop loading (TC003 duplicate keys, TC004 numerals)
    notes: list[Diagnostic] = field(default_factory=list)
    #: every file read, by resolved path: the top file first
    documents: dict[str, Document] = field(default_factory=dict)
    #: the places an include looked in and found no file, as absolute paths, in the order
    #: probed (each once): those before the place it was found in, all of them for an include
    #: not found. A file appearing at one of them would change what is loaded (it would shadow
    #: the file used), which is why the lint cache checks that they are still not files.
    probes: list[str] = field(default_factory=list)
    #: with `Loader(follow_includes=False)`: the paths of the includes, as written, in order
    includes: list[str] = field(default_factory=list)

    def raise_errors(self) -> Table:
        if self.errors:
            raise ParseError(self.errors)
        return self.table


class Loader:
    """Loads files with their includes; parses each file once, however often it is included."""

    def __init__(
        self,
        include_roots: Iterable[str | Path] = (),
        project_root: str | Path | None = None,
        allow_outside_roots: bool = False,
        follow_includes: bool = True,
    ) -> None:
        self.include_roots = [Path(r) for r in include_roots]
        #: False: a file's own entries only, its includes noted in `Loaded.includes` (what a
        #: check of an edit to one file compares)
        self.follow_includes = follow_includes
        self.project_root = Path(project_root) if project_root is not None else None
        self.allow_outside_roots = allow_outside_roots
        self._cache: dict[str, Document | None] = {}

    # ---- entry points -----------------------------------------------------------------------

    def load(self, path: str | Path) -> Loaded:
        path = Path(path)
        try:
            data = path.read_bytes()
        except OSError as error:
            reason = error.strerror or str(error)
            if isinstance(error, IsADirectoryError):
                reason = "is a folder, not a file"
            diagnostic = Diagnostic("TC001", f"cannot read the file: {reason}", path=str(path))
            return Loaded(Table(), errors=[diagnostic])
        return self._load_text(data, str(path), path.parent)

    def loads(self, text: str | bytes, path: str | Path | None = None) -> Loaded:
        base = Path(path).parent if path is not None else Path.cwd()
        return self._load_text(text, str(path) if path is not None else None, base)

    # ---- the work ---------------------------------------------------------------------------

    def _load_text(self, text: str | bytes, display: str | None, folder: Path) -> Loaded:
        root = self.project_root or find_project_root(folder)
        job = _Job(self, root)
        try:
            document = parse(text, display)
        except ParseError as error:
            return Loaded(Table(), errors=list(error.diagnostics))
        real = os.path.realpath(display) if display is not None else "<string>"
        job.loaded.documents[real] = document
        job.loaded.notes.extend(document.notes)
        table = job.loaded.table
        table.node = document
        job.stack.append((real, None))
        with gc_paused():
            job.fill(table, document.entries, folder, [0], depth=0)
        return job.loaded


class _Job:
    """One load: its result, the stack of files being included, and the resolver's settings."""

    def __init__(self, loader: Loader, root: Path):
        self.loader = loader
        self.root = root
        self.loaded = Loaded(Table())
        self.stack: list[tuple[str, Include | None]] = []
        self.reported: set[str] = set()
        self._probed: set[str] = set()

    def chain_notes(self) -> tuple[str, ...]:
        """"in the file included at a.graphics:3:1" for each include on the way here, the
        nearest first; a long chain is shortened in the middle."""
        notes = []
        for _, include in reversed(self.stack):
            if include is not None:
                span = include.span
                notes.append(f"in the file included at {span.path}:{span.line}:{span.column}")
        if len(notes) > _CHAIN_SHOWN:
            hidden = len(notes) - _CHAIN_SHOWN + 1
            notes[_CHAIN_SHOWN - 3 : -2] = [f"… {hidden} more includes …"]
        return tuple(notes)

    def fill(self, table: Table, entries: Iterable[Any], folder: Path, counter: list[int], depth: int) -> None:
        """Add `entries` to `table`; `counter` is the last positional index used (shared with
        the entries of included files, which continue the numbering)."""
        # entries: syntax.Entry nodes, dispatched on their exact type (`type(x) is`, which mypy
        # does not narrow): typed Any here
        for entry in entries:
            kind = type(entry)
            if kind is Keyed:
                key = entry.key.value
                if key in table:
                    self._duplicate(table, key, entry)
                value = self.value(entry.value, folder, depth)
                if value is None:
                    table._delete(key)
                else:
                    table._set(key, value, entry)
            elif kind is Positional:
                counter[0] += 1
                index = counter[0]
                if index in table:
                    self._duplicate(table, index, entry)
                table._set(index, self.value(entry.value, folder, depth), entry)
            else:
                self.include(table, entry, folder, counter, depth)

    def value(self, node: Any, folder: Path, depth: int) -> Any:
        # node: a syntax.Value, dispatched on its exact type (see `fill`)
        kind = type(node)
        if kind is Number or kind is String or kind is Boolean:
            return node.value
        if kind is Nil:
            return None
        if kind is NumberTable:
            if depth + (2 if node.nested else 1) > MAX_DEPTH:
                self.error(node, f"tables nested deeper than {MAX_DEPTH} levels (counting included files)", brace=True)
                return Table()
            if not node.nested:
                return Table._of_numbers(node.values, node, None)
            return Table._of_matrix(node.values, node)
        # TableNode: nesting is limited per file by the lexer; across includes, here.
        if depth + 1 > MAX_DEPTH:
            self.error(node, f"tables nested deeper than {MAX_DEPTH} levels (counting included files)", brace=True)
            return Table()
        table = Table()
        table.node = node
        head = node.head
        if head is None:
            self.fill(table, node.entries, folder, [0], depth + 1)
        else:  # leading numbers read as one token: keys 1..k at once
            table._seq = list(head.values)
            table._head = head
            self.fill(table, node.entries_after_head, folder, [len(head.values)], depth + 1)
        return table

    def _duplicate(self, table: Table, key: Key, entry: Keyed | Positional) -> None:
        first = table.entry(key)
        if first is None:
            span = table.value_span(key)  # a number of a table's leading run, if anything
            if span is None:
                return
        elif first.source is not entry.source:
            return  # overriding a key of an included file is what includes are for
        else:
            span = first.span
        shown = key if isinstance(key, str) else f"[{key}]"
        self.loaded.notes.append(
            Diagnostic(
                DUPLICATE_KEY,
                f"key `{shown}` is given twice in one table; the later value wins",
                entry.key.span if isinstance(entry, Keyed) else entry.span,
                severity="warning",
                notes=(f"first given at line {span.line}, column {span.column}",),
            )
        )

    def error(self, node: Node, message: str, brace: bool = False) -> None:
        """An include error at `node` (with `brace`, at the opening brace of a table)."""
        span = node.source.span(node.start, node.start + 1) if brace else node.span
        self.loaded.errors.append(Diagnostic(INCLUDE_ERROR, message, span, notes=self.chain_notes()))

    # ---- includes ---------------------------------------------------------------------------

    def include(self, table: Table, entry: Include, folder: Path, counter: list[int], depth: int) -> None:
        target = entry.path.value
        if not self.loader.follow_includes:
            self.loaded.includes.append(target)
            return
        if len(self.stack) > MAX_INCLUDE_DEPTH:
            self.error(entry, f"includes nested deeper than {MAX_INCLUDE_DEPTH} files")
            return
        resolved = self.resolve(entry, target, folder)
        if resolved is None:
            return
        real = os.path.realpath(resolved)
        chain = [p for p, _ in self.stack]
        if real in chain:
            names = [os.path.basename(p) for p in chain[chain.index(real) :]] + [os.path.basename(real)]
            self.error(entry, "include cycle: " + " → ".join(names))
            return
        document = self.document(entry, resolved, real)
        if document is None:
            return
        self.stack.append((real, entry))
        try:
            self.fill(table, document.entries, resolved.parent, counter, depth)
        finally:
            self.stack.pop()

    def resolve(self, entry: Include, target: str, folder: Path) -> Path | None:
        loader = self.loader
        if not target:
            self.error(entry, "include of an empty file name")
            return None
        candidate = Path(target)
        if candidate.is_absolute():
            if not loader.allow_outside_roots:
                self.error(entry, f'absolute include path `{target}` is refused: give it relative to the including file or an include root')
                return None
            places = [candidate]
        else:
            places = [folder / candidate] + [root / candidate for root in loader.include_roots]
        for place in places:
            if not place.is_file():
                self.probed(place)
                continue
            if not loader.allow_outside_roots and not self.allowed(place):
                self.error(
                    entry,
                    f"include `{target}` resolves outside the allowed folders "
                    f"(the project root {self.root} and the include roots)",
                )
                return None
            return Path(os.path.normpath(place))
        looked = ", ".join(str(p.parent) or "." for p in places)
        self.error(entry, f"included file `{target}` not found (looked in {looked})")
        return None

    def probed(self, place: Path) -> None:
        """Note a place looked in without finding a file. The path is made absolute but not
        normalised: `..` is then resolved by the system when the cache looks again, as it was
        when the loader looked, also through symbolic links."""
        probe = os.path.join(os.getcwd(), place)
        if probe not in self._probed:
            self._probed.add(probe)
            self.loaded.probes.append(probe)

    def allowed(self, place: Path) -> bool:
        real = Path(os.path.realpath(place))
        for root in [self.root, *self.loader.include_roots]:
            if real.is_relative_to(Path(os.path.realpath(root))):
                return True
        return False

    def document(self, entry: Include, resolved: Path, real: str) -> Document | None:
        cache = self.loader._cache
        if real in cache:
            document = cache[real]
        else:
            document = None
            try:
                document = parse(resolved.read_bytes(), str(resolved))
            except OSError as error:
                self.error(entry, f"cannot read included file `{resolved}`: {error.strerror or error}")
            except ParseError as error:
                notes = (f"in the file included at {entry.span.path}:{entry.span.line}:{entry.span.column}",) + self.chain_notes()
                for diagnostic in error.diagnostics:
                    diagnostic.notes = diagnostic.notes + notes
                    self.loaded.errors.append(diagnostic)
            cache[real] = document
        if document is not None and real not in self.loaded.documents:
            self.loaded.documents[real] = document
            self.loaded.notes.extend(document.notes)
        return document


# ---- the public functions ---------------------------------------------------------------------


def loads(text: str | bytes, path: str | Path | None = None, include_roots: Iterable[str | Path] = ()) -> Table:
    """Parse a document from text; includes resolve against `path`'s folder (or the current one).
    Raises ParseError carrying every error found."""
    return Loader(include_roots).loads(text, path).raise_errors()


def load(
    path: str | Path,
    include_roots: Iterable[str | Path] = (),
    project_root: str | Path | None = None,
    allow_outside_roots: bool = False,
) -> Table:
    """Read a file with its includes. Raises ParseError carrying every error found."""
    return Loader(include_roots, project_root, allow_outside_roots).load(path).raise_errors()
