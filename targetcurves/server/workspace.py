"""`workspace/diagnostic`: the findings of every file of the workspace folders, as
`targetcurves lint FOLDER` finds them (its file discovery, configuration and cache)."""

from __future__ import annotations

import os
from collections import defaultdict

from lsprotocol import types

from ..core.reading import read_bytes
from ..core.source import decode_replacing
from ..lint.config import ConfigError
from ..lint.findings import Finding
from ..lint.runner import LintOptions, lint_paths
from .diagnostics import RulePages, path_uri, to_lsp
from .documents import LintSettings, LintState, uri_to_path
from .positions import LineIndex


def workspace_reports(
    folder_uris: list[str], options: LintSettings, encoding: str, docs: RulePages, skip: set[str]
) -> list[types.WorkspaceDocumentDiagnosticReport]:
    """A full report for each file with findings (the open documents in `skip` are reported
    by their own pulls)."""
    folders = [p for p in (uri_to_path(uri) for uri in folder_uris) if p is not None and os.path.isdir(p)]
    if not folders:
        return []
    lint_options = LintOptions(
        cache=True, jobs=1, config=options.config, isolated=options.isolated, overrides=dict(options.overrides)
    )
    try:
        report = lint_paths(folders, lint_options)
    except ConfigError:
        return []  # the open documents say what is wrong with the configuration
    by_file: dict[str, list[Finding]] = defaultdict(list)
    for finding in report.findings:
        by_file[os.path.abspath(finding.path)].append(finding)
    skipped = {os.path.realpath(p) for p in skip}
    reports: list[types.WorkspaceDocumentDiagnosticReport] = []
    for path, findings in sorted(by_file.items()):
        if os.path.realpath(path) in skipped:
            continue
        try:
            text = decode_replacing(read_bytes(path))
        except OSError:
            text = ""
        state = LintState(None, text, findings, None, None)
        uri = path_uri(path)
        items = to_lsp(state, path, uri, LineIndex(text, encoding), docs)
        reports.append(types.WorkspaceFullDocumentDiagnosticReport(uri=uri, items=items, version=None))
    return reports
