"""What linting one file gives: the engine fills these, the fixer, the cache, the parallel
runner and the outputs read them (a module of its own, so the fixer needs no import of the
engine that calls it)."""

from __future__ import annotations

from ..core.diagnostics import Diagnostic
from ..core.records import Record
from ..core.source import SourceFile
from ..data.loader import Loaded
from . import registry
from .findings import Finding


class FileResult(Record):
    __slots__ = (
        "path",
        "findings",
        "content_hash",
        "dependencies",
        "probes",
        "places",
        "cacheable",
        "fixed",
        "diff",
        "messages",
        "internal_error",
        "source",
        "text",
        "from_cache",
        "stamp",
        "noqa_used_elsewhere",
        "suppression_tally",
        "suppressed",
        "curve_paths",
    )
    path: str
    findings: list[Finding]
    #: the hash and stamp of the bytes linted, and [hash, *stamp] of each included file (by real path)
    content_hash: str | None
    dependencies: dict[str, list]
    #: the places includes looked in and found no file (Loaded.probes): the result holds only
    #: while they are still not files
    probes: list[str]
    #: each place an include was found at -> its real path (Loaded.places): the result holds
    #: only while each place still leads there (a linked folder re-pointed does not)
    places: dict[str, str]
    cacheable: bool
    #: --fix / --diff: fixes applied, the diff, and why some fixes were not applied
    fixed: int
    diff: str | None
    messages: list[str]
    #: a bug of ours (or of a rule) met while linting this file
    internal_error: str | None
    #: lint_text: the text the findings' positions are in (not on disk), when it decodes
    source: SourceFile | None
    #: lint_text with `fix`: the fixed text, when fixes changed it (standard input)
    text: str | None
    from_cache: bool
    stamp: list[int] | None
    #: (real path, offset, code) of noqa directives in included files that silenced findings
    #: here (Suppressions.used_elsewhere): TC901 of those files counts them as used
    noqa_used_elsewhere: list
    #: with a suppressions file: [file, code, curve, count] of every finding it could count
    #: (suppressed or not), and how many it suppressed (lint/suppressions_file.py)
    suppression_tally: list
    suppressed: int
    #: the dotted paths of the file's curves (its includes' too), when its configuration
    #: declares curves: what TC903 (unused-declaration) looks for over a whole run
    curve_paths: list[str]

    def __init__(
        self,
        path: str,
        findings: list[Finding] | None = None,
        content_hash: str | None = None,
        dependencies: dict[str, list] | None = None,
        probes: list[str] | None = None,
        places: dict[str, str] | None = None,
        cacheable: bool = False,
        fixed: int = 0,
        diff: str | None = None,
        messages: list[str] | None = None,
        internal_error: str | None = None,
        source: SourceFile | None = None,
        text: str | None = None,
        from_cache: bool = False,
        stamp: list[int] | None = None,
        noqa_used_elsewhere: list | None = None,
        suppression_tally: list | None = None,
        suppressed: int = 0,
        curve_paths: list[str] | None = None,
    ) -> None:
        self.path = path
        self.findings = [] if findings is None else findings
        self.content_hash = content_hash
        self.dependencies = {} if dependencies is None else dependencies
        self.probes = [] if probes is None else probes
        self.places = {} if places is None else places
        self.cacheable = cacheable
        self.fixed = fixed
        self.diff = diff
        self.messages = [] if messages is None else messages
        self.internal_error = internal_error
        self.source = source
        self.text = text
        self.from_cache = from_cache
        self.stamp = stamp
        self.noqa_used_elsewhere = [] if noqa_used_elsewhere is None else noqa_used_elsewhere
        self.suppression_tally = [] if suppression_tally is None else suppression_tally
        self.suppressed = suppressed
        self.curve_paths = [] if curve_paths is None else curve_paths

    @property
    def unreadable(self) -> bool:
        return any(f.code == registry.IO_ERROR for f in self.findings)


class Checked(Record):
    """One file's text, checked."""

    __slots__ = ("loaded", "diagnostics", "findings", "noqa_used_elsewhere", "suppression_tally", "suppressed")
    loaded: Loaded
    diagnostics: list[Diagnostic]
    findings: list[Finding]
    noqa_used_elsewhere: list
    #: see FileResult
    suppression_tally: list
    suppressed: int

    def __init__(
        self,
        loaded: Loaded,
        diagnostics: list[Diagnostic],
        findings: list[Finding],
        noqa_used_elsewhere: list | None = None,
        suppression_tally: list | None = None,
        suppressed: int = 0,
    ) -> None:
        self.loaded = loaded
        self.diagnostics = diagnostics
        self.findings = findings
        self.noqa_used_elsewhere = [] if noqa_used_elsewhere is None else noqa_used_elsewhere
        self.suppression_tally = [] if suppression_tally is None else suppression_tally
        self.suppressed = suppressed
