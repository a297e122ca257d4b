"""The language server: initialize, initialized, shutdown and the server's status (`targetcurves/status`)."""

from __future__ import annotations

import sys
from typing import Any

from lsprotocol import types

from ... import __version__
from ..base import STATUS_REQUEST, WATCHED, TargetcurvesServer


def initialize(ls: TargetcurvesServer, params: types.InitializeParams) -> None:
    ls.apply_settings(params.initialization_options)
    text = params.capabilities.text_document
    ls.pull = bool(text is not None and text.diagnostic is not None)
    code_action = text.code_action if text is not None else None
    resolve = code_action.resolve_support if code_action is not None else None
    ls.resolves_edits = bool(resolve is not None and "edit" in resolve.properties)


async def initialized(ls: TargetcurvesServer, params: types.InitializedParams) -> None:
    ls.log(
        f"targetcurves {__version__} language server ready (positions in {ls.encoding}, "
        f"diagnostics {'pulled' if ls.pull else 'pushed'})"
    )
    workspace = ls.client_capabilities.workspace
    watched = workspace.did_change_watched_files if workspace is not None else None
    if watched is not None and watched.dynamic_registration:
        # configuration files and the files documents include change outside the editor
        watchers = [types.FileSystemWatcher(glob_pattern=f"**/{pattern}") for pattern in WATCHED]
        registration = types.Registration(
            id="targetcurves-watched-files",
            method=types.WORKSPACE_DID_CHANGE_WATCHED_FILES,
            register_options=types.DidChangeWatchedFilesRegistrationOptions(watchers=watchers),
        )
        try:
            await ls.client_register_capability_async(types.RegistrationParams(registrations=[registration]))
        except Exception as error:  # the client refused: it watches what it watches
            ls.log(f"could not register file watching: {error}", types.MessageType.Warning)
            return
        ls.log("watching configuration and included files for changes")


def shutdown(ls: TargetcurvesServer, params: None) -> None:
    for task in ls._pending.values():
        task.cancel()
    ls.linter.shutdown(wait=False, cancel_futures=True)
    ls.log("targetcurves language server shutting down")


def status(ls: TargetcurvesServer, params: Any) -> dict[str, Any]:
    return {
        "version": __version__,
        "positionEncoding": ls.encoding,
        "pull": ls.pull,
        "open": sorted(ls.open),
        "modules": sorted({name.split(".")[0] for name in sys.modules}),
    }


def register(server: TargetcurvesServer) -> None:
    server.feature(types.INITIALIZE)(initialize)
    server.feature(types.INITIALIZED)(initialized)
    server.feature(types.SHUTDOWN)(shutdown)
    server.feature(STATUS_REQUEST)(status)
