"""The rules' cases as data (tests/rule_cases/<CODE>.yml, sqlfluff's std_rule_cases as model):
reading a cases file, and what a document gives (its findings as `line:column CODE message`,
the text a rule's fixes write). The format is tests/rule_cases/README.md; the test that runs
every file is tests/test_rule_cases.py. A plugin's tests may use this module too."""

from __future__ import annotations

import re
import string
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from targetcurves.data.loader import Loader
from targetcurves.rewrite.edits import apply_edits
from targetcurves.rules import check
from targetcurves.rules.base import Rule, RuleDoc

FOLDER = Path(__file__).resolve().parent / "rule_cases"
#: the file name the documents are checked under (it appears in no finding string)
PATH = "example.graphics"
_TOP_KEYS = {"rule", "failing_example", "cases"}
#: optional: what the documents' curves are declared to mean (docs/schema.md), as the
#: `[curves."pattern"]` tables of a targetcurves.toml
_OPTIONAL_KEYS = {"declarations"}
_CASE_KEYS = {"fail", "pass", "findings", "fixed"}


@dataclass(frozen=True)
class Case:
    """One document of a cases file: failing (with its exact findings, and the text the rule's
    fixes write when it has any) or passing (no finding of any rule)."""

    name: str
    text: str
    findings: tuple[str, ...] | None  # None: a passing document
    fixed: str | None = None
    #: the curve declarations the document is checked under (the file's `declarations`)
    declarations: Callable[[str], Any] | None = None


def declarations_of(toml: str) -> Callable[[str], Any]:
    """The declaration of each curve path under `[curves."pattern"]` tables (TOML)."""
    import tomllib

    from targetcurves.settings.curves import read_declarations

    return read_declarations(tomllib.loads(toml).get("curves", {}), "", "the cases file").for_path


def findings_of(text: str, path: str = PATH, declarations: Callable[[str], Any] | None = None) -> list[str]:
    """Every finding of every rule in `text`, as `line:column CODE message`, in order."""
    loaded = Loader().loads(text, path)
    return [f"{d.line}:{d.column} {d.code} {d.message}" for d in check(loaded, declarations=declarations)]


def fixed_by(
    rule: type[Rule], text: str, path: str = PATH, declarations: Callable[[str], Any] | None = None
) -> str | None:
    """`text` after every fix of `rule`'s findings (safe or not), or None when it has none."""
    loaded = Loader().loads(text, path)
    found = [d for d in check(loaded, declarations=declarations) if d.code == rule.code and d.fix]
    if not found:
        return None
    return apply_edits(text, [e for d in found for e in d.fix.edits])[0]  # type: ignore[union-attr]


def read_cases(path: Path, rule: type[Rule]) -> list[Case]:
    """The cases of one file, the docstring's two examples first. ValueError for a file that is
    not in the form (unknown keys, a failing case without findings...): a mistake in a cases
    file fails the tests, it is never a case that checks nothing."""
    data: Any = yaml.safe_load(path.read_text(encoding="utf-8"))
    where = path.name
    if not isinstance(data, dict) or not _TOP_KEYS <= set(data) <= _TOP_KEYS | _OPTIONAL_KEYS:
        raise ValueError(f"{where}: the keys are {sorted(_TOP_KEYS)} (and maybe {sorted(_OPTIONAL_KEYS)})")
    declared = declarations_of(data["declarations"]) if "declarations" in data else None
    if data["rule"] != rule.code or path.stem != rule.code:
        raise ValueError(f"{where}: `rule` and the file name must be {rule.code}")
    doc = RuleDoc.of(rule)
    documented = data["failing_example"]
    if not isinstance(documented, dict) or not set(documented) <= {"findings", "fixed"} or "findings" not in documented:
        raise ValueError(f"{where}: `failing_example` holds the `findings` (and `fixed`) of the docstring's example")
    cases = [
        Case(
            "failing_example",
            doc.failing_example + "\n",
            tuple(documented["findings"]),
            documented.get("fixed"),
            declared,
        ),
        Case("passing_example", doc.passing_example + "\n", None, None, declared),
    ]
    if not isinstance(data["cases"], dict):
        raise ValueError(f"{where}: `cases` maps a name to a case")
    for name, case in data["cases"].items():
        if not isinstance(case, dict) or not set(case) <= _CASE_KEYS or ("fail" in case) == ("pass" in case):
            raise ValueError(f"{where}: case `{name}` has `fail` (with `findings`, maybe `fixed`) or `pass`")
        if "pass" in case:
            if set(case) != {"pass"}:
                raise ValueError(f"{where}: passing case `{name}` has only `pass`")
            cases.append(Case(name, case["pass"], None, None, declared))
            continue
        if not case.get("findings"):
            raise ValueError(f"{where}: failing case `{name}` lists its `findings`")
        cases.append(Case(name, case["fail"], tuple(case["findings"]), case.get("fixed"), declared))
    return cases


def template_pattern(template: str) -> re.Pattern[str]:
    """A message template (`str.format` fields) as a regular expression its messages match."""
    parts = []
    for literal, field, _, _ in string.Formatter().parse(template):
        parts.append(re.escape(literal))
        if field is not None:
            parts.append(".*?")
    return re.compile("".join(parts) + r"\Z", re.DOTALL)
