"""Linting paths: find the files, take what the cache knows, lint the rest (in parallel), and
put the findings together in one stable order.

A file included by several linted files is reported once: findings with the same code,
file, place and message are one. With --fix, a fixable finding inside another linted file is
left to that file's own run (which fixes it, or reports it).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

from ..core.records import Record
from ..data.loader import project_folder as project_folder_of
from ..settings.files import discover
from . import registry, suppressions_file
from .config import ConfigError, ConfigResolver
from .findings import Finding
from .output import SHOWS_EDITS
from .parallel import default_jobs, lint_files
from .results import FileResult
from .suppressions_file import Outcome, Recorded


class LintOptions(Record):
    __slots__ = (
        "fix",
        "unsafe_fixes",
        "diff",
        "jobs",
        "cache",
        "cache_dir",
        "config",
        "isolated",
        "overrides",
        "force_exclude",
        "respect_gitignore",
        "fixes",
        "fix_edits",
        "progress",
        "suppressions_location",
        "suppress",
        "suppress_codes",
        "changed_since",
        "shard",
    )
    fix: bool
    unsafe_fixes: bool
    diff: bool
    jobs: int | None
    cache: bool
    cache_dir: str | None
    config: str | None
    isolated: bool
    #: settings given on the command line (kebab-case keys, as in a configuration file)
    overrides: dict
    force_exclude: bool | None
    respect_gitignore: bool | None
    #: whether findings carry their fixes: the command asks for them only when what it prints
    #: or counts shows them (TC114's fixes cost more than finding the problem); always with
    #: `fix` or `diff`
    fixes: bool
    #: whether those fixes carry their edits: the full view, the summary line and --statistics
    #: show only a fix's title and whether it applies (output.SHOWS_EDITS show the edits);
    #: always with `fix` or `diff`. None: as the configuration's `output-format` asks
    fix_edits: bool | None
    #: called as progress(done, total, path) after each file linted (a progress display)
    progress: Callable[[int, int, str], None] | None
    #: the suppressions file (docs/lint.md#suppressions-file): where it is (None: beside the
    #: configuration at the project root), and what to do with it: None (apply it), "all"
    #: (--suppress-all), "rule" (--suppress-rule, `suppress_codes`), "prune"
    suppressions_location: str | None
    suppress: str | None
    suppress_codes: frozenset[str]
    #: lint only the files changed since this git revision, and those that include them
    changed_since: str | None
    #: lint only this shard (K, N) of the files: the K-th of N, from 1
    shard: tuple[int, int] | None

    def __init__(
        self,
        fix: bool = False,
        unsafe_fixes: bool = False,
        diff: bool = False,
        jobs: int | None = None,
        cache: bool = True,
        cache_dir: str | None = None,
        config: str | None = None,
        isolated: bool = False,
        overrides: dict | None = None,
        force_exclude: bool | None = None,
        respect_gitignore: bool | None = None,
        fixes: bool = True,
        fix_edits: bool | None = True,
        progress: Callable[[int, int, str], None] | None = None,
        suppressions_location: str | None = None,
        suppress: str | None = None,
        suppress_codes: frozenset[str] = frozenset(),
        changed_since: str | None = None,
        shard: tuple[int, int] | None = None,
    ) -> None:
        self.fix = fix
        self.unsafe_fixes = unsafe_fixes
        self.diff = diff
        self.jobs = jobs
        self.cache = cache
        self.cache_dir = cache_dir
        self.config = config
        self.isolated = isolated
        self.overrides = {} if overrides is None else overrides
        self.force_exclude = force_exclude
        self.respect_gitignore = respect_gitignore
        self.fixes = fixes
        self.fix_edits = fix_edits
        self.progress = progress
        self.suppressions_location = suppressions_location
        self.suppress = suppress
        self.suppress_codes = suppress_codes
        self.changed_since = changed_since
        self.shard = shard


class LintReport(Record):
    __slots__ = ("findings", "results", "resolver", "messages", "suppressions", "suppressions_path")
    findings: list[Finding]
    results: list[FileResult]
    resolver: ConfigResolver
    messages: list[str]
    #: what the run did with the suppressions file (None: there is none)
    suppressions: Outcome | None
    suppressions_path: Path | None

    def __init__(
        self,
        findings: list[Finding],
        results: list[FileResult],
        resolver: ConfigResolver,
        messages: list[str] | None = None,
        suppressions: Outcome | None = None,
        suppressions_path: Path | None = None,
    ) -> None:
        self.findings = findings
        self.results = results
        self.resolver = resolver
        self.messages = [] if messages is None else messages
        self.suppressions = suppressions
        self.suppressions_path = suppressions_path

    @property
    def files(self) -> list[str]:
        return [r.path for r in self.results]

    @property
    def sources(self) -> dict:
        """The texts not on disk that findings are in (standard input), by path."""
        return {r.path: r.source for r in self.results if r.source is not None}

    @property
    def fixed(self) -> int:
        return sum(r.fixed for r in self.results)

    @property
    def diffs(self) -> list[str]:
        return [r.diff for r in self.results if r.diff]

    @property
    def internal_errors(self) -> list[str]:
        return [r.internal_error for r in self.results if r.internal_error]

    @property
    def unreadable(self) -> bool:
        return any(f.code == registry.IO_ERROR for f in self.findings)

    def count(self, severity: str) -> int:
        return sum(1 for f in self.findings if f.severity == severity)


def cache_folder(options: LintOptions, resolver: ConfigResolver) -> tuple[Path, bool]:
    """The cache folder, and whether the user named it (`--cache-dir`, the environment) rather
    than the project's files (a configuration's `cache-dir`, the default): see lint/cache.py."""
    named = options.cache_dir or os.environ.get("TARGETCURVES_CACHE_DIR")
    if named:
        return Path(named), True
    if resolver.root.cache_dir:
        return Path(resolver.root.cache_dir), False
    from .cache import CACHE_DIR_NAME

    return project_folder(resolver) / CACHE_DIR_NAME, False


def project_folder(resolver: ConfigResolver) -> Path:
    """The project's root: the folder of the configuration that applies here, or the folder
    `find_project_root` finds (where the cache and the suppressions file live)."""
    config = resolver.root.config
    return project_folder_of(config, resolver.cwd)


def suppressions_path(options: LintOptions, resolver: ConfigResolver) -> Path:
    if options.suppressions_location:
        return Path(options.suppressions_location)
    return project_folder(resolver) / suppressions_file.FILE_NAME


def _recorded(options: LintOptions, resolver: ConfigResolver) -> tuple[Path, Recorded | None]:
    """The suppressions file's counts, or None when there is no file and none is to be written."""
    path = suppressions_path(options, resolver)
    if options.suppress is None and not os.path.lexists(path):
        return path, None
    try:
        return path, suppressions_file.load(path)
    except suppressions_file.SuppressionsError as error:
        raise ConfigError(str(error)) from None


def lint_paths(paths, options: LintOptions | None = None) -> LintReport:
    """Lint files and folders (relative paths from the current folder). Raises ConfigError for
    a configuration that cannot be used."""
    options = options or LintOptions()
    resolver = ConfigResolver(config=options.config, isolated=options.isolated, overrides=options.overrides)
    discovered = discover(
        paths, resolver, force_exclude=options.force_exclude, respect_gitignore=options.respect_gitignore
    )
    select(discovered, options, resolver)
    fixing = options.fix or options.diff
    fixes = options.fixes or fixing
    if options.fix_edits is None:  # as the configuration's output-format asks
        edits = fixing or (resolver.root.output_format or "full") in SHOWS_EDITS
    else:
        edits = fixing or options.fix_edits
    where, recorded = _recorded(options, resolver)
    cache = None
    if options.cache:
        from .cache import LintCache

        folder, named = cache_folder(options, resolver)
        cache = LintCache(folder, named=named)
    results: list[FileResult | None] = [None] * len(discovered.files)
    absolute = [os.path.abspath(path) for path, _ in discovered.files]
    misses = []

    # the suppressions file changes what is reported: its counts are part of the key
    suppressed_by = "" if recorded is None else f"/suppressions:{recorded.folder}:{recorded.digest}"

    # results without fixes, or with fixes without their edits, are kept apart: they serve
    # only runs that need no more
    kept_apart = "/without-fixes" if not fixes else "" if edits else "/fix-titles"

    def fingerprint(settings) -> str:
        return settings.fingerprint + kept_apart + suppressed_by

    for index, (path, settings) in enumerate(discovered.files):
        if cache is not None:
            hit = cache.lookup(path, fingerprint(settings), absolute[index])
            if hit is not None and not (
                fixing and any(f.fix is not None and f.fix.applies(options.unsafe_fixes) for f in hit.findings)
            ):
                results[index] = hit
                continue
        misses.append(index)
    # never more processes than files to lint or cores to run them (`--jobs 100000`)
    jobs = max(1, min(options.jobs or default_jobs(), default_jobs(), len(misses)))
    # With several files, TC901's fixes wait until every file has been looked at once: a noqa
    # in one file may be used by a file that includes it, and must not be removed then.
    deferred = frozenset({registry.UNUSED_NOQA}) if fixing and len(discovered.files) > 1 else frozenset()
    linted = lint_files(
        [discovered.files[i] for i in misses],
        jobs=jobs,
        fix=options.fix,
        unsafe=options.unsafe_fixes,
        diff=options.diff,
        deferred=deferred,
        fixes=fixes,
        edits=edits,
        progress=options.progress,
        recorded=recorded,
    )
    for index, result in zip(misses, linted, strict=True):
        results[index] = result
    done: list[FileResult] = results  # type: ignore[assignment]  # each one a hit or linted
    again = _second_round(done, absolute, bool(deferred), options.unsafe_fixes)
    if again:
        protected = frozenset(u for r in done for u in r.noqa_used_elsewhere)
        relinted = lint_files(
            [discovered.files[i] for i in again],
            jobs=jobs,
            fix=options.fix,
            unsafe=options.unsafe_fixes,
            diff=options.diff,
            protected=protected,
            fixes=fixes,
            edits=edits,
            recorded=recorded,
        )
        for index, result in zip(again, relinted, strict=True):
            first = done[index]
            if options.fix:  # the first round's fixes are written: count them and keep its words
                result.fixed += first.fixed
                result.messages[:0] = first.messages
            done[index] = result
    if cache is not None:
        for index in sorted(set(misses) | set(again)):
            cache.store(done[index], fingerprint(discovered.files[index][1]))
        cache.save()
    findings = [Finding.for_path(registry.IO_ERROR, "io-error", path, message) for path, message in discovered.problems]
    findings += _merge(done, absolute, fixing, options.unsafe_fixes)
    # a run over some files cannot tell; a run where nothing declares curves has none to tell
    # of (only then is the module imported: docs/lint.md#start-up-time)
    if options.shard is None and options.changed_since is None and any(s.curves for _, s in discovered.files):
        from .declarations import unused_declarations

        findings += unused_declarations(paths, discovered.files, done)  # type: ignore[arg-type]  # lint's Settings
    findings.sort(key=Finding.sort_key)
    messages = [m for r in done for m in r.messages]
    if cache is not None and cache.refusal is not None:
        messages.append(cache.refusal)
    outcome = None
    if recorded is not None:
        outcome, findings = _use_suppressions(recorded, where, done, findings, options)
    return LintReport(findings, done, resolver, messages, outcome, where)


def select(discovered, options: LintOptions, resolver: ConfigResolver) -> None:
    """--changed-since and --shard: keep the files this run is to lint (docs/lint.md#linting-what-changed)."""
    if options.changed_since is None and options.shard is None:
        return
    from . import selection  # only these runs need it (docs/lint.md#start-up-time)

    if options.changed_since is not None:
        changed = selection.changed_files(options.changed_since, str(resolver.cwd))
        discovered.files = selection.touched_by(discovered.files, changed)
    if options.shard is not None:
        number, total = options.shard
        paths = [path for path, _ in discovered.files]
        discovered.files = selection.shard(discovered.files, paths, project_folder(resolver), number, total)


def _use_suppressions(
    recorded: Recorded, where: Path, results: list[FileResult], findings: list[Finding], options: LintOptions
) -> tuple[Outcome, list[Finding]]:
    """Record, prune or just count: what the run does with the suppressions file."""
    tally = suppressions_file.tallies_of(results)
    files = suppressions_file.looked_at(recorded, results)
    outcome = Outcome(suppressed=suppressions_file.suppressed_count(recorded, tally))
    if options.suppress in ("all", "rule"):
        codes = None if options.suppress == "all" else options.suppress_codes
        outcome.written = suppressions_file.record(recorded, tally, files, codes)

        # what is recorded now is suppressed from this run on (what the engine counted)
        def now_recorded(f: Finding) -> bool:
            key = (recorded.file_key(f.path), f.code, suppressions_file.curve_of(f.notes))
            return key in tally and (codes is None or f.code in codes)

        outcome.recorded_now = sum(1 for f in findings if now_recorded(f)) + outcome.suppressed
        findings = [f for f in findings if not now_recorded(f)]
    elif options.suppress == "prune":
        outcome.written = suppressions_file.prune(recorded, tally, files)
    else:
        outcome.unused = suppressions_file.unused_count(recorded, tally, files)
    if outcome.written is not None:
        try:
            suppressions_file.save(where, outcome.written)
        except OSError as error:
            raise ConfigError(f"{where}: cannot write the suppressions file: {error.strerror or error}") from None
    return outcome, findings


def lint_stdin(data: bytes, filename: str | None = None, options: LintOptions | None = None) -> LintReport:
    """Lint text read from standard input as the file `filename` (its configuration, its
    per-file-ignores, its includes resolved beside it); findings name `filename`, or `-`.
    Never cached; nothing is written (with --fix, the fixed text is the result's `text`).
    Excluded by `--force-exclude` (or `force-exclude = true`), it is not linted."""
    options = options or LintOptions()
    resolver = ConfigResolver(config=options.config, isolated=options.isolated, overrides=options.overrides)
    display = filename or "-"
    settings = resolver.for_file(filename) if filename else resolver.for_folder(resolver.cwd)
    forced = settings.force_exclude if options.force_exclude is None else options.force_exclude
    if filename and forced:
        from ..settings.files import is_excluded

        if is_excluded(os.path.abspath(filename), settings):
            return LintReport([], [FileResult(display)], resolver)
    from .engine import lint_text

    _, recorded = _recorded(options, resolver) if options.suppress is None else (None, None)
    result = lint_text(
        data, display, settings, fix=options.fix, unsafe=options.unsafe_fixes, diff=options.diff, recorded=recorded
    )
    findings = sorted(result.findings, key=Finding.sort_key)
    outcome = None if recorded is None else Outcome(suppressed=result.suppressed)
    return LintReport(findings, [result], resolver, list(result.messages), outcome)


def _second_round(results: list[FileResult], absolute: list[str], fixing: bool, unsafe: bool) -> list[int]:
    """The files to lint again once every file was looked at: with TC901's fixes waiting, those
    that have one to make; and those whose TC901 names a directive another file of the run used
    (through an include), now to be counted as used."""
    marked = {(path, start) for r in results for path, start, _ in r.noqa_used_elsewhere}
    again = []
    for index, (result, top) in enumerate(zip(results, absolute, strict=True)):
        unused = [f for f in result.findings if f.code == registry.UNUSED_NOQA and os.path.abspath(f.path) == top]
        to_fix = fixing and any(f.fix is not None and f.fix.applies(unsafe) for f in unused)
        if to_fix or (marked and any((os.path.realpath(f.path), f.start) in marked for f in unused)):
            again.append(index)
    return again


def _merge(results: list[FileResult], absolute: list[str], fixing: bool, unsafe: bool) -> list[Finding]:
    linted = set(absolute)
    seen: set[tuple] = set()
    merged = []
    places: dict[str, str] = {}  # path -> its absolute form, worked out once per file

    def place(path: str) -> str:
        found = places.get(path)
        if found is None:
            found = places[path] = os.path.normpath(os.path.abspath(path))
        return found

    for result, top in zip(results, absolute, strict=True):
        for finding in result.findings:
            if fixing and finding.fix is not None and finding.fix.applies(unsafe):
                where = place(finding.path)
                if where != top and where in linted:
                    continue
            identity = finding.identity(place(finding.path))
            if identity not in seen:
                seen.add(identity)
                merged.append(finding)
    return merged
