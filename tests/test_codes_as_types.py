"""Codes are types: a Diagnostic is made only of a declared code (a `Code` class or a rule), no
code is written as a string outside the class that declares it, and TC001 is only a syntax
error (a USD write failure is TC810)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from targetcurves.core.codes import Code, code_of, temporary_codes
from targetcurves.core.diagnostics import Diagnostic

ROOT = Path(__file__).resolve().parent.parent
CODE = re.compile(r"TC[0-9]{3}")


def _code_literals(tree: ast.AST) -> list[tuple[int, str]]:
    """Every string constant that is a code (`"TC106"`, or a code inside an f-string), except the
    `code = "TCnnn"` of a class body: the declaration itself."""
    declarations = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ClassDef):
            for statement in node.body:
                if (
                    isinstance(statement, ast.Assign)
                    and [getattr(t, "id", None) for t in statement.targets] == ["code"]
                    and isinstance(statement.value, ast.Constant)
                ):
                    declarations.add(id(statement.value))
    found = []
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Constant) and isinstance(node.value, str)) or id(node) in declarations:
            continue
        if CODE.fullmatch(node.value.strip(" :[]'\"`")):
            found.append((node.lineno, node.value))
    return found


def test_no_code_is_a_string_outside_its_declaration():
    wrong = []
    for base in ("targetcurves", "converters"):
        for path in sorted((ROOT / base).rglob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"))
            wrong += [f"{path.relative_to(ROOT)}:{line}: {text!r}" for line, text in _code_literals(tree)]
    assert not wrong, "use the code's class (`SomeCode.code`), not its string:\n" + "\n".join(wrong)


def test_the_walk_would_find_a_literal():
    tree = ast.parse('x = Diagnostic("TC001", "m")\nclass C(Code):\n    code = "TC999"\ny = f"TC002"\n')
    assert [text for _, text in _code_literals(tree)] == ["TC001", "TC002"]


def test_a_diagnostic_of_an_undeclared_code_cannot_be_made():
    with pytest.raises(TypeError, match="not a declared code"):
        Diagnostic("TC999", "nobody declared this")
    with pytest.raises(TypeError, match="not a declared code"):
        Diagnostic("syntax-error", "a name is not a code")


def test_a_declared_code_makes_a_diagnostic_named_after_it():
    with temporary_codes():

        class Example(Code):
            """An example."""

            code = "TC998"
            name = "example-code"

        diagnostic = Diagnostic(Example.code, "found")
        assert (diagnostic.code, diagnostic.name) == ("TC998", "example-code")
    with pytest.raises(TypeError):  # forgotten with its class
        Diagnostic("TC998", "found")


def test_the_rules_of_the_parser_codes_refine_them():
    """The parser declares TC001 below the rules; the rule of TC001 is that class, refined, so
    the catalogue's page is the rule's and every Diagnostic of the parser is of a declared code."""
    import targetcurves.rules  # noqa: F401 (declares the rules)
    from targetcurves.data.loader import DuplicateKeyCode, IncludeErrorCode
    from targetcurves.facts.curvefacts import MissingKeyCode
    from targetcurves.rules import get_rule
    from targetcurves.text.codes import InvalidNumberCode, SyntaxErrorCode

    for low in (SyntaxErrorCode, InvalidNumberCode, IncludeErrorCode, DuplicateKeyCode, MissingKeyCode):
        rule = get_rule(low.code)
        assert issubclass(rule, low) and code_of(low.code) is rule


def test_a_code_declared_twice_by_unrelated_classes_is_refused():
    with temporary_codes(), pytest.raises(TypeError, match="declared twice"):

        class Other(Code):
            """Not the syntax error."""

            code = "TC001"
            name = "syntax-error"


def test_tc001_is_only_a_syntax_error(monkeypatch, tmp_path):
    """A USD layer that cannot be written is TC810, exit 1, never TC001."""
    from oracle import need_module

    need_module("pxr", "the USD converter")
    from pxr import Sdf

    from targetcurves.cli import main

    source = tmp_path / "a.graphics"
    source.write_text("c = { input = { 0, 1 } output = { 0, 1 } }\n")
    monkeypatch.setattr(Sdf.Layer, "Export", lambda self, path: False)
    import contextlib
    import io

    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        status = main(["convert", str(source), "--to", "usda", "-o", str(tmp_path / "a.usda")])
    assert "TC810" in err.getvalue() and "TC001" not in err.getvalue(), err.getvalue()
    assert status == 1
    assert not (tmp_path / "a.usda").exists()


def test_the_projects_codes_declared_inside_a_scratch_registry_stay_declared():
    """A module of ours first imported inside `temporary_codes` (a test's scratch registry, as
    the plugin tests use) declares its codes once: they stay declared afterwards."""
    import subprocess
    import sys

    script = (
        "import sys\n"
        "from targetcurves.core.codes import code_of, temporary_codes\n"
        "assert 'targetcurves.converters.codes' not in sys.modules\n"
        "with temporary_codes():\n"
        "    import targetcurves.converters.codes\n"
        "assert code_of('TC810').name == 'write-failed'\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
