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
is corrupt, unreadable or unwritable is ignored: it never fails a run.
"""

from __future__ import annotations

import hashlib
import json
import os
from functools import lru_cache
from pathlib import Path
from typing import Any

from ..rules import plugins
from .engine import content_hash
from .findings import Finding
from .results import FileResult

CACHE_DIR_NAME = ".targetcurves_cache"
_FORMAT = 3
_FILE = "lint-v2.json"
#: A stamp is trusted only when the file's time is this much older than its reading (coarse
#: file-system clocks tick in up to 2 s).
RACY_NS = 2_000_000_000


@lru_cache(maxsize=1)
def linter_fingerprint() -> str:
    import targetcurves

    package = Path(targetcurves.__file__).resolve().parent
    parts = [targetcurves.__version__]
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
    return hashlib.blake2b("\n".join(parts).encode(), digest_size=16).hexdigest()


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


class LintCache:
    def __init__(self, folder: Path):
        self.folder = Path(folder)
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
        try:
            with open(self.folder / _FILE, encoding="utf-8") as handle:
                data = json.load(handle)
            if not isinstance(data, dict) or data.get("format") != _FORMAT:
                return {}
            entries = data.get("entries")
            return entries if isinstance(entries, dict) else {}
        except (OSError, ValueError, UnicodeDecodeError):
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
        }

    def save(self) -> None:
        """Write the entries of this run, merged with the file as it is now; errors are ignored."""
        if not self.changed:
            return
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            ignore = self.folder / ".gitignore"
            if not ignore.exists():
                ignore.write_text("# Created by targetcurves automatically.\n*\n", encoding="utf-8")
            tag = self.folder / "CACHEDIR.TAG"
            if not tag.exists():
                tag.write_text(
                    "Signature: 8a477f597d28d172789f06886806bc55\n# targetcurves lint cache\n", encoding="utf-8"
                )
            merged = self._read()
            merged.update(self.changed)
            for path in [p for p in merged if p not in self.changed and not os.path.exists(p)]:
                del merged[path]
            from ..core.fileio import write_atomic

            write_atomic(self.folder / _FILE, json.dumps({"format": _FORMAT, "entries": merged}, separators=(",", ":")))
        except (OSError, ValueError):
            pass
