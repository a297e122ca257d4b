"""The catalogue of every message code, read from the classes that declare them.

    python -m targetcurves.catalogue            # write docs/rules/TCxxx.md and README.md
    python -m targetcurves.catalogue --check    # exit 1 when a page is not current

The lint rules (TC0xx-TC1xx, `targetcurves.rules`), the converters' codes (TC8xx,
`targetcurves.converters.codes`) and the lint engine's (TC9xx, `targetcurves.lint.codes`) are
`targetcurves.core.codes.Code` classes; importing their modules here (unconditionally: a module that
fails to import fails the caller) declares them. `targetcurves rule` and docs/rules/ read this
catalogue, so a new code is documented everywhere once its class exists.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import rules as rule_classes
from .converters import codes as converter_codes
from .core.codes import BUILTIN_PREFIX, Code, declared
from .core.didyoumean import did_you_mean, suggest_code
from .lint import codes as engine_codes
from .rules.base import Rule
from .rules.docs import GENERATED, rule_page
from .rules.plugins import load_plugins

#: The modules whose classes make up the catalogue (imported above).
MODULES = (rule_classes, converter_codes, engine_codes)


def catalogue() -> list[type[Code]]:
    """Every code class, the rule plugins' too (`targetcurves.rules.plugins`), in code order."""
    load_plugins()
    return declared()


def get_code(code_or_name: str) -> type[Code]:
    """A code by code (`TC802`, any case) or name (`usd-unsupported`). Raises KeyError, whose
    message suggests the closest code."""
    text = code_or_name.strip()
    by_name = {alias.lower(): c for c in catalogue() for alias in c.aliases}
    by_name.update({c.name: c for c in catalogue()})
    by_code = {c.code: c for c in catalogue()}
    found = by_code.get(text.upper()) or by_name.get(text.lower())
    if found is not None:
        return found
    suggestion = suggest_code(text, list(by_code), list(by_name))
    raise KeyError(f"no code `{code_or_name}`{did_you_mean(suggestion)} (`targetcurves rule --all` lists them)")


def code_page(declared_code: type[Code]) -> str:
    """The Markdown page of one code (a rule's shows its examples and their findings)."""
    if issubclass(declared_code, Rule):
        return rule_page(declared_code)
    fix = "yes" if declared_code.fixable else "no"
    lines = [
        GENERATED,
        "",
        f"# {declared_code.code} `{declared_code.name}`",
        "",
        declared_code.summary(),
        "",
        "| Code | Name | Default severity | Fix |",
        "|---|---|---|---|",
        f"| `{declared_code.code}` | `{declared_code.name}` | {declared_code.severity} | {fix} |",
        "",
        "## What it finds",
        "",
        declared_code.explanation(),
        "",
        f"Reported by {declared_code.reporter}, not by a curve rule. All codes: [README.md](README.md).",
        "",
    ]
    return "\n".join(lines)


def index_page() -> str:
    lines = [
        GENERATED,
        "",
        "# Lint rules and message codes",
        "",
        (
            "Every code has a kebab-case name; either may be used wherever a rule is named "
            "(`select`, `ignore`, `-- noqa:`, `targetcurves rule`). Error-level findings in a curve make it "
            "unusable: `targetcurves eval` and `convert` refuse it and `find_curves` leaves it out. "
            "`targetcurves rule CODE` prints a page in the terminal. TC0xx-TC1xx are the lint rules, "
            "TC8xx the converters' messages, TC9xx the linter's own."
        ),
        "",
        "| Code | Name | Severity | Fix | What it finds |",
        "|---|---|---|---|---|",
    ]
    for entry in (c for c in catalogue() if c.code.startswith(BUILTIN_PREFIX)):
        fix = "yes" if entry.fixable else ""
        lines.append(
            f"| [{entry.code}]({entry.code}.md) | `{entry.name}` | {entry.severity} | {fix} | {entry.summary()} |"
        )
    lines.append("")
    return "\n".join(lines)


def pages() -> dict[str, str]:
    """File name → content of every page of the project's own codes (docs/rules/; a plugin's
    pages are `targetcurves rule CODE`)."""
    result = {f"{entry.code}.md": code_page(entry) for entry in catalogue() if entry.code.startswith(BUILTIN_PREFIX)}
    result["README.md"] = index_page()
    return result


def default_folder() -> Path:
    return Path(__file__).resolve().parent.parent / "docs" / "rules"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m targetcurves.catalogue", description="Write the code pages.")
    parser.add_argument("--out", type=Path, default=None, help="folder to write (default: docs/rules of the checkout)")
    parser.add_argument("--check", action="store_true", help="only report pages that are not current (exit 1)")
    args = parser.parse_args(argv)
    folder = args.out or default_folder()
    stale = []
    for name, text in pages().items():
        target = folder / name
        current = target.read_text(encoding="utf-8") if target.is_file() else None
        if current == text:
            continue
        stale.append(name)
        if not args.check:
            folder.mkdir(parents=True, exist_ok=True)
            target.write_text(text, encoding="utf-8", newline="\n")
    if args.check and stale:
        print(f"not current in {folder}: {', '.join(stale)} (run python -m targetcurves.catalogue)", file=sys.stderr)
        return 1
    if not args.check and stale:
        print(f"wrote {len(stale)} page(s) to {folder}")
    return 0


__all__ = ["catalogue", "code_page", "get_code", "index_page", "pages"]

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
