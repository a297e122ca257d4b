"""`targetcurves config-schema`: print the JSON Schema (draft 2020-12) of the configuration,
`[tool.targetcurves]` in pyproject.toml or a targetcurves.toml (for SchemaStore, taplo, Even
Better TOML; docs/lint.md#the-configurations-json-schema). Generated from the settings' own
definitions (targetcurves/lint/schema.py)."""

from __future__ import annotations

import argparse
import sys

from ..lint.schema import config_schema_text
from . import EXIT_OK


def configure(parser: argparse.ArgumentParser) -> None:
    parser.epilog = "Save it with `targetcurves config-schema > targetcurves.schema.json`."


def run(args: argparse.Namespace) -> int:
    sys.stdout.write(config_schema_text())
    return EXIT_OK
