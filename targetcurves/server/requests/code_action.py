"""The language server: quick fixes, fix-all and noqa actions, resolved lazily or at once."""

from __future__ import annotations

from lsprotocol import types
from pygls.exceptions import JsonRpcContentModified

from .. import actions
from ..base import TargetcurvesServer
from ..changes import text_edits
from ..diagnostics import finding_range
from ..documents import same_file
from ..positions import LineIndex


def _overlaps(a: types.Range, b: types.Range) -> bool:
    def key(p: types.Position) -> tuple[int, int]:
        return p.line, p.character

    return key(a.start) <= key(b.end) and key(b.start) <= key(a.end)


async def code_action(ls: TargetcurvesServer, params: types.CodeActionParams) -> list[types.CodeAction]:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    if state.loaded is None:
        return []
    index = LineIndex(state.text, ls.encoding)
    only = params.context.only
    lsp_diagnostics = ls.diagnostics_of(doc, state)

    def wanted(kind: str) -> bool:
        return only is None or any(kind == k or kind.startswith(f"{k}.") for k in only)

    found: list[types.CodeAction] = []
    if wanted(types.CodeActionKind.QuickFix):
        for number, finding in enumerate(state.findings):
            if not same_file(finding.path, doc.lint_path):
                continue
            where = finding_range(finding, index, state.bom)
            if not _overlaps(where, params.range):
                continue
            diagnostic = lsp_diagnostics[number]
            if finding.fix is not None:
                unsafe = finding.fix.applicability != "safe"
                found.append(
                    types.CodeAction(
                        title=f"{finding.fix.message}{' (unsafe)' if unsafe else ''}",
                        kind=types.CodeActionKind.QuickFix,
                        diagnostics=[diagnostic],
                        is_preferred=not unsafe,
                        data={"uri": doc.uri, "version": doc.version, "action": "fix", "finding": number},
                    )
                )
            if finding.code not in actions.UNSILENCEABLE:
                found.append(
                    types.CodeAction(
                        title=f"Silence {finding.code} with `-- noqa: {finding.code}`",
                        kind=types.CodeActionKind.QuickFix,
                        diagnostics=[diagnostic],
                        data={"uri": doc.uri, "version": doc.version, "action": "noqa", "finding": number},
                    )
                )
    fixable = any(
        f.fix is not None and f.fix.applies(ls.options.unsafe_fixes) and same_file(f.path, doc.lint_path)
        for f in state.findings
    )
    if fixable:
        for kind in (types.CodeActionKind.SourceFixAll, actions.FIX_ALL_KIND, types.CodeActionKind.QuickFix):
            if wanted(kind) and (kind != types.CodeActionKind.QuickFix or found):
                found.append(
                    types.CodeAction(
                        title=actions.FIX_ALL_TITLE,
                        kind=actions.FIX_ALL_KIND
                        if kind != types.CodeActionKind.QuickFix
                        else types.CodeActionKind.QuickFix,
                        data={"uri": doc.uri, "version": doc.version, "action": "fixAll"},
                    )
                )
                break
    if not ls.resolves_edits:
        resolved = []
        for action in found:
            done = await _resolve(ls, action)
            if done.edit is not None:
                resolved.append(done)
        return resolved
    return found


async def code_action_resolve(ls: TargetcurvesServer, action: types.CodeAction) -> types.CodeAction:
    return await _resolve(ls, action)


async def _resolve(ls: TargetcurvesServer, action: types.CodeAction) -> types.CodeAction:
    data = action.data if isinstance(action.data, dict) else {}
    uri = data.get("uri")
    if uri not in ls.open:
        return action
    doc = ls.document(uri)
    if data.get("version") != doc.version:
        raise JsonRpcContentModified(
            f"{uri} changed since the action was offered (version {data.get('version')}, now {doc.version})"
        )
    state = await ls.linted(doc)
    path = doc.lint_path
    index = LineIndex(state.text, ls.encoding)
    try:
        kind = data.get("action")
        if kind == "fixAll":
            change = actions.fix_all_change(state, path, ls.options.unsafe_fixes)
            if change is None:
                return action
            for message in change.messages:
                ls.log(message, types.MessageType.Warning)
            edits = text_edits(index, state.body, change.text, state.bom)
        else:
            finding = state.findings[int(data.get("finding", -1))]
            change = (actions.fix_change if kind == "fix" else actions.noqa_change)(state, path, finding)
            edits = [
                types.TextEdit(range=index.range(e.start + state.bom, e.end + state.bom), new_text=e.text)
                for e in change.edits
            ]
    except actions.Refused as refusal:
        ls.tell(f"{action.title}: not applied, {refusal}")
        return action
    except (IndexError, ValueError):
        return action
    action.edit = types.WorkspaceEdit(
        document_changes=[
            types.TextDocumentEdit(
                text_document=types.OptionalVersionedTextDocumentIdentifier(uri=uri, version=doc.version),
                edits=edits,
            )
        ]
    )
    return action


def register(server: TargetcurvesServer) -> None:
    server.feature(
        types.TEXT_DOCUMENT_CODE_ACTION,
        types.CodeActionOptions(
            code_action_kinds=[types.CodeActionKind.QuickFix, types.CodeActionKind.SourceFixAll, actions.FIX_ALL_KIND],
            resolve_provider=True,
        ),
    )(code_action)
    server.feature(types.CODE_ACTION_RESOLVE)(code_action_resolve)
