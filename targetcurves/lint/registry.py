"""Every code the linter can report, and rule selection (`select`, `ignore`, prefixes, `ALL`).

The rules come from `targetcurves.rules` (its CONTRACT: `all_rules()`); the loader's own
findings (TC001-TC004) are known here too, so that linting works with whatever rules exist,
and the engine adds its codes in the TC9xx range:

- TC901 `unused-noqa` (warning, fixable): a suppression comment that suppresses nothing, or
  names a code that does not exist or is not enabled (ruff's RUF100).
- TC902 `io-error` (error): a file or folder that could not be read (ruff's E902); it makes
  the exit status 2 and cannot be switched off.

Selection follows ruff: selectors are codes (`TC106`), kebab-case names (`input-order`),
prefixes (`TC1`, `TC10`) or `ALL`. Within one layer (the configuration file, then the command
line), selectors apply from the least specific to the most specific, and at equal specificity
`ignore` wins; a layer that sets `select` starts afresh, one that only extends builds on the
layer below.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

SYNTAX_ERROR = "TC001"
UNUSED_NOQA = "TC901"
IO_ERROR = "TC902"
#: Findings that configuration cannot switch off or silence: without them nothing was linted.
ALWAYS_ON = frozenset({SYNTAX_ERROR, IO_ERROR})

SEVERITIES = ("error", "warning")
_CODE = re.compile(r"TC\d+\Z")


@dataclass(frozen=True, slots=True)
class RuleInfo:
    code: str
    name: str
    severity: str
    fixable: bool
    summary: str
    doc: str = ""


_BUILTIN = (
    RuleInfo("TC001", "syntax-error", "error", False, "The file does not parse."),
    RuleInfo("TC002", "include-error", "error", False,
             "An include is not found, makes a cycle, is nested too deep, or leaves the allowed roots."),
    RuleInfo("TC003", "duplicate-key", "warning", False, "A key is given twice in one table; the later value wins."),
    RuleInfo("TC004", "invalid-number", "error", False, "A numeral overflows to infinity."),
)
_ENGINE = (
    RuleInfo(UNUSED_NOQA, "unused-noqa", "warning", True,
             "A `noqa` comment that suppresses nothing, or names an unknown or disabled code."),
    RuleInfo(IO_ERROR, "io-error", "error", False, "A file or folder could not be read."),
)


def _doc_summary(doc: str) -> str:
    for line in (doc or "").strip().splitlines():
        if line.strip():
            return line.strip()
    return ""


@lru_cache(maxsize=1)
def rules() -> dict[str, RuleInfo]:
    """code -> RuleInfo for every code, in code order."""
    found: dict[str, RuleInfo] = {info.code: info for info in _BUILTIN}
    try:
        from .. import rules as rule_module

        classes = rule_module.all_rules()
    except (ImportError, AttributeError):
        classes = ()
    for rule in classes:
        doc = rule.__doc__ or ""
        found[rule.code] = RuleInfo(
            rule.code, rule.name, rule.severity, bool(getattr(rule, "fixable", False)), _doc_summary(doc), doc
        )
    for info in _ENGINE:
        found.setdefault(info.code, info)
    return dict(sorted(found.items()))


@lru_cache(maxsize=1)
def _names() -> dict[str, str]:
    return {info.name: code for code, info in rules().items()}


def code_of(token: str) -> str | None:
    """The code a token names exactly (a code in any case, or a kebab-case name), or None."""
    upper = token.upper()
    if upper in rules():
        return upper
    return _names().get(token.lower())


def info(code: str) -> RuleInfo:
    return rules().get(code) or RuleInfo(code, "", "error", False, "")


def expand(selector: str) -> tuple[int, frozenset[str]]:
    """(specificity, codes) of a selector; raises KeyError for one that selects nothing.

    Specificity: `ALL` 0, `TC` 1, `TC1` 2, `TC10` 3, a full code or a name 9."""
    token = selector.strip()
    if token.upper() == "ALL":
        return 0, frozenset(rules())
    code = code_of(token)
    if code is not None:
        return 9, frozenset({code})
    upper = token.upper()
    if upper.startswith("TC") and upper[2:].isdigit() or upper == "TC":
        matched = frozenset(c for c in rules() if c.startswith(upper))
        if matched:
            return len(upper) - 1, matched
    raise KeyError(selector)


@dataclass(frozen=True)
class SelectionLayer:
    """One layer of selectors (a configuration file, or the command line)."""

    select: tuple[str, ...] | None = None
    extend_select: tuple[str, ...] = ()
    ignore: tuple[str, ...] = ()


def resolve_selection(layers: list[SelectionLayer]) -> frozenset[str]:
    """The codes enabled by the layers, lowest first (default: everything)."""
    enabled: set[str] = set(rules())
    for layer in layers:
        chosen: list[tuple[int, bool, frozenset[str]]] = []
        if layer.select is not None:
            enabled = set()
            chosen += [(*expand(s), True) for s in layer.select]
        chosen += [(*expand(s), True) for s in layer.extend_select]
        chosen += [(*expand(s), False) for s in layer.ignore]
        # least specific first; at equal specificity selects before ignores, so ignore wins
        for _, codes, selecting in sorted(chosen, key=lambda c: (c[0], not c[2])):
            if selecting:
                enabled |= codes
            else:
                enabled -= codes
    return frozenset(enabled | ALWAYS_ON)


def resolve_severities(overrides: dict[str, str]) -> dict[str, str]:
    """code -> severity for the codes whose severity is configured (least specific first, so
    `TC1 = "warning"` with `TC106 = "error"` keeps TC106 an error)."""
    severity: dict[str, str] = {}
    ranked = sorted(((expand(sel), level) for sel, level in overrides.items()), key=lambda item: item[0][0])
    for (_, codes), level in ranked:
        for code in codes:
            if code not in ALWAYS_ON:
                severity[code] = level
    return severity
