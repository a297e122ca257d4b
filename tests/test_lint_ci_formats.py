"""The CI output formats of `targetcurves lint`, each read by its consumer's schema or parser:
gitlab (GitLab Code Quality), junit (junitparser, a JUnit XML reader), rdjson (reviewdog's own
jsonschema), pylint; rule URLs in json and sarif (`docs-url`); non-UTF-8 file names."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import jsonschema
import pytest

from lint_support import REGRESSIVE, lint, write
from oracle import need_module

DATA = Path(__file__).parent / "data"
# reviewdog's DiagnosticResult schema, proto/rdf/jsonschema/DiagnosticResult.json of
# github.com/reviewdog/reviewdog (commit 34a54e5b85daba36f973c910b1a6df937ebf37bc), unchanged.
RDJSON = json.loads((DATA / "reviewdog-DiagnosticResult.json").read_text())
GITLAB = json.loads((DATA / "gitlab-codequality.schema.json").read_text())
SARIF = json.loads((DATA / "sarif-schema-2.1.0.json").read_text())

MIXED = 'input = { 1, 0 }\noutput = { 0, 1 }\npre_behavior = "constant"\ncolour = 1\n'


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(tmp_path, {"m.curve": MIXED, "sub/r.graphics": REGRESSIVE})
    return tmp_path


def _errors(schema: dict, document, draft=jsonschema.Draft7Validator) -> list[str]:
    return [f"{list(e.path)}: {e.message}" for e in draft(schema).iter_errors(document)]


def test_gitlab_is_code_quality(here, capsys):
    run = lint(capsys, "--output-format", "gitlab", ".")
    items = run.json()
    assert _errors(GITLAB, items) == []
    assert {i["check_name"].split()[0] for i in items} == {"TC106", "TC111", "TC113", "TC114"}
    by_code = {i["check_name"].split()[0]: i for i in items}
    assert by_code["TC114"]["location"] == {"path": "sub/r.graphics", "lines": {"begin": 6, "end": 6}}
    assert by_code["TC106"]["severity"] == "major" and by_code["TC111"]["severity"] == "minor"
    assert len({i["fingerprint"] for i in items}) == len(items)


def test_gitlab_fingerprints_survive_runs_and_line_moves(here, capsys):
    first = {i["check_name"]: i["fingerprint"] for i in lint(capsys, "--output-format", "gitlab", ".").json()}
    again = {i["check_name"]: i["fingerprint"] for i in lint(capsys, "--output-format", "gitlab", ".").json()}
    assert first == again
    write(here, {"sub/r.graphics": "-- a comment\n\n-- moved down\n" + REGRESSIVE})
    moved = lint(capsys, "--output-format", "gitlab", ".").json()
    assert {i["check_name"]: i["fingerprint"] for i in moved} == first
    assert [i["location"]["lines"]["begin"] for i in moved if i["check_name"].startswith("TC114")] == [9]


def test_gitlab_tells_equal_findings_apart(here, capsys):
    write(
        here,
        {
            "two.curve": "colour = 1\ninput = { 0, 1 }\noutput = { 0, 1 }\n",
            "other/two.curve": "colour = 1\ninput = { 0, 1 }\noutput = { 0, 1 }\n",
        },
    )
    items = lint(capsys, "--output-format", "gitlab", ".").json()
    assert len({i["fingerprint"] for i in items}) == len(items)


def test_junit_is_read_by_a_junit_reader(here, capsys):
    junitparser = need_module("junitparser", "the JUnit XML reader the junit format is checked with")
    run = lint(capsys, "--output-format", "junit", ".")
    (here / "report.xml").write_text(run.out, encoding="utf-8")
    report = junitparser.JUnitXml.fromfile(str(here / "report.xml"))
    suites = {suite.name: suite for suite in report}
    assert set(suites) == {"m.curve", os.path.join("sub", "r.graphics")}
    cases = [case for suite in suites.values() for case in suite]
    assert len(cases) == 4 and all(not case.is_passed for case in cases)
    failure = next(case for case in suites["m.curve"] if case.name.startswith("TC106")).result[0]
    assert failure.message.startswith("input 2 (0) is less than input 1 (1)")
    assert suites["m.curve"].tests == 3 and suites["m.curve"].failures == 3


def test_junit_of_a_clean_run_passes(tmp_path, monkeypatch, capsys):
    junitparser = need_module("junitparser")
    monkeypatch.chdir(tmp_path)
    write(tmp_path, {"ok.curve": "input = { 0, 1 }\noutput = { 0, 1 }\n"})
    (tmp_path / "r.xml").write_text(lint(capsys, "--output-format", "junit", ".").out)
    cases = [case for suite in junitparser.JUnitXml.fromfile(str(tmp_path / "r.xml")) for case in suite]
    assert len(cases) == 1 and cases[0].is_passed


def test_rdjson_follows_reviewdogs_schema(here, capsys):
    run = lint(capsys, "--output-format", "rdjson", "--config", 'docs-url = "https://example.org/rules/"', ".")
    log = run.json()
    assert _errors(RDJSON, log, jsonschema.Draft4Validator) == []
    assert log["source"]["name"] == "targetcurves"
    tc114 = next(d for d in log["diagnostics"] if d["code"]["value"] == "TC114")
    assert tc114["code"]["url"] == "https://example.org/rules/TC114.md"
    assert tc114["severity"] == "WARNING"
    # the fix's edits, as suggestions that reviewdog applies: replacing them gives the fixed text
    text = (here / "sub" / "r.graphics").read_text().splitlines()
    for suggestion in tc114["suggestions"]:
        start, end = suggestion["range"]["start"], suggestion["range"]["end"]
        assert start["line"] == end["line"] and text[start["line"] - 1][start["column"] - 1 : end["column"] - 1]
    assert _errors(
        RDJSON,
        {"diagnostics": [{"message": "x", "location": {"path": "a", "range": {"start": {"line": "1"}}}}]},
        jsonschema.Draft4Validator,
    )  # the schema does check something


def test_rdjson_columns_count_utf8_bytes(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    write(tmp_path, {"u.curve": 'name = "é€"; colour = 1\ninput = { 0, 1 }\noutput = { 0, 1 }\n'})
    diagnostics = lint(capsys, "--output-format", "rdjson", ".").json()["diagnostics"]
    diagnostic = next(d for d in diagnostics if "`colour`" in d["message"])
    assert diagnostic["location"]["range"]["start"] == {"line": 1, "column": len('name = "é€"; '.encode()) + 1}


def test_pylint_is_path_line_code_message(here, capsys):
    lines = lint(capsys, "--output-format", "pylint", "m.curve").out.splitlines()
    assert lines[0] == "m.curve:1: [TC106] input 2 (0) is less than input 1 (1): inputs must be strictly increasing"
    assert all(re.fullmatch(r"[^:]+:\d+: \[TC\d{3}\] .+", line) for line in lines) and len(lines) == 3


def test_json_and_sarif_carry_rule_urls(here, capsys):
    write(
        here, {"targetcurves.toml": 'docs-url = "https://git.example.org/team/targetcurves/-/blob/main/docs/rules/"\n'}
    )
    items = lint(capsys, "--output-format", "json", ".").json()
    assert {i["url"] for i in items if i["code"] == "TC106"} == {
        "https://git.example.org/team/targetcurves/-/blob/main/docs/rules/TC106.md"
    }
    log = lint(capsys, "--output-format", "sarif", ".").json()
    assert _errors(SARIF, log) == []
    rules = {r["id"]: r for r in log["runs"][0]["tool"]["driver"]["rules"]}
    assert rules["TC114"]["helpUri"].endswith("/docs/rules/TC114.md")
    write(here, {"targetcurves.toml": 'docs-url = "https://docs.example.org/{code}.html"\n'})
    assert lint(capsys, "--output-format", "json", "m.curve").json()[0]["url"] == "https://docs.example.org/TC106.html"


def test_sarif_edits_have_their_lines(here, capsys):
    log = lint(capsys, "--output-format", "sarif", "sub/r.graphics").json()
    replacement = log["runs"][0]["results"][0]["fixes"][0]["artifactChanges"][0]["replacements"][0]
    assert replacement["deletedRegion"]["startLine"] >= 5


@pytest.mark.skipif(os.name != "posix", reason="file names of any bytes are a POSIX thing")
@pytest.mark.parametrize("fmt", ["sarif", "json", "gitlab", "rdjson", "junit", "concise", "full", "github", "pylint"])
def test_a_file_name_that_is_not_utf8(tmp_path, monkeypatch, capsys, fmt):
    monkeypatch.chdir(tmp_path)
    with open(os.path.join(os.fsencode(tmp_path), b"bad\xff.curve"), "wb") as handle:
        handle.write(MIXED.encode())
    run = lint(capsys, "--output-format", fmt, ".")
    assert run.code == 1, run.err
    assert "internal error" not in run.err
    if fmt == "sarif":
        log = run.json()
        assert _errors(SARIF, log) == []
        assert (
            log["runs"][0]["results"][0]["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
            == "bad%FF.curve"
        )
    else:
        shown = run.out.replace("\\\\", "\\")  # JSON doubles the backslash
        assert "bad\\xff.curve" in shown  # escaped as every format shows it


def test_fixes_are_built_only_for_the_runs_that_show_them(here, capsys, monkeypatch):
    from targetcurves.rules.tangents.tc114_regressive_tangent import RegressiveTangent

    built = []
    real = RegressiveTangent._fix

    def counting(self, *args, edits=True):
        built.append(edits)
        return real(self, *args, edits=edits)

    monkeypatch.setattr(RegressiveTangent, "_fix", counting)
    for fmt in ("github", "pylint", "gitlab", "junit"):
        run = lint(capsys, "--output-format", fmt, "sub/r.graphics")
        assert run.code == 0 and "TC114" in run.out
    assert lint(capsys, "--output-format", "concise", "-q", "sub/r.graphics").out.count("TC114") == 1
    assert built == []  # none of these shows a fix or counts the fixable ones
    concise = lint(capsys, "--output-format", "concise", "sub/r.graphics").out
    assert "1 fixable with `--fix`" in concise and built == [False]  # the count needs no edits
    items = lint(capsys, "--output-format", "json", "sub/r.graphics").json()
    assert items[0]["fix"]["edits"] and built == [False, True]


def test_results_cached_without_fixes_never_serve_a_run_that_shows_fixes(here, capsys):
    cache = ["--cache-dir", str(here / "cache")]
    assert "TC114" in lint(capsys, *cache, "--output-format", "github", "sub/r.graphics").out
    assert "TC114" in lint(capsys, *cache, "--output-format", "github", "sub/r.graphics").out  # from the cache
    items = lint(capsys, *cache, "--output-format", "json", "sub/r.graphics").json()
    assert items[0]["fix"] is not None and items[0]["fix"]["edits"]
