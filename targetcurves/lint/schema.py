"""The JSON Schema (draft 2020-12) of the configuration: `[tool.targetcurves]` in
pyproject.toml, or a targetcurves.toml (`targetcurves config-schema`; a copy for SchemaStore,
taplo and Even Better TOML is targetcurves/schemas/config.schema.json).

Generated from the settings' own definitions, never written by hand: the kinds of the
project's settings and what each means (settings/project.py), the formatter's
(settings/format.py), the curve declarations' keys (settings/curves.py), the output formats and
the severities (lint/registry.py). tests/test_config_schema.py holds that what the checkers accept the schema
accepts, that it refuses unknown keys, and that the copy is current.
"""

from __future__ import annotations

import json
from typing import Any

from ..rules.shape.tc106_input_order import InputOrder
from ..settings import curves as declarations
from ..settings import format as format_settings
from ..settings import project
from . import registry

SCHEMA_ID = "urn:targetcurves:schemas:config:1"
#: what a selector looks like (a code in any case, a kebab-case name, a prefix, ALL; a
#: plugin's codes have letters of their own): lint/config.py checks that it selects something
_SELECTOR_PATTERN = r"^\s*[A-Za-z][A-Za-z0-9]*(-[A-Za-z0-9]+)*\s*$"


#: the rule the selectors' examples name (its code, a prefix of it, its name)
_EXAMPLE = InputOrder


def _selector() -> dict[str, Any]:
    # By its form, not a list of the codes: plugins bring codes of their own, and the copy for
    # SchemaStore stays the same when a rule is added (lint/config.py checks the rule exists).
    return {
        "type": "string",
        "pattern": _SELECTOR_PATTERN,
        "examples": ["ALL", _EXAMPLE.code[:3], _EXAMPLE.code, _EXAMPLE.name],
        "description": "A rule: its code (TC106), its name (input-order), a prefix (TC1) or ALL.",
    }


def _strings(description: str, *, nonempty: bool = False) -> dict[str, Any]:
    item: dict[str, Any] = {"type": "string"}
    if nonempty:
        item["minLength"] = 1
        item["pattern"] = r"\S"  # a glob of blanks is refused (settings.globs.glob_problem)
    return {"type": "array", "items": item, "description": description}


def _setting(name: str) -> dict[str, Any]:
    description = project.DESCRIPTIONS[name]
    schema: dict[str, Any]
    if name in ("select", "extend-select", "ignore"):
        schema = {"type": "array", "items": _selector()}
    elif name in project._GLOB_LISTS:
        schema = _strings(description, nonempty=True)
    elif name in project._LISTS:
        schema = _strings(description)
    elif name in ("per-file-ignores", "extend-per-file-ignores"):
        schema = {
            "type": "object",
            "propertyNames": {"minLength": 1, "pattern": r"\S"},
            "additionalProperties": {"type": "array", "items": _selector()},
        }
    elif name == "severity":
        schema = {
            "type": "object",
            "propertyNames": {"pattern": _SELECTOR_PATTERN},
            "additionalProperties": {"enum": list(registry.SEVERITIES)},
        }
    elif name in project._BOOLS:
        schema = {"type": "boolean"}
    elif name == "output-format":
        schema = {"enum": list(project.OUTPUT_FORMATS)}
    elif name in project._STRINGS:
        schema = {"type": "string"}
    elif name == "format":
        schema = {
            "type": "object",
            "additionalProperties": False,
            "properties": {key: dict(format_settings.SCHEMAS[key]) for key in format_settings.SETTINGS},
        }
    elif name == "curves":
        schema = {
            "type": "object",
            "propertyNames": {"minLength": 1},
            "additionalProperties": {"$ref": "#/$defs/declaration"},
        }
    else:  # a setting without a kind here is a setting the schema would refuse: fail loudly
        raise KeyError(f"the configuration schema has no kind for the setting `{name}`")
    schema["description"] = description
    if name in project.DEFAULTS:
        schema["default"] = project.DEFAULTS[name]
    return schema


def _declaration() -> dict[str, Any]:
    properties = {}
    for key, (schema, description) in declarations.DECLARATION_KEYS.items():
        properties[key] = {**schema, "description": description}
    return {
        "type": "object",
        "additionalProperties": False,
        "properties": properties,
        "description": "What the curves a pattern matches mean (docs/schema.md#declarations).",
    }


def config_schema() -> dict[str, Any]:
    """The JSON Schema of the configuration's settings (the same for a targetcurves.toml and
    for `[tool.targetcurves]`, as ruff's schema serves ruff.toml and `[tool.ruff]`)."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": SCHEMA_ID,
        "title": "targetcurves",
        "description": (
            "The configuration of targetcurves (lint, format, the curve declarations): "
            "`[tool.targetcurves]` in pyproject.toml, or a targetcurves.toml. docs/lint.md#configuration."
        ),
        "type": "object",
        "additionalProperties": False,
        "properties": {name: _setting(name) for name in project.SETTINGS},
        "$defs": {"declaration": _declaration()},
    }


def config_schema_text() -> str:
    """The schema as `targetcurves config-schema` prints it (and the copy holds)."""
    return json.dumps(config_schema(), indent=2, ensure_ascii=False) + "\n"
