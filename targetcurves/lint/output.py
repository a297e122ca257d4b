"""Output formats of `targetcurves lint`: full, concise, json, sarif, github; statistics; the
summary line.

- full: ruff's full view: `path:line:col: CODE [*] message`, the source line with carets
  labelled with the severity and rule name, the notes, and `= help:` with the fix.
- concise: `path:line:col: CODE message`, one line each (docs/lint.md#output-formats).
- json: an array in ruff's shape (docs/lint.md#output-formats); `filename` is absolute, as ruff writes it.
- sarif: SARIF 2.1.0, paths relative to `%SRCROOT%` (the current folder) where they can be,
  columns in Unicode code points, fixes as artifact changes.
- github: GitHub Actions workflow commands (`::error file=...::message`), one per line.
"""

from __future__ import annotations

import json
import os
from collections import Counter
from pathlib import Path

from ..diagnostics import render_excerpt
from ..source import DecodeError, SourceFile, decode
from . import registry
from .findings import Finding

FORMATS = ("full", "concise", "json", "sarif", "github")


class _Paint:
    """ANSI colours, or none."""

    def __init__(self, enabled: bool):
        self.enabled = enabled

    def __call__(self, text: str, *styles: str) -> str:
        if not self.enabled or not text:
            return text
        codes = {"bold": "1", "red": "31", "yellow": "33", "cyan": "36", "blue": "34", "dim": "2"}
        return "\x1b[" + ";".join(codes[s] for s in styles) + "m" + text + "\x1b[0m"


class SourceCache:
    """The text of files, read again to show their lines (None when it cannot be read)."""

    def __init__(self, known: dict[str, SourceFile] | None = None):
        #: `known`: texts not to read from disk (standard input), by the path findings give
        self._sources: dict[str, SourceFile | None] = dict(known or {})

    def get(self, path: str) -> SourceFile | None:
        if path not in self._sources:
            try:
                with open(path, "rb") as handle:
                    text, has_bom = decode(handle.read())
                self._sources[path] = SourceFile(text, path, has_bom=has_bom)
            except (OSError, DecodeError):
                self._sources[path] = None
        return self._sources[path]


def _fixable(finding: Finding, unsafe: bool) -> bool:
    return finding.fix is not None and finding.fix.applies(unsafe)


def render_full(findings: list[Finding], *, unsafe: bool = False, color: bool = False,
                sources: dict[str, SourceFile] | None = None) -> str:
    """`sources`: the texts of files not to read again from disk (standard input)."""
    paint = _Paint(color)
    texts = SourceCache(sources)
    blocks = []
    for finding in findings:
        tone = "red" if finding.severity == "error" else "yellow"
        marker = paint("[*] ", "cyan") if _fixable(finding, unsafe) else ""
        head = (
            f"{paint(finding.path, 'bold')}:{finding.line}:{finding.column}: "
            f"{paint(finding.code, 'bold', tone)} {marker}{finding.message}"
        )
        lines = [head]
        label = f"{finding.severity}: {finding.name}" if finding.name else finding.severity
        source = texts.get(finding.path) if finding.start >= 0 else None
        diagnostic = finding.to_diagnostic(source)
        if diagnostic.span is not None:
            excerpt = render_excerpt(diagnostic.span)
            excerpt[-1] += " " + paint(label, tone)
            lines += [paint(excerpt[0], "blue"), excerpt[1], excerpt[2]]
            pad = excerpt[0].rstrip("|")
        else:
            pad = "  "
            lines.append(f"{pad}= {label}")
        extra = [f"{pad}= {note}" for note in finding.notes]
        if finding.fix is not None:
            kind = "" if _fixable(finding, unsafe) else f" ({finding.fix.applicability} fix: `--unsafe-fixes`)"
            extra.append(f"{pad}= help: {finding.fix.message}{kind}")
        if extra and diagnostic.span is not None:
            lines.append(paint(excerpt[0], "blue"))
        lines += extra
        blocks.append("\n".join(lines))
    return "".join(block + "\n\n" for block in blocks)


def render_concise(findings: list[Finding], *, color: bool = False) -> str:
    paint = _Paint(color)
    lines = []
    for f in findings:
        tone = "red" if f.severity == "error" else "yellow"
        lines.append(f"{paint(f.path, 'bold')}:{f.line}:{f.column}: {paint(f.code, 'bold', tone)} {f.message}")
    return "".join(line + "\n" for line in lines)


def _location(line: int, column: int) -> dict:
    return {"row": line, "column": column}


def json_items(findings: list[Finding]) -> list[dict]:
    items = []
    for f in findings:
        fix = None
        if f.fix is not None:
            fix = {
                "message": f.fix.message,
                "applicability": f.fix.applicability,
                "edits": [
                    {"content": e.content, "location": _location(e.line, e.column),
                     "end_location": _location(e.end_line, e.end_column)}
                    for e in f.fix.edits
                ],
            }
        items.append({
            "code": f.code,
            "name": f.name,
            "severity": f.severity,
            "message": f.message,
            "filename": os.path.abspath(f.path),
            "location": _location(f.line, f.column),
            "end_location": _location(f.end_line, f.end_column),
            "fix": fix,
            "notes": list(f.notes),  # the include chain, the first place of a duplicate key...
        })
    return items


def render_json(findings: list[Finding]) -> str:
    return json.dumps(json_items(findings), indent=2, ensure_ascii=False) + "\n"


def _uri(path: str, cwd: str) -> dict:
    absolute = os.path.abspath(path)
    if absolute.startswith(cwd.rstrip(os.sep) + os.sep):
        from urllib.parse import quote

        relative = absolute[len(cwd.rstrip(os.sep)) + 1 :].replace(os.sep, "/")
        return {"uri": quote(relative), "uriBaseId": "%SRCROOT%"}
    return {"uri": Path(absolute).as_uri()}


def _region(line: int, column: int, end_line: int, end_column: int) -> dict:
    return {"startLine": line, "startColumn": column, "endLine": end_line, "endColumn": end_column}


def sarif_log(findings: list[Finding], *, successful: bool = True, cwd: str | None = None) -> dict:
    from .. import __version__

    cwd = cwd or os.getcwd()
    rules = registry.rules()
    index = {code: i for i, code in enumerate(rules)}
    descriptors = []
    for code, rule in rules.items():
        descriptor = {
            "id": code,
            "name": rule.name,
            "shortDescription": {"text": rule.summary or rule.name},
            "defaultConfiguration": {"level": rule.severity},
            "properties": {"fixable": rule.fixable},
        }
        if rule.doc:
            descriptor["fullDescription"] = {"text": rule.doc.strip()}
            descriptor["help"] = {"text": rule.doc.strip(), "markdown": rule.doc.strip()}
        descriptors.append(descriptor)
    results = []
    for f in findings:
        physical: dict = {"artifactLocation": _uri(f.path, cwd)}
        if f.start >= 0:
            physical["region"] = _region(f.line, f.column, f.end_line, f.end_column)
        result: dict = {
            "ruleId": f.code,
            "level": "error" if f.severity == "error" else "warning",
            "message": {"text": f.message},
            "locations": [{"physicalLocation": physical}],
        }
        if f.code in index:
            result["ruleIndex"] = index[f.code]
        if f.fix is not None and f.fix.edits:
            changes: dict[str, list] = {}
            for e in f.fix.edits:
                if e.line > 0:
                    deleted = _region(e.line, e.column, e.end_line, e.end_column)
                else:
                    deleted = {"charOffset": e.start, "charLength": e.end - e.start}
                changes.setdefault(e.path, []).append({"deletedRegion": deleted, "insertedContent": {"text": e.content}})
            result["fixes"] = [{
                "description": {"text": f.fix.message},
                "artifactChanges": [
                    {"artifactLocation": _uri(path, cwd), "replacements": replacements}
                    for path, replacements in changes.items()
                ],
            }]
        results.append(result)
    return {
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {"name": "targetcurves", "version": __version__, "rules": descriptors}},
            "invocations": [{"executionSuccessful": successful}],
            "originalUriBaseIds": {"%SRCROOT%": {"uri": Path(cwd).as_uri().rstrip("/") + "/"}},
            "columnKind": "unicodeCodePoints",
            "results": results,
        }],
    }


def render_sarif(findings: list[Finding], *, successful: bool = True) -> str:
    return json.dumps(sarif_log(findings, successful=successful), indent=2, ensure_ascii=False) + "\n"


def _escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_property(text: str) -> str:
    return _escape_data(text).replace(":", "%3A").replace(",", "%2C")


def render_github(findings: list[Finding]) -> str:
    lines = []
    for f in findings:
        level = "error" if f.severity == "error" else "warning"
        properties = (
            f"file={_escape_property(f.path)},line={f.line},col={f.column},"
            f"endLine={f.end_line},endColumn={f.end_column},title={_escape_property(f.code)}"
        )
        lines.append(f"::{level} {properties}::{_escape_data(f.message)}")
    return "".join(line + "\n" for line in lines)


def render(findings: list[Finding], output_format: str, *, unsafe: bool = False, color: bool = False,
           successful: bool = True, sources: dict[str, SourceFile] | None = None) -> str:
    if output_format == "full":
        return render_full(findings, unsafe=unsafe, color=color, sources=sources)
    if output_format == "concise":
        return render_concise(findings, color=color)
    if output_format == "json":
        return render_json(findings)
    if output_format == "sarif":
        return render_sarif(findings, successful=successful)
    if output_format == "github":
        return render_github(findings)
    raise ValueError(f"unknown output format {output_format!r}")


def statistics(findings: list[Finding], *, unsafe: bool = False) -> list[dict]:
    """One entry per code: count, name and whether a fix exists, most frequent first."""
    counts = Counter(f.code for f in findings)
    fixable = {f.code for f in findings if _fixable(f, unsafe)}
    names = {f.code: f.name for f in findings}
    return [
        {"code": code, "name": names[code], "count": count, "fixable": code in fixable}
        for code, count in sorted(counts.items(), key=lambda item: (-item[1], item[0]))
    ]


def render_statistics(findings: list[Finding], output_format: str, *, unsafe: bool = False) -> str:
    rows = statistics(findings, unsafe=unsafe)
    if output_format == "json":
        return json.dumps(rows, indent=2) + "\n"
    if not rows:
        return ""
    count_width = max(len(str(r["count"])) for r in rows)
    code_width = max(len(r["code"]) for r in rows)
    return "".join(
        f"{r['count']:>{count_width}}\t{r['code']:<{code_width}}\t{'[*]' if r['fixable'] else '   '} {r['name']}\n"
        for r in rows
    )


def _plural(count: int, word: str) -> str:
    return f"{count} {word}{'' if count == 1 else 's'}"


def summary(findings: list[Finding], *, fixed: int = 0, fixing: bool = False, unsafe: bool = False) -> str:
    """`Found 3 errors, 1 warning (2 fixable with `--fix`).`, or `All checks passed!`."""
    errors = sum(1 for f in findings if f.severity == "error")
    warnings = len(findings) - errors
    if fixing and fixed:
        return f"Found {_plural(fixed + len(findings), 'problem')} ({fixed} fixed, {len(findings)} remaining)."
    if not findings:
        return "All checks passed!"
    parts = [p for p in (errors and _plural(errors, "error"), warnings and _plural(warnings, "warning")) if p]
    text = "Found " + ", ".join(parts)
    fixable = sum(1 for f in findings if _fixable(f, unsafe))
    hidden = sum(1 for f in findings if f.fix is not None and not _fixable(f, unsafe) and f.fix.applicability == "unsafe")
    notes = []
    if fixable:
        notes.append(f"{fixable} fixable with `--fix{' --unsafe-fixes' if unsafe else ''}`")
    if hidden:
        notes.append(f"{hidden} more with `--fix --unsafe-fixes`")
    if notes:
        text += " (" + ", ".join(notes) + ")"
    return text + "."
