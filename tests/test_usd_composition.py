"""The composition policy of USD input (docs/usd.md#composition), and the round trips that lost
or misread curves (docs/usd.md#the-way-back): each gives a correct curve or a finding naming
the attribute, never a silent loss, a hang or a crash."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from oracle import need_module
from targetcurves.cli import main
from targetcurves.converter import ConversionError, Options, get_converter
from targetcurves.core.reading import MAX_FILE_BYTES
from targetcurves.curves.reader import find_curve_tables, read_curve
from targetcurves.data.loader import loads

pxr = need_module("pxr", "usd-core reads the layers")
from pxr import Gf, Sdf, Usd  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT / "tests" / "hostile" / "convert"
#: a conversion of a few small layers takes about a second; a hang guard allows far more
HANG_GUARD_SECONDS = 120

ANIMATED = """
def Scope "x"
{
    double a.timeSamples = {
        0: 0,
        24: 1,
    }
}
"""


def layer(path: Path, metadata: str = "", body: str = ANIMATED) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"#usda 1.0\n(\n    timeCodesPerSecond = 24\n{metadata}\n)\n{body}")
    return path


def with_sublayer(path: Path, asset: str) -> Path:
    return layer(path, f"    subLayers = [@{asset}@]")


def read(path: Path, **values) -> tuple[object, Options]:
    options = Options(values, source_name=str(path))
    return get_converter("usda").read(path, options), options


def refused(path: Path, **values) -> str:
    with pytest.raises(ConversionError) as caught:
        read(path, **values)
    return " ".join(f"{d.code} {d.message}" for d in caught.value.diagnostics)


def convert_cli(path: Path, *extra: str, cwd: Path) -> subprocess.CompletedProcess:
    """`targetcurves convert` in a process of its own: a hang fails by the guard, not forever."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-m", "targetcurves", "convert", str(path), "--to", "json", *extra],
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd,
        timeout=HANG_GUARD_SECONDS,
    )


# ---- the policy: the layer's own folder and the include roots --------------------------------


def test_layers_inside_the_folder_are_composed(tmp_path):
    layer(
        tmp_path / "shots" / "parts" / "b.usda",
        body='def Scope "y"\n{\n    double b.timeSamples = { 0: 2, 24: 3 }\n}\n',
    )
    top = with_sublayer(tmp_path / "shots" / "top.usda", "./parts/b.usda")
    table, options = read(top)
    assert {path for path, _ in find_curve_tables(table)} == {"x.a", "y.b"}
    assert not [d for d in options.diagnostics if d.code == "TC807"]


def test_a_sublayer_that_climbs_out_with_dotdot_is_refused(tmp_path):
    layer(tmp_path / "secret.usda")
    top = with_sublayer(tmp_path / "project" / "top.usda", "../secret.usda")
    text = refused(top)
    assert "TC807 the sublayer `../secret.usda`" in text and "resolves outside the allowed folders" in text


def test_a_link_inside_the_folder_to_a_layer_outside_is_refused(tmp_path):
    layer(tmp_path / "secret.usda")
    (tmp_path / "project").mkdir()
    (tmp_path / "project" / "inside.usda").symlink_to(tmp_path / "secret.usda")
    top = layer(
        tmp_path / "project" / "top.usda", body='def Scope "r" (\n    prepend references = @./inside.usda@\n)\n{\n}\n'
    )
    text = refused(top)
    assert "TC807 the reference or payload `./inside.usda`" in text and str(tmp_path / "secret.usda") in text


SECRET = 'def Scope "secret"\n{\n    double s.timeSamples = { 0: 7, 24: 8 }\n}\n'


@pytest.mark.parametrize(
    "asset", ["./linked/secret.usda", "./linked/../deep/secret.usda", "linked/../../outside/deep/secret.usda"]
)
def test_a_linked_folder_and_dotdot_cannot_leave_either(tmp_path, asset):
    layer(tmp_path / "outside" / "deep" / "secret.usda", body=SECRET)
    (tmp_path / "project").mkdir()
    (tmp_path / "project" / "linked").symlink_to(tmp_path / "outside" / "deep")
    top = with_sublayer(tmp_path / "project" / "top.usda", asset)
    try:
        table, options = read(top)
    except ConversionError as error:
        assert [d.code for d in error.diagnostics] == ["TC807"]
    else:  # USD joins `..` by the names, not through the link: no such file, and it says so
        assert {path for path, _ in find_curve_tables(table)} == {"x.a"}
        assert any("Could not open" in d.message or "could not" in d.message.lower() for d in options.diagnostics)


def test_a_payload_in_a_variant_is_checked_too(tmp_path):
    layer(tmp_path / "secret.usda")
    body = (
        'def Scope "r" (\n    variantSets = "v"\n)\n{\n    variantSet "v" = {\n'
        '        "a" (\n            prepend payload = @../secret.usda@\n        ) {\n        }\n    }\n}\n'
    )
    top = layer(tmp_path / "project" / "top.usda", body=body)
    assert "TC807 the reference or payload `../secret.usda`" in refused(top)


def test_an_include_root_allows_its_folder(tmp_path):
    layer(tmp_path / "library" / "lib.usda", body='def Scope "y"\n{\n    double b.timeSamples = { 0: 2, 24: 3 }\n}\n')
    top = with_sublayer(tmp_path / "project" / "top.usda", "../library/lib.usda")
    assert "TC807" in refused(top)
    table, _ = read(top, include_root=[str(tmp_path / "library")])
    assert {path for path, _ in find_curve_tables(table)} == {"x.a", "y.b"}


def test_the_command_line_include_root_reaches_the_usd_reader(tmp_path):
    layer(tmp_path / "library" / "lib.usda")
    top = with_sublayer(tmp_path / "project" / "top.usda", "../library/lib.usda")
    assert convert_cli(top, cwd=tmp_path).returncode == 1
    run = convert_cli(top, "--include-root", str(tmp_path / "library"), cwd=tmp_path)
    assert run.returncode == 0, run.stderr


def test_a_value_clip_outside_is_refused(tmp_path):
    layer(tmp_path / "clip.usda")
    body = (
        'def Scope "x" (\n    clips = {\n        dictionary default = {\n'
        "            asset[] assetPaths = [@../clip.usda@]\n"
        "            double2[] active = [(0, 0)]\n            double2[] times = [(0, 0)]\n"
        "        }\n    }\n)\n{\n    double a.timeSamples = { 0: 0, 24: 1 }\n}\n"
    )
    top = layer(tmp_path / "project" / "top.usda", body=body)
    assert "TC807 the value clip `../clip.usda` of /x" in refused(top)


# ---- nothing hangs, explodes or crashes -------------------------------------------------------


def test_a_fifo_as_a_sublayer_never_hangs(tmp_path):
    os.mkfifo(tmp_path / "pipe.usda")
    top = with_sublayer(tmp_path / "top.usda", "./pipe.usda")
    run = convert_cli(top, cwd=tmp_path)
    assert run.returncode == 2, run
    assert "TC902 cannot read the sublayer `./pipe.usda`" in run.stderr and "not a regular file" in run.stderr


def test_a_link_to_dev_zero_as_a_reference_never_hangs(tmp_path):
    (tmp_path / "zero.usda").symlink_to("/dev/zero")
    top = layer(tmp_path / "top.usda", body='def Scope "r" (\n    prepend references = @./zero.usda@\n)\n{\n}\n')
    run = convert_cli(top, cwd=tmp_path)
    assert run.returncode == 1, run
    assert "TC807 the reference or payload `./zero.usda`" in run.stderr and "/dev/zero" in run.stderr


def test_a_damaged_crate_as_a_sublayer_is_a_finding_not_a_crash(tmp_path):
    shutil.copy(CORPUS / "segfault.usdc", tmp_path / "damaged.usdc")
    top = with_sublayer(tmp_path / "top.usda", "./damaged.usdc")
    run = convert_cli(top, cwd=tmp_path)
    assert run.returncode == 1, run  # a TC001 finding (exit 1, as every command), not 139 (SIGSEGV)
    assert "the sublayer `./damaged.usdc`" in run.stderr and "usd-core crashes (SIGSEGV)" in run.stderr


@pytest.mark.parametrize("where", ["top", "sublayer"])
def test_usd_input_has_the_size_limit_of_every_input(tmp_path, where):
    big = tmp_path / "big.usda"
    with open(big, "wb") as handle:  # sparse: no disk used, and nothing must read it
        handle.write(b"#usda 1.0\n")
        handle.truncate(MAX_FILE_BYTES + 1)
    path = big if where == "top" else with_sublayer(tmp_path / "top.usda", "./big.usda")
    text = refused(path)
    assert "TC902" in text and "larger than 128 MiB" in text


def test_the_crate_guard_works_without_fork(monkeypatch):
    from targetcurves.converters.usd import crate

    monkeypatch.delattr(os, "fork")
    assert "usd-core crashes (SIGSEGV)" in (crate.crate_crashes(str(CORPUS / "segfault.usdc")) or "")
    assert crate.crate_crashes(str(CORPUS / "truncated.usdc")) is None  # damaged, but no crash: USD says why


# ---- round trips --------------------------------------------------------------------------------


def converted(tmp_path: Path, text: str, name: str, **values) -> Path:
    target = tmp_path / f"{name}.usda"
    tmp_path.mkdir(parents=True, exist_ok=True)
    get_converter("usda").write(loads(text), target, Options(values, source_name=f"{name}.graphics"))
    return target


def test_two_converted_files_with_one_root_name_stay_two_documents(tmp_path):
    a = converted(tmp_path / "a", "a = { input = { 0, 1 } output = { 0, 2 } }", "Plane")
    b = converted(tmp_path / "b", "a = { input = { 0, 1 } output = { 0, 3 } }", "Plane")
    shot = Usd.Stage.CreateNew(str(tmp_path / "shot.usda"))
    shot.SetTimeCodesPerSecond(24)
    for letter, source in (("A", a), ("B", b)):
        shot.DefinePrim(f"/Shot/{letter}/Plane").GetReferences().AddReference(f"./{source.relative_to(tmp_path)}")
    shot.Save()
    table, options = read(tmp_path / "shot.usda")
    curves = {path: read_curve(t, path) for path, t in find_curve_tables(table)}
    assert {path: record.output for path, record in curves.items()} == {
        "A_Plane.a": [0.0, 2.0],
        "B_Plane.a": [0.0, 3.0],
    }
    assert any(d.code == "TC808" and "/Shot/A/Plane" in d.message for d in options.diagnostics)


def test_a_duplicated_prim_keeps_both_curves(tmp_path):
    source = converted(tmp_path, "wing = { a = { input = { 0, 1 } output = { 0, 2 } } }", "plane", no_document=True)
    layer_ = Sdf.Layer.FindOrOpen(str(source))
    assert Sdf.CopySpec(layer_, "/plane/wing", layer_, "/plane/wing_copy")  # what "Duplicate" does in a DCC
    layer_.GetAttributeAtPath("/plane/wing_copy.targetcurves:a").GetSpline()  # (a copy of the spline)
    layer_.Save()
    table, options = read(source)
    paths = {path for path, _ in find_curve_tables(table)}
    assert paths == {"wing.a", 'wing_copy."targetcurves:a"'}
    assert any(d.code == "TC808" and "/plane/wing_copy.targetcurves:a" in d.message for d in options.diagnostics)


@pytest.mark.parametrize(
    ("type_name", "values"),
    [("Int", [0, 10, 3]), ("Bool", [False, True, False]), ("Int2", [Gf.Vec2i(0, 1), Gf.Vec2i(10, 11), Gf.Vec2i(3, 4)])],
)
def test_int_and_bool_samples_are_held_as_usd_holds_them(tmp_path, type_name, values):
    stage = Usd.Stage.CreateNew(str(tmp_path / "held.usda"))
    stage.SetTimeCodesPerSecond(24)
    attribute = stage.DefinePrim("/World").CreateAttribute("count", getattr(Sdf.ValueTypeNames, type_name))
    for frame, value in zip((0, 12, 24), values, strict=True):
        attribute.Set(value, frame)
    stage.Save()
    table, _ = read(tmp_path / "held.usda")
    record = read_curve(*reversed(find_curve_tables(table)[0]))
    assert set(record.segment_interpolation) == {"step"}
    curve = record.to_curve()
    for frame in (0, 3, 6, 11.5, 12, 18, 24, 30):  # USD, the oracle, at and between the samples
        expected = np.asarray(attribute.Get(frame), dtype=float).ravel()
        assert np.asarray(curve(frame / 24), dtype=float).ravel().tolist() == expected.tolist(), frame


def test_a_string_sample_is_not_a_point(tmp_path):
    table, options = read(CORPUS / "string-samples.usda")
    assert {path for path, _ in find_curve_tables(table)} == {"x.a"}  # no curve `x.label` through (1, 2)
    assert any(d.code == "TC802" and d.message.startswith("/x.label:") for d in options.diagnostics)


def test_knots_that_collapse_to_one_input_are_reported(tmp_path):
    table, options = read(CORPUS / "collapsed-knots.usda")
    assert {path for path, _ in find_curve_tables(table)} == {"x.a"}
    assert any(d.code == "TC802" and d.message.startswith("/x.tiny:") for d in options.diagnostics)


def test_an_untimed_pattern_that_matches_nothing_is_a_warning(tmp_path, capsys):
    source = tmp_path / "plane.graphics"
    source.write_text("parts = { { deflection = { input = { -1, 1 } output = { -20, 20 } } } }\n")
    assert main(["convert", str(source), "--to", "usda", "--untimed", "parts.*.deflektion"]) == 0
    err = capsys.readouterr().err
    assert "TC809" in err and "--untimed 'parts.*.deflektion' matches no curve" in err
    assert main(["convert", str(source), "--to", "usda", "--untimed", "parts.*.deflection"]) == 0
    assert "TC809" not in capsys.readouterr().err
