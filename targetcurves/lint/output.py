"""Output formats of `targetcurves lint`: full, concise, json, sarif, github; statistics; the
summary line.

- full: ruff's full view: `path:line:col: CODE [*] message`, the source line with carets
  labelled with the severity and rule name, the notes, and `= help:` with the fix.
- concise: `path:line:col: CODE message`, one line each (docs/lint.md#output-formats).
- json: an array in ruff's shape (docs/lint.md#output-formats); `filename` is absolute, as ruff writes it.
- sarif: SARIF 2.1.0, paths relative to `%SRCROOT%` (the current folder) where they can be,
  columns in Unicode code points, fixes as artifact changes.
- github: GitHub Actions workflow commands (`::error file=...::message`), one per line.
- gitlab: GitLab Code Quality (a JSON array); the fingerprint hashes the path, code, message
  and the flagged text (and its rank among equal ones), not the line: it survives line moves.
- junit: JUnit XML, a test suite per file and a failing test case per finding (as ruff's).
- rdjson: reviewdog's Diagnostic JSON (rdjson), with a fix's edits as suggestions.
- pylint: `path:line: [CODE] message`, one line each.

json and sarif carry each rule's documentation URL (`url`, SARIF `helpUri`): the setting
`docs-url` is a base URL (`{docs-url}TC114.md`, or `{code}` in it is replaced).
"""

from __future__ import annotations

import json
import os
from collections import Counter
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any, TextIO

from ..core.diagnostics import excerpt_of
from ..core.reading import read_bytes
from ..core.source import DecodeError, SourceFile, decode, decode_replacing
from . import registry
from .findings import EditRecord, Finding

FORMATS = ("full", "concise", "json", "sarif", "github", "gitlab", "junit", "rdjson", "pylint")
#: the formats that show a fix's edits; the others show at most its title and whether it applies
SHOWS_EDITS = ("json", "sarif", "rdjson")


def rule_url(code: str, docs_url: str | None) -> str | None:
    """The documentation page of a code under the base URL `docs_url` (None: not known)."""
    if not docs_url:
        return None
    if "{code}" in docs_url:
        return docs_url.replace("{code}", code)
    return f"{docs_url if docs_url.endswith('/') else docs_url + '/'}{code}.md"


def _shown_path(path: str) -> str:
    """A path as text any output can carry: bytes that are not UTF-8 (held as surrogates
    since the file system gave them) become `\\xff`, as ruff and git show them."""
    try:
        path.encode("utf-8")
        return path
    except UnicodeEncodeError:
        return path.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")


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
    """The text of files, read again to show their lines (None when it cannot be read).

    Only the last few files read are kept: findings come sorted by file, and a run over a
    big repository should not hold every file's text at once."""

    KEPT = 8

    def __init__(self, known: dict[str, SourceFile] | None = None):
        #: `known`: texts not to read from disk (standard input), by the path findings give
        self._known: dict[str, SourceFile] = dict(known or {})
        self._sources: dict[str, SourceFile | None] = {}

    def get(self, path: str) -> SourceFile | None:
        if path in self._known:
            return self._known[path]
        if path in self._sources:
            return self._sources[path]
        found: SourceFile | None = None
        try:
            data = read_bytes(path)
        except OSError:
            data = None
        if data is not None:
            try:
                text, has_bom = decode(data)
                found = SourceFile(text, path, has_bom=has_bom)
            except DecodeError:
                # shown anyway, bad bytes as U+FFFD (docs/format.md#encoding-line-endings-positions):
                # the columns of the invalid-UTF-8 finding count the same way
                found = SourceFile(decode_replacing(data), path)
        if len(self._sources) >= self.KEPT:
            del self._sources[next(iter(self._sources))]
        self._sources[path] = found
        return found


def _unpainted(text: str, *styles: str) -> str:
    """What `_Paint(False)` does."""
    return text


def _fixable(finding: Finding, unsafe: bool) -> bool:
    return finding.fix is not None and finding.fix.applies(unsafe)


def render_full(
    findings: list[Finding], *, unsafe: bool = False, color: bool = False, sources: dict[str, SourceFile] | None = None
) -> str:
    """`sources`: the texts of files not to read again from disk (standard input)."""
    return "".join(stream_full(findings, unsafe=unsafe, color=color, sources=sources))


def stream_full(
    findings: Iterable[Finding],
    *,
    unsafe: bool = False,
    color: bool = False,
    sources: dict[str, SourceFile] | None = None,
) -> Iterator[str]:
    """The full view, one finding's block at a time."""
    paint = _Paint(color) if color else _unpainted  # a few calls a finding: a plain function
    texts = SourceCache(sources)
    heads: dict[str, str] = {}  # a path as the head of its findings shows it, found once a file
    for finding in findings:
        path = finding.path
        shown = heads.get(path)
        if shown is None:
            shown = heads[path] = paint(_shown_path(path), "bold")
        tone = "red" if finding.severity == "error" else "yellow"
        fix = finding.fix
        fixable = fix is not None and fix.applies(unsafe)
        marker = paint("[*] ", "cyan") if fixable else ""
        head = f"{shown}:{finding.line}:{finding.column}: {paint(finding.code, 'bold', tone)} {marker}{finding.message}"
        label = f"{finding.severity}: {finding.name}" if finding.name else finding.severity
        start = finding.start
        source = texts.get(path) if start >= 0 else None
        # the span as Finding.to_diagnostic finds it, without making the Diagnostic
        if source is not None and start <= finding.end <= len(source.text):
            above, line, caret = excerpt_of(source, start, finding.end)
            rule = paint(above, "blue")
            lines = [head, rule, line, f"{caret} {paint(label, tone)}"]
            pad = above.rstrip("|")
        else:
            rule = ""
            pad = "  "
            lines = [head, f"{pad}= {label}"]
        extra = [f"{pad}= {note}" for note in finding.notes]
        if fix is not None:
            kind = "" if fixable else f" ({fix.applicability} fix: `--unsafe-fixes`)"
            extra.append(f"{pad}= help: {fix.message}{kind}")
        if extra:
            if rule:
                lines.append(rule)
            lines += extra
        yield "\n".join(lines) + "\n\n"


def render_concise(findings: list[Finding], *, color: bool = False) -> str:
    paint = _Paint(color)
    return "".join(_concise_line(f, paint) + "\n" for f in findings)


def _concise_line(f: Finding, paint: _Paint) -> str:
    tone = "red" if f.severity == "error" else "yellow"
    return f"{paint(_shown_path(f.path), 'bold')}:{f.line}:{f.column}: {paint(f.code, 'bold', tone)} {f.message}"


def _location(line: int, column: int) -> dict:
    return {"row": line, "column": column}


def edit_positions(edit: EditRecord, texts: SourceCache) -> tuple[int, int, int, int]:
    """(line, column, end line, end column) of an edit, from its file's text; zeros when the
    text cannot be read (findings keep offsets only, see findings.EditRecord)."""
    if edit.line > 0:
        return edit.line, edit.column, edit.end_line, edit.end_column
    source = texts.get(edit.path)
    if source is None or not 0 <= edit.start <= edit.end <= len(source.text):
        return 0, 0, 0, 0
    return (*source.line_col(edit.start), *source.line_col(edit.end))


def json_item(f: Finding, texts: SourceCache, docs_url: str | None = None) -> dict[str, Any]:
    fix = None
    if f.fix is not None:
        edits = []
        for e in f.fix.edits:
            line, column, end_line, end_column = edit_positions(e, texts)
            edits.append(
                {
                    "content": e.content,
                    "location": _location(line, column),
                    "end_location": _location(end_line, end_column),
                }
            )
        fix = {"message": f.fix.message, "applicability": f.fix.applicability, "edits": edits}
    return {
        "code": f.code,
        "name": f.name,
        "severity": f.severity,
        "message": f.message,
        "url": rule_url(f.code, docs_url),
        "filename": _shown_path(os.path.abspath(f.path)),
        "location": _location(f.line, f.column),
        "end_location": _location(f.end_line, f.end_column),
        "fix": fix,
        "notes": list(f.notes),  # the include chain, the first place of a duplicate key...
    }


def json_items(
    findings: list[Finding], *, docs_url: str | None = None, sources: dict[str, SourceFile] | None = None
) -> list[dict]:
    texts = SourceCache(sources)
    return [json_item(f, texts, docs_url) for f in findings]


def render_json(
    findings: list[Finding], *, docs_url: str | None = None, sources: dict[str, SourceFile] | None = None
) -> str:
    return "".join(stream_json(findings, docs_url=docs_url, sources=sources))


def stream_json(
    findings: Iterable[Finding], *, docs_url: str | None = None, sources: dict[str, SourceFile] | None = None
) -> Iterator[str]:
    """The json output piece by piece: an array written as the findings come."""
    texts = SourceCache(sources)
    first = True
    for f in findings:
        item = json.dumps(json_item(f, texts, docs_url), indent=2, ensure_ascii=False)
        yield ("[\n  " if first else ",\n  ") + item.replace("\n", "\n  ")
        first = False
    yield "[]\n" if first else "\n]\n"


def _uri(path: str, cwd: str) -> dict:
    from urllib.parse import quote

    absolute = os.path.abspath(path)
    if absolute.startswith(cwd.rstrip(os.sep) + os.sep):
        relative = absolute[len(cwd.rstrip(os.sep)) + 1 :].replace(os.sep, "/")
        # bytes that are not UTF-8 are percent-encoded as the bytes they are
        return {"uri": quote(relative, errors="surrogateescape"), "uriBaseId": "%SRCROOT%"}
    return {"uri": "file://" + quote(absolute.replace(os.sep, "/"), errors="surrogateescape")}


def _region(line: int, column: int, end_line: int, end_column: int) -> dict:
    return {"startLine": line, "startColumn": column, "endLine": end_line, "endColumn": end_column}


def sarif_log(
    findings: list[Finding],
    *,
    successful: bool = True,
    cwd: str | None = None,
    docs_url: str | None = None,
    sources: dict[str, SourceFile] | None = None,
) -> dict:
    from .. import __version__

    cwd = cwd or os.getcwd()
    texts = SourceCache(sources)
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
        url = rule_url(code, docs_url)
        if url:
            descriptor["helpUri"] = url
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
                line, column, end_line, end_column = edit_positions(e, texts)
                if line > 0:
                    deleted = _region(line, column, end_line, end_column)
                else:
                    deleted = {"charOffset": e.start, "charLength": e.end - e.start}
                changes.setdefault(e.path, []).append(
                    {"deletedRegion": deleted, "insertedContent": {"text": e.content}}
                )
            result["fixes"] = [
                {
                    "description": {"text": f.fix.message},
                    "artifactChanges": [
                        {"artifactLocation": _uri(path, cwd), "replacements": replacements}
                        for path, replacements in changes.items()
                    ],
                }
            ]
        results.append(result)
    return {
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [
            {
                "tool": {"driver": {"name": "targetcurves", "version": __version__, "rules": descriptors}},
                "invocations": [{"executionSuccessful": successful}],
                "originalUriBaseIds": {"%SRCROOT%": {"uri": Path(cwd).as_uri().rstrip("/") + "/"}},
                "columnKind": "unicodeCodePoints",
                "results": results,
            }
        ],
    }


def render_sarif(
    findings: list[Finding],
    *,
    successful: bool = True,
    docs_url: str | None = None,
    sources: dict[str, SourceFile] | None = None,
) -> str:
    log = sarif_log(findings, successful=successful, docs_url=docs_url, sources=sources)
    return json.dumps(log, indent=2, ensure_ascii=False) + "\n"


def _escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_property(text: str) -> str:
    return _escape_data(text).replace(":", "%3A").replace(",", "%2C")


def render_github(findings: list[Finding]) -> str:
    lines = []
    for f in findings:
        level = "error" if f.severity == "error" else "warning"
        properties = (
            f"file={_escape_property(_shown_path(f.path))},line={f.line},col={f.column},"
            f"endLine={f.end_line},endColumn={f.end_column},title={_escape_property(f.code)}"
        )
        lines.append(f"::{level} {properties}::{_escape_data(f.message)}")
    return "".join(line + "\n" for line in lines)


def _relative(path: str, cwd: str) -> str:
    absolute = os.path.abspath(path)
    prefix = cwd.rstrip(os.sep) + os.sep
    shown = absolute[len(prefix) :] if absolute.startswith(prefix) else absolute
    return _shown_path(shown.replace(os.sep, "/"))


_GITLAB_SEVERITY = {"error": "major", "warning": "minor"}


def gitlab_items(
    findings: list[Finding], *, cwd: str | None = None, sources: dict[str, SourceFile] | None = None
) -> list[dict[str, Any]]:
    """GitLab Code Quality issues. The fingerprint is the same from run to run and when lines
    move: it hashes the path, the code, the message and the text flagged, with a count for
    findings that agree on all of these (the second of two equal ones stays the second)."""
    import hashlib

    cwd = cwd or os.getcwd()
    texts = SourceCache(sources)
    seen: Counter[tuple[str, ...]] = Counter()
    items = []
    for f in findings:
        path = _relative(f.path, cwd)
        source = texts.get(f.path) if f.start >= 0 else None
        flagged = source.text[f.start : f.end] if source is not None and f.end <= len(source.text) else ""
        key = (path, f.code, f.message, flagged)
        seen[key] += 1
        digest = hashlib.md5(
            json.dumps([*key, seen[key]]).encode("utf-8", "surrogateescape"), usedforsecurity=False
        ).hexdigest()
        items.append(
            {
                "description": f"{f.code} {f.message}",
                "check_name": f"{f.code} {f.name}" if f.name else f.code,
                "fingerprint": digest,
                "severity": _GITLAB_SEVERITY.get(f.severity, "minor"),
                "location": {"path": path, "lines": {"begin": f.line, "end": f.end_line}},
            }
        )
    return items


def render_junit(findings: list[Finding]) -> str:
    """JUnit XML: one test suite per file with findings, one failing test case per finding."""
    from xml.etree import ElementTree as ET

    root = ET.Element(
        "testsuites", name="targetcurves", tests=str(len(findings)), failures=str(len(findings)), errors="0"
    )
    by_path: dict[str, list[Finding]] = {}
    for f in findings:
        by_path.setdefault(f.path, []).append(f)
    if not findings:
        suite = ET.SubElement(root, "testsuite", name="targetcurves", tests="1", failures="0", errors="0")
        ET.SubElement(suite, "testcase", name="No findings", classname="targetcurves")
    for path, group in by_path.items():
        shown = _shown_path(path)
        suite = ET.SubElement(
            root, "testsuite", name=shown, tests=str(len(group)), failures=str(len(group)), errors="0"
        )
        for f in group:
            case = ET.SubElement(
                suite,
                "testcase",
                name=f"{f.code} {f.name}".strip(),
                classname=shown.replace("/", "."),
                file=shown,
                line=str(f.line),
            )
            failure = ET.SubElement(case, "failure", message=f.message, type=f.severity)
            failure.text = f"{shown}:{f.line}:{f.column}: {f.code} {f.message}"
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _byte_column(source: SourceFile | None, line: int, column: int) -> int:
    """reviewdog counts columns in UTF-8 bytes; ours count characters."""
    if source is None or line < 1 or line > len(source.line_starts):
        return column
    return len(source.line_text(line)[: column - 1].encode("utf-8", "surrogatepass")) + 1


def rdjson_log(
    findings: list[Finding], *, docs_url: str | None = None, sources: dict[str, SourceFile] | None = None
) -> dict[str, Any]:
    texts = SourceCache(sources)
    diagnostics = []
    for f in findings:
        source = texts.get(f.path) if f.start >= 0 else None

        def position(line: int, column: int, source: SourceFile | None = source) -> dict[str, int]:
            return {"line": line, "column": _byte_column(source, line, column)}

        diagnostic: dict[str, Any] = {
            "message": f.message,
            "location": {
                "path": _shown_path(f.path),
                "range": {"start": position(f.line, f.column), "end": position(f.end_line, f.end_column)},
            },
            "severity": "ERROR" if f.severity == "error" else "WARNING",
            "code": {"value": f.code},
        }
        url = rule_url(f.code, docs_url)
        if url:
            diagnostic["code"]["url"] = url
        if f.fix is not None and f.fix.applies(False):
            suggestions = []
            for e in f.fix.edits:
                if os.path.abspath(e.path) != os.path.abspath(f.path):
                    continue  # reviewdog suggests changes to the file of the finding only
                line, column, end_line, end_column = edit_positions(e, texts)
                if line > 0:
                    where = {"start": position(line, column), "end": position(end_line, end_column)}
                    suggestions.append({"range": where, "text": e.content})
            if suggestions:
                diagnostic["suggestions"] = suggestions
        diagnostics.append(diagnostic)
    return {"source": {"name": "targetcurves"}, "severity": "WARNING", "diagnostics": diagnostics}


def render_pylint(findings: list[Finding]) -> str:
    return "".join(f"{_shown_path(f.path)}:{f.line}: [{f.code}] {f.message}\n" for f in findings)


#: the formats whose text is a concatenation of one piece per finding, written as they come
STREAMED = ("full", "concise", "github", "pylint", "json")


def write(
    findings: Iterable[Finding],
    output_format: str,
    stream: TextIO,
    *,
    unsafe: bool = False,
    color: bool = False,
    successful: bool = True,
    sources: dict[str, SourceFile] | None = None,
    docs_url: str | None = None,
) -> None:
    """Write the findings in a format to `stream`; the formats in STREAMED take any iterable
    and write piece by piece, the others need the list."""
    if output_format == "full":
        for block in stream_full(findings, unsafe=unsafe, color=color, sources=sources):
            stream.write(block)
    elif output_format == "concise":
        paint = _Paint(color)
        for f in findings:
            stream.write(_concise_line(f, paint) + "\n")
    elif output_format == "github":
        for f in findings:
            stream.write(render_github([f]))
    elif output_format == "pylint":
        for f in findings:
            stream.write(render_pylint([f]))
    elif output_format == "json":
        for piece in stream_json(findings, docs_url=docs_url, sources=sources):
            stream.write(piece)
    else:
        stream.write(
            render(
                list(findings),
                output_format,
                unsafe=unsafe,
                color=color,
                successful=successful,
                sources=sources,
                docs_url=docs_url,
            )
        )


def render(
    findings: list[Finding],
    output_format: str,
    *,
    unsafe: bool = False,
    color: bool = False,
    successful: bool = True,
    sources: dict[str, SourceFile] | None = None,
    docs_url: str | None = None,
) -> str:
    if output_format == "full":
        return render_full(findings, unsafe=unsafe, color=color, sources=sources)
    if output_format == "concise":
        return render_concise(findings, color=color)
    if output_format == "json":
        return render_json(findings, docs_url=docs_url, sources=sources)
    if output_format == "sarif":
        return render_sarif(findings, successful=successful, docs_url=docs_url, sources=sources)
    if output_format == "github":
        return render_github(findings)
    if output_format == "gitlab":
        return json.dumps(gitlab_items(findings, sources=sources), indent=2, ensure_ascii=False) + "\n"
    if output_format == "junit":
        return render_junit(findings)
    if output_format == "rdjson":
        return json.dumps(rdjson_log(findings, docs_url=docs_url, sources=sources), indent=2, ensure_ascii=False) + "\n"
    if output_format == "pylint":
        return render_pylint(findings)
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
    hidden = sum(
        1 for f in findings if f.fix is not None and not _fixable(f, unsafe) and f.fix.applicability == "unsafe"
    )
    notes = []
    if fixable:
        notes.append(f"{fixable} fixable with `--fix{' --unsafe-fixes' if unsafe else ''}`")
    if hidden:
        notes.append(f"{hidden} more with `--fix --unsafe-fixes`")
    if notes:
        text += " (" + ", ".join(notes) + ")"
    return text + "."
