"""The lint rules: one module per rule (code, name, severity, docs with examples, messages, check, fix).

CONTRACT (shared by the linter engine and the curve reader; owned by the rules module):
- Each built-in rule is one module, `rules/<topic>/tc106_input_order.py` (its code and name),
  holding one `Rule` subclass; importing this package imports every such module (`builtin_modules`),
  so adding a rule is adding its module and its cases file (tests/rule_cases/TC106.yml).
- `Rule` subclasses set `code` ("TC106"), `name` ("input-order"), `severity` ("error" or
  "warning"), `fixable` (bool), `tags`, `aliases` (names it had), `messages` and `fix_titles`
  (templates), and have a docstring whose sections "**Failing example**" and
  "**Passing example**" hold fenced code blocks; those examples are run as the rule's tests and
  rendered as docs/rules/<code>.md (`python -m targetcurves.catalogue`). Plugins add rules of
  the same form (`targetcurves.rules.plugins`, docs/plugins.md).
- `all_rules()` returns the rule classes in code order; `get_rule(code_or_name)` finds one
  (code in any case, or kebab-case name; KeyError with a did-you-mean otherwise).
- `check(loaded, rules=None)` (a `targetcurves.data.loader.Loaded`) returns every Diagnostic of every
  rule (or of the rules named in `rules`), sorted by file and position, each with code, `name`
  (the rule's name), the rule's default severity, the span of the offending value, and `fix`
  where the rule has one. The loader's findings (TC001–TC004) are passed through (a number the
  loader reported is not reported again from its curve); a file that did not parse has only
  those, and a curve holding an include that failed is not checked (its findings would only be
  consequences of the missing file).
- `check_curve(facts)` runs the curve rules over one curve (`targetcurves.facts.curvefacts.CurveFacts`);
  `targetcurves.curves.reader.read_curve` uses it. Error-level findings make a curve unusable: the
  rules are the one place that decides what a valid curve is.
- `plainly_fine(table)`: every error-level curve rule's `plainly_fine` predicate says the
  curve is fine (the readers' fast path); a rule without one makes it False.
- Pure Python: importing this package or running `check` never imports numpy.
"""

from __future__ import annotations

import importlib
import importlib.machinery
import os
import re
from collections.abc import Callable, Iterable
from types import ModuleType
from typing import TYPE_CHECKING

from ..core.codes import BUILTIN_PREFIX, generation
from ..core.diagnostics import Diagnostic, Edit, Fix
from ..core.didyoumean import suggest
from ..core.source import Span
from ..data.loader import INCLUDE_ERROR
from ..data.model import Table
from ..facts.curvefacts import CurveFacts, PlainCurve
from ..facts.declared import CurveDeclaration
from ..facts.paths import find_curve_tables
from .base import CurveRule, DocumentRule, Rule, RuleDoc, all_rules, get_rule, temporary_rules

if TYPE_CHECKING:  # pragma: no cover
    from ..data.loader import Loaded

#: a built-in rule's module: `tc` and its code's digits, then its name (`tc106_input_order`)
RULE_MODULE = re.compile(r"tc[0-9]{3}(?:_[a-z]+)+\Z")


#: what a module's file name ends with (pkgutil's reading: source, bytecode, extension)
_MODULE_SUFFIXES = frozenset(importlib.machinery.all_suffixes())


def _has_init(folder: str) -> bool:
    return any(os.path.isfile(os.path.join(folder, "__init__" + suffix)) for suffix in (".py", ".pyc"))


def _names_in(package_path: Iterable[str], *, packages: bool) -> list[str]:
    """The names of the sub-packages (or of the modules) in a package's folders, by listing
    the folders: what `pkgutil.iter_modules` finds, without its import and per-entry
    inspection (start-up time: docs/lint.md#start-up-time). A package that is not in plain
    folders (a zip) is walked with pkgutil."""
    names: set[str] = set()
    for folder in package_path:
        try:
            entries = os.scandir(folder)
        except OSError:  # not a folder on disk: a zip, or another importer's place
            import pkgutil

            names.update(m.name for m in pkgutil.iter_modules([folder]) if m.ispkg == packages)
            continue
        with entries:
            for entry in entries:
                if packages:
                    if entry.is_dir() and "." not in entry.name and _has_init(entry.path):
                        names.add(entry.name)
                elif entry.is_file():
                    name, dot, suffix = entry.name.partition(".")
                    if dot and f".{suffix}" in _MODULE_SUFFIXES and name != "__init__":
                        names.add(name)
    return sorted(names)


def _import_builtins() -> tuple[ModuleType, ...]:
    """Import every rule module of the topic folders (importing one declares its rule). A
    module that fails to import fails the import of the rules: a rule is never silently lost."""
    found = []
    for topic in _names_in(__path__, packages=True):
        package = importlib.import_module(f"{__name__}.{topic}")
        for module in _names_in(package.__path__, packages=False):
            if RULE_MODULE.match(module):
                found.append(importlib.import_module(f"{package.__name__}.{module}"))
    return tuple(found)


_BUILTIN_MODULES = _import_builtins()


def builtin_modules() -> tuple[ModuleType, ...]:
    """The modules of the built-in rules, one rule each, by topic and code."""
    return _BUILTIN_MODULES


_INSTANCES: dict[str, Rule] = {}


def _instance(rule: type[Rule]) -> Rule:
    instance = _INSTANCES.get(rule.code)
    if type(instance) is not rule:
        instance = _INSTANCES[rule.code] = rule()
    return instance


def _selected(rules: Iterable[str | type[Rule]] | None) -> list[type[Rule]]:
    if rules is None:
        return all_rules()
    chosen = {(r if isinstance(r, type) else get_rule(r)).code for r in rules}
    return [r for r in all_rules() if r.code in chosen]


def _curve_checks(rules: list[type[Rule]]) -> list:
    """The check of each curve rule (and of document rules that also look at curves)."""
    checks = []
    for rule in rules:
        instance = _instance(rule)
        if rule.scope == "curve":
            checks.append(instance.check)
        elif hasattr(instance, "check_curve"):
            checks.append(instance.check_curve)
    return checks


# (registry generation, checks): rebuilt when a rule is added or taken away
_ALL_CURVE_CHECKS: list = [-1, []]
_ERROR_PREDICATES: list = [-1, []]


def builtin_rules() -> list[type[Rule]]:
    """The project's own rules (code prefix TC), without any plugin's: they alone decide what a
    valid curve is for the readers (`check_curve`, `plainly_fine`); a plugin adds findings to
    `lint` and the server (docs/plugins.md#what-a-plugin-rule-changes)."""
    return [rule for rule in all_rules() if rule.code.startswith(BUILTIN_PREFIX)]


def _all_curve_checks() -> list:
    if _ALL_CURVE_CHECKS[0] != generation():
        _ALL_CURVE_CHECKS[:] = [generation(), _curve_checks(builtin_rules())]
    return _ALL_CURVE_CHECKS[1]


def _error_predicates() -> list:
    """The `plainly_fine` of every error-level rule that looks at curves."""
    if _ERROR_PREDICATES[0] != generation():
        predicates = []
        for rule in builtin_rules():
            if rule.severity == "error" and (rule.scope == "curve" or hasattr(rule, "check_curve")):
                predicates.append(_instance(rule).plainly_fine)
        _ERROR_PREDICATES[:] = [generation(), predicates]
    return _ERROR_PREDICATES[1]


def plainly_fine(curve: Table | PlainCurve) -> bool:
    """Whether every error-level curve rule says, from the curve's plain view, that its check
    finds nothing (then no error-level finding is possible; warnings may be)."""
    plain = curve if isinstance(curve, PlainCurve) else PlainCurve(curve)
    return all(fine(plain) for fine in _error_predicates())


def check_curve(
    facts: CurveFacts, rules: Iterable[str | type[Rule]] | None = None, *, lazy_fixes: bool = False
) -> list[Diagnostic]:
    """Every finding of the built-in curve rules (or of those named in `rules`) in one curve,
    in rule order. With `lazy_fixes`, fixes that cost to build are left to `Diagnostic.resolve_fix`."""
    checks = _all_curve_checks() if rules is None else _curve_checks(_selected(rules))
    found: list[Diagnostic] = []
    for run in checks:
        found.extend(run(facts))
    if not lazy_fixes:
        for diagnostic in found:
            diagnostic.resolve_fix()
    return found


def check(
    loaded: Loaded,
    rules: Iterable[str | type[Rule]] | None = None,
    *,
    lazy_fixes: bool = False,
    declarations: Callable[[str], CurveDeclaration | None] | None = None,
) -> list[Diagnostic]:
    """Every finding in a loaded document: the loader's, then each curve's, sorted by
    position. Pure Python. With `lazy_fixes`, fixes that cost to build are left to
    `Diagnostic.resolve_fix` (the lint engine builds them only for runs that use them).
    `declarations`: the declaration of a curve by its dotted path (the project's
    `curves` setting, settings.curves), which the declaration rules (TC118, TC119) check."""
    selected = _selected(rules)
    found: list[Diagnostic] = []
    for rule in selected:
        if rule.scope == "document":
            found.extend(_instance(rule).check(loaded))
    # A number the loader already reported is not reported again from the curve.
    reported = {(d.code, d.filename, d.span.start) for d in found if d.span is not None}
    # A curve holding an include that failed lacks what that file holds: checking it would
    # only report the consequences.
    failed_includes = [d.span for d in loaded.errors if d.code == INCLUDE_ERROR and d.span is not None]
    checks = _curve_checks(selected)
    for path, table in find_curve_tables(loaded.table):
        if failed_includes and _holds_any(table, failed_includes):
            continue
        facts = CurveFacts(table, path, declarations(path) if declarations is not None else None)
        for diagnostic in (d for run in checks for d in run(facts)):
            if diagnostic.span is None or (diagnostic.code, diagnostic.filename, diagnostic.span.start) not in reported:
                found.append(diagnostic)
    found.sort(key=lambda d: (d.filename, d.span.start if d.span is not None else -1, d.code))
    if not lazy_fixes:
        for diagnostic in found:
            diagnostic.resolve_fix()
    return found


def _holds_any(table, spans) -> bool:
    where = table.span
    if where is None:
        return False
    return any(s.path == where.path and where.start <= s.start < where.end for s in spans)


#: The public rule API (docs/plugins.md): the base classes and what `check` reads and makes.
__all__ = [
    "CurveFacts",
    "CurveRule",
    "Diagnostic",
    "DocumentRule",
    "Edit",
    "Fix",
    "Span",
    "Rule",
    "RuleDoc",
    "all_rules",
    "builtin_modules",
    "builtin_rules",
    "check",
    "check_curve",
    "get_rule",
    "plainly_fine",
    "suggest",
    "temporary_rules",
]
