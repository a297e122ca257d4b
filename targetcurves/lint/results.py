"""What linting one file gives: the engine fills these, the fixer, the cache, the parallel
runner and the outputs read them (a module of its own, so the fixer needs no import of the
engine that calls it)."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..core.diagnostics import Diagnostic
from ..core.source import SourceFile
from ..data.loader import Loaded
from . import registry
from .findings import Finding


@dataclass
class FileResult:
    path: str
    findings: list[Finding] = field(default_factory=list)
    #: the hash and stamp of the bytes linted, and [hash, *stamp] of each included file (by real path)
    content_hash: str | None = None
    dependencies: dict[str, list] = field(default_factory=dict)
    #: the places includes looked in and found no file (Loaded.probes): the result holds only
    #: while they are still not files
    probes: list[str] = field(default_factory=list)
    #: each place an include was found at -> its real path (Loaded.places): the result holds
    #: only while each place still leads there (a linked folder re-pointed does not)
    places: dict[str, str] = field(default_factory=dict)
    cacheable: bool = False
    #: --fix / --diff: fixes applied, the diff, and why some fixes were not applied
    fixed: int = 0
    diff: str | None = None
    messages: list[str] = field(default_factory=list)
    #: a bug of ours (or of a rule) met while linting this file
    internal_error: str | None = None
    #: lint_text: the text the findings' positions are in (not on disk), when it decodes
    source: SourceFile | None = None
    #: lint_text with `fix`: the fixed text, when fixes changed it (standard input)
    text: str | None = None
    from_cache: bool = False
    stamp: list[int] | None = None
    #: (real path, offset, code) of noqa directives in included files that silenced findings
    #: here (Suppressions.used_elsewhere): TC901 of those files counts them as used
    noqa_used_elsewhere: list = field(default_factory=list)
    #: with a suppressions file: [file, code, curve, count] of every finding it could count
    #: (suppressed or not), and how many it suppressed (lint/suppressions_file.py)
    suppression_tally: list = field(default_factory=list)
    suppressed: int = 0
    #: the dotted paths of the file's curves (its includes' too), when its configuration
    #: declares curves: what TC903 (unused-declaration) looks for over a whole run
    curve_paths: list[str] = field(default_factory=list)

    @property
    def unreadable(self) -> bool:
        return any(f.code == registry.IO_ERROR for f in self.findings)


@dataclass
class Checked:
    """One file's text, checked."""

    loaded: Loaded
    diagnostics: list[Diagnostic]
    findings: list[Finding]
    noqa_used_elsewhere: list = field(default_factory=list)
    #: see FileResult
    suppression_tally: list = field(default_factory=list)
    suppressed: int = 0
