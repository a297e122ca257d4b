"""The suppressions file: a baseline kept beside the configuration, never in the assets
(ESLint's bulk suppressions, `eslint-suppressions.json`, as the model; docs/lint.md#suppressions-file).

`targetcurves-suppressions.json` counts today's findings by file, code and curve:

    {
      "format": 1,
      "suppressions": {
        "aircraft.graphics": {
          "TC106": {"parts.1.rotation": 1},
          "TC113": {"": 2}
        }
      }
    }

Paths are relative to the file's folder, with `/`; the curve is its dotted path (docs/curves.md),
`""` for a finding outside every curve. Keys carry no line numbers, so a recorded finding stays
suppressed when lines are inserted or removed above it; a file renamed is a new file. A run
suppresses the findings of a (file, code, curve) when there are at most as many as recorded,
and reports all of them when there are more (which of them is new cannot be told): that is
ESLint's rule too. Recorded counts above what a run finds are reported once, with the command
that prunes them. The file is written sorted, one count per line, with a newline at the end: the
same findings give the same bytes on every machine, and two branches that touch different files
merge without a conflict.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Mapping
from pathlib import Path

from ..core.diagnostics import Diagnostic
from ..core.fileio import write_atomic
from ..core.reading import cannot_read, read_bytes
from ..core.records import FrozenRecord, Record
from ..core.records import set_field as _set
from . import registry

FILE_NAME = "targetcurves-suppressions.json"
FORMAT = 1
#: The curve key of a finding outside every curve.
NO_CURVE = ""
_CURVE_NOTE = "in the curve `"

#: file -> code -> curve -> count
Counts = dict[str, dict[str, dict[str, int]]]
#: (file, code, curve)
Key = tuple[str, str, str]


class SuppressionsError(Exception):
    """A suppressions file that cannot be read or used (exit 2, with the file's name)."""


def curve_of(notes: Iterable[str]) -> str:
    """The curve a finding is in, from the note every curve finding carries (curvefacts)."""
    for note in notes:
        if note.startswith(_CURVE_NOTE) and note.endswith("`"):
            return note[len(_CURVE_NOTE) : -1]
    return NO_CURVE


def countable(code: str) -> bool:
    """Whether findings of this code can be suppressed: not a syntax error, an unreadable file
    or an unused `noqa` (the same as `--add-noqa`)."""
    return code not in registry.ALWAYS_ON and code != registry.UNUSED_NOQA


class Recorded(FrozenRecord):
    """What a lint run suppresses: the counts, and the folder their paths are relative to.
    Plain data: it travels to the worker processes once per run."""

    __slots__ = ("folder", "counts", "digest")
    folder: str
    counts: Mapping[str, Mapping[str, Mapping[str, int]]]
    #: a digest of the counts, for the cache key (a changed file is a new key)
    digest: str

    def __init__(
        self,
        folder: str,
        counts: Mapping[str, Mapping[str, Mapping[str, int]]] | None = None,
        digest: str = "",
    ) -> None:
        _set(self, "folder", folder)
        _set(self, "counts", {} if counts is None else counts)
        _set(self, "digest", digest)

    def file_key(self, path: str) -> str:
        relative = os.path.relpath(os.path.abspath(path), self.folder)
        return relative.replace(os.sep, "/")

    def apply(self, diagnostics: list[Diagnostic]) -> tuple[list[Diagnostic], dict[Key, int]]:
        """The diagnostics to report, and the tally of every countable one by key (the
        suppressed ones included: what `--suppress-all` records and `--prune-suppressions`
        compares with)."""
        keys: list[Key | None] = []
        tally: dict[Key, int] = {}
        files: dict[str, str] = {}
        for diagnostic in diagnostics:
            if not countable(diagnostic.code):
                keys.append(None)
                continue
            name = diagnostic.filename
            file = files.get(name)
            if file is None:
                file = files[name] = self.file_key(name)
            key = (file, diagnostic.code, curve_of(diagnostic.notes))
            keys.append(key)
            tally[key] = tally.get(key, 0) + 1
        reported = []
        for diagnostic, counted in zip(diagnostics, keys, strict=True):
            if counted is not None:
                recorded = self.counts.get(counted[0], {}).get(counted[1], {}).get(counted[2], 0)
                if tally[counted] <= recorded:
                    continue
                if recorded:
                    diagnostic.notes = (
                        *diagnostic.notes,
                        f"{FILE_NAME} records {recorded} of these here, and there are {tally[counted]}: all are shown",
                    )
            reported.append(diagnostic)
        return reported, tally


def load(path: Path) -> Recorded:
    """Read a suppressions file; a missing one records nothing."""
    folder = str(path.resolve().parent)
    try:
        data = read_bytes(path)
    except FileNotFoundError:
        return Recorded(folder)
    except (OSError, ValueError) as error:
        raise SuppressionsError(f"{path}: {cannot_read(error, 'the suppressions file')}") from None
    try:
        document = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError) as error:
        raise SuppressionsError(f"{path}: not a suppressions file ({error}); fix it or record it again") from None
    counts = _checked(document, path)
    return Recorded(folder, counts, _digest(counts))


_loaded: dict[str, tuple[tuple[int, int], Recorded]] = {}


def for_file(config: str | None, path: str) -> Recorded | None:
    """The suppressions file that applies to one file (the language server): beside the
    configuration that applies to it, or at its project's root; None when there is none. Read
    again only when it changed (size and time)."""
    from ..data.loader import project_folder

    folder = project_folder(config, Path(path).resolve().parent)
    where = folder / FILE_NAME
    try:
        status = os.stat(where)
    except OSError:
        return None
    stamp = (status.st_size, status.st_mtime_ns)
    known = _loaded.get(str(where))
    if known is not None and known[0] == stamp:
        return known[1]
    recorded = load(where)
    _loaded[str(where)] = (stamp, recorded)
    return recorded


def _checked(document: object, path: Path) -> Counts:
    def bad(what: str) -> SuppressionsError:
        return SuppressionsError(f"{path}: {what}; record it again with `targetcurves lint --suppress-all`")

    if not isinstance(document, dict) or document.get("format") != FORMAT:
        raise bad(f'not a suppressions file of format {FORMAT} (`"format": {FORMAT}` missing)')
    unknown = sorted(set(document) - {"format", "suppressions"})
    if unknown:
        raise bad(f"unknown key `{unknown[0]}`")
    table = document.get("suppressions", {})
    if not isinstance(table, dict):
        raise bad("`suppressions` is not a table")
    counts: Counts = {}
    for file, codes in table.items():
        if not isinstance(codes, dict):
            raise bad(f"the entry of `{file}` is not a table of codes")
        for code, curves in codes.items():
            if not isinstance(curves, dict):
                raise bad(f"`{file}` / `{code}` is not a table of curves")
            for curve, count in curves.items():
                if type(count) is not int or count < 1:
                    raise bad(f"`{file}` / `{code}` / `{curve}`: the count must be a whole number of 1 or more")
                counts.setdefault(file, {}).setdefault(code, {})[curve] = count
    return counts


def _digest(counts: Mapping) -> str:
    import hashlib

    return hashlib.sha256(json.dumps(counts, sort_keys=True).encode()).hexdigest()[:16]


def dumps(counts: Mapping[str, Mapping[str, Mapping[str, int]]]) -> str:
    """The file's text: sorted, two-space indents, a newline at the end (stable in git)."""
    cleaned = {
        file: {code: dict(sorted(curves.items())) for code, curves in sorted(codes.items()) if curves}
        for file, codes in sorted(counts.items())
    }
    cleaned = {file: codes for file, codes in cleaned.items() if codes}
    return json.dumps({"format": FORMAT, "suppressions": cleaned}, indent=2, ensure_ascii=False) + "\n"


def save(path: Path, counts: Mapping[str, Mapping[str, Mapping[str, int]]]) -> None:
    write_atomic(path, dumps(counts))


class Outcome(Record):
    """What a run did with the suppressions file."""

    __slots__ = ("suppressed", "unused", "written", "recorded_now")
    suppressed: int
    #: recorded counts above what was found, in the files this run looked at
    unused: int
    #: --suppress-all / --suppress-rule / --prune-suppressions: the counts written
    written: Counts | None
    recorded_now: int

    def __init__(
        self,
        suppressed: int = 0,
        unused: int = 0,
        written: Counts | None = None,
        recorded_now: int = 0,
    ) -> None:
        self.suppressed = suppressed
        self.unused = unused
        self.written = written
        self.recorded_now = recorded_now


def tallies_of(results: Iterable) -> dict[Key, int]:
    """The tallies of a run's results; a file included by several linted files counts once
    (the largest tally of its results)."""
    merged: dict[Key, int] = {}
    for result in results:
        for file, code, curve, count in result.suppression_tally:
            key = (file, code, curve)
            if count > merged.get(key, 0):
                merged[key] = count
    return merged


def looked_at(recorded: Recorded, results: Iterable) -> set[str]:
    """The files (keys) a run looked at: each linted file and every file it included."""
    files = set()
    for result in results:
        files.add(recorded.file_key(result.path))
        for dependency in result.dependencies:
            files.add(recorded.file_key(dependency))
    return files


def suppressed_count(recorded: Recorded, tally: Mapping[Key, int]) -> int:
    """How many findings the counts suppressed (each finding once, however many files include it)."""
    total = 0
    for (file, code, curve), count in tally.items():
        if count <= recorded.counts.get(file, {}).get(code, {}).get(curve, 0):
            total += count
    return total


def unused_count(recorded: Recorded, tally: Mapping[Key, int], files: set[str]) -> int:
    unused = 0
    for file in files & set(recorded.counts):
        for code, curves in recorded.counts[file].items():
            for curve, count in curves.items():
                unused += max(0, count - tally.get((file, code, curve), 0))
    return unused


def record(recorded: Recorded, tally: Mapping[Key, int], files: set[str], codes: frozenset[str] | None) -> Counts:
    """The counts after `--suppress-all` (codes None) or `--suppress-rule CODES`: the files this
    run looked at are recorded as they are now (for those codes), the others kept."""
    counts: Counts = {f: {c: dict(v) for c, v in cs.items()} for f, cs in recorded.counts.items()}
    for file in files:
        kept = {c: v for c, v in counts.get(file, {}).items() if codes is not None and c not in codes}
        counts[file] = kept
    for (file, code, curve), count in tally.items():
        if codes is None or code in codes:
            counts.setdefault(file, {}).setdefault(code, {})[curve] = count
    return counts


def prune(recorded: Recorded, tally: Mapping[Key, int], files: set[str]) -> Counts:
    """The counts after `--prune-suppressions`: in the files this run looked at, each count
    lowered to what occurs now (gone when nothing does); records of files that no longer
    exist are dropped."""
    counts: Counts = {}
    for file, codes in recorded.counts.items():
        if file not in files:
            if os.path.exists(os.path.join(recorded.folder, file)):
                counts[file] = {c: dict(v) for c, v in codes.items()}
            continue
        for code, curves in codes.items():
            for curve, count in curves.items():
                now = min(count, tally.get((file, code, curve), 0))
                if now:
                    counts.setdefault(file, {}).setdefault(code, {})[curve] = now
    return counts
