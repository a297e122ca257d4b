"""The add-on zip (`targetcurves blender-addon`) installed into a real headless Blender with a
user configuration of its own, enabled, and used on an example."""

from __future__ import annotations

import ast
import json
import subprocess
import zipfile
from pathlib import Path

import pytest
from test_blender import blender_environment

import targetcurves
from oracle import need_executable
from targetcurves.cli import main

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "aircraft.graphics"


@pytest.fixture(scope="module")
def addon_zip(tmp_path_factory) -> Path:
    target = tmp_path_factory.mktemp("addon") / "targetcurves_blender.zip"
    assert main(["blender-addon", "-o", str(target)]) == 0
    return target


def test_the_zip_is_one_addon_folder_with_bl_info_and_everything_vendored(addon_zip):
    with zipfile.ZipFile(addon_zip) as archive:
        names = archive.namelist()
        init = archive.read("targetcurves_blender/__init__.py").decode()
    assert {name.split("/")[0] for name in names} == {"targetcurves_blender"}
    # Blender reads bl_info from the file's syntax tree without running it
    (assignment,) = [n for n in ast.parse(init).body if isinstance(n, ast.Assign) and n.targets[0].id == "bl_info"]
    info = ast.literal_eval(assignment.value)
    assert info["name"] == "Targetware curves" and info["category"] == "Import-Export"
    vendor = "targetcurves_blender/vendor/"
    for needed in (
        "targetcurves/blender/operators.py",
        "targetcurves/grammar/targetware.lark",
        "targetcurves/converters/__init__.py",
        "lark/__init__.py",
    ):
        assert vendor + needed in names
    assert not any("__pycache__" in name or name.startswith(vendor + "numpy") for name in names)


def test_blender_installs_the_zip_and_imports_an_example(addon_zip, tmp_path):
    blender = need_executable("blender", "Debian's blender package: apt-get install -y blender python3-numpy")
    env = blender_environment(cache=tmp_path / "cache")
    env.pop("PYTHONPATH")  # only the installed add-on may provide targetcurves
    env["BLENDER_USER_CONFIG"] = str(tmp_path / "config")
    env["BLENDER_USER_SCRIPTS"] = str(tmp_path / "scripts")
    exported = tmp_path / "exported.graphics"
    result_path = tmp_path / "result.json"
    script = ROOT / "tests" / "blender_addon_session.py"
    run = subprocess.run(
        [
            blender,
            "-b",
            "--factory-startup",
            "--python",
            str(script),
            "--",
            str(addon_zip),
            str(EXAMPLE),
            str(exported),
            str(result_path),
        ],
        env=env,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result_path.is_file(), run.stdout[-3000:] + run.stderr[-3000:]
    result = json.loads(result_path.read_text())
    assert "error" not in result, result["error"]
    assert result["install"] == ["FINISHED"] and result["enable"] == ["FINISHED"]
    assert result["targetcurves_from"].startswith(str(tmp_path / "scripts")), result["targetcurves_from"]
    assert result["import"] == ["FINISHED"] and result["object"] == "aircraft.graphics"
    assert result["fcurves"] == 1 + 1 + 1 + 1 + 1 + 3 + 3
    assert result["export"] == ["FINISHED"]
    assert {"menu_import", "menu_export"} <= set(result["menus"])
    assert targetcurves.load(exported) == targetcurves.load(EXAMPLE)


def test_an_unwritable_target_is_exit_2(tmp_path, capsys):
    assert main(["blender-addon", "-o", str(tmp_path / "missing" / "addon.zip")]) == 2
    assert "cannot write" in capsys.readouterr().err
