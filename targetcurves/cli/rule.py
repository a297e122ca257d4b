"""`targetcurves rule CODE|NAME`: print the documentation page of a message code; `--all` lists
every code on a line of its own (code, name, summary), `--all --verbose` prints every page.

Every code is known: the lint rules', the converters' (TC8xx) and the linter's own (TC9xx),
from `targetcurves.catalogue`.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ..catalogue import catalogue, code_page, get_code
from ..core.codes import Code, renamed
from ..rules.base import Rule, RuleDoc
from ..rules.plugins import PluginError, load_plugins
from . import EXIT_OK, UsageError


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("rule", nargs="?", metavar="CODE|NAME", help="a code (TC114) or name (regressive-tangent)")
    parser.add_argument("--all", action="store_true", help="every code, one line each: code, name, summary")
    parser.add_argument("--verbose", "-v", action="store_true", help="with --all: every code's full page")
    parser.add_argument(
        "--format", choices=("text", "json"), default="text", help="output format (default: text, the Markdown page)"
    )


def run(args: argparse.Namespace) -> int:
    if args.all == (args.rule is not None):
        raise UsageError("give one code (such as TC114), a name (such as regressive-tangent), or --all")
    try:
        load_plugins()
    except PluginError as error:
        raise UsageError(str(error)) from None
    if args.all:
        chosen = catalogue()
    else:
        try:
            chosen = [get_code(args.rule)]
        except KeyError as error:
            raise UsageError(error.args[0]) from None
        old = renamed(args.rule)
        if old is not None:  # a rule answers to its former names: say so, then show it
            print(f"`{args.rule}` was renamed: it is now {old.code} `{old.name}`", file=sys.stderr)
    if args.format == "json":
        entries = [_json_entry(entry) for entry in chosen]
        json.dump(entries if args.all else entries[0], sys.stdout, indent=2, ensure_ascii=False)
        sys.stdout.write("\n")
        return EXIT_OK
    if args.all and not args.verbose:
        sys.stdout.write(_table(chosen))
        return EXIT_OK
    sys.stdout.write("\n\n".join(_without_marker(code_page(entry)) for entry in chosen))
    return EXIT_OK


def _table(chosen: list[type[Code]]) -> str:
    """One line a code: `TC106  input-order  Inputs that are not ...` (names padded to a column)."""
    width = max(len(entry.name) for entry in chosen)
    lines = [f"{entry.code}  {entry.name.ljust(width)}  {entry.summary()}" for entry in chosen]
    return "\n".join(lines) + "\n\n`targetcurves rule CODE` shows a code's page; `--all --verbose` shows every page.\n"


def _json_entry(entry: type[Code]) -> dict[str, Any]:
    found: dict[str, Any] = {
        "code": entry.code,
        "name": entry.name,
        "severity": entry.severity,
        "fixable": entry.fixable,
        "summary": entry.summary(),
        "aliases": list(entry.aliases),
        "tags": sorted(entry.tags),
    }
    if issubclass(entry, Rule):
        doc = RuleDoc.of(entry)
        found.update(
            explanation=doc.explanation,
            failing_example=doc.failing_example,
            passing_example=doc.passing_example,
            messages=dict(entry.messages),
            fix_titles=dict(entry.fix_titles),
        )
    else:
        found.update(explanation=entry.explanation(), reporter=entry.reporter)
    return found


def _without_marker(page: str) -> str:
    # the "generated" comment is for the files in docs/rules, not for a reader in a terminal
    first, _, rest = page.partition("\n")
    return rest.lstrip("\n") if first.startswith("<!--") else page
