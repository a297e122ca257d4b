"""Every rule's cases (tests/rule_cases/<CODE>.yml): the exact findings of its failing
documents, nothing in its passing ones, the text its fixes write; and that the files, the
rules and their declared messages agree (a rule without cases fails here)."""

from __future__ import annotations

import importlib

import pytest
from rulecases import FOLDER, PATH, findings_of, fixed_by, read_cases, template_pattern

from targetcurves.data.loader import Loader
from targetcurves.rules import all_rules, builtin_modules, check

RULES = all_rules()


def test_every_rule_has_a_cases_file_and_every_file_a_rule():
    files = {path.stem for path in FOLDER.glob("*.yml")}
    codes = {rule.code for rule in RULES}
    assert codes - files == set(), f"rules without cases: {sorted(codes - files)} (add tests/rule_cases/<CODE>.yml)"
    assert files - codes == set(), f"cases of no rule: {sorted(files - codes)}"


@pytest.mark.parametrize("rule", RULES, ids=lambda r: r.code)
def test_the_cases(rule):
    cases = read_cases(FOLDER / f"{rule.code}.yml", rule)
    said = []
    fixes = 0
    for case in cases:
        found = findings_of(case.text, declarations=case.declarations)
        if case.findings is None:
            assert found == [], f"{case.name}: a passing document gives findings"
            continue
        assert found == list(case.findings), f"{case.name}: the findings differ"
        assert any(f.split(" ", 2)[1] == rule.code for f in found), f"{case.name}: no finding of {rule.code}"
        loaded = Loader().loads(case.text, PATH)
        diagnostics = [d for d in check(loaded, declarations=case.declarations) if d.code == rule.code]
        assert {(d.name, d.severity) for d in diagnostics} == {(rule.name, rule.severity)}
        said += [d.message for d in diagnostics]
        written = fixed_by(rule, case.text, declarations=case.declarations)
        assert written == case.fixed, f"{case.name}: `fixed` must be the text its fixes write (or absent: none)"
        if written is not None:
            fixes += 1
            assert not Loader().loads(written, PATH).errors, f"{case.name}: the fixed text does not load"
    assert (fixes > 0) == rule.fixable, "a fixable rule shows its fix in a case; a rule without fixes has none"
    # TC004's own message is for tables made in code (a file's numerals the loader reports):
    # tests/test_rules.py::test_non_finite_numbers_made_in_code_make_a_curve_unusable shows it
    for key, template in rule.messages.items() if rule.scope == "curve" else ():
        pattern = template_pattern(template)
        assert any(pattern.match(message) for message in said), f"no case shows the message `{key}`"


def test_one_rule_per_module_named_after_it():
    from targetcurves.rules.base import Rule

    for module in builtin_modules():
        declared = [
            value
            for value in vars(module).values()
            if isinstance(value, type) and issubclass(value, Rule) and value.__module__ == module.__name__
        ]
        assert len(declared) == 1, f"{module.__name__}: one rule per module"
        rule = declared[0]
        assert module.__name__.rpartition(".")[2] == f"{rule.code.lower()}_{rule.name.replace('-', '_')}"
    assert len(builtin_modules()) == len(RULES)


def test_rule_modules_are_found_as_pkgutil_finds_them():
    """The rules package lists its folders itself (start-up time); it finds what a walk with
    pkgutil finds: every tc<NNN>_* module of every topic package, in the same order."""
    import pkgutil

    import targetcurves.rules as rules

    walked = []
    for topic in sorted(pkgutil.iter_modules(rules.__path__), key=lambda m: m.name):
        if topic.ispkg:
            package = importlib.import_module(f"targetcurves.rules.{topic.name}")
            names = sorted(m.name for m in pkgutil.iter_modules(package.__path__))
            walked += [f"{package.__name__}.{n}" for n in names if rules.RULE_MODULE.match(n)]
    assert [m.__name__ for m in builtin_modules()] == walked
    assert len(walked) >= 20


def test_a_module_without_source_is_found_too(tmp_path):
    """Bytecode-only and extension modules count, as for pkgutil; other files and folders
    without an __init__ do not."""
    from importlib.machinery import EXTENSION_SUFFIXES

    from targetcurves.rules import _names_in

    (tmp_path / "topic").mkdir()
    (tmp_path / "topic" / "__init__.py").write_text("")
    (tmp_path / "loose").mkdir()
    (tmp_path / "compiled").mkdir()
    (tmp_path / "compiled" / "__init__.pyc").write_bytes(b"")
    for name in ("tc001_a.py", "tc002_b.pyc", "tc003_c" + EXTENSION_SUFFIXES[0], "notes.txt", "tc004_d.py~"):
        (tmp_path / "topic" / name).write_bytes(b"")
    assert _names_in([str(tmp_path)], packages=True) == ["compiled", "topic"]
    assert _names_in([str(tmp_path / "topic")], packages=False) == ["tc001_a", "tc002_b", "tc003_c"]
