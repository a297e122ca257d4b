"""The language server: pulled diagnostics: `textDocument/diagnostic` and `workspace/diagnostic`."""

from __future__ import annotations

import asyncio

from lsprotocol import types

from ..base import NAME, TargetcurvesServer


async def document_diagnostic(
    ls: TargetcurvesServer, params: types.DocumentDiagnosticParams
) -> types.DocumentDiagnosticReport:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    result_id = f"{doc.version}:{id(state)}"
    if params.previous_result_id == result_id:
        return types.RelatedUnchangedDocumentDiagnosticReport(result_id=result_id)
    return types.RelatedFullDocumentDiagnosticReport(items=ls.diagnostics_of(doc, state), result_id=result_id)


async def workspace_diagnostic(
    ls: TargetcurvesServer, params: types.WorkspaceDiagnosticParams
) -> types.WorkspaceDiagnosticReport:
    from ..workspace import workspace_reports

    folders = [f.uri for f in ls.workspace.folders.values()] or (
        [ls.workspace.root_uri] if ls.workspace.root_uri else []
    )
    loop = asyncio.get_running_loop()
    open_paths = {doc.path for doc in ls.open.values() if doc.path}
    reports = await loop.run_in_executor(
        ls.linter, workspace_reports, folders, ls.options, ls.encoding, ls.docs, open_paths
    )
    return types.WorkspaceDiagnosticReport(items=reports)


def register(server: TargetcurvesServer) -> None:
    server.feature(
        types.TEXT_DOCUMENT_DIAGNOSTIC,
        types.DiagnosticOptions(identifier=NAME, inter_file_dependencies=True, workspace_diagnostics=True),
    )(document_diagnostic)
    server.feature(types.WORKSPACE_DIAGNOSTIC)(workspace_diagnostic)
