"""Hostile converter input (tests/hostile/convert/): every file gets a diagnostic naming the file
and the attribute or JSON path, never an internal error, a traceback, raw non-UTF-8 bytes or a
memory blow-up; byte-flipped and truncated USD files likewise (a hypothesis family)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from targetcurves.cli import main
from targetcurves.converter import ConversionError, Options, get_converter
from targetcurves.data.loader import load

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT / "tests" / "hostile" / "convert"

#: file -> (exit status, a text the messages must hold)
EXPECTED = {
    "deep.json": (1, "TC801 $[0][0]"),
    "deep-document.json": (1, "nested deeper than 256 levels"),
    "long-keys.curves.json": (1, "$.curves[0].keys: more than"),
    "prefix-keys.curves.json": (1, "$.curves[1].keys: a prefix of the keys of $.curves[0]"),
    "prefix-keys-2.curves.json": (1, "$.curves[1].keys: inside the curve $.curves[0]"),
    "dimension-huge.usda": (0, "TC805 /x.targetcurves:c: customData targetcurves.dimension"),
    "dimension-zero.usda": (0, "TC805 /x.targetcurves:c: customData targetcurves.dimension"),
    "component-out-of-range.usda": (1, "customData targetcurves.component: 7 is not below the dimension 2"),
    "wrong-types.usda": (0, "customData targetcurves.pre: expected a behaviour"),
    "bad-path.usda": (0, "customData targetcurves.path"),
    "timescale-zero.usda": (0, "customData targetcurves.timeScale: expected a scale above 0"),
    "timescale-negative.usda": (0, "customData targetcurves.timeScale: expected a scale above 0"),
    "fps-huge.usda": (0, "customData targetcurves.fps"),
    "version-wrong-type.usda": (0, "customData targetcurves.version"),
    "document-deep.usda": (0, "the stored document can't be read ($: arrays or objects nested deeper than 256 levels)"),
    "document-not-json.usda": (0, "the stored document can't be read"),
    "not-usd.usda": (1, "TC001 not a USD file USD can open"),
    "non-utf8.usda": (1, "not valid UTF-8"),
    "empty.usdc": (1, "TC001"),
    "garbage.usdc": (1, "Sdf crate file corrupt"),
    "truncated.usdc": (1, "possibly truncated"),
    # a byte-flipped copy of the example that crashes usd-core 26.11's crate reader (SIGSEGV)
    "segfault.usdc": (1, "usd-core crashes (SIGSEGV) reading this crate file: it is damaged"),
    # composition (docs/usd.md#composition): only the layer's folder and the include roots
    "sublayer-outside.usda": (1, "TC807 the sublayer `../empty.graphics` of"),
    "reference-device.usda": (1, "TC807 the reference or payload `/dev/zero` of"),
    "sublayer-segfault.usda": (1, "the sublayer `./segfault.usdc` of"),
    # round trips: a correct curve or a finding naming the attribute, never a silent loss
    "string-samples.usda": (0, "TC802 /x.label: time samples of type string are not numbers"),
    "collapsed-knots.usda": (0, "TC802 /x.tiny: the knots at time codes 0.0 and 5e-324 are the same input"),
    "two-roots-one-name.usda": (0, "TC808 /Shot/B/Plane: another converted file's root prim has the name `Plane`"),
    "duplicated-prim.usda": (0, "TC808 /Plane/wing_copy.targetcurves:a: carries the curve path `wing.a`"),
    # JSON keeps the last of two keys silently: a finding instead (docs/json.md#errors)
    "duplicate-keys.json": (1, "TC801 $.wing.input: the key `input` is given twice in one object"),
    "duplicate-index.json": (1, "TC801 $.t: the keys `[1]` and `[01]` name the same entry"),
}


def assert_clean(text: str) -> None:
    assert "internal error" not in text and "Traceback" not in text, text
    text.encode("utf-8")  # no lone surrogates: nothing raw from USD
    assert all(c.isprintable() or c in "\n\t" for c in text), repr(text)


def test_the_corpus_is_all_listed():
    assert sorted(p.name for p in CORPUS.iterdir()) == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_each_hostile_file_gets_a_diagnostic(tmp_path, capsys, name):
    pytest.importorskip("pxr") if name.endswith((".usda", ".usdc")) else None
    status, expected = EXPECTED[name]
    source = CORPUS / name
    assert main(["convert", str(source), "-o", str(tmp_path / "out.json")]) == status
    captured = capsys.readouterr()
    text = captured.out + captured.err
    assert_clean(text)
    assert expected in text, text
    assert str(source) in text  # the file is named
    assert (tmp_path / "out.json").exists() == (status == 0)


# ---- damaged USD files ----------------------------------------------------------------------


_CONVERTED: dict[str, bytes] = {}


def converted() -> dict[str, bytes]:
    """The example written as USD three ways (made once; not a fixture, so that hypothesis
    doesn't print 80 kB of bytes for each failing example)."""
    if not _CONVERTED:
        import tempfile

        pytest.importorskip("pxr")
        table = load(ROOT / "examples" / "aircraft.graphics")
        with tempfile.TemporaryDirectory() as folder:
            for suffix, mode in ((".usdc", "splines"), (".usda", "splines"), (".usdc", "samples")):
                path = Path(folder) / f"a.{mode}{suffix}"
                get_converter(suffix[1:]).write(
                    table, path, Options({"animation": mode}, source_name="aircraft.graphics")
                )
                _CONVERTED[f"{mode}{suffix}"] = path.read_bytes()
    return _CONVERTED


def _read_damaged(data: bytes, suffix: str, capfd) -> None:
    options = Options({}, source_name="<damaged>")
    try:
        get_converter(suffix[1:]).read(data, options)
        diagnostics = options.diagnostics
    except ConversionError as error:
        diagnostics = error.diagnostics
    for diagnostic in diagnostics:
        assert diagnostic.path == "<damaged>"
        assert_clean(diagnostic.message)
        assert "targetcurves-" not in diagnostic.message  # the temporary copy is never named
    printed = capfd.readouterr()
    assert printed.err == "" and printed.out == ""  # nothing printed raw by USD


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_byte_flipped_usd_files_never_fail_internally(capfd, data):
    kind = data.draw(st.sampled_from(sorted(converted())))
    original = bytearray(converted()[kind])
    for _ in range(data.draw(st.integers(1, 4))):
        position = data.draw(st.integers(0, len(original) - 1))
        original[position] ^= 1 << data.draw(st.integers(0, 7))
    _read_damaged(bytes(original), kind[-5:], capfd)


@pytest.mark.parametrize("kind", ["splines.usdc", "samples.usdc", "splines.usda"])
def test_truncated_usd_files_never_fail_internally(capfd, kind):
    data = converted()[kind]
    for cut in range(0, len(data), max(1, len(data) // 40)):
        _read_damaged(data[:cut], kind[-5:], capfd)
