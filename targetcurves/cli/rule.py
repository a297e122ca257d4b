"""`targetcurves rule CODE|NAME` (or `--all`): print a rule's documentation page."""

from __future__ import annotations

import json
import sys

from . import EXIT_OK, UsageError


def configure(parser) -> None:
    parser.add_argument("rule", nargs="?", metavar="CODE|NAME", help="a rule code (TC114) or name (regressive-tangent)")
    parser.add_argument("--all", action="store_true", help="every rule")
    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format (default: text, the Markdown page)")


def run(args) -> int:
    from ..rules import all_rules, get_rule
    from ..rules.base import RuleDoc

    if args.all == (args.rule is not None):
        raise UsageError("give one rule (a code such as TC114 or a name such as regressive-tangent), or --all")
    if args.all:
        rules = all_rules()
    else:
        try:
            rules = [get_rule(args.rule)]
        except KeyError as error:
            engine = _engine_code(args.rule)
            if engine is None:
                raise UsageError(error.args[0]) from None
            return _print_engine_code(engine, args.format)
    if args.format == "json":
        entries = [_json_entry(RuleDoc.of(rule)) for rule in rules]
        json.dump(entries if args.all else entries[0], sys.stdout, indent=2, ensure_ascii=False)
        sys.stdout.write("\n")
        return EXIT_OK
    from ..rules.docs import rule_page

    pages = [_without_marker(rule_page(rule)) for rule in rules]
    sys.stdout.write("\n\n".join(pages))
    return EXIT_OK


def _engine_code(token: str):
    """A code the lint engine itself reports (TC9xx: unused-noqa, io-error), if `token` names one."""
    try:
        from ..lint import registry
    except ImportError:
        return None
    code = registry.code_of(token)
    return registry.info(code) if code is not None and code.startswith("TC9") else None


def _print_engine_code(info, form: str) -> int:
    if form == "json":
        entry = {"code": info.code, "name": info.name, "severity": info.severity, "fixable": info.fixable, "summary": info.summary}
        json.dump(entry, sys.stdout, indent=2, ensure_ascii=False)
        sys.stdout.write("\n")
        return EXIT_OK
    fix = "yes" if info.fixable else "no"
    sys.stdout.write(
        f"# {info.code} `{info.name}`\n\n{info.summary}\n\n| Code | Name | Default severity | Fix |\n|---|---|---|---|\n"
        f"| `{info.code}` | `{info.name}` | {info.severity} | {fix} |\n\nReported by the linter itself (`targetcurves lint`), not by a curve rule.\n"
    )
    return EXIT_OK


def _json_entry(doc) -> dict:
    return {
        "code": doc.code,
        "name": doc.name,
        "severity": doc.severity,
        "fixable": doc.fixable,
        "summary": doc.summary,
        "explanation": doc.explanation,
        "failing_example": doc.failing_example,
        "passing_example": doc.passing_example,
    }


def _without_marker(page: str) -> str:
    # the "generated" comment is for the files in docs/rules, not for a reader in a terminal
    first, _, rest = page.partition("\n")
    return rest.lstrip("\n") if first.startswith("<!--") else page
