"""The converter registry and `targetcurves convert`."""

from __future__ import annotations

import io
import json
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

import targetcurves.converter as registry
from targetcurves.cli import main
from targetcurves.cli.convert import Progress
from targetcurves.converter import Converter, Options, converter_for_path, get_converter
from targetcurves.data.loader import load

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "aircraft.graphics"
CURVE = "c = { input = { 0, 1 }, output = { 0, 2 } }\n"


# ---- the registry ---------------------------------------------------------------------------


def test_builtins_are_found_without_installation_metadata():
    assert {"targetware", "json", "curves-json", "usda", "usdc"} <= set(registry.converter_names())
    for name in ("targetware", "json", "curves-json", "usda", "usdc"):
        converter = get_converter(name)
        assert converter.name == name and converter.can_read() and converter.can_write()


def test_unknown_format():
    with pytest.raises(KeyError, match="unknown format `nope`"):
        get_converter("nope")


@pytest.mark.parametrize(
    ("name", "head", "expected"),
    [
        ("a.graphics", b"", "targetware"),
        ("a.particles.json", b'{"x": 1}', "json"),
        ("a.json", b'{\n  "format": "targetcurves-curves",', "curves-json"),
        ("a.curves.json", b"", "curves-json"),
        ("a.usda", b"#usda 1.0", "usda"),
        ("a.USDC", b"PXR-USDC", "usdc"),
        ("a.unknown", b"", None),
    ],
)
def test_formats_from_file_names(name, head, expected):
    found = converter_for_path(Path(name), reading=True, head=head)
    assert (found.name if found else None) == expected


class ToyConverter(Converter):
    """A third-party format: one line per curve path."""

    name = "toy"
    extensions = (".toy",)
    default_extension = ".toy"

    def dumps(self, table, options):
        from targetcurves.curves.reader import find_curve_tables

        return "".join(path + "\n" for path, _ in find_curve_tables(table))

    def write(self, table, target, options):
        Path(target).write_text(self.dumps(table, options))


def test_a_plugin_comes_in_through_its_entry_point(monkeypatch, tmp_path):
    from importlib.metadata import EntryPoint

    monkeypatch.setitem(sys.modules, "toy_plugin", sys.modules[__name__])
    entry = EntryPoint("toy", "toy_plugin:ToyConverter", registry.ENTRY_POINT_GROUP)
    hijack = EntryPoint("json", "toy_plugin:ToyConverter", registry.ENTRY_POINT_GROUP)
    monkeypatch.setattr(
        "importlib.metadata.entry_points", lambda group: [entry, hijack] if group == registry.ENTRY_POINT_GROUP else []
    )
    monkeypatch.setattr(registry, "_entries", None)
    monkeypatch.setattr(registry, "_loaded", {})
    assert get_converter("toy").can_write() and not get_converter("toy").can_read()
    assert get_converter("json").name == "json"  # a plugin can't take over a built-in
    source = tmp_path / "fx.graphics"
    source.write_text(CURVE)
    assert main(["convert", str(source), "-o", str(tmp_path / "fx.toy")]) == 0
    assert (tmp_path / "fx.toy").read_text() == "c\n"


# ---- the command line -----------------------------------------------------------------------


def test_convert_to_json_on_stdout(capsys):
    assert main(["convert", str(EXAMPLE), "--to", "json"]) == 0
    value = json.loads(capsys.readouterr().out)
    assert value["parts"][0]["name"] == "propeller"


def test_output_format_from_the_output_name(tmp_path):
    out = tmp_path / "a.usda"
    assert main(["convert", str(EXAMPLE), "-o", str(out)]) == 0
    assert out.read_text().startswith("#usda 1.0")
    back = tmp_path / "back.graphics"
    assert main(["convert", str(out), "-o", str(back)]) == 0
    assert load(back) == load(EXAMPLE)


def test_nothing_is_overwritten_without_force(tmp_path, capsys):
    out = tmp_path / "a.json"
    out.write_text("keep me")
    assert main(["convert", str(EXAMPLE), "-o", str(out)]) == 2
    assert "pass --force" in capsys.readouterr().err
    assert out.read_text() == "keep me"
    assert main(["convert", str(EXAMPLE), "-o", str(out), "--force"]) == 0
    assert json.loads(out.read_text())["model"] == "trainer.mesh"


def test_a_broken_link_is_something_there(tmp_path, capsys):
    """A dangling symbolic link as the output needs --force too; with it, the file the link
    names is written and the link stays (docs/lint.md, "How files are written")."""
    link = tmp_path / "a.json"
    link.symlink_to(tmp_path / "elsewhere" / "target.json")
    (tmp_path / "elsewhere").mkdir()
    assert main(["convert", str(EXAMPLE), "-o", str(link)]) == 2
    assert "pass --force" in capsys.readouterr().err
    assert not (tmp_path / "elsewhere" / "target.json").exists()
    assert main(["convert", str(EXAMPLE), "-o", str(link), "--force"]) == 0
    assert link.is_symlink()
    assert json.loads((tmp_path / "elsewhere" / "target.json").read_text())["model"] == "trainer.mesh"


def test_binary_output_needs_a_file(capsys):
    assert main(["convert", str(EXAMPLE), "--to", "usdc"]) == 2
    assert "binary" in capsys.readouterr().err


def test_batch_converts_a_folder_into_a_folder(tmp_path):
    source = tmp_path / "in"
    (source / "sub").mkdir(parents=True)
    (source / "a.graphics").write_text(CURVE)
    (source / "sub" / "b.particles").write_text(CURVE.replace("c =", "d ="))
    (source / "notes.txt").write_text("not a Targetware file by its name")
    (source / ".hidden.graphics").write_text("broken {")
    out = tmp_path / "out"
    assert main(["convert", str(source), "--to", "usdc", "-o", str(out)]) == 0
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()) == [
        "a.graphics.usdc",
        "sub/b.particles.usdc",
    ]
    back = tmp_path / "back"
    assert main(["convert", str(out), "--to", "targetware", "-o", str(back)]) == 0
    assert load(back / "sub" / "b.particles") == load(source / "sub" / "b.particles")
    # the same outputs again: refused as a whole, nothing written
    assert main(["convert", str(source), "--to", "usdc", "-o", str(out)]) == 2


def test_batch_goes_on_after_a_bad_file(tmp_path, capsys):
    (tmp_path / "good.graphics").write_text(CURVE)
    (tmp_path / "bad.graphics").write_text("c = { input = { 0, 1 }, output = { 0 } }\n")
    out = tmp_path / "out"
    code = main(
        ["convert", str(tmp_path / "good.graphics"), str(tmp_path / "bad.graphics"), "--to", "usda", "-o", str(out)]
    )
    err = capsys.readouterr().err
    assert code == 1  # an error-level finding (TC101), as in every command
    assert "bad.graphics:1:" in err and "TC101" in err and "1 of 2 files" in err
    assert (out / "good.graphics.usda").exists() and not (out / "bad.graphics.usda").exists()


def test_several_inputs_need_an_output_folder(tmp_path, capsys):
    (tmp_path / "a.graphics").write_text(CURVE)
    assert main(["convert", str(tmp_path / "a.graphics"), str(tmp_path / "a.graphics"), "--to", "json"]) == 2
    assert "-o DIR" in capsys.readouterr().err


def test_invalid_json_input_names_the_json_path(tmp_path, capsys):
    source = tmp_path / "doc.json"
    source.write_text('{"parts": [{"name": "x", "speed": null}]}')
    assert main(["convert", str(source), "--to", "targetware"]) == 1  # TC801, an error finding
    err = capsys.readouterr().err
    assert "doc.json" in err and "$.parts[1].speed" in err and "Traceback" not in err


def test_standard_input_with_from(monkeypatch, capsys):
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(CURVE.encode())))
    assert main(["convert", "-", "--from", "targetware", "--to", "curves-json"]) == 0
    assert json.loads(capsys.readouterr().out)["curves"][0]["path"] == "c"


def test_options_reach_the_converter(tmp_path):
    from pxr import Usd

    source = tmp_path / "m.graphics"
    source.write_text("move = { input = { 0, 1 }, output = { { 0, 0 }, { 1, 2 } } }\n")
    out = tmp_path / "m.usda"
    argv = [
        "convert",
        str(source),
        "-o",
        str(out),
        "--time-scale",
        "24",
        "--animation",
        "samples",
        "--bake",
        "6",
        "--root-prim",
        "Rig",
    ]
    assert main(argv) == 0
    stage = Usd.Stage.Open(str(out))
    assert (stage.GetStartTimeCode(), stage.GetEndTimeCode()) == (0.0, 24.0)
    assert stage.GetTimeCodesPerSecond() == 24.0
    attribute = stage.GetPrimAtPath("/Rig").GetAttribute("targetcurves:move")
    assert attribute.GetTimeSamples() == [0.0, 4.0, 8.0, 12.0, 16.0, 20.0, 24.0]


@pytest.mark.parametrize(
    "bad",
    [
        ["--time-scale", "-1"],
        ["--time-scale", "1e308"],
        ["--fps", "0"],
        ["--fps", "nan"],
        ["--bake", "1e9"],
        ["--bake-range", "nan", "1"],
        ["--bake-range", "0", "inf"],
        ["--animation", "keys"],
        ["--up-axis", "X"],
    ],
)
def test_out_of_range_options_are_refused_with_a_message(tmp_path, capsys, bad):
    source = tmp_path / "m.graphics"
    source.write_text("move = { input = { 0, 1 }, output = { 0, 1 } }\n")
    with pytest.raises(SystemExit) as exited:  # argparse's own usage error
        main(["convert", str(source), "-o", str(tmp_path / "x.usda"), *bad])
    assert exited.value.code == 2
    assert "expected" in capsys.readouterr().err
    assert not (tmp_path / "x.usda").exists()


def test_too_many_samples_is_a_message_not_a_huge_file(tmp_path, capsys):
    source = tmp_path / "m.graphics"
    source.write_text("move = { input = { 0, 1000 }, output = { 0, 1 } }\n")
    assert (
        main(["convert", str(source), "-o", str(tmp_path / "x.usda"), "--animation", "samples", "--bake", "1e6"]) == 1
    )
    captured = capsys.readouterr()
    assert "TC804" in captured.out + captured.err
    assert not (tmp_path / "x.usda").exists()


def test_progress_bar_only_on_a_terminal():
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    shown = Terminal()
    progress = Progress(3, shown)
    progress.show(1, "a.graphics")
    progress.clear()
    assert "[########................] 1/3 a.graphics" in shown.getvalue()
    assert shown.getvalue().endswith("\r")
    quiet = io.StringIO()
    Progress(3, quiet).show(1, "a.graphics")
    assert quiet.getvalue() == ""


def test_convert_does_not_import_usd_for_json():
    code = "import sys; from targetcurves.cli import main; main(['convert', sys.argv[1], '--to', 'json']); print('pxr' in sys.modules)"
    result = subprocess.run([sys.executable, "-c", code, str(EXAMPLE)], capture_output=True, text=True, cwd=ROOT)
    assert result.stdout.strip().splitlines()[-1] == "False"


def test_options_fall_back_to_defaults_and_collect_reports():
    from targetcurves.core.diagnostics import Diagnostic

    options = Options({"time_scale": None, "bake": 2.0}, source_name="x")
    assert options.get("time_scale", 1.0) == 1.0 and options.get("bake") == 2.0
    options.report(Diagnostic("TC802", "a note"))
    assert [d.message for d in options.diagnostics] == ["a note"]


@given(keys=st.lists(st.one_of(st.text(max_size=5), st.integers(-50, 50)), max_size=5))
def test_keys_of_a_record_invert_its_dotted_path(keys):
    from targetcurves.converters.curvedata import keys_of
    from targetcurves.curves.reader import CurveRecord, format_path

    record = CurveRecord(path=format_path(keys), table=None, diagnostics=[])
    assert keys_of(record) == tuple(keys)


def test_output_with_a_trailing_slash_is_a_folder_made_with_its_parents(tmp_path):
    source = tmp_path / "fx.graphics"
    source.write_text(CURVE)
    out = tmp_path / "new" / "deeper"
    assert main(["convert", str(source), "--to", "json", "-o", str(out) + "/"]) == 0
    assert (out / "fx.graphics.json").is_file() and not (tmp_path / "new" / "deeper").is_file()
    assert main(["convert", str(source), "-o", str(tmp_path / "made" / "for" / "fx.json")]) == 0
    assert (tmp_path / "made" / "for" / "fx.json").is_file()


def test_curve_and_curves_files_are_targetware_and_found_in_folders(tmp_path):
    folder = tmp_path / "assets"
    folder.mkdir()
    (folder / "a.curve").write_text(CURVE)
    (folder / "b.curves").write_text(CURVE)
    (folder / "notes.txt").write_text("not a curve\n")
    assert main(["convert", str(folder), "--to", "json", "-o", str(tmp_path / "out")]) == 0
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["a.curve.json", "b.curves.json"]
    assert (
        main(
            [
                "convert",
                str(tmp_path / "out" / "a.curve.json"),
                "--to",
                "targetware",
                "-o",
                str(tmp_path / "back") + "/",
            ]
        )
        == 0
    )
    assert (tmp_path / "back" / "a.curve").read_text().startswith("c =")


@pytest.mark.parametrize("kind", ["fifo", "device"])
def test_fifos_and_devices_are_tc902_never_a_hang(tmp_path, capsys, kind):
    import os

    if kind == "fifo":
        source = tmp_path / "pipe.graphics"
        os.mkfifo(source)
        argv = ["convert", str(source), "--to", "json"]
    else:
        source = Path("/dev/zero")
        argv = ["convert", str(source), "--from", "json", "--to", "targetware"]
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert "TC902" in captured.out + captured.err and "not a regular file" in captured.out + captured.err
    folder = tmp_path / "assets"
    folder.mkdir()
    (folder / "a.graphics").write_text(CURVE)
    os.mkfifo(folder / "b.graphics")
    assert main(["convert", str(folder), "--to", "json", "-o", str(tmp_path / "out")]) == 2
    assert (tmp_path / "out" / "a.graphics.json").is_file()  # the rest is converted
