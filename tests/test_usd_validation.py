"""OpenUSD's own validation (UsdValidation, every validator usd-core registers) reports nothing
on the files we write; names that would clash with a schema, and UTF-8 names."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from convert_strategies import documents
from oracle import need_module
from targetcurves.converter import Options, get_converter
from targetcurves.data.loader import load, loads
from targetcurves.data.model import Table

need_module("pxr", "usd-core")
from pxr import Sdf, Usd, UsdGeom  # noqa: E402

from targetcurves.converters.usd.names import identifier  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = sorted((ROOT / "tests" / "golden").glob("*.before"))
MODES = ["splines", "samples", "both"]


def validate(path: Path) -> list[str]:
    from pxr import UsdValidation

    registry = UsdValidation.ValidationRegistry()
    validators = registry.GetOrLoadAllValidators()
    assert len(validators) >= 20  # the whole set usd-core registers, not a few
    stage = Usd.Stage.Open(str(path))
    errors = UsdValidation.ValidationContext(validators).Validate(stage)
    return [f"{e.GetName()}: {e.GetMessage()}" for e in errors]


def write(table: Table, path: Path, **values) -> Options:
    options = Options(values, source_name=path.name.split(".")[0] + ".graphics")
    get_converter(path.suffix[1:]).write(table, path, options)
    return options


def read(path: Path, **values) -> Table:
    return get_converter(path.suffix[1:]).read(path, Options(values, source_name=str(path)))


def curve_paths(table: Table) -> list[str]:
    from targetcurves.curves.reader import find_curve_tables

    return [p for p, _ in find_curve_tables(table)]


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("suffix", [".usda", ".usdc"])
def test_the_example_is_valid_usd(tmp_path, mode, suffix):
    path = tmp_path / ("aircraft" + suffix)
    write(load(ROOT / "examples" / "aircraft.graphics"), path, animation=mode, untimed=["parts.*.deflection"])
    assert validate(path) == []


def test_every_test_file_that_converts_converts_to_valid_usd(tmp_path):
    from targetcurves.converter import ConversionError
    from targetcurves.data.loader import Loader

    converted = 0
    for source in GOLDEN + [ROOT / "examples" / "common" / "effects.graphics"]:
        loaded = Loader([source.parent]).load(source)
        for mode in MODES:
            path = tmp_path / f"{source.stem}.{mode}.usda"
            try:
                write(loaded.table, path, animation=mode)
            except ConversionError:
                break  # a formatter case with an invalid curve: nothing is written
            assert validate(path) == [], (source.name, mode)
        else:
            converted += 1
    assert converted >= 5


@settings(max_examples=20, deadline=None)
@given(document=documents(with_data=False), mode=st.sampled_from(MODES))
def test_any_document_converts_to_valid_usd(tmp_path_factory, document, mode):
    path = tmp_path_factory.mktemp("valid") / "doc.usda"
    write(document, path, animation=mode)
    assert validate(path) == []


def test_stage_metadata(tmp_path):
    path = tmp_path / "fx.usda"
    write(
        loads("a = { input = { 0, 1 }, output = { 0, 1 } }\n"),
        path,
        meters_per_unit=0.01,
        up_axis="Z",
        kind="component",
    )
    stage = Usd.Stage.Open(str(path))
    assert UsdGeom.GetStageMetersPerUnit(stage) == 0.01 and UsdGeom.GetStageUpAxis(stage) == "Z"
    assert stage.GetDefaultPrim().GetName() == "fx"
    assert Usd.ModelAPI(stage.GetDefaultPrim()).GetKind() == "component"
    assert "fx.graphics" in stage.GetRootLayer().documentation
    assert validate(path) == []


def test_names_that_are_schema_attributes_dont_clash(tmp_path):
    # `visibility` and `purpose` are tokens in every Imageable schema; ours live in a namespace
    text = "visibility = { input = { 0, 1 }, output = { 0, 1 } }\npurpose = { input = { 0, 1 }, output = { 1, 0 } }\n"
    path = tmp_path / "clash.usda"
    write(loads(text), path)
    stage = Usd.Stage.Open(str(path))
    root = stage.GetDefaultPrim()
    assert root.GetAttribute("targetcurves:visibility").GetTypeName() == Sdf.ValueTypeNames.Double
    assert not root.GetAttribute("visibility").IsAuthored()  # the schema's token stays untouched
    assert validate(path) == []
    assert curve_paths(read(path, no_document=True)) == ["visibility", "purpose"]
    assert read(path) == loads(text)


def test_utf8_names_stay_and_named_elements_name_their_prim(tmp_path):
    text = (
        '"größe" = { input = { 0, 1 }, output = { 0, 1 } }\n'
        '"名前" = { input = { 0, 1 }, output = { 0, 1 } }\n'
        '"muzzle flash" = { input = { 0 }, output = { 1 } }\n'
        'parts = { { name = "propeller", spin = { input = { 0, 1 }, output = { 0, 360 } } },'
        ' { name = "rotor", spin = { input = { 0, 1 }, output = { 0, 90 } } } }\n'
    )
    path = tmp_path / "names.usda"
    document = loads(text)
    write(document, path)
    stage = Usd.Stage.Open(str(path))
    root = stage.GetDefaultPrim()
    assert root.GetAttribute("targetcurves:größe").GetCustomDataByKey("targetcurves")["path"] == '"größe"'
    assert root.GetAttribute("targetcurves:名前").IsValid()
    assert root.GetAttribute("targetcurves:muzzle_flash").GetCustomDataByKey("targetcurves")["path"] == '"muzzle flash"'
    spin = stage.GetPrimAtPath("/names/parts_propeller").GetAttribute("targetcurves:spin")
    assert spin.GetCustomDataByKey("targetcurves")["path"] == "parts.1.spin"
    assert stage.GetPrimAtPath("/names/parts_rotor").IsValid()
    assert validate(path) == []
    assert curve_paths(read(path, no_document=True)) == curve_paths(document)
    assert read(path) == document


@settings(max_examples=300)
@given(key=st.text(min_size=1, max_size=8))
def test_our_identifiers_are_usd_identifiers_and_kept_where_usd_allows(key):
    name = identifier(key)
    assert Sdf.Path.IsValidIdentifier(name), (key, name)
    if Sdf.Path.IsValidIdentifier(key):
        assert name == key
