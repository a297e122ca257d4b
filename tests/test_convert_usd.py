"""USD both ways: round trips, agreement with USD's own evaluation, splines other tools wrote."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from convert_strategies import curve_tables, documents, sample_points
from oracle import need_module
from targetcurves.converter import ConversionError, Options, get_converter
from targetcurves.curves.reader import find_curve_tables, read_curve
from targetcurves.data.model import Table

pxr = need_module("pxr", "usd-core, the USD oracle")
from pxr import Sdf, Ts, Usd  # noqa: E402


def curves_of(table: Table) -> dict:
    return {path: read_curve(t, path) for path, t in find_curve_tables(table)}


def convert_to_usd(table: Table, path, **values):
    options = Options(values, source_name="test.graphics")
    get_converter(path.suffix[1:]).write(table, path, options)
    return options


def read_usd(path, **values) -> tuple[Table, Options]:
    options = Options(values, source_name=str(path))
    table = get_converter("usda" if path.suffix == ".usda" else "usdc").read(path, options)
    return table, options


def assert_same_curves(before: Table, after: Table, seed: int, tolerance: float = 1e-12) -> None:
    old, new = curves_of(before), curves_of(after)
    assert list(old) == list(new)
    rng = np.random.default_rng(seed)
    for path, record in old.items():
        other = new[path]
        assert other.usable, other.errors
        assert other.segment_interpolation == record.segment_interpolation
        assert (other.pre, other.post) == (record.pre, record.post)
        assert other.is_scalar == record.is_scalar and other.dimension == record.dimension
        a, b = record.to_curve(), other.to_curve()
        xs = sample_points(a, rng)
        ya, yb = np.asarray(a(xs)), np.asarray(b(xs))
        scale = max(1.0, float(np.max(np.abs(ya))))
        assert np.max(np.abs(ya - yb)) <= tolerance * scale, path


# ---- round trips ----------------------------------------------------------------------------


@pytest.mark.parametrize("suffix", [".usda", ".usdc"])
@settings(max_examples=25)
@given(document=documents())
def test_round_trip_keeps_the_whole_document(tmp_path_factory, suffix, document):
    from targetcurves.converters.targetware import write_text
    from targetcurves.data.loader import loads

    original = loads(write_text(document))  # Targetware -> USD -> Targetware
    path = tmp_path_factory.mktemp("rt") / ("doc" + suffix)
    convert_to_usd(original, path)
    back, _ = read_usd(path)
    assert back == original, (back.to_python(), original.to_python())
    assert loads(write_text(back)) == original


@pytest.mark.parametrize("suffix", [".usda", ".usdc"])
@settings(max_examples=30)
@given(document=documents(with_data=False), seed=st.integers(0, 2**32 - 1), scale=st.sampled_from([1.0, 24.0, 0.1]))
def test_curves_from_the_splines_alone_evaluate_identically(tmp_path_factory, suffix, document, seed, scale):
    path = tmp_path_factory.mktemp("rt") / ("doc" + suffix)
    convert_to_usd(document, path, time_scale=scale)
    back, options = read_usd(path, no_document=True)
    assert not [d for d in options.diagnostics if d.code == "TC802"]
    assert_same_curves(document, back, seed)


def test_an_edited_spline_wins_over_the_stored_document(tmp_path):
    from targetcurves.data.loader import loads

    document = loads('fx = { size = { input = { 0, 1 }, output = { 0, 2 } }, name = "smoke" }\n')
    path = tmp_path / "fx.usda"
    convert_to_usd(document, path)
    stage = Usd.Stage.Open(str(path))
    attribute = stage.GetPrimAtPath("/test/fx").GetAttribute("targetcurves:size")
    spline = attribute.GetSpline()
    knot = spline.GetKnots().values()[1]
    knot.SetValue(5.0)
    spline.SetKnot(knot)
    attribute.SetSpline(spline)
    stage.Save()
    back, _ = read_usd(path)
    assert back["fx"]["name"] == "smoke"
    assert back["fx"]["size"]["output"].array() == [0.0, 5.0]
    stage = Usd.Stage.Open(str(path))
    stage.GetPrimAtPath("/test/fx").RemoveProperty("targetcurves:size")
    stage.Save()
    back, options = read_usd(path)
    assert "size" not in back["fx"] and back["fx"]["name"] == "smoke"
    assert any("`fx.size` has no spline" in d.message for d in options.diagnostics)


# ---- agreement with USD ---------------------------------------------------------------------


@settings(max_examples=40)
@given(curve=curve_tables(tame=True), seed=st.integers(0, 2**32 - 1), scale=st.sampled_from([1.0, 24.0]))
def test_exported_attributes_evaluate_as_targetcurves_does(tmp_path_factory, curve, seed, scale):
    path = tmp_path_factory.mktemp("diff") / "c.usda"
    document = Table()
    document.set("c", curve)
    convert_to_usd(document, path, time_scale=scale)
    stage = Usd.Stage.Open(str(path))
    record = read_curve(curve, "c")
    evaluate = record.to_curve()
    xs = sample_points(evaluate, np.random.default_rng(seed))
    expected = np.asarray(evaluate(xs)).reshape(len(xs), -1)
    value_range = max(1.0, float(np.ptp(expected)), float(np.max(np.abs(expected))) * 1e-3)
    names = ["targetcurves:c"] if record.is_scalar else [f"targetcurves:c:{s}" for s in "xyz"[: record.dimension]]
    prim = stage.GetPrimAtPath("/test")
    for d, name in enumerate(names):
        attribute = prim.GetAttribute(name)
        assert attribute.HasSpline()
        assert attribute.GetCustomDataByKey("targetcurves")["component"] == d
        got = np.array([attribute.Get(float(x) * scale) for x in xs])
        assert np.max(np.abs(got - expected[:, d])) <= 1e-9 * value_range


def test_samples_mode_writes_components_and_the_vector(tmp_path):
    from targetcurves.data.loader import loads

    document = loads("move = { input = { 0, 2 }, output = { { 0, 0, 0 }, { 2, 4, 6 } } }\n")
    path = tmp_path / "m.usda"
    convert_to_usd(document, path, animation="samples", fps=1.0, bake=2.0)
    stage = Usd.Stage.Open(str(path))
    attribute = stage.GetPrimAtPath("/test").GetAttribute("targetcurves:move")
    assert attribute.GetTypeName() == Sdf.ValueTypeNames.Double3
    assert attribute.GetTimeSamples() == [0.0, 0.5, 1.0, 1.5, 2.0]
    assert tuple(attribute.Get(1.5)) == (1.5, 3.0, 4.5)
    assert stage.GetPrimAtPath("/test").GetAttribute("targetcurves:move:y").Get(1.5) == 3.0
    assert not any(a.HasSpline() for a in stage.GetPrimAtPath("/test").GetAttributes())
    assert (stage.GetStartTimeCode(), stage.GetEndTimeCode()) == (0.0, 2.0)
    back, _ = read_usd(path, no_document=True)  # the vector attribute is not a curve of its own
    assert [p for p, _ in find_curve_tables(back)] == ["move"]


def test_layout_names_and_custom_data(tmp_path):
    from targetcurves.data.loader import loads

    spin = "spin = { input = { 0, 1 }, output = { 0, 1 } }"
    text = f'parts = {{ {{ {spin} }}, {{ {spin} }} }}\n"odd key" = {{ input = {{ 0 }}, output = {{ 1 }} }}\nodd_key = {{ input = {{ 0 }}, output = {{ 2 }} }}\n'
    path = tmp_path / "fx.particles.usda"
    convert_to_usd(loads(text), path)
    stage = Usd.Stage.Open(str(path))
    assert stage.GetDefaultPrim().GetPath() == Sdf.Path("/test")
    for position in (1, 2):
        attribute = stage.GetPrimAtPath(f"/test/parts_{position}").GetAttribute("targetcurves:spin")
        assert attribute.GetCustomDataByKey("targetcurves")["path"] == f"parts.{position}.spin"
    root = stage.GetPrimAtPath("/test")
    assert root.GetAttribute("targetcurves:odd_key").GetCustomDataByKey("targetcurves")["path"] == '"odd key"'
    assert root.GetAttribute("targetcurves:odd_key_2").GetCustomDataByKey("targetcurves")["path"] == "odd_key"


def test_vertical_handle_is_reported(tmp_path):
    from targetcurves.data.loader import loads

    text = 'c = { input = { 0, 1 }, output = { 0, 1 }, interpolation = "bezier", in_tangent = { { 0, 0 }, { 1, 1 } }, out_tangent = { { 0, 0.5 }, { 1, 1 } } }\n'
    options = convert_to_usd(loads(text), tmp_path / "v.usda")
    assert [d.code for d in options.diagnostics] == ["TC803"]
    assert "out handle of point 1 is vertical" in options.diagnostics[0].message


def test_invalid_curve_is_refused_with_its_position(tmp_path):
    from targetcurves.data.loader import Loader

    source = tmp_path / "bad.graphics"
    source.write_text("c = { input = { 0, 2, 1 }, output = { 0, 1, 2 } }\n")
    table = Loader().load(source).table
    with pytest.raises(ConversionError) as caught:
        convert_to_usd(table, tmp_path / "bad.usda")
    first = caught.value.diagnostics[0]
    assert first.code == "TC106" and first.line == 1
    assert not (tmp_path / "bad.usda").exists()


# ---- splines written by other tools ---------------------------------------------------------


def _foreign_stage(path):
    stage = Usd.Stage.CreateNew(str(path))
    prim = stage.DefinePrim("/World/arm", "Xform")

    def spline(knots, curve_type=Ts.CurveTypeBezier, pre=Ts.ExtrapHeld, post=Ts.ExtrapHeld, type_name="double"):
        result = Ts.Spline(type_name)
        result.SetCurveType(curve_type)
        for time, value, interp, pre_slope, post_slope in knots:
            knot = Ts.Knot(type_name)
            knot.SetTime(time)
            knot.SetValue(value)
            knot.SetNextInterpolation(interp)
            knot.SetPreTanSlope(pre_slope)
            knot.SetPostTanSlope(post_slope)
            if curve_type == Ts.CurveTypeBezier:
                knot.SetPreTanWidth(0.4)
                knot.SetPostTanWidth(0.6)
            result.SetKnot(knot)
        result.SetPreExtrapolation(Ts.Extrapolation(pre))
        result.SetPostExtrapolation(Ts.Extrapolation(post))
        return result

    hermite = spline(
        [
            (0.0, 0.0, Ts.InterpCurve, 0.0, 2.0),
            (3.0, 1.0, Ts.InterpHeld, 1.0, 0.0),
            (4.0, 2.0, Ts.InterpCurve, 0.0, -1.0),
            (9.0, 0.5, Ts.InterpLinear, 0.5, 0.0),
        ],
        curve_type=Ts.CurveTypeHermite,
        pre=Ts.ExtrapLoopRepeat,
        post=Ts.ExtrapLoopOscillate,
    )
    prim.CreateAttribute("bend", Sdf.ValueTypeNames.Double).SetSpline(hermite)
    bezier = spline(
        [
            (1.0, 1.0, Ts.InterpCurve, 0.0, 1.0),
            (2.0, 3.0, Ts.InterpLinear, -1.0, 0.0),
            (4.0, 2.0, Ts.InterpHeld, 0.0, 0.0),
        ],
        pre=Ts.ExtrapLoopReset,
        post=Ts.ExtrapLinear,
    )
    prim.CreateAttribute("lift", Sdf.ValueTypeNames.Double).SetSpline(bezier)
    floats = spline([(0.0, 0.5, Ts.InterpLinear, 0.0, 0.0), (2.0, 1.5, Ts.InterpLinear, 0.0, 0.0)], type_name="float")
    prim.CreateAttribute("grip", Sdf.ValueTypeNames.Float).SetSpline(floats)
    dual = spline(
        [
            (0.0, 0.0, Ts.InterpLinear, 0.0, 0.0),
            (1.0, 1.0, Ts.InterpLinear, 0.0, 0.0),
            (2.0, 0.0, Ts.InterpValueBlock, 0.0, 0.0),
            (3.0, 1.0, Ts.InterpLinear, 0.0, 0.0),
        ]
    )
    knot = dual.GetKnots().values()[1]
    knot.SetPreValue(0.25)
    dual.SetKnot(knot)
    prim.CreateAttribute("jump", Sdf.ValueTypeNames.Double).SetSpline(dual)
    sloped = spline([(0.0, 0.0, Ts.InterpLinear, 0.0, 0.0), (1.0, 1.0, Ts.InterpLinear, 0.0, 0.0)])
    extrapolation = Ts.Extrapolation(Ts.ExtrapSloped)
    extrapolation.slope = 3.0
    sloped.SetPostExtrapolation(extrapolation)
    prim.CreateAttribute("reach", Sdf.ValueTypeNames.Double).SetSpline(sloped)
    prim.CreateAttribute("weight", Sdf.ValueTypeNames.Double).Set(2.0, 1.0)  # time samples
    stage.Save()
    return stage


EXACT = ("bend", "lift", "grip")


def test_splines_of_other_tools_evaluate_as_usd_says(tmp_path):
    path = tmp_path / "foreign.usda"
    stage = _foreign_stage(path)
    back, options = read_usd(path, fps=1.0)  # one time code per second of curve input
    curves = curves_of(back)
    assert set(curves) == {f"World.arm.{name}" for name in (*EXACT, "jump", "reach", "weight")}
    bend = curves["World.arm.bend"]
    assert bend.segment_interpolation == ("bezier", "step", "bezier")
    assert (bend.pre, bend.post) == ("cycle_relative", "oscillate")
    lift = curves["World.arm.lift"]
    assert (lift.pre, lift.post) == ("cycle", "gradient")  # Linear after a linear segment: exact
    xs = np.linspace(-20, 30, 1001) + 1e-3
    prim = stage.GetPrimAtPath("/World/arm")
    for name in EXACT:
        curve = curves[f"World.arm.{name}"].to_curve()
        expected = np.array([prim.GetAttribute(name).Get(float(x)) for x in xs])
        # USD evaluates a float spline in single precision
        tolerance = 1e-6 if name == "grip" else 1e-9
        assert np.max(np.abs(curve(xs) - expected)) <= tolerance * max(1.0, np.ptp(expected)), name
    messages = [d.message for d in options.diagnostics]
    assert all(d.code == "TC802" for d in options.diagnostics)
    assert any(m.startswith("/World/arm.jump:") and "dual-valued" in m for m in messages)
    assert any(m.startswith("/World/arm.jump:") and "value block" in m for m in messages)
    assert any(m.startswith("/World/arm.reach:") and "slope 3.0" in m for m in messages)
    assert not any("bend" in m or "lift" in m or "grip" in m for m in messages)


def test_inner_loops_are_baked_and_reported(tmp_path):
    path = tmp_path / "loops.usda"
    stage = Usd.Stage.CreateNew(str(path))
    spline = Ts.Spline()
    for time, value in ((0.0, 0.0), (1.0, 2.0), (2.0, 1.0), (3.0, 3.0)):
        knot = Ts.Knot()
        knot.SetTime(time)
        knot.SetValue(value)
        knot.SetNextInterpolation(Ts.InterpLinear)
        spline.SetKnot(knot)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)  # inner loops are deprecated in Ts
        loop = Ts.LoopParams()
    loop.protoStart, loop.protoEnd, loop.numPostLoops, loop.valueOffset = 1.0, 2.0, 2, 0.5
    spline.SetInnerLoopParams(loop)
    attribute = stage.DefinePrim("/A").CreateAttribute("x", Sdf.ValueTypeNames.Double)
    attribute.SetSpline(spline)
    stage.Save()
    back, options = read_usd(path, fps=1.0)
    assert any("inner loop" in d.message and d.message.startswith("/A.x:") for d in options.diagnostics)
    curve = curves_of(back)["A.x"].to_curve()
    xs = np.linspace(-1, 8, 181) + 1e-4
    expected = np.array([attribute.Get(float(x)) for x in xs])
    assert np.max(np.abs(curve(xs) - expected)) <= 1e-12


def test_not_a_usd_file(tmp_path):
    path = tmp_path / "junk.usda"
    path.write_text("this is not usd\n")
    with pytest.raises(ConversionError) as caught:
        read_usd(path)
    assert caught.value.diagnostics[0].code == "TC001"


def test_reading_usd_bytes(tmp_path):
    from targetcurves.data.loader import loads

    path = tmp_path / "b.usdc"
    document = loads("c = { input = { 0, 1 }, output = { 2, 3 } }\n")
    convert_to_usd(document, path)
    table = get_converter("usdc").read(path.read_bytes(), Options(source_name="<stdin>"))
    assert table == document


def test_a_spline_added_in_usd_joins_the_document(tmp_path):
    from targetcurves.data.loader import loads

    document = loads('fx = { size = { input = { 0, 1 }, output = { 0, 2 } } }\nname = "smoke"\n')
    path = tmp_path / "fx.usda"
    convert_to_usd(document, path)
    stage = Usd.Stage.Open(str(path))
    spline = Ts.Spline()
    for time, value in ((0.0, 1.0), (2.0, 3.0)):
        knot = Ts.Knot()
        knot.SetTime(time)
        knot.SetValue(value)
        knot.SetNextInterpolation(Ts.InterpLinear)
        spline.SetKnot(knot)
    stage.GetPrimAtPath("/test/fx").CreateAttribute("glow", Sdf.ValueTypeNames.Double).SetSpline(spline)
    stage.Save()
    back, _ = read_usd(path)
    assert back["name"] == "smoke" and back["fx"]["size"] == document["fx"]["size"]
    assert back["fx"]["glow"]["output"].array() == [1.0, 3.0]
