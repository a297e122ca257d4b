"""Declared curves drive real USD attributes (docs/usd.md#declared-attributes): a `usd`
declaration in the project configuration makes the curve's spline (or samples) the value of
`xformOp:rotateZ`, `inputs:intensity`, ... on the prim of its table. USD itself is the oracle:
UsdGeom.XformCache and UsdLux read the curve's values in a shot at another frame rate, every
registered validator is silent, and the way back gives the same document."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from oracle import need_module
from targetcurves.cli import main
from targetcurves.converter import Options, get_converter
from targetcurves.curves.reader import find_curve_tables, read_curve
from targetcurves.data.loader import load

need_module("pxr", "usd-core is the oracle")
from pxr import Gf, Usd, UsdGeom, UsdLux  # noqa: E402
from test_usd_validation import validate  # noqa: E402

MODES = ["splines", "samples", "both"]

DOCUMENT = """
parts =
{
	{
		name = "propeller"
		rotation = { input = { 0, 0.1 } output = { 0, 360 } interpolation = "linear" pre_behaviour = "cycle_relative" post_behaviour = "cycle_relative" }
	}
	{
		name = "elevator"
		deflection = { input = { -1, 0, 1 } output = { -25, 0, 20 } interpolation = "linear" }
	}
}
lights =
{
	beacon =
	{
		intensity = { input = { 0, 0.45, 0.5, 1 } output = { 0, 1, 0, 0 } interpolation = { "step", "linear", "step", "step" } pre_behaviour = "cycle" post_behaviour = "cycle" }
		colour = { input = { 0, 1 } output = { { 1, 0.2, 0.1 }, { 0.5, 0.5, 1 } } interpolation = "linear" }
	}
	sweep =
	{
		offset = { input = { 0, 2 } output = { { 0, 0.2, 1 }, { 0.5, 0.6, 0.7 } } interpolation = "linear" pre_behaviour = "oscillate" post_behaviour = "oscillate" }
	}
}
"""

DECLARATIONS = """
[tool.targetcurves.curves."parts.*.rotation"]
usd = { attribute = "xformOp:rotateZ" }

[tool.targetcurves.curves."parts.*.deflection"]
input = "untimed"

[tool.targetcurves.curves."lights.*.intensity"]
dimension = 1
output-range = [0, 10]
usd = { attribute = "inputs:intensity", prim-type = "SphereLight", scale = 10 }

[tool.targetcurves.curves."lights.*.colour"]
usd = { attribute = "inputs:color", prim-type = "SphereLight" }

[tool.targetcurves.curves."lights.sweep.offset"]
usd = { attribute = "xformOp:translate" }
"""

#: the spans the shot looks at (seconds), and the samples' range that covers them
SECONDS = 2.0


def project(tmp_path: Path, document: str = DOCUMENT, declarations: str = DECLARATIONS) -> Path:
    (tmp_path / "pyproject.toml").write_text(declarations)
    source = tmp_path / "aircraft.graphics"
    source.write_text(document)
    return source


def convert(source: Path, target: Path, *extra: str) -> None:
    assert main(["convert", str(source), "-o", str(target), "--force", *extra]) == 0


def curve(source: Path, path: str):
    return read_curve(dict(find_curve_tables(load(source)))[path], path)


_OPEN: list[Usd.Stage] = []


def opened(layer: Path) -> Usd.Stage:
    """The stage of a layer, kept open for the test (a prim of a stage gone is expired)."""
    stage = Usd.Stage.Open(str(layer))
    _OPEN.append(stage)
    return stage


def shot(layer: Path, fps: float) -> Usd.Stage:
    """A shot at `fps` that references the converted layer (USD rescales its time codes)."""
    stage = Usd.Stage.CreateInMemory()
    stage.SetTimeCodesPerSecond(fps)
    stage.DefinePrim("/Shot/Aircraft").GetReferences().AddReference(str(layer))
    return stage


@pytest.mark.parametrize("fps", [24.0, 30.0])
@pytest.mark.parametrize("mode", ["splines", "samples"])
def test_xform_cache_gives_the_curves_angle_and_offset_at_every_frame(tmp_path, fps, mode):
    source = project(tmp_path)
    layer = tmp_path / "aircraft.usda"
    convert(source, layer, "--animation", mode, "--bake-range", "0", str(SECONDS))
    stage = shot(layer, fps)
    propeller = stage.GetPrimAtPath("/Shot/Aircraft/parts_propeller")
    sweep = stage.GetPrimAtPath("/Shot/Aircraft/lights/sweep")
    assert propeller.IsA(UsdGeom.Xform) and sweep.IsA(UsdGeom.Xform)
    rotation = curve(source, "parts.1.rotation").to_curve()
    offset = curve(source, "lights.sweep.offset").to_curve()
    for frame in range(int(SECONDS * fps) + 1):
        if mode == "samples" and (frame * 24 / fps) % 1:
            continue  # between the layer's frames USD interpolates its samples linearly
        cache = UsdGeom.XformCache(frame)
        expected = Gf.Matrix4d().SetRotate(Gf.Rotation(Gf.Vec3d(0, 0, 1), float(rotation(frame / fps))))
        got = cache.GetLocalTransformation(propeller)[0]
        assert np.allclose(np.array(got), np.array(expected), atol=1e-9), (frame, got, expected)
        moved = cache.GetLocalTransformation(sweep)[0].ExtractTranslation()
        assert np.allclose(list(moved), np.ravel(offset(frame / fps)), atol=1e-12), frame


@pytest.mark.parametrize("fps", [24.0, 30.0])
@pytest.mark.parametrize("mode", MODES)
def test_the_sphere_light_gives_the_curves_intensity_and_colour(tmp_path, fps, mode):
    source = project(tmp_path)
    layer = tmp_path / "aircraft.usda"
    convert(source, layer, "--animation", mode, "--bake-range", "0", str(SECONDS))
    stage = shot(layer, fps)
    light = UsdLux.SphereLight(stage.GetPrimAtPath("/Shot/Aircraft/lights/beacon"))
    assert light
    intensity = curve(source, "lights.beacon.intensity").to_curve()
    colour = curve(source, "lights.beacon.colour").to_curve()
    for frame in range(int(SECONDS * fps) + 1):
        if mode == "samples" and (frame * 24 / fps) % 1:
            continue
        value = light.GetIntensityAttr().Get(frame)
        assert value == pytest.approx(10 * float(intensity(frame / fps)), rel=1e-6, abs=1e-6), frame
        if not (frame * 24 / fps) % 1:  # the colour is time samples at the layer's frames
            assert np.allclose(list(light.GetColorAttr().Get(frame)), np.ravel(colour(frame / fps)), atol=1e-6), frame


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("suffix", [".usda", ".usdc"])
def test_declared_layers_are_valid_usd_and_come_back_the_same(tmp_path, mode, suffix):
    source = project(tmp_path)
    layer = tmp_path / f"aircraft{suffix}"
    convert(source, layer, "--animation", mode)
    assert validate(layer) == []
    back = tmp_path / "back.graphics"
    assert main(["convert", str(layer), "-o", str(back), "--force"]) == 0
    assert back.read_text() == get_converter("targetware").dumps(load(source), Options({}))


@pytest.mark.parametrize("mode", ["splines", "samples"])
def test_a_curve_edited_in_usd_comes_back_in_the_curves_units(tmp_path, mode):
    source = project(tmp_path)
    layer = tmp_path / "aircraft.usda"
    convert(source, layer, "--animation", mode, "--no-document")
    table = get_converter("usda").read(layer, Options({}, source_name=str(layer)))
    intensity = read_curve(dict(find_curve_tables(table))["lights.beacon.intensity"], "lights.beacon.intensity")
    assert max(intensity.output) == pytest.approx(1.0, rel=1e-7)  # not 10: usd.scale is undone
    rotation = read_curve(dict(find_curve_tables(table))["parts.1.rotation"], "parts.1.rotation")
    assert rotation.output[-1] == 360


def test_untimed_in_the_declaration_replaces_the_option(tmp_path):
    source = project(tmp_path)
    layer = tmp_path / "aircraft.usda"
    convert(source, layer)
    stage = opened(layer)
    deflection = stage.GetPrimAtPath("/aircraft/parts_elevator").GetAttribute("targetcurves:deflection")
    assert deflection.GetCustomDataByKey("targetcurves")["timed"] is False
    assert stage.GetStartTimeCode() == 0  # the deflection's -1 does not stretch the shot
    # the option stays, as an override that adds
    convert(source, tmp_path / "again.usda", "--untimed", "lights.beacon.intensity")
    attribute = (
        opened(tmp_path / "again.usda").GetPrimAtPath("/aircraft/lights/beacon").GetAttribute("inputs:intensity")
    )
    assert attribute.GetCustomDataByKey("targetcurves")["timed"] is False


def test_the_customdata_is_the_same_as_on_a_curves_own_attribute(tmp_path):
    source = project(tmp_path)
    layer = tmp_path / "aircraft.usda"
    convert(source, layer)
    plain = tmp_path / "plain" / "aircraft.graphics"
    plain.parent.mkdir()
    plain.write_text(DOCUMENT)
    (plain.parent / "targetcurves.toml").write_text("")  # a project of its own, declaring nothing
    convert(plain, tmp_path / "plain.usda")
    declared = opened(layer).GetPrimAtPath("/aircraft/parts_propeller").GetAttribute("xformOp:rotateZ")
    own = opened(tmp_path / "plain.usda").GetPrimAtPath("/aircraft/parts_propeller")
    assert declared.HasSpline()
    assert declared.GetCustomDataByKey("targetcurves") == own.GetAttribute("targetcurves:rotation").GetCustomDataByKey(
        "targetcurves"
    )
    assert list(UsdGeom.Xformable(declared.GetPrim()).GetXformOpOrderAttr().Get()) == ["xformOp:rotateZ"]


LOOP = 'blink = { input = { 0, 0.5 } output = { 3, 4 } interpolation = "step" post_behaviour = "cycle" }\n'


def test_a_cycle_whose_last_output_differs_is_reported_and_samples_hold_it(tmp_path, capsys):
    source = project(tmp_path, LOOP, '[tool.targetcurves.curves."blink"]\nusd = { attribute = "xformOp:rotateZ" }\n')
    layer = tmp_path / "loop.usda"
    convert(source, layer)
    err = capsys.readouterr().err
    assert "TC803 curve `blink`: it cycles after its last point" in err and "(0.5 s, time code 12.0)" in err
    blink = load(source)["blink"]
    value = read_curve(blink, "blink").to_curve()
    attribute = opened(layer).GetPrimAtPath("/aircraft").GetAttribute("xformOp:rotateZ")
    assert float(value(0.5)) == 4 and attribute.Get(12) == 3  # what the message says
    for frame in (0, 6, 11, 13, 24, 30, 36):  # everywhere else they agree
        assert attribute.Get(frame) == float(value(frame / 24)), frame
    convert(source, tmp_path / "samples.usda", "--animation", "samples", "--bake-range", "0", "2")
    err = capsys.readouterr().err
    assert "it cycles after its last point" not in err  # samples hold Targetware's value at 0.5 s
    assert "TC803" not in err  # and the baked range covers what the shot shows
    samples = opened(tmp_path / "samples.usda").GetPrimAtPath("/aircraft").GetAttribute("xformOp:rotateZ")
    assert samples.Get(12) == 4


@pytest.mark.parametrize(
    ("declaration", "why"),
    [
        ('usd = { attribute = "inputs:color", prim-type = "SphereLight" }', "inputs:color holds 3 numbers (color3f)"),
        ('usd = { attribute = "xformOp:translate" }', "xformOp:translate is three numbers"),
        ('usd = { attribute = "visibility", prim-type = "Xform" }', "visibility is a token"),
        ('usd = { attribute = "xformOp:orient" }', "xformOp:orient is no xformOp a curve can drive"),
    ],
)
def test_a_declaration_the_curve_cannot_drive_is_reported_and_nothing_lost(tmp_path, capsys, declaration, why):
    source = project(tmp_path, LOOP, f'[tool.targetcurves.curves."blink"]\n{declaration}\n')
    layer = tmp_path / "loop.usda"
    convert(source, layer)
    err = capsys.readouterr().err
    assert "TC803 curve `blink`: the declaration at" in err and why in err, err
    attribute = opened(layer).GetPrimAtPath("/aircraft").GetAttribute("targetcurves:blink")
    assert attribute.HasSpline()


LAMP = "lamp = { a = { input = { 0, 1 } output = { 0, 1 } } b = { input = { 0, 1 } output = { 1, 2 } } }\n"


def test_two_prim_types_for_one_prim_are_reported(tmp_path, capsys):
    declarations = (
        '[tool.targetcurves.curves."lamp.a"]\nusd = { attribute = "inputs:intensity", prim-type = "SphereLight" }\n'
        '[tool.targetcurves.curves."lamp.b"]\nusd = { attribute = "inputs:exposure", prim-type = "DiskLight" }\n'
    )
    source = project(tmp_path, LAMP, declarations)
    convert(source, tmp_path / "lamp.usda")
    err = capsys.readouterr().err
    assert "curve `lamp.b` needs a DiskLight prim, and curve `lamp.a` on the same prim a SphereLight" in err
    assert opened(tmp_path / "lamp.usda").GetPrimAtPath("/aircraft/lamp").GetTypeName() == "SphereLight"


def test_two_curves_for_one_attribute_are_reported_and_both_kept(tmp_path, capsys):
    declarations = (
        '[tool.targetcurves.curves."lamp.*"]\nusd = { attribute = "inputs:intensity", prim-type = "SphereLight" }\n'
    )
    source = project(tmp_path, LAMP, declarations)
    convert(source, tmp_path / "lamp.usda")
    err = capsys.readouterr().err
    assert "curve `lamp.b`: the declaration at" in err and "curve `lamp.a` drives it on the same prim" in err
    table = get_converter("usda").read(tmp_path / "lamp.usda", Options({"no_document": True}, source_name="lamp.usda"))
    assert {path for path, _ in find_curve_tables(table)} == {"lamp.a", "lamp.b"}


def test_shot_angles_match_the_curve_beyond_its_knots(tmp_path):
    """The propeller's angle grows turn after turn (cycle_relative), in the 30 fps shot too."""
    source = project(tmp_path)
    layer = tmp_path / "aircraft.usda"
    convert(source, layer)
    stage = shot(layer, 30)
    prim = stage.GetPrimAtPath("/Shot/Aircraft/parts_propeller")
    angle = prim.GetAttribute("xformOp:rotateZ")
    assert angle.Get(30) == pytest.approx(3600, rel=1e-12)  # one second: ten turns
    assert math.isclose(angle.Get(45), 5400, rel_tol=1e-12)


@pytest.mark.parametrize("mode", MODES)
def test_the_example_with_its_declarations_is_valid_and_comes_back(tmp_path, mode):
    """examples/targetcurves.toml declares the example's curves: the layer animates real
    attributes, validates clean, and converts back to the document."""
    from targetcurves.data.loader import Loader

    example = Path(__file__).resolve().parent.parent / "examples" / "aircraft.graphics"
    layer = tmp_path / "aircraft.usda"
    convert(example, layer, "--animation", mode)
    assert validate(layer) == []
    stage = opened(layer)
    assert stage.GetPrimAtPath("/aircraft/parts_propeller").IsA(UsdGeom.Xform)
    assert UsdLux.SphereLight(stage.GetPrimAtPath("/aircraft/lights/beacon"))
    back = tmp_path / "back.graphics"
    assert main(["convert", str(layer), "-o", str(back), "--force"]) == 0
    assert load(back) == Loader([example.parent]).load(example).table


# ---- a property: whatever is declared, the way back gives the same document -------------------

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from convert_strategies import documents  # noqa: E402
from targetcurves.converter import ConversionError  # noqa: E402
from targetcurves.settings.curves import read_declarations  # noqa: E402

TARGETS = [
    {"attribute": "xformOp:rotateZ"},
    {"attribute": "inputs:intensity", "prim-type": "SphereLight"},
    {"attribute": "xformOp:translate"},
    {"attribute": "inputs:color", "prim-type": "DiskLight"},
]


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    document=documents(),
    target=st.sampled_from(TARGETS),
    scale=st.sampled_from([1.0, 10.0, 0.01, -2.5, 1e-3]),
    mode=st.sampled_from(MODES),
)
def test_any_declared_document_comes_back_the_same(tmp_path_factory, document, target, scale, mode):
    from targetcurves.converters.targetware import write_text
    from targetcurves.data.loader import loads

    original = loads(write_text(document))
    declarations = read_declarations({"**": {"usd": {**target, "scale": scale}}}, "", "the test")
    path = tmp_path_factory.mktemp("declared") / "doc.usda"
    options = Options({"animation": mode, "curve_declarations": declarations}, source_name="doc.graphics")
    try:
        get_converter("usda").write(original, path, options)
    except ConversionError as error:  # only what USD can't hold, said as such
        assert all(d.code == "TC803" and "USD cannot hold" in d.message for d in error.diagnostics), error
        return
    back = get_converter("usda").read(path, Options({}, source_name=str(path)))
    assert back == original, (back.to_python(), original.to_python())


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize(
    ("declaration", "document"),
    [
        (
            '{ attribute = "inputs:intensity", prim-type = "SphereLight" }',
            "lamp = { a = { input = { 0, 1 } output = { 0, 1e39 } } }\n",
        ),
        (
            '{ attribute = "inputs:color", prim-type = "SphereLight", scale = 1e30 }',
            "lamp = { a = { input = { 0, 1 } output = { { 0, 0, 0 }, { 1e9, 1, 1 } } } }\n",
        ),
    ],
)
def test_a_float_attribute_that_cannot_hold_the_curve_is_a_finding(tmp_path, capsys, mode, declaration, document):
    source = project(tmp_path, document, f'[tool.targetcurves.curves."lamp.a"]\nusd = {declaration}\n')
    assert main(["convert", str(source), "-o", str(tmp_path / "lamp.usda"), "--animation", mode]) == 1
    err = capsys.readouterr().err
    assert "TC803 curve `lamp.a`" in err and "beyond the largest float" in err and "internal error" not in err, err
    assert not (tmp_path / "lamp.usda").exists()
