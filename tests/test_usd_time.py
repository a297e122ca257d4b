"""Time in USD: curve inputs are seconds, layers author their rate, and a layer referenced into a
shot at another rate gives each curve's value at the same second."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from convert_strategies import curve_tables, sample_points
from oracle import need_module
from targetcurves.cli import main
from targetcurves.converter import Options, get_converter
from targetcurves.curves.reader import find_curve_tables, read_curve
from targetcurves.data.loader import loads
from targetcurves.data.model import Table

need_module("pxr", "usd-core")
from pxr import Sdf, Usd  # noqa: E402


def write(table: Table, path, **values) -> Options:
    options = Options(values, source_name="curves.graphics")
    get_converter(path.suffix[1:]).write(table, path, options)
    return options


def shot(tmp_path, layer_path, fps: float, name: str = "shot.usda"):
    """A stage at `fps` that references the converted layer under /Shot/Curves."""
    stage = Usd.Stage.CreateNew(str(tmp_path / name))
    stage.SetTimeCodesPerSecond(fps)
    stage.SetFramesPerSecond(fps)
    prim = stage.DefinePrim("/Shot/Curves")
    prim.GetReferences().AddReference(str(layer_path))
    stage.Save()
    return stage


@pytest.mark.parametrize("mode", ["splines", "samples"])
@settings(max_examples=15, deadline=None)
@given(curve=curve_tables(tame=True), seed=st.integers(0, 2**32 - 1), fps=st.sampled_from([24.0, 30.0, 12.5]))
def test_a_layer_referenced_at_24_25_30_fps_gives_the_value_at_the_same_second(
    tmp_path_factory, mode, curve, seed, fps
):
    folder = tmp_path_factory.mktemp("time")
    document = Table()
    document._set("c", curve)
    layer = folder / "curves.usda"
    write(document, layer, fps=fps, animation=mode)
    record = read_curve(curve, "c")
    evaluate = record.to_curve()
    if mode == "splines":
        xs = sample_points(evaluate, np.random.default_rng(seed))
    else:  # samples are exact at themselves: every frame and every knot in the range
        xs = np.unique(
            np.concatenate(
                [np.arange(np.ceil(record.input[0] * fps), np.floor(record.input[-1] * fps) + 1) / fps, record.input]
            )
        )
    expected = np.asarray(evaluate(xs)).reshape(len(xs), -1)
    scale = max(1.0, float(np.max(np.abs(expected))))
    names = ["targetcurves:c"] if record.is_scalar else [f"targetcurves:c:{s}" for s in "xyzw"[: record.dimension]]
    for shot_fps in (24.0, 25.0, 30.0):
        stage = shot(folder, layer, shot_fps, f"shot{shot_fps:g}.usda")
        prim = stage.GetPrimAtPath("/Shot/Curves")
        for d, name in enumerate(names):
            attribute = prim.GetAttribute(name)
            got = np.array([attribute.Get(float(x) * shot_fps) for x in xs])
            assert np.max(np.abs(got - expected[:, d])) <= 1e-9 * scale, (shot_fps, name)


def test_every_layer_authors_its_rate_and_range(tmp_path):
    document = loads(
        "spin = { input = { 0, 2 }, output = { 0, 1 } }\nstick = { input = { -1, 1 }, output = { -25, 20 } }\n"
    )
    path = tmp_path / "a.usda"
    write(document, path, fps=30.0, untimed=["stick"])
    layer = Sdf.Layer.FindOrOpen(str(path))
    assert (layer.timeCodesPerSecond, layer.framesPerSecond) == (30.0, 30.0)
    # the stick deflection is converted (at input x 30) but doesn't stretch the shot to -30
    assert (layer.startTimeCode, layer.endTimeCode) == (0.0, 60.0)
    stage = Usd.Stage.Open(layer)
    stick = stage.GetPrimAtPath("/curves").GetAttribute("targetcurves:stick")
    assert stick.GetCustomDataByKey("targetcurves")["timed"] is False
    assert stick.Get(-30.0) == -25.0


def test_time_scale_is_the_former_name_of_fps(tmp_path):
    document = loads("spin = { input = { 0, 2 }, output = { 0, 1 } }\n")
    write(document, tmp_path / "a.usda", time_scale=30.0)
    write(document, tmp_path / "b.usda", fps=30.0)
    assert (tmp_path / "a.usda").read_text() == (tmp_path / "b.usda").read_text()


@pytest.mark.parametrize("fps", [24.0, 30.0, 1000.0])
def test_reading_divides_by_the_layers_rate_without_options(tmp_path, fps):
    document = loads("spin = { input = { 0, 0.5, 2 }, output = { 0, 3, 1 } }\n")
    path = tmp_path / "a.usda"
    write(document, path, fps=fps, no_document=True)
    options = Options({}, source_name=str(path))
    back = get_converter("usda").read(path, options)
    assert back["spin"]["input"].array() == [0.0, 0.5, 2.0]
    assert not options.diagnostics


def test_a_layer_without_a_rate_is_read_at_24_and_says_so_once(tmp_path):
    stage = Usd.Stage.CreateNew(str(tmp_path / "other.usda"))
    prim = stage.DefinePrim("/World/arm")
    for name in ("a", "b"):
        attribute = prim.CreateAttribute(name, Sdf.ValueTypeNames.Double)
        attribute.Set(0.0, 0.0)
        attribute.Set(1.0, 48.0)
    stage.Save()
    options = Options({}, source_name="other.usda")
    back = get_converter("usda").read(tmp_path / "other.usda", options)
    assert back["World"]["arm"]["a"]["input"].array() == [0.0, 2.0]
    notes = [d for d in options.diagnostics if "timeCodesPerSecond" in d.message]
    assert len(notes) == 1 and "24" in notes[0].message


def test_the_cli_round_trip_keeps_seconds(tmp_path):
    source = tmp_path / "fx.graphics"
    source.write_text("fx = { size = { input = { 0, 1.5 }, output = { 0, 2 } } }\n")
    assert main(["convert", str(source), "-o", str(tmp_path / "fx.usda"), "--fps", "30", "--no-document"]) == 0
    assert main(["convert", str(tmp_path / "fx.usda"), "-o", str(tmp_path / "back.graphics")]) == 0
    back = loads((tmp_path / "back.graphics").read_text())
    assert [p for p, _ in find_curve_tables(back)] == ["fx.size"]
    assert back["fx"]["size"]["input"].array() == [0.0, 1.5]


@pytest.mark.parametrize("shot_fps", [24.0, 25.0, 30.0])
def test_loops_evaluate_at_every_frame_of_a_shot_even_on_their_boundaries(tmp_path, shot_fps):
    # the propeller: 360 degrees in 0.1 s, cycle_relative; at 24 fps its period is 2.4 time
    # codes, and Ts fails evaluating a loop boundary of an inexact period (2.4000000000000004)
    from targetcurves.curves.reader import find_curves

    loops = 'pre_behaviour = "cycle_relative", post_behaviour = "cycle_relative"'
    rotation = f"{{ input = {{ 0, 0.1 }}, output = {{ 0, 360 }}, {loops} }}"
    source = loads(f'parts = {{ {{ name = "propeller", rotation = {rotation} }} }}\n')
    layer = tmp_path / "prop.usda"
    write(source, layer, fps=24.0)
    stage = shot(tmp_path, layer, shot_fps)
    attribute = stage.GetPrimAtPath("/Shot/Curves/parts_propeller").GetAttribute("targetcurves:rotation")
    curve = find_curves(source)["parts.1.rotation"]
    for frame in range(0, int(2 * shot_fps) + 1):
        assert attribute.Get(float(frame)) == pytest.approx(float(curve(frame / shot_fps)), abs=1e-9)


@settings(max_examples=300)
@given(x=st.floats(-1e6, 1e6), fps=st.sampled_from([24.0, 25.0, 30.0, 29.97, 12.5, 1000.0]))
def test_time_codes_are_the_product_within_an_ulp_and_come_back(x, fps):
    from targetcurves.facts.timecodes import seconds, time_code

    code = time_code(x, fps)
    assert code == pytest.approx(x * fps, rel=4e-16, abs=1e-300)
    assert seconds(code, fps) == pytest.approx(x, rel=1e-15, abs=1e-300)
