"""The lint cache: `.targetcurves_cache/` at the project root (or `cache-dir`).

A file's findings are reused when its bytes, the bytes of every file it included, its settings
and the linter itself are all unchanged: an entry holds the file's content hash, its settings'
fingerprint and the linter's fingerprint (the version, and the size and time of each of the
package's source files, so that an edited checkout never reads stale results, and the rule
plugins installed with their versions), and the hash of
each included file, all checked on use, and the places includes looked in before the file
they found (a file appearing at one of them would now be included instead): each must still
not be a file, one stat call each; and each include by the place it was found at, as written
(not normalised, so through any linked folder): each must still resolve to the same real file
(re-pointing a linked include folder is a miss even when both targets hold the same bytes).
As git does with its index, a file whose size, modification time, change time and inode
equal those recorded when it was hashed, and whose time was then at least 2 s old, is taken as
unchanged without reading it again (a file replaced by another, or touched by `chmod` or a
rename over it, is read again); any other file is read and hashed.
Results with an include error are not cached (a missing file may appear).

The cache is one JSON file (never pickle: a cache folder may come from anyone), read once and
written once per run, atomically, merged with what another run wrote meanwhile. A cache that
is corrupt (however deeply nested), unreadable or unwritable is ignored: it never fails a run.

A cache folder may come from a repository, so it is used only when it is targetcurves' own
(docs/lint.md, "The cache"): a new folder, or a real folder (not a link) of this user that is
empty or holds the CACHEDIR.TAG targetcurves writes. Any other folder is refused with a
message and the run goes on without a cache. A folder the user named (`--cache-dir`,
`TARGETCURVES_CACHE_DIR`) may be a link and need not be empty. Its files are read without
following a link, never from a FIFO or device, and written only as new regular files renamed
into place (`fileio.write_unnamed`), never through a link planted in the folder.
"""

from __future__ import annotations

import contextlib
import json
import os
import stat
from functools import lru_cache
from pathlib import Path
from typing import Any

from ..core.digest import digest
from ..core.reading import read_bytes
from ..rules import plugins
from .engine import content_hash
from .findings import Finding
from .results import FileResult

CACHE_DIR_NAME = ".targetcurves_cache"
_FORMAT = 3
_FILE = "lint-v2.json"
_TAG = "CACHEDIR.TAG"
_SIGNATURE = "Signature: 8a477f597d28d172789f06886806bc55"
_TAG_TEXT = f"{_SIGNATURE}\n# targetcurves lint cache\n"
_IGNORE_TEXT = "# Created by targetcurves automatically.\n*\n"
#: A stamp is trusted only when the file's time is this much older than its reading (coarse
#: file-system clocks tick in up to 2 s).
RACY_NS = 2_000_000_000


@lru_cache(maxsize=1)
def linter_fingerprint() -> str:
    import targetcurves

    package = Path(targetcurves.__file__).resolve().parent
    parts = [targetcurves.__version__]
    # An installed copy changes only when it is installed again, which writes its RECORD (the
    # list of its files with their hashes) anew: one stat instead of one for each of the ~180
    # source files (start-up time, docs/lint.md#start-up-time). A checkout: each file.
    record = package.parent / f"targetcurves-{targetcurves.__version__}.dist-info" / "RECORD"
    with contextlib.suppress(OSError):
        stat = record.stat()
        parts.append(f"{record}:{stat.st_size}:{stat.st_mtime_ns}")
        parts.append(plugins.fingerprint())
        return digest("\n".join(parts).encode())
    # every folder of the package, at any depth (the rules live in rules/<topic>/)
    folders = [package] + sorted(
        Path(root) / name for root, names, _ in os.walk(package) for name in names if not name.startswith((".", "_"))
    )
    grammar = package.parent / "grammar"
    if grammar.is_dir():
        folders.append(grammar)
    for folder in folders:
        try:
            with os.scandir(folder) as entries:
                for entry in sorted(entries, key=lambda e: e.name):
                    if entry.name.endswith((".py", ".lark")):
                        stat = entry.stat()
                        parts.append(f"{entry.path}:{stat.st_size}:{stat.st_mtime_ns}")
        except OSError:
            continue
    parts.append(plugins.fingerprint())  # the rule plugins installed, and their versions
    return digest("\n".join(parts).encode())


def _unnamed(record: list[Any], top: str) -> list[Any]:
    """A finding's record with its paths stored as None (the linted file) or absolute."""

    def store(path: str) -> str | None:
        absolute = os.path.abspath(path)
        return None if absolute == top else absolute

    record[4] = store(record[4])
    if record[-1] is not None:
        for edit in record[-1][2]:
            edit[0] = store(edit[0])
    return record


def _named(record: list[Any], path: str) -> list[Any]:
    """The reverse of _unnamed, naming the linted file as it is named in this run."""
    cwd = os.getcwd() + os.sep

    def load(stored: str | None) -> str:
        if stored is None:
            return path
        return stored[len(cwd) :] if stored.startswith(cwd) else stored

    record[4] = load(record[4])
    if record[-1] is not None:
        for edit in record[-1][2]:
            edit[0] = load(edit[0])
    return record


def _refusal(folder: Path, named: bool) -> str | None:
    """Why the folder is not targetcurves' own cache folder (see the module), or None."""
    from ..core.fileio import WriteError, ensure_folder

    try:
        os.lstat(folder)
    except OSError:
        return None  # made fresh when the cache is written (or, unwritable, silently ignored)
    try:
        ensure_folder(folder, follow=named)
    except WriteError as error:
        return f"the cache folder {error}: the cache is not used"
    if named or _is_ours(folder):
        return None
    return (
        f"the cache folder {folder} is not targetcurves' own (it is not empty and has no CACHEDIR.TAG "
        "written by targetcurves): the cache is not used; remove the folder or choose another with --cache-dir"
    )


def _is_ours(folder: Path) -> bool:
    try:
        with os.scandir(folder) as entries:
            if next(entries, None) is None:
                return True
        tag = read_bytes(folder / _TAG, follow_symlinks=False, limit=4096)
    except OSError:
        return False
    return tag.decode("utf-8", "replace").startswith(_SIGNATURE) and "targetcurves" in tag.decode("utf-8", "replace")


class LintCache:
    def __init__(self, folder: Path, *, named: bool = True):
        self.folder = Path(folder)
        #: why this folder is not used (a message for the user), or None
        self.refusal = _refusal(self.folder, named)
        self.entries: dict[str, dict[str, Any]] = {}
        self.changed: dict[str, dict[str, Any]] = {}
        self._hashes: dict[str, str] = {}
        #: the places known to be still without a file, in this run
        self._absent: dict[str, bool] = {}
        #: place as written -> the real path it resolves to now, in this run
        self._leads: dict[str, str] = {}
        #: files found unchanged by their content whose stamps can now be trusted
        self.restamped: dict[str, list[int]] = {}
        self._load()

    def _load(self) -> None:
        self.entries = self._read()

    def _read(self) -> dict[str, dict[str, Any]]:
        if self.refusal is not None:
            return {}
        try:
            data = json.loads(read_bytes(self.folder / _FILE, follow_symlinks=False))
            if not isinstance(data, dict) or data.get("format") != _FORMAT:
                return {}
            entries = data.get("entries")
            return entries if isinstance(entries, dict) else {}
        except (OSError, ValueError, RecursionError):  # RecursionError: JSON nested too deep
            return {}

    @staticmethod
    def key(settings_fingerprint: str) -> str:
        return f"{linter_fingerprint()}:{settings_fingerprint}"

    def _same_content(self, path: str, expected: str, stamp: list[int]) -> bool:
        """Does the file still hold the bytes hashed as `expected`? Its stamp answers without
        reading it when the size and time are unchanged and the time was at least RACY_NS
        before the bytes were read (git's rule against a change within one clock tick)."""
        known = self._hashes.get(path)
        if known is not None:
            return known == expected
        same = False
        try:
            status = os.stat(path)
            size, mtime, read_at, ctime, inode = stamp
            if (
                status.st_size == size
                and status.st_mtime_ns == mtime
                and status.st_ctime_ns == ctime
                and status.st_ino == inode
                and read_at - mtime >= RACY_NS
            ):
                same = True
            else:
                from .engine import read_stamped

                data, new_stamp = read_stamped(path)
                same = content_hash(data) == expected
                if same and new_stamp[2] - new_stamp[1] >= RACY_NS:
                    self.restamped[path] = new_stamp
        except (OSError, TypeError, ValueError):
            same = False
        self._hashes[path] = expected if same else ""
        return same

    def _still_absent(self, path: str) -> bool:
        """Is there still no file at a place an include looked in (and found none)?"""
        known = self._absent.get(path)
        if known is None:
            known = self._absent[path] = not os.path.isfile(path)
        return known

    def _still_leads(self, place: str, real: str) -> bool:
        """Does the place an include was found at, as written, still resolve to that file?"""
        known = self._leads.get(place)
        if known is None:
            known = self._leads[place] = os.path.realpath(place)
        return known == real

    def lookup(self, path: str, settings_fingerprint: str, absolute: str | None = None) -> FileResult | None:
        """The cached result for the file as it is now, with these settings, or None."""
        absolute = absolute or os.path.abspath(path)
        entry = self.entries.get(absolute)
        if not isinstance(entry, dict):
            return None
        try:
            if entry["key"] != self.key(settings_fingerprint):
                return None
            if not self._same_content(absolute, entry["hash"], entry["stamp"]):
                return None
            dependencies = entry["dependencies"]
            for dependency, (expected, *stamp) in dependencies.items():
                if not expected or not self._same_content(dependency, expected, stamp):
                    return None
            probes = entry["probes"]
            if not all(isinstance(probe, str) and self._still_absent(probe) for probe in probes):
                return None
            places = entry["places"]
            if not all(self._still_leads(place, real) for place, real in places.items()):
                return None
            findings = [Finding.from_record(_named(record, path)) for record in entry["findings"]]
            # keyed relative to the suppressions file, whose digest is in the settings' key
            tally = [[str(f), str(code), str(curve), int(n)] for f, code, curve, n in entry["tally"]]
            suppressed = int(entry["suppressed"])
            curve_paths = [str(p) for p in entry.get("curves", [])]
        except Exception:  # an entry is data from disk: whatever is wrong with it, it is a miss
            return None
        if absolute in self.restamped or any(d in self.restamped for d in dependencies):
            refreshed = dict(entry)
            refreshed["stamp"] = self.restamped.get(absolute, entry["stamp"])
            refreshed["dependencies"] = {
                d: [values[0], *self.restamped[d]] if d in self.restamped else values
                for d, values in dependencies.items()
            }
            self.changed[absolute] = refreshed
        return FileResult(
            path,
            findings,
            entry["hash"],
            dict(dependencies),
            probes=list(probes),
            places=dict(places),
            cacheable=True,
            from_cache=True,
            stamp=entry["stamp"],
            suppression_tally=tally,
            suppressed=suppressed,
            curve_paths=curve_paths,
        )

    def store(self, result: FileResult, settings_fingerprint: str) -> None:
        if not result.cacheable or result.content_hash is None or result.stamp is None:
            return
        top = os.path.abspath(result.path)
        self.changed[top] = {
            "key": self.key(settings_fingerprint),
            "hash": result.content_hash,
            "stamp": result.stamp,
            "dependencies": result.dependencies,
            "probes": result.probes,
            "places": result.places,
            "findings": [_unnamed(f.to_record(), top) for f in result.findings],
            "tally": result.suppression_tally,
            "suppressed": result.suppressed,
            "curves": result.curve_paths,
        }

    def save(self) -> None:
        """Write the entries of this run, merged with the file as it is now; errors are ignored."""
        if not self.changed or self.refusal is not None:
            return
        from ..core.fileio import ensure_folder, write_unnamed

        try:
            ensure_folder(self.folder, follow=True)  # checked by _refusal when it was there
            for name, text in ((".gitignore", _IGNORE_TEXT), (_TAG, _TAG_TEXT)):
                if not _is_regular(self.folder / name):
                    write_unnamed(self.folder / name, text, durable=False)  # a link planted there is replaced
            merged = self._read()
            merged.update(self.changed)
            for path in [p for p in merged if p not in self.changed and not os.path.exists(p)]:
                del merged[path]
            text = json.dumps({"format": _FORMAT, "entries": merged}, separators=(",", ":"))
            write_unnamed(self.folder / _FILE, text, durable=False)  # a cache: not synced
        except (OSError, ValueError, RecursionError):
            pass


def _is_regular(path: Path) -> bool:
    try:
        return stat.S_ISREG(os.lstat(path).st_mode)
    except OSError:
        return False
