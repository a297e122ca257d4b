"""Every code the linter can report, and rule selection (`select`, `ignore`, prefixes, `ALL`).

The rules come from `targetcurves.rules` (its CONTRACT: `all_rules()`; the loader's own
findings TC001-TC004 are document rules there), imported unconditionally: a rule module that
fails to import fails the run. The engine adds its codes in the TC9xx range
(`targetcurves.lint.codes`):

- TC901 `unused-noqa` (warning, fixable): a suppression comment that suppresses nothing, or
  names a code that does not exist or is not enabled (ruff's RUF100).
- TC902 `io-error` (error): a file or folder that could not be read (ruff's E902); it makes
  the exit status 2 and cannot be switched off.
- TC903 `unused-declaration` (warning): a curve declaration (docs/schema.md) that matches no
  curve of a run over the configuration's whole folder.

Selection follows ruff: selectors are codes (`TC106`), kebab-case names (`input-order`),
prefixes (`TC1`, `TC10`) or `ALL`. Within one layer (the configuration file, then the command
line), selectors apply from the least specific to the most specific, and at equal specificity
`ignore` wins; a layer that sets `select` starts afresh, one that only extends builds on the
layer below.
"""

from __future__ import annotations

import re
from functools import lru_cache

from ..core import codes as code_classes
from ..core.codes import Code
from ..core.records import FrozenRecord
from ..core.records import set_field as _set
from ..text.codes import SyntaxErrorCode
from . import codes as engine_codes

SEVERITIES = code_classes.SEVERITIES
SYNTAX_ERROR = SyntaxErrorCode.code
UNUSED_NOQA = engine_codes.UnusedNoqa.code
IO_ERROR = engine_codes.IoError.code
UNUSED_DECLARATION = engine_codes.UnusedDeclaration.code
#: Findings that configuration cannot switch off or silence: without them nothing was linted.
ALWAYS_ON = frozenset({SYNTAX_ERROR, IO_ERROR})


class RuleInfo(FrozenRecord):
    """What the linter needs of one code (read from its class)."""

    __slots__ = ("code", "name", "severity", "fixable", "summary", "doc", "tags", "aliases")
    code: str
    name: str
    severity: str
    fixable: bool
    summary: str
    doc: str
    #: editor tags ("unnecessary", "deprecated")
    tags: frozenset[str]
    #: names and codes it had before (they still name it)
    aliases: tuple[str, ...]

    def __init__(
        self,
        code: str,
        name: str,
        severity: str,
        fixable: bool,
        summary: str,
        doc: str = "",
        tags: frozenset[str] = frozenset(),
        aliases: tuple[str, ...] = (),
    ) -> None:
        _set(self, "code", code)
        _set(self, "name", name)
        _set(self, "severity", severity)
        _set(self, "fixable", fixable)
        _set(self, "summary", summary)
        _set(self, "doc", doc)
        _set(self, "tags", tags)
        _set(self, "aliases", aliases)

    @classmethod
    def of(cls, declared: type[Code]) -> RuleInfo:
        return cls(
            declared.code,
            declared.name,
            declared.severity,
            declared.fixable,
            declared.summary(),
            declared.__doc__ or "",
            frozenset(declared.tags),
            tuple(declared.aliases),
        )


#: The codes of the linter itself, beside the rules'.
ENGINE_CODES: tuple[type[Code], ...] = (engine_codes.UnusedNoqa, engine_codes.IoError, engine_codes.UnusedDeclaration)


_RULES: list = [-1, {}]


def rules() -> dict[str, RuleInfo]:
    """code -> RuleInfo for every code the linter can report (the rules', TC001-TC1xx, and the
    engine's, TC9xx), in code order. Read from the classes: nothing here is a copy. The rules
    are imported here, on first use, so that `format` (which reads the lint settings) imports
    none; unconditionally: a rule module that fails to import fails the run."""
    from .. import rules as rule_classes
    from ..rules.plugins import load_plugins

    load_plugins()  # a plugin that cannot be used stops the run (PluginError)
    if _RULES[0] != code_classes.generation():
        found = {rule.code: RuleInfo.of(rule) for rule in (*rule_classes.all_rules(), *ENGINE_CODES)}
        _RULES[:] = [code_classes.generation(), dict(sorted(found.items()))]
        _names.cache_clear()
    return _RULES[1]


@lru_cache(maxsize=1)
def _names() -> dict[str, str]:
    """name or alias (lower case) -> code; a rule renamed keeps answering to its old name."""
    names = {alias.lower(): code for code, info in rules().items() for alias in info.aliases}
    names.update({info.name: code for code, info in rules().items()})
    return names


def code_of(token: str) -> str | None:
    """The code a token names exactly (a code in any case, a kebab-case name, or a name or
    code the rule had before), or None."""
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
    prefix = _PREFIX.match(upper)
    if prefix:  # `TC`, `TC1`, `TC10`; a plugin's `ST`, `ST1`: the whole of a code's letters
        letters = prefix["letters"]
        matched = frozenset(c for c in rules() if c.startswith(upper) and _PREFIX.match(c)["letters"] == letters)  # type: ignore[index]
        if matched:
            return 1 + len(upper) - len(letters), matched
    raise KeyError(selector)


#: a code's letters and its first digits (a selector that is a prefix of codes)
_PREFIX = re.compile(r"(?P<letters>[A-Z]+)[0-9]{0,3}")


class SelectionLayer(FrozenRecord):
    """One layer of selectors (a configuration file, or the command line)."""

    __slots__ = ("select", "extend_select", "ignore")
    select: tuple[str, ...] | None
    extend_select: tuple[str, ...]
    ignore: tuple[str, ...]

    def __init__(
        self,
        select: tuple[str, ...] | None = None,
        extend_select: tuple[str, ...] = (),
        ignore: tuple[str, ...] = (),
    ) -> None:
        _set(self, "select", select)
        _set(self, "extend_select", extend_select)
        _set(self, "ignore", ignore)


def resolve_selection(layers: list[SelectionLayer]) -> frozenset[str]:
    """The codes enabled by the layers, lowest first (default: everything)."""
    enabled: set[str] = set(rules())
    for layer in layers:
        chosen: list[tuple[int, frozenset[str], bool]] = []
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
