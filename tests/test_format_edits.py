"""`apply_and_verify`: edits applied, the result parsed again, the data checked to have changed
only where the edit meant to (the check lint fixes go through)."""

import pytest

from targetcurves.core.diagnostics import Edit
from targetcurves.rewrite.edits import EditError, apply_and_verify, apply_edits, only_at

TEXT = 'curve =\n{\n\tpre_behavior = "cycle"\n\tinput = { 0, 1 }\n\toutput = { 0, 2 }\n}\nname = "x"\n'


def _edit(old: str, new: str, text: str = TEXT) -> Edit:
    start = text.index(old)
    return Edit("x.graphics", start, start + len(old), new)


def test_a_layout_edit_changes_no_data():
    result = apply_and_verify(TEXT, [_edit("{ 0, 1 }", "{0,1}")], "x.graphics")
    assert "input = {0,1}" in result


def test_a_layout_edit_that_changes_data_is_refused():
    with pytest.raises(EditError, match=r"`curve\.input\.2`"):
        apply_and_verify(TEXT, [_edit("{ 0, 1 }", "{ 0, 1.0 }")], "x.graphics")


def test_a_rename_where_it_was_meant():
    path = ("curve",)
    edit = _edit("pre_behavior", "pre_behaviour")
    result = apply_and_verify(TEXT, [edit], "x.graphics", only_at(path + ("pre_behavior",), path + ("pre_behaviour",)))
    assert 'pre_behaviour = "cycle"' in result


def test_a_change_beyond_the_paths_meant_is_refused():
    edits = [_edit('"cycle"', '"constant"'), _edit('"x"', '"y"')]
    with pytest.raises(EditError, match="`name`"):
        apply_and_verify(TEXT, edits, "x.graphics", only_at(("curve", "pre_behavior")))
    ok = apply_and_verify(TEXT, edits[:1], "x.graphics", only_at(("curve", "pre_behavior")))
    assert '"constant"' in ok


def test_a_whole_subtree_may_change_under_a_path():
    result = apply_and_verify(TEXT, [_edit("{ 0, 2 }", "{ 5, 6, 7 }")], None, only_at(("curve", "output")))
    assert "{ 5, 6, 7 }" in result


def test_an_edit_that_breaks_the_file_is_refused_with_the_diagnostics():
    with pytest.raises(EditError) as error:
        apply_and_verify(TEXT, [_edit("= { 0, 1 }", "= { 0, 1")], "x.graphics", only_at(("curve",)))
    assert "does not parse" in str(error.value)
    assert error.value.diagnostics and error.value.diagnostics[0].code == "TC001"


def test_overlapping_edits_are_refused():
    with pytest.raises(EditError, match="overlap"):
        apply_and_verify(TEXT, [_edit("pre_behavior", "a"), _edit("behavior", "b")])


def test_includes_are_compared_not_followed():
    text = 'include "missing.graphics"\na = 1\n'
    assert apply_and_verify(text, [_edit("a = 1", "a=1", text)]) == 'include "missing.graphics"\na=1\n'
    with pytest.raises(EditError, match="includes"):
        apply_and_verify(text, [_edit('"missing', '"other', text)], None, only_at(()))


def test_any_callable_can_say_what_was_meant():
    def only_growth(before, after):
        return None if after["curve"]["output"][2] > before["curve"]["output"][2] else "the peak"

    grown = apply_and_verify(TEXT, [_edit("{ 0, 2 }", "{ 0, 3 }")], None, only_growth)
    assert "{ 0, 3 }" in grown
    with pytest.raises(EditError, match="the peak"):
        apply_and_verify(TEXT, [_edit("{ 0, 2 }", "{ 0, 1 }")], None, only_growth)


def test_apply_edits_is_unchanged():
    assert apply_edits("abc", [Edit("p", 0, 1, "x"), Edit("p", 0, 2, "y")]) == ("xbc", [Edit("p", 0, 1, "x")])


def test_within_edits_allows_only_the_edited_values():
    from targetcurves.rewrite.edits import within_edits

    text = 'curve = { input = { 0, 1 } output = { 0, 2 } pre_behavior = "cycle" }\n'
    start = text.index("pre_behavior")
    rename = Edit("x.graphics", start, start + len("pre_behavior"), "pre_behaviour")
    assert "pre_behaviour" in apply_and_verify(text, [rename], "x.graphics", within_edits([rename], "x.graphics"))
    # an edit that also changes a value it does not touch is refused
    far = text.index("2 }")
    sneaky = Edit("x.graphics", far, far + 1, "3")
    with pytest.raises(EditError, match="output"):
        apply_and_verify(text, [rename, sneaky], "x.graphics", within_edits([rename], "x.graphics"))
