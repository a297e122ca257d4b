"""The rewrite gate (`targetcurves.gate.verify`): one `verify(before, after, level)` that every
writer calls. Its levels, and each writer refusing a rewrite the gate rejects: the writer's
transformation is made to change what it must keep (monkeypatched), and the writer says so
clearly and writes nothing."""

from __future__ import annotations

import pytest

import targetcurves
from targetcurves.cli import main
from targetcurves.core.diagnostics import Edit
from targetcurves.gate import verify as gate
from targetcurves.gate.verify import RewriteRefused, apply_verified, at_paths, inside_edits, verify
from targetcurves.rewrite.edits import apply_edits

TEXT = 'curve =\n{\n\tpre_behavior = "cycle"\n\tinput = { 0, 1 }\n\toutput = { 0, 2 }\n}\nname = "x" -- a note\n'
CURVE = "c = { input = { 0, 1, 2 } output = { 0, 1, 5 } }\n"


def _edit(old: str, new: str, text: str = TEXT) -> Edit:
    start = text.index(old)
    return Edit("x.graphics", start, start + len(old), new)


# ---- the levels ------------------------------------------------------------------------------


def test_layout_keeps_entries_numerals_and_comments():
    verify(TEXT, TEXT.replace("{ 0, 1 }", "{0,1}"), "layout")
    with pytest.raises(RewriteRefused, match=r"the data: '\{0,1\}' would become '\{0,1.0\}'"):
        verify(TEXT, TEXT.replace("{ 0, 1 }", "{0,1.0}"), "layout")  # the same value, another numeral
    with pytest.raises(RewriteRefused, match="the comments"):
        verify(TEXT, TEXT.replace("a note", "a nose"), "layout")
    with pytest.raises(RewriteRefused, match="it would not parse"):
        verify(TEXT, TEXT.replace("}", "", 1), "layout")


def test_layout_asks_the_rewrite_to_be_stable():
    with pytest.raises(RewriteRefused, match="not stable"):
        verify(TEXT, TEXT, "layout", again=lambda text: text + "\n")


def test_data_keeps_the_model_but_where_allowed():
    verify(TEXT, TEXT.replace("{ 0, 1 }", "{0,1}").replace("\t", "  "), "data")
    with pytest.raises(RewriteRefused, match=r"`curve\.input\.2`"):
        verify(TEXT, TEXT.replace("{ 0, 1 }", "{ 0, 1.0 }"), "data")  # an integer became a float
    with pytest.raises(RewriteRefused, match=r"`curve\.input\.2`"):
        verify(TEXT, TEXT.replace("{ 0, 1 }", "{ 0, 3 }"), "data")
    renamed = TEXT.replace("pre_behavior", "pre_behaviour")
    verify(TEXT, renamed, "data", allowed=at_paths(("curve", "pre_behavior"), ("curve", "pre_behaviour")))
    edit = _edit("pre_behavior", "pre_behaviour")
    verify(TEXT, apply_edits(TEXT, [edit])[0], "data", path="x.graphics", allowed=inside_edits([edit], "x.graphics"))
    with pytest.raises(RewriteRefused, match="`name`"):
        verify(TEXT, TEXT.replace('"x"', '"y"'), "data", path="x.graphics", allowed=inside_edits([edit], "x.graphics"))


def test_data_keeps_the_includes():
    text = 'include "missing.graphics"\na = 1\n'
    assert apply_verified(text, [_edit("a = 1", "a=1", text)]) == 'include "missing.graphics"\na=1\n'
    with pytest.raises(RewriteRefused, match="the includes"):
        apply_verified(text, [_edit('"missing', '"other', text)], None, at_paths(()))


def test_meaning_keeps_every_curve_as_evaluated():
    renamed = CURVE.replace("c = {", 'c = { pre_behaviour = "constant"')
    verify(CURVE, renamed, "meaning")  # the default written out: the same numbers
    with pytest.raises(RewriteRefused, match=r"the curve `c`: its value at"):
        verify(CURVE, CURVE.replace("0, 1, 5", "0, 1, 6"), "meaning", allowed=at_paths(("c", "output")))


def test_a_level_that_is_not_one_is_an_error():
    with pytest.raises(ValueError, match="no level 'style'"):
        verify(TEXT, TEXT, "style")  # type: ignore[arg-type]


# ---- every writer refuses what the gate rejects -----------------------------------------------


def _spoil(text: str) -> str:
    """A rewrite that changes a value: what no writer may do unasked."""
    return text.replace("5", "7", 1)


@pytest.fixture
def curve_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "c.graphics"
    path.write_text("c = { input = { 0, 1, 2 }   output = { 0, 1, 5 } }\n", encoding="utf-8")
    return path


def test_format_refuses_a_rewrite_beyond_layout(curve_file, monkeypatch, capsys):
    from targetcurves.rewrite import format as formatting

    original = formatting.format_document
    monkeypatch.setattr(formatting, "format_document", lambda document, options: _spoil(original(document, options)))
    before = curve_file.read_text()
    assert main(["format", "c.graphics"]) != 0
    err = capsys.readouterr().err
    assert "formatting would change more than the layout (the data: '{0,1,5}' would become '{0,1,7}')" in err
    assert curve_file.read_text() == before


def test_lint_fix_refuses_a_fix_that_changes_what_it_does_not_edit(curve_file, monkeypatch, capsys):
    from targetcurves.lint import fixes

    curve_file.write_text('c = { input = { 0, 1, 2 } output = { 0, 1, 5 } post_behaviour = "cycel" }\n')
    before = curve_file.read_text()
    real = fixes.apply_edits
    monkeypatch.setattr(fixes, "apply_edits", lambda text, edits: (_spoil(real(text, edits)[0]), list(edits)))
    main(["lint", "--no-cache", "--fix", "c.graphics"])
    captured = capsys.readouterr()
    assert "would change `c.output.3`, which the fix does not edit" in captured.out + captured.err
    assert curve_file.read_text() == before


def test_add_noqa_refuses_an_edit_that_changes_the_data(curve_file, monkeypatch, capsys):
    curve_file.write_text('c = { input = { 0, 1, 2 } output = { 0, 1, 5 } post_behaviour = "cycel" }\n')
    before = curve_file.read_text()
    real = gate.apply_edits
    monkeypatch.setattr(gate, "apply_edits", lambda text, edits: (_spoil(real(text, edits)[0]), list(edits)))
    main(["lint", "--no-cache", "--add-noqa", "c.graphics"])
    capsys.readouterr()
    assert curve_file.read_text() == before  # no directive added: the gate refused the edit


def test_the_servers_formatting_refuses_a_rewrite_beyond_layout(curve_file, monkeypatch):
    from targetcurves.server import formatting
    from targetcurves.server.documents import LintSettings

    text = curve_file.read_text()
    assert formatting.formatted(text, str(curve_file), LintSettings()) != text  # it formats
    real = formatting.format_text
    monkeypatch.setattr(formatting, "format_text", lambda *args: _spoil(real(*args)))
    with pytest.raises(formatting.NotFormatted, match=r"formatting would change the data: '\{0,1,5\}'"):
        formatting.formatted(text, str(curve_file), LintSettings())
    with pytest.raises(formatting.NotFormatted):
        formatting.formatted_range(text, str(curve_file), LintSettings(), 0, 0)


def test_the_servers_range_formatting_passes_the_gate(curve_file, monkeypatch):
    from targetcurves.server import formatting
    from targetcurves.server.documents import LintSettings

    text = curve_file.read_text()
    monkeypatch.setattr(formatting, "apply_edits", lambda body, edits: (_spoil(apply_edits(body, edits)[0]), edits))
    with pytest.raises(formatting.NotFormatted, match="formatting only this range would change the data"):
        formatting.formatted_range(text, str(curve_file), LintSettings(), 0, 0)


def test_the_servers_fixes_refuse_what_the_gate_rejects(curve_file, monkeypatch):
    from targetcurves.server import actions
    from targetcurves.server.documents import LintSettings, lint_document

    text = 'c = { input = { 0, 1, 2 } output = { 0, 1, 5 } post_behaviour = "cycel" }\n'
    state = lint_document(text, str(curve_file), 1, LintSettings())
    [finding] = [f for f in state.findings if f.code == "TC107"]
    assert "cycle" in actions.fix_change(state, str(curve_file), finding).text
    monkeypatch.setattr(actions, "apply_edits", lambda body, edits: (_spoil(apply_edits(body, edits)[0]), edits))
    with pytest.raises(actions.Refused, match="would change `c.output.3`, which the fix does not edit"):
        actions.fix_change(state, str(curve_file), finding)


def test_the_blender_export_refuses_a_text_that_does_not_hold_the_document(monkeypatch):
    from test_blender_mapping import imported

    from targetcurves.blender import mapping

    table = targetcurves.loads(CURVE)
    state, fcurves = imported(table)
    assert targetcurves.loads(mapping.export_document(state, fcurves, []).text) == table
    real = mapping.write_table
    monkeypatch.setattr(mapping, "write_table", lambda document, **style: _spoil(real(document, **style)))
    with pytest.raises(mapping.ExportRefused, match=r"not exported: the rewrite would change `c\.output\.3`"):
        mapping.export_document(state, fcurves, [])


def test_convert_to_targetware_refuses_a_text_that_does_not_hold_the_data(curve_file, monkeypatch, capsys):
    from targetcurves.rewrite import writer

    assert main(["convert", "c.graphics", "--to", "curves-json", "-o", "c.json"]) == 0
    real = writer.write_table
    monkeypatch.setattr(writer, "write_table", lambda table, **style: _spoil(real(table, **style)))
    assert main(["convert", "c.json", "--to", "targetware", "-o", "back.graphics"]) == 1
    err = capsys.readouterr().err
    assert "TC803" in err and "not written as Targetware: the rewrite would change `c.output.3`" in err
    assert not (curve_file.parent / "back.graphics").exists()
