"""The configuration's JSON Schema (issue 22): `targetcurves config-schema` prints a draft
2020-12 schema generated from the settings' own definitions; `jsonschema` (the oracle) finds
every documented example valid and unknown keys invalid; what the checkers accept the schema
accepts, and the copy for SchemaStore (targetcurves/schemas/config.schema.json) is current."""

from __future__ import annotations

import json
import re
import tomllib

import pytest
from conftest import ROOT
from hypothesis import given, settings
from hypothesis import strategies as st

from oracle import need_module
from targetcurves.cli import main
from targetcurves.lint.config import ConfigError, check_lint_options
from targetcurves.lint.schema import config_schema, config_schema_text
from targetcurves.settings import project
from targetcurves.settings.format import FormatConfigError, format_options

jsonschema = need_module("jsonschema", "the JSON Schema oracle")
COPY = ROOT / "targetcurves" / "schemas" / "config.schema.json"


@pytest.fixture(scope="module")
def validator():
    schema = config_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def test_the_command_prints_the_schema(capsys):
    assert main(["config-schema"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == config_schema()
    assert printed["$schema"] == "https://json-schema.org/draft/2020-12/schema"


def test_the_copy_for_schemastore_is_current():
    assert COPY.read_text(encoding="utf-8") == config_schema_text(), (
        "run `targetcurves config-schema > targetcurves/schemas/config.schema.json`"
    )


def test_every_setting_is_in_the_schema_with_what_it_means():
    properties = config_schema()["properties"]
    assert list(properties) == list(project.SETTINGS)
    assert set(project.DESCRIPTIONS) == set(project.SETTINGS)
    assert all(properties[name]["description"] for name in properties)


def test_docs_lint_documents_every_setting():
    text = (ROOT / "docs" / "lint.md").read_text(encoding="utf-8")
    documented = re.findall(r"^\| `([a-z-]+)` \| ", text.split("## Configuration", 1)[1].split("\n## ", 1)[0], re.M)
    assert sorted(documented) == sorted(project.SETTINGS)


def _documented_configurations():
    """Every TOML block of README.md and docs/*.md that is a targetcurves configuration (its
    `[tool.targetcurves]`, or a targetcurves.toml's keys), and examples/targetcurves.toml."""
    found = [("examples/targetcurves.toml", tomllib.loads((ROOT / "examples" / "targetcurves.toml").read_text()))]
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for index, block in enumerate(re.findall(r"```toml\n(.*?)```", path.read_text(encoding="utf-8"), re.S)):
            data = tomllib.loads(block)
            if "tool" in data:
                if "targetcurves" in data["tool"]:
                    found.append((f"{path.name} block {index + 1}", data["tool"]["targetcurves"]))
            elif set(data) <= set(project.SETTINGS):
                found.append((f"{path.name} block {index + 1}", data))
    return found


DOCUMENTED = _documented_configurations()


def test_the_documented_examples_are_many():
    names = {name.split(" ")[0] for name, _ in DOCUMENTED}
    assert {"README.md", "lint.md", "schema.md", "style.md", "examples/targetcurves.toml"} <= names


@pytest.mark.parametrize(("where", "data"), DOCUMENTED, ids=[name for name, _ in DOCUMENTED])
def test_every_documented_example_is_valid(validator, where, data):
    assert [e.message for e in validator.iter_errors(data)] == []
    check_lint_options(data, "", "the example")  # and the checker agrees
    format_options(data.get("format", {}), "")


@pytest.mark.parametrize(
    "data",
    [
        {"selct": ["TC1"]},
        {"format": {"line-lenght": 80}},
        {"curves": {"a.*": {"dimensoin": 1}}},
        {"curves": {"a.*": {"usd": {"attribute": "inputs:intensity", "prim": "SphereLight"}}}},
        {"severity": {"TC106": "fatal"}},
        {"output-format": "xml"},
        {"respect-gitignore": "yes"},
        {"curves": {"a": {"input": "frames"}}},
        {"curves": {"a": {"dimension": 0}}},
        {"format": {"indent": 17}},
    ],
)
def test_unknown_keys_and_wrong_values_are_refused(validator, data):
    assert list(validator.iter_errors(data)), data
    with pytest.raises((ConfigError, FormatConfigError)):
        check_lint_options(data, "", "the example")
        format_options(data.get("format", {}), "")


# ---- the checkers and the schema agree --------------------------------------------------------
SELECTORS = st.sampled_from(["ALL", "TC1", "TC106", "tc106", "input-order", "TC9", "nosuchrule", "T C1", "", 3])
GLOBS = st.sampled_from(["*.curve", "vendor", "gen/**/*.curves", "[abc", " ", "", 1])
NUMBERS = st.one_of(st.integers(-3, 20), st.sampled_from([0.5, -1.5, True, "1"]))
VALUES = {
    "select": st.lists(SELECTORS, max_size=3),
    "extend-select": st.lists(SELECTORS, max_size=2),
    "ignore": st.one_of(st.lists(SELECTORS, max_size=2), st.just("TC1")),
    "include": st.lists(GLOBS, max_size=2),
    "exclude": st.lists(GLOBS, max_size=2),
    "include-roots": st.one_of(st.lists(st.sampled_from(["shared", "lib"]), max_size=2), st.just(True)),
    "per-file-ignores": st.dictionaries(
        GLOBS.filter(lambda g: isinstance(g, str)), st.lists(SELECTORS, max_size=2), max_size=2
    ),
    "severity": st.dictionaries(
        st.sampled_from(["TC106", "TC1", "input-order"]), st.sampled_from(["error", "warning", "info"]), max_size=2
    ),
    "respect-gitignore": st.sampled_from([True, False, "no"]),
    "output-format": st.sampled_from(["full", "json", "xml"]),
    "docs-url": st.sampled_from(["https://x/", 3]),
    "format": st.dictionaries(
        st.sampled_from(["indent", "line-length", "width"]),
        st.one_of(NUMBERS, st.sampled_from(["tab", "  ", "x", 2000])),
        max_size=2,
    ),
    "curves": st.dictionaries(
        st.sampled_from(["parts.*.rotation", "**.intensity", "a..b"]),
        st.dictionaries(
            st.sampled_from(["input", "dimension", "output-range", "usd", "description", "range"]),
            st.one_of(
                NUMBERS,
                st.sampled_from(
                    [
                        "time",
                        "untimed",
                        "frames",
                        [0, 1],
                        [1, 0],
                        [[0, 1], [0, 1]],
                        [0],
                        {"attribute": "xformOp:rotateZ"},
                        {"attribute": "inputs:color", "prim-type": "SphereLight", "scale": 2},
                        {"scale": 1},
                    ]
                ),
            ),
            max_size=3,
        ),
        max_size=2,
    ),
}
#: what the checkers refuse and a schema cannot see: a selector that selects no rule, a glob or
#: pattern that does not compile, low > high, ranges and dimension that disagree
SEMANTIC = re.compile(
    r"unknown rule or prefix|invalid glob|invalid curve pattern|low <= high|ranges, one per component|must name a USD attribute"
)


@settings(max_examples=300, deadline=None)
@given(st.fixed_dictionaries({}, optional=VALUES))
def test_what_the_checkers_accept_the_schema_accepts(data):
    schema_errors = list(jsonschema.Draft202012Validator(config_schema()).iter_errors(data))
    try:
        check_lint_options(data, "", "the example")
        format_options(data.get("format", {}) if isinstance(data.get("format"), dict) else {}, "")
    except (ConfigError, FormatConfigError) as error:
        # refused: the schema refuses it too, unless only a check it cannot make failed
        assert schema_errors or SEMANTIC.search(str(error)), (data, str(error))
    else:
        assert schema_errors == [], (data, [e.message for e in schema_errors])
