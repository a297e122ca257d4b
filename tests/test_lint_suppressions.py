"""The suppressions file (`targetcurves-suppressions.json`, docs/lint.md#suppressions-file): a
baseline kept beside the configuration, never in the assets."""

from __future__ import annotations

import json
import os

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lint_support import lint, write
from targetcurves.cli import main

NAME = "targetcurves-suppressions.json"


def curve(name: str, bad: bool) -> str:
    inputs = "1, 0" if bad else "0, 1"
    return f"{name} =\n{{\n\tinput = {{ {inputs} }}\n\toutput = {{ 0, 1 }}\n}}\n"


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "pyproject.toml").write_text("[tool.targetcurves]\n", encoding="utf-8")
    return tmp_path


def codes(run) -> list[tuple[str, str, int]]:
    return [(i["code"], os.path.basename(i["filename"]), i["location"]["row"]) for i in run.json()]


def test_suppress_all_records_without_touching_the_assets(here, capsys):
    write(here, {"a.graphics": curve("left", True) + curve("right", True), "b.graphics": curve("c", False)})
    before = {p.name: p.read_bytes() for p in here.glob("*.graphics")}
    run = lint(capsys, "--suppress-all", ".")
    assert run.code == 0, run.err
    assert "recorded 2 findings in targetcurves-suppressions.json" in run.err
    assert {p.name: p.read_bytes() for p in here.glob("*.graphics")} == before
    recorded = json.loads((here / NAME).read_text())
    assert recorded == {"format": 1, "suppressions": {"a.graphics": {"TC106": {"left": 1, "right": 1}}}}
    # later runs read it without a flag
    again = lint(capsys, "--output-format", "json", ".")
    assert again.code == 0 and again.json() == []
    assert "2 findings suppressed" not in again.err  # -q-like formats: json prints no summary
    full = lint(capsys, ".")
    assert full.code == 0 and "All checks passed!" in full.out
    assert "2 findings suppressed by targetcurves-suppressions.json." in full.err


def test_one_more_of_a_recorded_code_or_a_new_file_is_reported(here, capsys):
    write(here, {"a.graphics": curve("left", True)})
    lint(capsys, "--suppress-all", ".")
    # the same curve with a second TC106: more than recorded, so all of them are shown
    (here / "a.graphics").write_text("left =\n{\n\tinput = { 2, 1, 0 }\n\toutput = { 0, 1, 2 }\n}\n")
    run = lint(capsys, "--output-format", "json", ".")
    assert run.code == 1
    assert [c for c, _, _ in codes(run)] == ["TC106", "TC106"]
    assert all("records 1 of these here, and there are 2" in json.dumps(item) for item in run.json())
    # a new file is reported
    (here / "a.graphics").write_text(curve("left", True))
    write(here, {"new.graphics": curve("x", True)})
    run = lint(capsys, "--output-format", "json", ".")
    assert codes(run) == [("TC106", "new.graphics", 3)]


def test_suppress_rule_records_one_code(here, capsys):
    misspelt = 'left =\n{\n\tinput = { 1, 0 }\n\toutput = { 0, 1 }\n\tpre_behavior = "constant"\n}\n'
    write(here, {"a.graphics": misspelt})
    run = lint(capsys, "--suppress-rule", "TC106", "--output-format", "json", ".")
    assert [c for c, _, _ in codes(run)] == ["TC111"]
    assert json.loads((here / NAME).read_text())["suppressions"] == {"a.graphics": {"TC106": {"left": 1}}}
    # recording another code keeps the first
    lint(capsys, "--suppress-rule", "TC111", ".")
    assert json.loads((here / NAME).read_text())["suppressions"] == {
        "a.graphics": {"TC106": {"left": 1}, "TC111": {"left": 1}}
    }


def test_prune_and_the_warning_that_names_it(here, capsys):
    write(here, {"a.graphics": curve("left", True) + curve("right", True)})
    lint(capsys, "--suppress-all", ".")
    (here / "a.graphics").write_text(curve("left", True) + curve("right", False))
    run = lint(capsys, ".")
    assert run.code == 0
    assert "1 suppression in targetcurves-suppressions.json no longer occurs" in run.err
    assert "targetcurves lint --prune-suppressions" in run.err
    lint(capsys, "--prune-suppressions", ".")
    assert json.loads((here / NAME).read_text())["suppressions"] == {"a.graphics": {"TC106": {"left": 1}}}
    assert "no longer occur" not in lint(capsys, ".").err
    # a file that is gone is pruned too
    (here / "a.graphics").unlink()
    write(here, {"b.graphics": curve("b", False)})
    lint(capsys, "--prune-suppressions", ".")
    assert json.loads((here / NAME).read_text())["suppressions"] == {}


def test_the_file_is_deterministic_and_relative(here, capsys):
    write(here, {"z/b.graphics": curve("q", True) + curve("a", True), "a.graphics": curve("m", True)})
    lint(capsys, "--suppress-all", ".")
    first = (here / NAME).read_bytes()
    lint(capsys, "--suppress-all", "z", "a.graphics")
    assert (here / NAME).read_bytes() == first
    text = first.decode()
    assert text.endswith("}\n") and str(here) not in text
    data = json.loads(text)["suppressions"]
    assert list(data) == sorted(data) and list(data["z/b.graphics"]["TC106"]) == ["a", "q"]


def test_a_partial_run_keeps_the_other_files_records(here, capsys):
    write(here, {"a.graphics": curve("x", True), "b.graphics": curve("y", True)})
    lint(capsys, "--suppress-all", ".")
    (here / "b.graphics").write_text(curve("y", False))
    lint(capsys, "--suppress-all", "a.graphics")  # b is not looked at: its record stays
    assert set(json.loads((here / NAME).read_text())["suppressions"]) == {"a.graphics", "b.graphics"}
    assert "no longer occur" not in lint(capsys, "a.graphics").err


def test_fix_leaves_suppressed_findings_alone(here, capsys):
    misspelt = 'left =\n{\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n\tpre_behavior = "constant"\n}\n'
    write(here, {"a.graphics": misspelt, "b.graphics": misspelt.replace("left", "other")})
    lint(capsys, "--suppress-all", "a.graphics")
    run = lint(capsys, "--fix", ".")
    assert run.code == 0, run.err
    assert (here / "a.graphics").read_text() == misspelt  # suppressed: not fixed
    assert "pre_behaviour" in (here / "b.graphics").read_text()  # not suppressed: fixed


def test_location_elsewhere_and_a_broken_file(here, capsys):
    write(here, {"a.graphics": curve("x", True)})
    run = lint(capsys, "--suppress-all", "--suppressions-location", "ci/base.json", ".")
    assert run.code == 2 and "ci/base.json: cannot write the suppressions file: no such file" in run.err.lower()
    (here / "ci").mkdir(exist_ok=True)
    run = lint(capsys, "--suppress-all", "--suppressions-location", "ci/base.json", ".")
    assert run.code == 0 and (here / "ci" / "base.json").exists() and not (here / NAME).exists()
    assert lint(capsys, "--suppressions-location", "ci/base.json", ".").code == 0
    assert lint(capsys, ".").code == 1  # the default place has no file
    (here / NAME).write_text('{"format": 1, "suppressions": {"a.graphics": {"TC106": {"x": 0}}}}')
    broken = lint(capsys, ".")
    assert broken.code == 2
    assert "targetcurves-suppressions.json" in broken.err and "whole number" in broken.err
    (here / NAME).write_text("[" * 100_000)
    assert lint(capsys, ".").code == 2


def test_flags_that_do_not_go_together(here, capsys):
    write(here, {"a.graphics": curve("x", True)})
    for args in (["--suppress-all", "--fix"], ["--suppress-all", "--prune-suppressions"], ["--suppress-all", "-"]):
        assert main(["lint", *args, "."] if "-" not in args else ["lint", *args]) == 2
    capsys.readouterr()


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.booleans(), min_size=1, max_size=5),
    st.lists(
        st.tuples(
            st.integers(0, 6), st.sampled_from(["\n", "-- a note\n", "good = { input = { 0 }, output = { 1 } }\n"])
        ),
        max_size=6,
    ),
)
def test_edits_above_and_below_keep_exactly_the_recorded_findings_suppressed(tmp_path_factory, bad, insertions):
    """Lines inserted anywhere between the entries (comments, blank lines, new good curves)
    keep every recorded finding suppressed, and report nothing else; one more bad curve is
    the one finding reported."""
    import os

    root = tmp_path_factory.mktemp("edits")
    old = os.getcwd()
    os.chdir(root)
    try:
        (root / "pyproject.toml").write_text("[tool.targetcurves]\n")
        entries = [curve(f"c{i}", is_bad) for i, is_bad in enumerate(bad)]
        (root / "a.graphics").write_text("".join(entries))
        assert main(["lint", "--no-cache", "-q", "--suppress-all", "."]) == 0
        edited = list(entries)
        for place, text in sorted(insertions, reverse=True):
            edited.insert(min(place, len(edited)), text.replace("good", f"good{place}"))
        (root / "a.graphics").write_text("".join(edited))
        assert main(["lint", "--no-cache", "-q", "."]) == 0
        edited.insert(0, curve("extra", True))
        (root / "a.graphics").write_text("".join(edited))
        assert main(["lint", "--no-cache", "-q", "."]) == 1
    finally:
        os.chdir(old)
