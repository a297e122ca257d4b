"""Linting one file: load it with its includes, run the rules, apply the configuration and the
suppression comments, and (with --fix) apply fixes.

What it returns is plain data (`FileResult`), the same whether the file was linted here, in a
worker process, or taken from the cache.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from functools import partial

from ..core.diagnostics import Diagnostic
from ..core.digest import digest
from ..core.gcpause import gc_paused
from ..core.reading import IoError, cannot_read, read_file
from ..core.source import DecodeError, SourceFile, decode
from ..data.loader import INCLUDE_ERROR, Loaded, Loader
from ..facts.paths import find_curve_tables
from ..rules import all_rules, check
from ..rules.plugins import load_plugins
from . import registry
from .config import Settings
from .findings import Finding
from .noqa import Suppressions
from .results import Checked, FileResult
from .suppressions_file import Recorded


def content_hash(data: bytes) -> str:
    return digest(data)


def read_stamped(path: str) -> tuple[bytes, list[int]]:
    """A file's bytes, and its stamp: [size, mtime_ns, when it was read (ns), ctime_ns, inode].
    The cache uses the stamp as git uses its index: a file whose size, times and inode are
    unchanged, and whose time was well before it was read, need not be read and hashed again."""
    read = read_file(path)
    status = read.status
    return read.data, [status.st_size, status.st_mtime_ns, time.time_ns(), status.st_ctime_ns, status.st_ino]


def _rule_check() -> tuple[Callable[..., list[Diagnostic]], frozenset[str]]:
    """The rules' check and the codes it can report (a seam for the tests). The rules are
    imported unconditionally: a rule module that fails to import fails the run."""
    load_plugins()  # in a worker process started afresh, too
    return check, frozenset(rule.code for rule in all_rules())


def check_text(
    data: bytes | str,
    path: str,
    settings: Settings,
    protected: frozenset = frozenset(),
    *,
    fixes: bool = True,
    recorded: Recorded | None = None,
    edits: bool = True,
) -> Checked:
    """Lint the text of the file at `path` (its includes are read from disk); `protected`:
    noqa directives other files of the run used (Suppressions.unused). Without `fixes`, the
    findings carry no fix: the rules do not build the fixes that cost (TC114's), and with them
    only the findings reported build theirs. Without `edits`, the fixes left for later carry
    their title and applicability only (what the full view and the summary line show).
    `recorded`: the suppressions file's counts; what it suppresses is neither reported nor
    fixed (docs/lint.md#suppressions-file)."""
    loader = Loader(settings.include_roots, None, settings.allow_outside_roots)
    loaded = loader.loads(data, path)
    diagnostics = list(loaded.errors) + list(loaded.notes)
    check, known = _rule_check()
    # only the rules that can report here (per-file-ignores only take codes away)
    codes = sorted(known & settings.enabled)
    # fixes that cost are built below, for the findings that are reported
    extra: dict = {"lazy_fixes": True}
    if settings.curves:  # what the curves mean (docs/schema.md): the declaration rules check it
        extra["declarations"] = settings.curves.for_path
    diagnostics += check(loaded, codes, **extra)
    diagnostics = _unique(diagnostics)
    suppressions = Suppressions(loaded.documents)
    kept = []
    for diagnostic in diagnostics:
        if diagnostic.code not in settings.enabled_for(diagnostic.filename):
            continue
        if suppressions.suppresses(diagnostic):
            continue
        kept.append(diagnostic)
    tally: dict = {}
    suppressed = 0
    if recorded is not None:
        before = len(kept)
        kept, tally = recorded.apply(kept)
        suppressed = before - len(kept)
    if fixes:
        for diagnostic in kept:
            diagnostic.resolve_fix(edits)
    top = next(iter(loaded.documents), None)
    if top is not None:
        enabled = settings.enabled_for(path)
        if registry.UNUSED_NOQA in enabled:
            kept += suppressions.unused(top, enabled, protected)
    findings = []
    notes: dict[tuple[str, ...], tuple[str, ...]] = {}  # one tuple per curve, not per finding
    infos = registry.rules()  # looked up once a file, not once a finding
    for diagnostic in kept:
        code = diagnostic.code
        rule = infos.get(code) or registry.info(code)
        severity = settings.severity.get(code, diagnostic.severity or rule.severity)
        finding = Finding.from_diagnostic(diagnostic, diagnostic.name or rule.name, severity)
        finding.notes = notes.setdefault(finding.notes, finding.notes)
        findings.append(finding)
    findings.sort(key=Finding.sort_key)
    checked = Checked(loaded, kept, findings, suppressions.used_elsewhere(top) if top is not None else [])
    checked.suppression_tally = [[*key, count] for key, count in tally.items()]
    checked.suppressed = suppressed
    return checked


def _unique(diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    # The loader's findings may also be returned by the rules (TC001-TC004 are rules too).
    seen = set()
    out = []
    for d in diagnostics:
        span = d.span
        key = (d.code, d.message, d.filename, span.start if span else None, span.end if span else None)
        if key not in seen:
            seen.add(key)
            out.append(d)
    return out


def read_error(path: str, error: OSError) -> Finding:
    return Finding.for_path(registry.IO_ERROR, IoError.name, path, cannot_read(error))


def lint_file(
    path: str,
    settings: Settings,
    *,
    fix: bool = False,
    unsafe: bool = False,
    diff: bool = False,
    protected: frozenset = frozenset(),
    deferred: frozenset = frozenset(),
    fixes: bool = True,
    recorded: Recorded | None = None,
    edits: bool = True,
) -> FileResult:
    """Lint (and with `fix` or `diff`, fix) one file. Never raises for bad input. `fixes`:
    whether the findings carry their fixes, `edits`: whether those carry their edits (both
    always with `fix` or `diff`); `recorded`: the suppressions file's counts."""
    # A file's work makes many objects that live until its end, and no lasting cycles: with
    # the collector on, they would survive its passes into the oldest generation and make it
    # walk the findings of every file linted before, again and again (a quarter of the time
    # of a one-process run of a legacy repository, docs/lint.md#parallel-runs). Reference counting
    # frees them when the file is done, before the collector runs again.
    with gc_paused():
        return _lint_file(
            path,
            settings,
            fix=fix,
            unsafe=unsafe,
            diff=diff,
            protected=protected,
            deferred=deferred,
            fixes=fixes,
            recorded=recorded,
            edits=edits,
        )


def _lint_file(
    path: str,
    settings: Settings,
    *,
    fix: bool,
    unsafe: bool,
    diff: bool,
    protected: frozenset,
    deferred: frozenset,
    fixes: bool,
    recorded: Recorded | None,
    edits: bool,
) -> FileResult:
    result = FileResult(path)
    try:
        data, result.stamp = read_stamped(path)
    except OSError as error:
        result.findings.append(read_error(path, error))
        return result
    result.content_hash = content_hash(data)
    checked = _check(
        data,
        path,
        settings,
        result,
        fix=fix,
        unsafe=unsafe,
        diff=diff,
        output="diff" if diff else "write",
        protected=protected,
        deferred=deferred,
        fixes=fixes or fix or diff,
        recorded=recorded,
        edits=edits or fix or diff,
    )
    if checked is None:
        return result
    result.dependencies = _dependencies(checked.loaded)
    result.probes = list(checked.loaded.probes)
    result.places = dict(checked.loaded.places)
    result.noqa_used_elsewhere = checked.noqa_used_elsewhere
    if settings.curves:
        result.curve_paths = [path for path, _ in find_curve_tables(checked.loaded.table)]
    # a result that depends on the other files of the run (noqa used elsewhere, protected
    # directives) is not cached
    result.cacheable = (
        not any(d.code == INCLUDE_ERROR for d in checked.loaded.errors)
        and result.fixed == 0
        and not result.noqa_used_elsewhere
        and not protected
    )
    return result


def lint_text(
    data: bytes,
    path: str,
    settings: Settings,
    *,
    fix: bool = False,
    unsafe: bool = False,
    diff: bool = False,
    recorded: Recorded | None = None,
) -> FileResult:
    """Lint text given rather than read (standard input) as if it were the file at `path`: its
    includes are read from beside `path`, its findings name `path`. Nothing is written: with
    `fix` the fixed text is `result.text`, with `diff` the diff is `result.diff`. Never cached."""
    result = FileResult(path)
    _check(
        data,
        path,
        settings,
        result,
        fix=fix,
        unsafe=unsafe,
        diff=diff,
        output="diff" if diff else "text",
        recorded=recorded,
    )
    try:
        text, has_bom = decode(result.text.encode("utf-8") if result.text is not None else data)
        result.source = SourceFile(text, path, has_bom=has_bom)
    except DecodeError:
        pass
    return result


def _check(
    data: bytes,
    path: str,
    settings: Settings,
    result: FileResult,
    *,
    fix: bool,
    unsafe: bool,
    diff: bool,
    output: str,
    protected: frozenset = frozenset(),
    deferred: frozenset = frozenset(),
    fixes: bool = True,
    recorded: Recorded | None = None,
    edits: bool = True,
) -> Checked | None:
    """Check (and fix) `data` into `result`; None after an internal error (recorded there)."""
    try:
        checked = check_text(data, path, settings, protected, fixes=fixes, recorded=recorded, edits=edits)
        if fix or diff:
            from .fixes import fix_file

            checked = fix_file(
                path,
                data,
                checked,
                settings,
                result,
                unsafe=unsafe,
                output=output,
                check_any=partial(check_text, recorded=recorded),
                protected=protected,
                deferred=deferred,
            )
    except Exception as error:  # a bug: reported with the file's name, the run goes on
        if os.environ.get("TARGETCURVES_DEBUG"):
            import traceback  # only for a bug's report (docs/lint.md#start-up-time)

            detail = traceback.format_exc()
        else:
            detail = f"{type(error).__name__}: {error}"
        result.internal_error = f"while linting {path}: {detail}"
        return None
    result.findings = checked.findings
    result.suppression_tally = checked.suppression_tally
    result.suppressed = checked.suppressed
    return checked


def _dependencies(loaded: Loaded) -> dict[str, list]:
    """[hash, *stamp] of each included file (an unreadable one is never equal again)."""
    found = {}
    for real in list(loaded.documents)[1:]:
        try:
            data, stamp = read_stamped(real)
            found[real] = [content_hash(data), *stamp]
        except OSError:
            found[real] = ["", -1, -1, -1, -1, -1]
    return found
