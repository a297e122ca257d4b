"""The converter registry: built-ins listed once (converters/manifest.json), chosen by suffix
without importing the others, loud when broken; plugins isolated."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from importlib.metadata import EntryPoint
from pathlib import Path

import pytest

from targetcurves import converter as registry
from targetcurves.cli import main

ROOT = Path(__file__).resolve().parent.parent
CURVE = "c = { input = { 0, 1 }, output = { 0, 2 } }\n"


def test_the_manifest_is_the_one_list_and_agrees_with_the_classes():
    entries = registry.builtin_manifest()
    assert [e.name for e in entries] == ["targetware", "json", "curves-json", "usda", "usdc"]
    for entry in entries:
        converter = registry.get_converter(entry.name)
        assert converter.extensions == entry.suffixes
        assert (converter.can_read(), converter.can_write()) == (entry.read, entry.write)
        # a built-in class declares no suffixes of its own: the manifest is the only list
        assert "extensions" not in type(converter).__dict__
    text = (ROOT / "pyproject.toml").read_text()
    assert "targetcurves.converters.usd:" not in text  # not listed a second time as entry points


@pytest.mark.parametrize(
    ("name", "imported", "not_imported"),
    [
        (
            "a.usda",
            "targetcurves.converters.usd",
            [
                "targetcurves.converters.curves_json",
                "targetcurves.converters.document_json",
                "targetcurves.converters.targetware",
            ],
        ),
        (
            "a.graphics",
            "targetcurves.converters.targetware",
            ["targetcurves.converters.usd", "targetcurves.converters.curves_json"],
        ),
        (
            "a.curves.json",
            "targetcurves.converters.curves_json",
            ["targetcurves.converters.usd", "targetcurves.converters.document_json"],
        ),
    ],
)
def test_choosing_by_suffix_imports_only_the_candidates(name, imported, not_imported):
    code = (
        "import sys; from pathlib import Path; from targetcurves.converter import converter_for_path;"
        f"c = converter_for_path(Path({name!r}), reading=True); print(c.name);"
        f"assert {imported!r} in sys.modules;"
        f"bad = [m for m in {not_imported!r} if m in sys.modules]; assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)})


def test_a_broken_builtin_fails_loudly_naming_its_module(tmp_path):
    # a temporary copy of the package with a converter module that fails to import
    copy = tmp_path / "repo"
    for part in ("targetcurves", "converters", "grammar"):
        shutil.copytree(ROOT / part, copy / part, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", copy / "pyproject.toml")
    usd = copy / "converters" / "curves_json.py"
    usd.write_text(usd.read_text() + '\nraise RuntimeError("a bad edit")\n')
    source = tmp_path / "fx.graphics"
    source.write_text(CURVE)
    env = {**os.environ, "PYTHONPATH": str(copy)}
    for argv in (["convert", str(source), "--to", "json"], ["convert", str(source), "-o", str(tmp_path / "x.json")]):
        run = subprocess.run(
            [sys.executable, "-m", "targetcurves", *argv], capture_output=True, text=True, env=env, cwd=tmp_path
        )
        assert run.returncode == 2, run
        assert "targetcurves.converters.curves_json" in run.stderr and "a bad edit" in run.stderr
        assert not (tmp_path / "x.json").exists()  # never a silent fall back to the document JSON


class _Fine(registry.Converter):
    name = "fine"
    extensions = (".fine",)
    default_extension = ".fine"

    def dumps(self, table, options):
        return "fine\n"

    def write(self, table, target, options):
        Path(target).write_text("fine\n")


def test_a_broken_plugin_is_reported_once_and_the_rest_works(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, "fine_plugin", sys.modules[__name__])
    plugins = [
        EntryPoint("broken", "no_such_module_xyz:Converter", registry.ENTRY_POINT_GROUP),
        EntryPoint("fine", "fine_plugin:_Fine", registry.ENTRY_POINT_GROUP),
    ]
    monkeypatch.setattr(
        "importlib.metadata.entry_points", lambda group: plugins if group == registry.ENTRY_POINT_GROUP else []
    )
    monkeypatch.setattr(registry, "_entries", None)
    monkeypatch.setattr(registry, "_loaded", {})
    monkeypatch.setattr(registry, "_broken_plugins", {})
    source = tmp_path / "fx.graphics"
    source.write_text(CURVE)
    assert main(["convert", str(source), "-o", str(tmp_path / "fx.fine")]) == 0
    assert (tmp_path / "fx.fine").read_text() == "fine\n"
    assert main(["convert", str(source), "-o", str(tmp_path / "fx.json")]) == 0
    err = capsys.readouterr().err
    assert err.count("converter plugin `broken`") == 1, err
    assert "no_such_module_xyz" in err
