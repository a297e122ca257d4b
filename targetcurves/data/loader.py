"""Documents to the data model: building Tables from syntax, and following includes.

`include "path"` splices the entries of another file into the enclosing table where it stands
(positional entries continue the numbering; later keys override earlier ones). Paths resolve
against the including file's folder, then the include roots in order, and must stay inside the
allowed roots (the project root and the include roots) unless that is switched off.

Safety: a place is resolved once (`os.path.realpath`), that real path is checked against the real
roots, and exactly that path is opened (no symbolic link as its last part, the same file as the
one checked, a regular file, at most `reading.MAX_FILE_BYTES`): `x/../../secret` through a
linked folder, or a link to `/dev/zero`, cannot be read. Include bombs: a table of an included
file is built once per nesting depth and shared wherever the file is spliced again, splicing
the same file of keys again right after itself is skipped (it changes nothing: later wins), and
at most MAX_SPLICED_ENTRIES entries are spliced into one document.

Each load records the places it looked in without finding a file (`Loaded.probes`) and the
place each include was found at with its real path (`Loaded.places`), so that the lint cache
can tell when a new file would shadow the one included, or a linked folder now points elsewhere.
"""

from __future__ import annotations

import errno
import os
import stat
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from ..core.codes import Code
from ..core.diagnostics import Diagnostic, Edit, Fix, ParseError, unreadable_file_error
from ..core.gcpause import gc_paused
from ..core.reading import IoError, cannot_read, io_error, read_bytes, why
from ..core.records import Record
from ..text.lexer import MAX_DEPTH
from ..text.parser import parse
from ..text.syntax import (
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
from .model import Table


class IncludeErrorCode(Code):
    """An `include` that cannot be followed (docs/format.md#includes)."""

    code = "TC002"
    name = "include-error"


class DuplicateKeyCode(Code):
    """A key given twice in one table (docs/format.md#assignment-rules-later-wins-nil-removes)."""

    code = "TC003"
    name = "duplicate-key"
    severity = "warning"


class IncludeBackslashCode(Code):
    """An include path with `\\` as a separator (docs/format.md#includes)."""

    code = "TC005"
    name = "include-backslash"
    severity = "warning"
    fixable = True


class IncludeCaseCode(Code):
    """An include path in another letter case than the file (docs/format.md#includes)."""

    code = "TC006"
    name = "include-case"
    severity = "warning"
    fixable = True


INCLUDE_ERROR = IncludeErrorCode.code
DUPLICATE_KEY = DuplicateKeyCode.code
IO_ERROR = IoError.code
#: Includes nested deeper than this are an error (docs/format.md#includes).
MAX_INCLUDE_DEPTH = 64
#: At most this many entries are spliced from included files into one document, counting every
#: entry of every table of an included file each time it is spliced, shared or built
#: (docs/format.md, Limits): what walks the data model (rules, converters) sees at most this many.
MAX_SPLICED_ENTRIES = 200_000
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


def project_folder(config: str | None, start: Path) -> Path:
    """The project's root for a configuration file (its folder) or, with none, the folder
    `find_project_root` finds from `start`: where the lint cache and the suppressions file live."""
    return Path(config).resolve().parent if config else find_project_root(start)


class Loaded(Record):
    """What loading a file gives: the table, and everything found on the way."""

    __slots__ = ("table", "errors", "notes", "documents", "probes", "places", "includes", "failures", "read_error")
    table: Table
    #: errors: the file or an include could not be read (TC001, TC002, TC902)
    errors: list[Diagnostic]
    #: findings that do not stop loading (TC003 duplicate keys, TC004 numerals), each place once
    notes: list[Diagnostic]
    #: every file read, by resolved path: the top file first
    documents: dict[str, Document]
    #: the places an include looked in and found no file, as absolute paths, in the order
    #: probed (each once): those before the place it was found in, all of them for an include
    #: not found. A file appearing at one of them would change what is loaded (it would shadow
    #: the file used), which is why the lint cache checks that they are still not files.
    probes: list[str]
    #: each place an include was found at (absolute, as looked in: not normalised) -> the real
    #: path read there; the lint cache checks that each place still leads to the same file
    places: dict[str, str]
    #: with `Loader(follow_includes=False)`: the paths of the includes, as written, in order
    includes: list[str]
    #: each include that failed: (the nodes that led there, top file first — include
    #: statements, or the table that nests too deep — and its error); no nodes: the whole
    #: document is incomplete (the expansion limit stopped it)
    failures: list[tuple[tuple[Node, ...], Diagnostic]]
    #: the system's error when the top file itself could not be read (then `errors` is TC902)
    read_error: OSError | ValueError | None

    def __init__(
        self,
        table: Table,
        errors: list[Diagnostic] | None = None,
        notes: list[Diagnostic] | None = None,
        documents: dict[str, Document] | None = None,
        probes: list[str] | None = None,
        places: dict[str, str] | None = None,
        includes: list[str] | None = None,
        failures: list[tuple[tuple[Node, ...], Diagnostic]] | None = None,
        read_error: OSError | ValueError | None = None,
    ) -> None:
        self.table = table
        self.errors = [] if errors is None else errors
        self.notes = [] if notes is None else notes
        self.documents = {} if documents is None else documents
        self.probes = [] if probes is None else probes
        self.places = {} if places is None else places
        self.includes = [] if includes is None else includes
        self.failures = [] if failures is None else failures
        self.read_error = read_error

    def raise_errors(self) -> Table:
        """The table; or ParseError with every error (an UnreadableFileError, which is also
        an OSError such as FileNotFoundError, when the file itself could not be read)."""
        if self.read_error is not None:
            error = self.read_error
            if isinstance(error, ValueError):
                error = OSError(errno.EINVAL, why(error), None)
            raise unreadable_file_error(error, self.errors)
        if self.errors:
            raise ParseError(self.errors)
        return self.table

    def failure_in(self, table: Table) -> Diagnostic | None:
        """The include error that `table` lacks the entries of, if any: an include that failed
        inside its text, or on the way to one inside it (a table of an included file that holds a
        failing include of its own). None when its entries are all there."""
        where = table.span
        for nodes, diagnostic in self.failures:
            if not nodes:
                return diagnostic
            if where is None:
                continue
            source = where.source
            for node in nodes:
                if node.source is source and where.start <= node.start < where.end:
                    return diagnostic
        return None


class Loader:
    """Loads files with their includes; parses each file once, however often it is included."""

    def __init__(
        self,
        include_roots: Iterable[str | os.PathLike[str]] = (),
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
        #: real path -> the parsed document (None: it could not be read or parsed)
        self._cache: dict[str, Document | None] = {}

    # ---- entry points -----------------------------------------------------------------------

    def load(self, path: str | Path) -> Loaded:
        """Read a file (a regular file, at most reading.MAX_FILE_BYTES) with its includes. A file
        that cannot be read gives one TC902 error, and `read_error`."""
        path = Path(path)
        try:
            data = read_bytes(path)
        except (OSError, ValueError) as error:
            return Loaded(Table(), errors=[io_error(path, error)], read_error=error)
        return self._load_text(data, str(path), path.parent)

    def loads(self, text: str | bytes, path: str | Path | None = None) -> Loaded:
        if not isinstance(text, (str, bytes, bytearray)):
            raise TypeError(f"loads() takes the text of a file as str or bytes, not {type(text).__name__}")
        if path is not None and not isinstance(path, (str, os.PathLike)):
            raise TypeError(f"loads() takes the path as str or a path, not {type(path).__name__}")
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
        for note in document.notes:
            job.note(note)
        table = job.loaded.table
        table.node = document
        job.stack.append((real, None))
        with gc_paused():
            job.fill(table, document.entries, folder, [0], depth=0)
        return job.loaded


#: (table, real path, counter before) of a splice that added no positional entry
_Splice = tuple[Table, str, int]


class _Job:
    """One load: its result, the stack of files being included, and the resolver's settings."""

    def __init__(self, loader: Loader, root: Path):
        self.loader = loader
        self.root = root
        self.loaded = Loaded(Table())
        self.stack: list[tuple[str, Include | None]] = []
        self._probed: set[str] = set()
        self._noted: set[tuple[str, str, str, int, int]] = set()
        self._real_roots: list[Path] | None = None
        #: entries spliced from included files so far (MAX_SPLICED_ENTRIES)
        self.spliced = 0
        self.exploded = False
        #: (id of a TableNode of an included file, depth) -> (the Table built from it, the
        #: entries it holds at every depth), shared wherever the file is spliced again (only
        #: tables built without an error); a shared table counts its entries again each time
        self._built: dict[tuple[int, int], tuple[Table, int]] = {}
        #: real path -> the error of a file that could not be read, for its later includes
        self._unreadable: dict[str, str] = {}
        #: (folder, path as written) -> what it resolved to (each include resolved once a load)
        self._resolved: dict[tuple[str, str], tuple[str, str, tuple[int, int]]] = {}

    def chain_notes(self) -> tuple[str, ...]:
        """ "in the file included at a.graphics:3:1" for each include on the way here, the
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

    def chain_nodes(self, last: Node | None) -> tuple[Node, ...]:
        nodes: list[Node] = [include for _, include in self.stack if include is not None]
        if last is not None:
            nodes.append(last)
        return tuple(nodes)

    def note(self, diagnostic: Diagnostic) -> None:
        """A finding that does not stop loading, once per place (a file spliced twenty times
        has its duplicate keys reported once)."""
        span = diagnostic.span
        key = (diagnostic.code, diagnostic.message, span.path, span.start, span.end) if span is not None else None
        if key is not None:
            if key in self._noted:
                return
            self._noted.add(key)
        self.loaded.notes.append(diagnostic)

    def fill(self, table: Table, entries: Sequence[Any], folder: Path, counter: list[int], depth: int) -> None:
        """Add `entries` to `table`; `counter` is the last positional index used (shared with
        the entries of included files, which continue the numbering)."""
        if len(self.stack) > 1:
            if self.exploded:
                return
            self.spliced += len(entries)
            if self.spliced > MAX_SPLICED_ENTRIES:
                self.explode()
                return
        # (table, real path, counter) right after splicing a file that added no positional
        # entry: the same file spliced again at once changes nothing (see include)
        last: _Splice | None = None
        for entry in entries:
            kind = type(entry)
            if kind is Keyed:
                last = None
                key = entry.key.value
                if key in table:
                    self._duplicate(table, key, entry)
                value = self.value(entry.value, folder, depth)
                if value is None:
                    table._delete(key)
                else:
                    table._set(key, value, entry)
            elif kind is Positional:
                last = None
                counter[0] += 1
                index = counter[0]
                if index in table:
                    self._duplicate(table, index, entry)
                table._set(index, self.value(entry.value, folder, depth), entry)
            else:
                last = self.include(table, entry, folder, counter, depth, last)

    def value(self, node: Any, folder: Path, depth: int) -> Any:
        # node: a syntax.Value, dispatched on its exact type (see `fill`)
        kind = type(node)
        if kind is Number or kind is String or kind is Boolean:
            return node.value
        if kind is Nil:
            return None
        if kind is NumberTable:
            if depth + (2 if node.nested else 1) > MAX_DEPTH:
                self.too_deep(node)
                return Table()
            if not node.nested:
                return Table._of_numbers(node.values, node, None)
            return Table._of_matrix(node.values, node)
        # TableNode: nesting is limited per file by the lexer; across includes, here.
        if depth + 1 > MAX_DEPTH:
            self.too_deep(node)
            return Table()
        shared = len(self.stack) > 1
        if shared:
            built = self._built.get((id(node), depth))
            if built is not None:
                table, size = built
                # Shared, not copied; but whoever walks the model sees it again: it counts.
                self.spliced += size
                if self.spliced > MAX_SPLICED_ENTRIES:
                    self.explode()
                    return Table()
                return table
            errors_before = len(self.loaded.errors)
            spliced_before = self.spliced
        table = Table()
        table.node = node
        head = node.head
        if node.strings is not None and not shared:  # a table of strings read as one token
            table._seq = list(node.strings)  # keys 1..n, as `fill` would set them one by one
            table._origins = dict(enumerate(node.entries, 1))
        elif head is None:
            self.fill(table, node.entries, folder, [0], depth + 1)
        else:  # leading numbers read as one token: keys 1..k at once
            table._seq = list(head.values)
            table._head = head
            self.fill(table, node.entries_after_head, folder, [len(head.values)], depth + 1)
        if shared and len(self.loaded.errors) == errors_before and not self.exploded:
            # Built without an error, it is what the same node gives at this depth anywhere:
            # no include below it can meet a file on the stack (that would have been a cycle).
            self._built[(id(node), depth)] = (table, self.spliced - spliced_before)
        return table

    def _duplicate(self, table: Table, key: int | str, entry: Keyed | Positional) -> None:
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
        self.note(
            Diagnostic(
                DUPLICATE_KEY,
                f"key `{shown}` is given twice in one table; the later value wins",
                entry.key.span if isinstance(entry, Keyed) else entry.span,
                severity="warning",
                notes=(f"first given at line {span.line}, column {span.column}",),
            )
        )

    def error(self, node: Node, message: str, brace: bool = False) -> Diagnostic:
        """An include error at `node` (with `brace`, at the opening brace of a table); the
        entries it stands for are missing (`Loaded.failures`)."""
        span = node.source.span(node.start, node.start + 1) if brace else node.span
        diagnostic = Diagnostic(INCLUDE_ERROR, message, span, notes=self.chain_notes())
        self.loaded.errors.append(diagnostic)
        self.loaded.failures.append((self.chain_nodes(node), diagnostic))
        return diagnostic

    def too_deep(self, node: Node) -> None:
        self.error(node, f"tables nested deeper than {MAX_DEPTH} levels (counting included files)", brace=True)

    def explode(self) -> None:
        """The expansion limit is reached: say so once, at the include being spliced, naming
        the chain of files; nothing more is spliced from any include."""
        if self.exploded:
            return
        self.exploded = True
        names = " → ".join(os.path.basename(real) for real, _ in self.stack)
        include = self.stack[-1][1]
        assert include is not None  # only entries of included files count
        span = include.span
        diagnostic = Diagnostic(
            INCLUDE_ERROR,
            f"includes splice more than {MAX_SPLICED_ENTRIES:,} entries into one document "
            f"(each include splices the whole file again): {names}",
            span,
            notes=self.chain_notes()[1:],
        )
        self.loaded.errors.append(diagnostic)
        self.loaded.failures.append(((), diagnostic))

    # ---- includes ---------------------------------------------------------------------------

    def include(
        self, table: Table, entry: Include, folder: Path, counter: list[int], depth: int, last: _Splice | None
    ) -> _Splice | None:
        """Splice the file `entry` names into `table`. `last`: what the entry before was, when it
        spliced a file that added no positional entry; returns the same for this one."""
        target = entry.path.value
        if not self.loader.follow_includes:
            self.loaded.includes.append(target)
            return None
        if self.exploded:
            return None
        if len(self.stack) > MAX_INCLUDE_DEPTH:
            self.error(entry, f"includes nested deeper than {MAX_INCLUDE_DEPTH} files")
            return None
        found = self._resolved.get((str(folder), target))
        if found is None:
            found = self.resolve(entry, target, folder)
            if found is None:
                return None
            self._resolved[(str(folder), target)] = found
        display, real, identity = found
        chain = [p for p, _ in self.stack]
        if real in chain:
            names = [os.path.basename(p) for p in chain[chain.index(real) :]] + [os.path.basename(real)]
            self.error(entry, "include cycle: " + " → ".join(names))
            return None
        if last is not None and last[0] is table and last[1] == real and last[2] == counter[0]:
            return last  # the same keys set to the same values again: later wins, nothing changes
        document = self.document(entry, display, real, identity)
        if document is None:
            return None
        before = counter[0]
        self.stack.append((real, entry))
        try:
            self.fill(table, document.entries, Path(display).parent, counter, depth)
        finally:
            self.stack.pop()
        return (table, real, before) if counter[0] == before and not self.exploded else None

    def resolve(self, entry: Include, target: str, folder: Path) -> tuple[str, str, tuple[int, int]] | None:
        """(the path to name the file by, its real path, its (device, inode)), or None after
        reporting why not. The real path is what is checked and what is opened."""
        loader = self.loader
        if not target:
            self.error(entry, "include of an empty file name")
            return None
        if "\x00" in target:
            self.error(entry, "include path with a NUL character")
            return None
        if "\\" in target:  # a Windows-born file: `\` is a separator there (docs/format.md#includes)
            written, target = target, target.replace("\\", "/")
            self.rewritten(
                entry,
                IncludeBackslashCode,
                f"include path `{written}` uses `\\` as a separator, which "
                f"only Windows reads: write `/` (`{target}`), which every system reads",
                target,
            )
        candidate = Path(target)
        if candidate.is_absolute():
            if not loader.allow_outside_roots:
                self.error(
                    entry,
                    f"absolute include path `{target}` is refused: "
                    "give it relative to the including file or an include root",
                )
                return None
            places = [candidate]
        else:
            places = [folder / candidate] + [root / candidate for root in loader.include_roots]
        for place in places:
            try:
                real = os.path.realpath(place)
                status = os.stat(real)
            except OSError as error:
                if error.errno in (errno.ENOENT, errno.ENOTDIR):
                    self.probed(place)
                    continue
                self.error(entry, f"cannot look for included file `{target}` at `{place}`: {why(error)}")
                return None
            if stat.S_ISDIR(status.st_mode):
                self.probed(place)
                continue
            if not loader.allow_outside_roots and not self.allowed(real):
                self.error(
                    entry,
                    f"include `{target}` resolves outside the allowed folders "
                    f"(the project root {self.root} and the include roots)",
                )
                return None
            if not stat.S_ISREG(status.st_mode):
                self.error(entry, f"included `{target}` is not a regular file (a FIFO, socket or device)")
                return None
            display = os.path.normpath(place)
            if os.path.realpath(display) != real:  # `..` after a linked folder: name the real file
                display = real
            self.loaded.places[os.path.join(os.getcwd(), place)] = real
            return display, real, (status.st_dev, status.st_ino)
        if not candidate.is_absolute():
            for base in [folder, *loader.include_roots]:
                spelled = _spelled_on_disk(base, target)
                if spelled is not None:  # found as Windows and macOS find it: in another case
                    self.rewritten(
                        entry,
                        IncludeCaseCode,
                        f"include path `{target}` names `{spelled}` in another "
                        "letter case: found on Windows and macOS, not on Linux; write it as on disk",
                        spelled,
                    )
                    return self.resolve(entry, spelled, folder)
        looked = ", ".join(str(p.parent) or "." for p in places)
        self.error(entry, f"included file `{target}` not found (looked in {looked})")
        return None

    def rewritten(self, entry: Include, code: type[Code], message: str, path: str) -> None:
        """A warning at the include's path whose safe fix writes `path` instead."""
        span = entry.path.span
        fix = None
        if path.isprintable() and '"' not in path:  # else no fix: what to write is not plain
            fix = Fix(f"write `{path}`", (Edit(span.path, span.start, span.end, f'"{path}"'),))
        self.note(Diagnostic(code.code, message, span, severity="warning", notes=self.chain_notes(), fix=fix))

    def probed(self, place: Path) -> None:
        """Note a place looked in without finding a file. The path is made absolute but not
        normalised: `..` is then resolved by the system when the cache looks again, as it was
        when the loader looked, also through symbolic links."""
        probe = os.path.join(os.getcwd(), place)
        if probe not in self._probed:
            self._probed.add(probe)
            self.loaded.probes.append(probe)

    def allowed(self, real: str) -> bool:
        """Is a real path (no links, no `..`) inside the real project root or an include root?"""
        if self._real_roots is None:
            self._real_roots = [Path(os.path.realpath(root)) for root in [self.root, *self.loader.include_roots]]
        path = Path(real)
        return any(path.is_relative_to(root) for root in self._real_roots)

    def document(self, entry: Include, display: str, real: str, identity: tuple[int, int]) -> Document | None:
        cache = self.loader._cache
        if real in cache:
            document = cache[real]
            if document is None and real in self._unreadable:
                self.error(entry, self._unreadable[real])
            elif document is None:  # its syntax errors are reported once, in the file
                self.loaded.failures.append((self.chain_nodes(entry), self._first_error_of(real)))
        else:
            document = None
            try:
                data = read_bytes(real, follow_symlinks=False, identity=identity)
                document = parse(data, display)
            except OSError as error:
                message = cannot_read(error, f"included file `{display}`")
                self._unreadable[real] = message
                self.error(entry, message)
            except ParseError as error:
                span = entry.span
                notes = (f"in the file included at {span.path}:{span.line}:{span.column}",) + self.chain_notes()
                for diagnostic in error.diagnostics:
                    diagnostic.notes = diagnostic.notes + notes
                    self.loaded.errors.append(diagnostic)
                if error.diagnostics:
                    self.loaded.failures.append((self.chain_nodes(entry), error.diagnostics[0]))
            cache[real] = document
        if document is not None and real not in self.loaded.documents:
            self.loaded.documents[real] = document
            for note in document.notes:
                self.note(note)
        return document

    def _first_error_of(self, real: str) -> Diagnostic:
        for diagnostic in self.loaded.errors:
            if diagnostic.span is not None and os.path.realpath(diagnostic.span.path) == real:
                return diagnostic
        return self.loaded.errors[0] if self.loaded.errors else Diagnostic(INCLUDE_ERROR, f"`{real}` could not be read")


# ---- the public functions ---------------------------------------------------------------------


def _spelled_on_disk(base: Path, target: str) -> str | None:
    """`target` (relative, `/`-separated) as spelled on disk under `base` when it names a
    regular file there in another letter case, each part matching exactly one name; else None.
    Only looked for when the include is not found: one folder listing per part."""
    parts = [part for part in target.split("/") if part not in ("", ".")]
    if not parts or ".." in parts:
        return None
    current, spelled = base, []
    for part in parts:
        if (current / part).exists():
            name = part
        else:
            try:
                matches = [e for e in os.listdir(current or ".") if e.casefold() == part.casefold()]
            except OSError:
                return None
            if len(matches) != 1:
                return None
            name = matches[0]
        spelled.append(name)
        current = current / name
    found = "/".join(spelled)
    return found if found != "/".join(parts) and os.path.isfile(current) else None


def loads(
    text: str | bytes, path: str | Path | None = None, include_roots: Iterable[str | os.PathLike[str]] = ()
) -> Table:
    """Parse a document from text; includes resolve against `path`'s folder (or the current one).
    Raises ParseError carrying every error found."""
    return Loader(include_roots).loads(text, path).raise_errors()


def load(
    path: str | Path,
    include_roots: Iterable[str | os.PathLike[str]] = (),
    project_root: str | Path | None = None,
    allow_outside_roots: bool = False,
) -> Table:
    """Read a file with its includes. Raises ParseError carrying every error found; a file that
    cannot be read raises UnreadableFileError, which is also the OSError the system gave
    (FileNotFoundError, PermissionError, IsADirectoryError...) and a ParseError."""
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"load() takes a path (str or os.PathLike), not {type(path).__name__}")
    return Loader(include_roots, project_root, allow_outside_roots).load(path).raise_errors()
