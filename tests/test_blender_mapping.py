"""The add-on's mapping without Blender (targetcurves.blender.mapping is plain Python).

Blender itself is stood in for by float32 rounding of everything it stores (what reading the
F-curves back gives); tests/test_blender.py checks the same in a real Blender.
"""

from __future__ import annotations

import copy
import json

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

import targetcurves
from convert_strategies import BEHAVIOURS, curve_tables, documents
from targetcurves.blender import mapping
from targetcurves.blender.mapping import (
    ExportRefused,
    FCurveData,
    Key,
    Modifier,
    data_path,
    export_document,
    float32,
    plan_import,
    property_name,
    read_behaviours,
    shortest,
    split_wide_segments,
    state_json,
)
from targetcurves.curves.reader import find_curve_tables, read_curve
from targetcurves.data.model import Table

FPS = 24.0


def as_stored(fc: FCurveData) -> FCurveData:
    """The F-curve as Blender holds it: every number float32."""
    keys = [
        Key(
            float32(k.frame),
            float32(k.value),
            k.interpolation,
            (float32(k.left[0]), float32(k.left[1])),
            (float32(k.right[0]), float32(k.right[1])),
            k.easing,
        )
        for k in fc.keys
    ]
    modifiers = []
    for m in fc.modifiers:
        settings = {
            name: (
                [float32(v) for v in value]
                if name == "coefficients"
                else float32(value)
                if type(value) is float
                else value
            )
            for name, value in m.settings.items()
        }
        modifiers.append(Modifier(m.type, settings))
    return FCurveData(fc.index, keys, fc.extrapolation, modifiers, fc.mute, helpers=list(fc.helpers))


def imported(table: Table) -> tuple[dict, dict[str, list[FCurveData]]]:
    """(the state as the object holds it, F-curves by property) after a stand-in import."""
    plan = plan_import(table, FPS, "test.graphics")
    snapshots = {curve.path: [as_stored(fc) for fc in curve.fcurves] for curve in plan.curves}
    state = json.loads(state_json(plan.state, snapshots))
    fcurves = {curve.property: copy.deepcopy(snapshots[curve.path]) for curve in plan.curves}
    return state, fcurves


def one_curve(table: Table) -> Table:
    return Table({"thing": table})


@given(documents())
def test_export_without_edits_is_the_same_document(table):
    state, fcurves = imported(table)
    result = export_document(state, fcurves, [])
    assert result.edited == [] and result.messages == []
    assert targetcurves.loads(result.text) == table


@given(curve_tables(), st.sampled_from(BEHAVIOURS), st.sampled_from(BEHAVIOURS))
def test_behaviours_read_back_from_modifiers(table, pre, post):
    for key in ("pre_behaviour", "pre_behavior", "post_behaviour", "post_behavior"):
        if key in table:
            table._delete(key)
    table._set("pre_behaviour", pre)
    table._set("post_behaviour", post)
    record = read_curve(table, "thing")
    for fc in mapping.fcurves_of(record, FPS):
        messages: list[str] = []
        stored = as_stored(fc)
        stored.keys = [k for i, k in enumerate(stored.keys) if i not in fc.helpers]  # as the export sees them
        found = read_behaviours(stored, "thing", messages)
        if len(record.input) > 1:
            for k, (want, side) in enumerate(((pre, "pre"), (post, "post"))):
                rows = record.outputs[:2] if side == "pre" else record.outputs[-2:]
                flat = float32(rows[0][fc.index]) == float32(rows[1][fc.index])
                # a flat end's `gradient` is constant (in float32), and may read back as either
                assert found[k] == want or (flat and {found[k], want} == {"gradient", "constant"})
        else:  # a single point: `gradient` is constant (no Generator), the loops stay
            assert found == tuple("constant" if b == "gradient" else b for b in (pre, post))
        assert messages == [], [(k.frame, k.value) for k in stored.keys] + [m.settings for m in stored.modifiers]


@given(curve_tables())
def test_an_edited_key_reaches_the_document_and_nothing_else_changes(table):
    document = one_curve(table)
    state, fcurves = imported(document)
    key = fcurves["thing"][0].keys[0]
    key.value = float32(key.value + 1.5)
    key.left = (key.left[0], float32(key.left[1] + 1.5))
    key.right = (key.right[0], float32(key.right[1] + 1.5))
    result = export_document(state, fcurves, [])
    assert result.edited == ["thing"]
    before = read_curve(table, "thing")
    after = read_curve(targetcurves.loads(result.text)["thing"], "thing")
    assert float32(after.outputs[0][0]) == key.value
    assert after.input[0] == before.input[0]
    assert after.outputs[0][1:] == before.outputs[0][1:]
    # the other points are as they were; a point more only where the import split a segment
    # Blender would clamp (its helper key then shapes an edited segment: kept, exactly)
    at = {float32(x * FPS): row for x, row in zip(after.input, after.outputs, strict=True)}
    for x, row in zip(before.input[1:], before.outputs[1:], strict=True):
        assert at.pop(float32(x * FPS)) == row
    helpers = {frame for frames in state["curves"][0]["helpers"] for frame in frames}
    assert set(at) - {float32(before.input[0] * FPS)} <= helpers
    for side in ("pre", "post"):
        # an edit can leave Blender's extrapolation off the keys (a Generator stays where it was):
        # then the export says so and writes the behaviour through the new keys
        if not any(f"the {side} " in m for m in result.messages):
            assert getattr(after, side) == getattr(before, side)


@given(curve_tables().filter(lambda t: len(t["input"]) > 1))
def test_a_changed_loop_reaches_the_document(table):
    document = one_curve(table)
    state, fcurves = imported(document)
    for fc in fcurves["thing"]:
        fc.modifiers = [Modifier("CYCLES", {"mode_before": "MIRROR", "mode_after": "REPEAT_OFFSET"})]
    result = export_document(state, fcurves, [])
    after = read_curve(targetcurves.loads(result.text)["thing"], "thing")
    assert (after.pre, after.post) == ("oscillate", "cycle_relative")


@given(st.floats(-1e30, 1e30, allow_nan=False))
@example(999999963137.0)  # float32 holds 999999995904.0; 1e12 has fewer digits but a longer repr
def test_shortest_gives_blenders_float32_with_the_fewest_digits(value):
    stored = float32(value)
    written = shortest(stored)
    assert float32(written) == stored
    assert len(repr(written)) <= len(repr(stored))


def test_shortest_drops_float32_noise():
    assert shortest(float32(0.1)) == 0.1
    seconds = shortest(14.0 / FPS, 14.0, FPS)  # a key on frame 14
    assert float32(seconds * FPS) == 14.0 and seconds == 0.58333333


@given(st.lists(st.text(min_size=0, max_size=80), min_size=1, max_size=12))
def test_property_names_are_unique_and_fit_blender(paths):
    used: set[str] = set()
    names = [property_name(path, used) for path in paths]
    assert len(set(names)) == len(names)
    assert all(0 < len(name.encode("utf-8")) <= 63 for name in names)


def test_data_paths_escape_as_blender_does():
    assert data_path("parts.1.rotation") == '["parts.1.rotation"]'
    assert data_path('fx."muzzle flash".scale') == '["fx.\\"muzzle flash\\".scale"]'
    assert data_path("a\\b\n") == '["a\\\\b\\n"]'


def test_a_wide_handle_is_split_into_pieces_of_the_same_cubic():
    # w1 = 1.2 of the width, not regressive for Ts (the curve keeps it), clamped by Blender
    table = targetcurves.loads(
        'c = { input = {0, 1}, output = {0, 1}, interpolation = "bezier",'
        " in_tangent = {{0, 0}, {0.9, 1}}, out_tangent = {{1.2, 0.3}, {1, 1}} }"
    )["c"]
    record = read_curve(table, "c")
    curve = record.to_curve()
    assert curve.regressive_segments() == ()
    (fc,) = mapping.fcurves_of(record, FPS)
    assert fc.helpers and len(fc.keys) == 2 + len(fc.helpers)
    for a, b in zip(fc.keys, fc.keys[1:], strict=False):
        width = b.frame - a.frame
        assert a.right[0] - a.frame <= width and b.frame - b.left[0] <= width
    for i in fc.helpers:
        helper = fc.keys[i]
        assert helper.value == pytest.approx(curve(helper.frame / FPS), abs=1e-12)
    unsplit, none = split_wide_segments(fc.keys)
    assert none == [] and unsplit == fc.keys


def test_what_the_format_cannot_hold_is_named():
    table = targetcurves.loads('c = { input = {0, 1, 2}, output = {0, 1, 0}, post_behaviour = "cycle" }')
    state, fcurves = imported(table)
    fc = fcurves["c"][0]
    fc.keys[1].interpolation = "ELASTIC"
    fc.keys[1].easing = "EASE_OUT"
    fc.modifiers.append(Modifier("NOISE", {"mute": False}))
    result = export_document(state, fcurves, ['["other"][0]', "location[2]"])
    text = "\n".join(result.messages)
    assert "Elastic interpolation (ease-out)" in text and "written as `linear`" in text
    assert "Noise modifier has no Targetware form" in text
    assert "location[2] animates nothing" in text
    after = read_curve(targetcurves.loads(result.text)["c"], "c")
    assert after.post == "cycle"


def test_linear_extrapolation_off_the_chord_is_named():
    table = targetcurves.loads(
        'c = { input = {0, 1}, output = {0, 1}, interpolation = "bezier",'
        " in_tangent = {{0, 0}, {0.7, 1}}, out_tangent = {{0.3, 0}, {1.5, 1.4}} }"
    )
    state, fcurves = imported(table)
    fcurves["c"][0].extrapolation = "LINEAR"
    result = export_document(state, fcurves, [])
    after = read_curve(targetcurves.loads(result.text)["c"], "c")
    # before: the first key's left handle is (0, 0): on its key, Blender holds the value
    assert after.pre == "constant"
    # after: the handle (1.5, 1.4) runs at 0.8, the chord at 1: named, written as `gradient`
    assert after.post == "gradient"
    assert any("post extrapolation follows the end key's handle" in m for m in result.messages)


def test_keys_at_different_frames_are_refused():
    table = targetcurves.loads("c = { input = {0, 1}, output = {{0, 0}, {1, 1}} }")
    state, fcurves = imported(table)
    fcurves["c"][1].keys[1].frame += 3.0
    with pytest.raises(ExportRefused, match="other frames"):
        export_document(state, fcurves, [])


@settings(max_examples=30)
@given(documents(max_curves=2))
def test_every_curve_becomes_a_property_and_fcurves(table):
    plan = plan_import(table, FPS, "x.graphics")
    paths = [path for path, curve_table in find_curve_tables(table)]
    assert [curve.path for curve in plan.curves] == paths
    for curve in plan.curves:
        record = read_curve(dict(find_curve_tables(table))[curve.path], curve.path)
        assert len(curve.fcurves) == (record.dimension or 1)
        assert curve.data_path == data_path(curve.property)
        assert isinstance(curve.default, float) == record.is_scalar


def test_the_addon_module_imports_without_blender():
    import subprocess
    import sys

    code = (
        "import sys, targetcurves.blender as a, targetcurves.blender.mapping; "
        "print(a.bl_info['name'], 'bpy' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "Targetware curves False"


@given(curve_tables().filter(lambda t: len(t["input"]) > 1), st.sampled_from(["CONSTANT", "LINEAR", "BEZIER"]))
def test_an_added_key_and_a_changed_interpolation_reach_the_document(table, ipo):
    document = one_curve(table)
    state, fcurves = imported(document)
    real = sorted(set.intersection(*({k.frame for k in fc.keys} for fc in fcurves["thing"])))
    frame = float32((real[0] + real[1]) / 2)
    for fc in fcurves["thing"]:
        at = next(i for i, k in enumerate(fc.keys) if k.frame > frame)
        value = float32(fc.keys[at - 1].value + 0.5)
        fc.keys.insert(at, Key(frame, value, "LINEAR", (frame - 1.0, value), (frame + 1.0, value)))
        fc.keys[0].interpolation = ipo
    result = export_document(state, fcurves, [])
    after = read_curve(targetcurves.loads(result.text)["thing"], "thing")
    frames = [float32(x * FPS) for x in after.input]
    assert frame in frames
    assert after.segment_interpolation[0] == mapping.METHOD_OF_IPO[ipo]
    i = frames.index(frame)
    assert [float32(v) for v in after.outputs[i]] == [
        k.value for fc in fcurves["thing"] for k in fc.keys if k.frame == frame
    ]


@pytest.mark.parametrize("newline", ["\n", "\r\n", "\r"])
@pytest.mark.parametrize("bom", [False, True])
def test_export_keeps_the_files_bom_and_line_endings(newline, bom):
    text = ("\ufeff" if bom else "") + newline.join(
        ["thing =", "{", "\tinput = { 0, 1 }", "\toutput = { 0, 2 }", "}", ""]
    )
    table = targetcurves.loads(text)
    plan = plan_import(table, FPS, "test.graphics", newline=newline, bom=bom)
    snapshots = {curve.path: [as_stored(fc) for fc in curve.fcurves] for curve in plan.curves}
    state = json.loads(state_json(plan.state, snapshots))
    fcurves = {curve.property: copy.deepcopy(snapshots[curve.path]) for curve in plan.curves}
    written = export_document(state, fcurves, []).text
    assert written.startswith("\ufeff") == bom
    body = written.removeprefix("\ufeff")
    assert newline in body and not {"\r", "\n"} & set(body.replace(newline, ""))  # every line ends so
    assert targetcurves.loads(written) == table


# ---- a damaged state (edited by hand or by a script): refused with a message, never a crash ----

_GARBAGE = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-3, 3),
    st.sampled_from([0.0, -1.0, 1e308, "x", "", "24", [], {}, [[]], ["a"] * 8, [0] * 8, {"type": 1}]),
)


def _damage(value, path: list, replacement):
    """`value` with the item at `path` replaced (or, `replacement` is `_DELETE`, removed)."""
    if not path:
        return replacement
    head, *rest = path
    copy_ = copy.copy(value)
    if rest:
        copy_[head] = _damage(value[head], rest, replacement)
    elif replacement is _DELETE:
        del copy_[head]
    else:
        copy_[head] = replacement
    return copy_


_DELETE = object()


def _places(value, path=()):
    """Every path into a JSON value (dict keys, list indices)."""
    yield list(path)
    if isinstance(value, dict):
        for key, item in value.items():
            yield from _places(item, (*path, key))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from _places(item, (*path, index))


_STATE_TABLE = one_curve(
    targetcurves.loads(
        'input = { 0, 1, 2 } output = { 0, 2, 1 } interpolation = "bezier" post_behaviour = "cycle"\n'
        "in_tangent = { { -0.5, 0 }, { 0.5, 2 }, { 1.5, 1 } } out_tangent = { { 0.5, 0 }, { 1.5, 2 }, { 2.5, 1 } }\n"
    )
)


@given(st.data(), st.one_of(_GARBAGE, st.just(_DELETE)))
@settings(max_examples=300)
def test_a_damaged_state_is_refused_with_a_message_never_a_crash(data, replacement):
    state, fcurves = imported(_STATE_TABLE)
    places = [p for p in _places(state) if p and not (replacement is _DELETE and isinstance(p[-1], int))]
    where = data.draw(st.sampled_from(places))
    damaged = json.dumps(_damage(state, where, replacement))
    try:
        parsed = mapping.parse_state(damaged)
    except ValueError as refused:  # said: the add-on shows it in Blender's info area
        assert str(refused), where
        return
    try:  # accepted: then it exports, or refuses with a message
        export_document(parsed, fcurves, [])
    except ExportRefused as refused:
        assert str(refused), where


@pytest.mark.parametrize(
    "text",
    [
        "[" * 100_000 + "]" * 100_000,
        '{"version": 1, "fps": 0, "document": {}, "curves": []}',
        '{"version": 1, "fps": 24, "document": ' + "[" * 300 + "]" * 300 + ', "curves": []}',
        '{"version": 1, "fps": 24, "document": {}, "curves": [{"path": "x", "property": "p", "dimension": 1}]}',
        '{"version": 1, "fps": "24", "document": {}, "curves": []}',
        "not json",
    ],
    ids=["nested 10^5 deep", "fps 0", "document too deep", "a curve the document lacks", "fps a string", "not JSON"],
)
def test_the_damages_reported_in_issue_20_are_named(text):
    with pytest.raises(ValueError) as refused:
        mapping.parse_state(text)
    assert "damaged" in str(refused.value) or "not a targetcurves state" in str(refused.value)


def test_an_edit_that_ends_a_flat_gradient_says_the_behaviour_changed():
    """A flat end imports `gradient` as constant extrapolation (the same curve); an edit that
    makes the end slope leaves Blender holding it constant, and the export says so (was a
    flaky case of the property above)."""
    table = targetcurves.loads(
        "input = { 0.0, 1.0 }\noutput = { 0.0, 0.0 }\nin_tangent = { { 0.0, 0.0 }, { 1.0, 0.0 } }\n"
        'out_tangent = { { 0.0, 0.0 }, { 1.0, 0.0 } }\ninterpolation = "bezier"\npre_behavior = "gradient"\n'
    )
    state, fcurves = imported(one_curve(table))
    key = fcurves["thing"][0].keys[0]
    key.value = float32(key.value + 1.5)
    key.left = (key.left[0], float32(key.left[1] + 1.5))
    key.right = (key.right[0], float32(key.right[1] + 1.5))
    result = export_document(state, fcurves, [])
    after = read_curve(targetcurves.loads(result.text)["thing"], "thing")
    assert after.pre == "constant"
    assert any("the pre behaviour `gradient` is written `constant`" in m for m in result.messages), result.messages
