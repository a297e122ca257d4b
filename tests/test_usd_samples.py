"""Time samples both ways: `--animation samples|both`, read by a USD from before splines
(usd-core 24.3, in its own venv), and time samples other tools wrote coming back as curves."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oracle import missing, need_module
from targetcurves.cli import main
from targetcurves.converter import ConversionError, Options, get_converter
from targetcurves.curves.reader import find_curve_tables, format_path, read_curve
from targetcurves.data.loader import load, loads
from targetcurves.data.model import Table

need_module("pxr", "usd-core")
from pxr import Sdf, Usd, UsdGeom  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "aircraft.graphics"
OLD_USD = Path(os.environ.get("TARGETCURVES_USD_OLD", "/tmp/targetcurves-usd-24.3"))


def write(table: Table, path: Path, **values) -> Options:
    options = Options(values, source_name="aircraft.graphics")
    get_converter(path.suffix[1:]).write(table, path, options)
    return options


def read(path: Path, **values) -> tuple[Table, Options]:
    options = Options(values, source_name=str(path))
    return get_converter(path.suffix[1:]).read(path, options), options


def sampled_values(stage) -> dict[str, dict[str, list]]:
    """Every time-sampled attribute: {path: {time: value}} as USD itself reads them."""
    out = {}
    for prim in stage.Traverse():
        for attribute in prim.GetAttributes():
            if attribute.GetNumTimeSamples():
                out[str(attribute.GetPath())] = {
                    str(t): np.asarray(attribute.Get(t), dtype=float).ravel().tolist()
                    for t in attribute.GetTimeSamples()
                }
    return out


# ---- samples mode ---------------------------------------------------------------------------


def test_samples_are_at_every_frame_and_every_knot_and_exact(tmp_path):
    document = load(EXAMPLE)
    path = tmp_path / "aircraft.usda"
    write(document, path, animation="samples", fps=24.0)
    text = path.read_text()
    assert ".spline" not in text
    stage = Usd.Stage.Open(str(path))
    root = stage.GetDefaultPrim()
    checked = 0
    for curve_path, table in find_curve_tables(document):
        record = read_curve(table, curve_path)
        curve = record.to_curve()
        found = [
            a
            for a in _attributes(root)
            if a.GetCustomDataByKey("targetcurves") and a.GetCustomDataByKey("targetcurves")["path"] == curve_path
        ]
        components = [a for a in found if a.GetCustomDataByKey("targetcurves")["component"] >= 0]
        assert len(components) == record.dimension
        for attribute in components:
            d = attribute.GetCustomDataByKey("targetcurves")["component"]
            times = attribute.GetTimeSamples()
            frames = set(
                range(int(np.ceil(record.input[0] * 24 - 1e-9)), int(np.floor(record.input[-1] * 24 + 1e-9)) + 1)
            )
            assert frames <= {round(t, 6) for t in times}  # every frame ...
            for x in record.input:  # ... and every knot
                assert any(abs(t - x * 24) < 1e-9 for t in times)
            for t in times:
                expected = np.asarray(curve(t / 24)).ravel()[d]
                assert attribute.Get(t) == pytest.approx(expected, rel=1e-12, abs=1e-12)
                checked += 1
        if not record.is_scalar and record.dimension > 1:
            assert any(a.GetCustomDataByKey("targetcurves")["component"] == -1 for a in found)  # the vector too
    assert checked > 100
    back, _ = read(path)
    assert back == document  # the stored document: the way back loses nothing


def _attributes(prim):
    for child in Usd.PrimRange(prim):
        yield from child.GetAttributes()


def test_bake_range_is_in_seconds(tmp_path):
    document = loads("spin = { input = { 0, 1 }, output = { 0, 10 } }\n")
    path = tmp_path / "s.usda"
    write(document, path, animation="samples", fps=10.0, bake=2.0, bake_range=[-1.0, 2.0])
    stage = Usd.Stage.Open(str(path))
    attribute = stage.GetDefaultPrim().GetAttribute("targetcurves:spin")
    assert attribute.GetTimeSamples() == [-10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0]
    assert (stage.GetStartTimeCode(), stage.GetEndTimeCode()) == (-10.0, 20.0)


def test_both_keeps_splines_selected_and_samples_in_a_variant(tmp_path):
    document = load(EXAMPLE)
    path = tmp_path / "both.usda"
    write(document, path, animation="both")
    stage = Usd.Stage.Open(str(path))
    root = stage.GetDefaultPrim()
    variants = root.GetVariantSets().GetVariantSet("animation")
    assert variants.GetVariantSelection() == "splines" and variants.GetVariantNames() == ["samples", "splines"]
    spin = stage.GetPrimAtPath("/aircraft/parts_propeller").GetAttribute("targetcurves:rotation")
    assert spin.HasSpline()
    times = [0.0, 1.0, 2.4]  # inside the sampled range (outside it USD holds the end values)
    with_splines = [spin.Get(t) for t in times]
    variants.SetVariantSelection("samples")
    spin = stage.GetPrimAtPath("/aircraft/parts_propeller").GetAttribute("targetcurves:rotation")
    assert not spin.HasSpline() and spin.GetNumTimeSamples() > 0
    assert [spin.Get(t) for t in times] == pytest.approx(with_splines, abs=1e-9)
    back, _ = read(path, no_document=True)
    assert [p for p, _ in find_curve_tables(back)] == [p for p, _ in find_curve_tables(document)]


def _old_python() -> Path:
    python = OLD_USD / "bin" / "python"
    if not python.exists():
        run = subprocess.run(
            ["bash", str(ROOT / ".ci" / "usd-old.sh")],
            capture_output=True,
            text=True,
            env={**os.environ, "TARGETCURVES_USD_OLD": str(OLD_USD)},
        )
        if run.returncode != 0 or not python.exists():
            reason = f"{run.stdout.strip()} {run.stderr.strip()[-300:]}"
            missing(f"usd-core 24.3 could not be installed in {OLD_USD} (.ci/usd-old.sh): {reason}")
    return python


OLD_READER = r"""
import json, sys
from pxr import Usd
assert Usd.GetVersion()[:2] == (0, 24), Usd.GetVersion()
stage = Usd.Stage.Open(sys.argv[1])
out = {"tcps": stage.GetTimeCodesPerSecond(), "values": {}}
for prim in stage.Traverse():
    for attribute in prim.GetAttributes():
        if attribute.GetNumTimeSamples():
            values = {}
            for t in attribute.GetTimeSamples():
                v = attribute.Get(t)
                values[str(t)] = [float(c) for c in v] if hasattr(v, "__len__") else [float(v)]
            out["values"][str(attribute.GetPath())] = values
print(json.dumps(out))
"""


@pytest.mark.parametrize("suffix", [".usda", ".usdc"])
def test_a_usd_before_splines_reads_the_same_values(tmp_path, suffix):
    python = _old_python()
    path = tmp_path / ("aircraft" + suffix)
    write(load(EXAMPLE), path, animation="samples", fps=30.0)
    run = subprocess.run(
        [str(python), "-c", OLD_READER, str(path)],
        capture_output=True,
        text=True,
        env={"PATH": os.environ.get("PATH", "")},
    )
    assert run.returncode == 0, run.stderr
    old = json.loads(run.stdout)
    assert old["tcps"] == 30.0
    new = sampled_values(Usd.Stage.Open(str(path)))
    assert len(old["values"]) == len(new) > 10
    assert old["values"] == new


# ---- import of time samples -----------------------------------------------------------------


def _sampled_stage(path: Path, fps: float | None, held: bool = False):
    stage = Usd.Stage.CreateNew(str(path))
    if fps is not None:
        stage.SetTimeCodesPerSecond(fps)
    if held:
        stage.SetInterpolationType(Usd.InterpolationTypeHeld)
    arm = UsdGeom.Xform.Define(stage, "/World/arm")
    translate, rotate, scale = arm.AddTranslateOp(), arm.AddRotateXYZOp(), arm.AddScaleOp()
    bend = arm.GetPrim().CreateAttribute("bend", Sdf.ValueTypeNames.Float)
    for frame, (t, r, s, b) in enumerate(
        [
            ((0, 0, 0), (0, 0, 0), (1, 1, 1), 0.0),
            ((1, 2, 3), (10, 20, 30), (2, 2, 2), 0.5),
            ((4, 2, 0), (90, 0, 45), (1, 3, 1), 0.25),
        ]
    ):
        code = frame * 6.0
        translate.Set(t, code)
        rotate.Set(r, code)
        scale.Set(s, code)
        bend.Set(b, code)
    stage.Save()
    return stage


@pytest.mark.parametrize("fps", [24.0, 30.0])
@pytest.mark.parametrize("held", [False, True])
def test_time_samples_of_other_tools_become_exact_curves(tmp_path, fps, held):
    path = tmp_path / "arm.usda"
    stage = _sampled_stage(path, fps, held)
    if held:  # the interpolation is the stage's setting (not in the file): read that stage
        from targetcurves.converters.usd import read_stage

        options = Options({}, source_name=str(path))
        back = read_stage(stage, options)
    else:
        back, options = read(path)
    curves = {p: read_curve(t, p) for p, t in find_curve_tables(back)}
    names = ("xformOp:translate", "xformOp:rotateXYZ", "xformOp:scale", "bend")
    assert set(curves) == {format_path(("World", "arm", name)) for name in names}  # `World.arm."xformOp:scale"`
    prim = stage.GetPrimAtPath("/World/arm")
    for name in names:
        record = curves[format_path(("World", "arm", name))]
        assert record.segment_interpolation == ("step" if held else "linear",) * 2
        assert record.input == [0.0, 6.0 / fps, 12.0 / fps]  # seconds
        attribute = prim.GetAttribute(name)
        curve = record.to_curve()
        for code in [0.0, 3.0, 6.0, 7.5, 12.0]:  # at the samples and between them
            expected = np.asarray(attribute.Get(code), dtype=float).ravel()
            assert np.allclose(np.asarray(curve(code / fps), dtype=float).ravel(), expected, rtol=1e-6, atol=1e-9), (
                name,
                code,
            )
    assert not [d for d in options.diagnostics if d.severity == "error"]


def test_the_fit_stays_within_the_tolerance_and_says_how_many_knots_remain(tmp_path):
    stage = Usd.Stage.CreateNew(str(tmp_path / "wave.usda"))
    stage.SetTimeCodesPerSecond(24)
    attribute = stage.DefinePrim("/World").CreateAttribute("wave", Sdf.ValueTypeNames.Double)
    codes = np.arange(0, 241)
    values = np.sin(codes / 24 * 2) + 0.2 * (codes > 120)
    for code, value in zip(codes, values, strict=True):
        attribute.Set(float(value), float(code))
    stage.Save()
    for tolerance in (0.1, 0.01, 0.001):
        back, options = read(tmp_path / "wave.usda", fit_tolerance=tolerance)
        record = read_curve(back["World"]["wave"], "World.wave")
        assert 2 < len(record.input) < len(codes)
        got = np.asarray(record.to_curve()(codes / 24), dtype=float)
        assert np.max(np.abs(got - values)) <= tolerance + 1e-12
        assert any(f"{len(record.input)} of {len(codes)} samples kept" in d.message for d in options.diagnostics)


def _fitted_curve(xs, rows, tolerance, step):
    from targetcurves.converters.curvedata import make_record
    from targetcurves.converters.usd.fit import fit_bezier, fit_held

    if step:
        kept, method, tin, tout = fit_held(rows, tolerance), "step", None, None
    else:
        fit = fit_bezier(xs, rows, tolerance)
        kept, method = fit.kept, "bezier"
        tin, tout = fit.tangents(xs, rows)
    knots = [xs[i] for i in kept]
    record = make_record(
        ("c",), knots, [rows[i] for i in kept], False, [method] * len(knots), tin, tout, "constant", "constant"
    )
    return kept, record.to_curve()


@settings(max_examples=60, deadline=None)
@given(
    values=st.lists(st.lists(st.floats(-1e6, 1e6), min_size=2, max_size=2), min_size=3, max_size=80),
    tolerance=st.floats(0, 10),
    step=st.booleans(),
)
def test_the_fit_stays_within_the_tolerance_of_every_sample(values, tolerance, step):
    xs = [i / 24 for i in range(len(values))]
    kept, curve = _fitted_curve(xs, values, tolerance, step)
    assert kept[0] == 0 and kept[-1] == len(values) - 1
    got = np.asarray(curve(np.asarray(xs)), dtype=float)
    scale = max(1.0, float(np.max(np.abs(values))))
    assert np.max(np.abs(got - np.asarray(values))) <= tolerance + 1e-9 * scale


def test_a_smooth_motion_needs_few_bezier_knots():
    xs = [i / 24 for i in range(241)]
    rows = [[np.sin(x * 2), np.cos(x * 3)] for x in xs]
    kept, curve = _fitted_curve(xs, rows, 1e-3, False)
    assert len(kept) <= 30  # linear segments would need nearly every sample (h <= 0.03 s here)
    assert np.max(np.abs(np.asarray(curve(np.asarray(xs))) - np.asarray(rows))) <= 1e-3


def test_animation_that_gives_no_curve_is_an_error_with_exit_1(tmp_path, capsys):
    stage = Usd.Stage.CreateNew(str(tmp_path / "words.usda"))
    prim = stage.DefinePrim("/World")
    words = prim.CreateAttribute("caption", Sdf.ValueTypeNames.String)
    words.Set("hello", 0.0)
    words.Set("world", 10.0)
    stage.Save()
    with pytest.raises(ConversionError) as caught:
        read(tmp_path / "words.usda")
    assert [d.code for d in caught.value.diagnostics][-1] == "TC806"
    assert main(["convert", str(tmp_path / "words.usda"), "-o", str(tmp_path / "out.json")]) == 1
    captured = capsys.readouterr()
    text = captured.out + captured.err
    assert "/World.caption" in text and "TC806" in text
    assert not (tmp_path / "out.json").exists()


def test_maya_usd_names_frame_stride_and_frame_range(tmp_path):
    source = tmp_path / "s.graphics"
    source.write_text("spin = { input = { 0, 1 }, output = { 0, 10 } }\n")
    out = tmp_path / "s.usda"
    argv = ["convert", str(source), "-o", str(out), "--fps", "10", "--animation", "timesamples"]
    assert main([*argv, "--frame-stride", "5", "--frame-range", "-10", "20"]) == 0
    stage = Usd.Stage.Open(str(out))
    attribute = stage.GetDefaultPrim().GetAttribute("targetcurves:spin")
    assert attribute.GetTimeSamples() == [-10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0]
    assert not attribute.HasSpline()
    assert main(["convert", str(source), "-o", str(tmp_path / "c.usda"), "--animation", "curves"]) == 0
    assert ".spline" in (tmp_path / "c.usda").read_text()
