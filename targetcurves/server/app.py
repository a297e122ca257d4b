"""The language server, wired: the server (server/base.py) with every request family's handlers
(server/requests/), and `serve`."""

from __future__ import annotations

import asyncio
import gc
import logging
import sys
import threading

from lsprotocol import types

from .base import GuardedReader, TargetcurvesServer
from .requests import register_all

server = TargetcurvesServer()
register_all(server)


def serve(tcp: tuple[str, int] | None = None) -> None:
    # The thousands of classes of lsprotocol and pygls live as long as the server: out of the
    # collector's sight, a lint (which allocates a great deal) does not pay to scan them again.
    gc.freeze()
    if tcp is not None:
        server.start_tcp(*tcp)
        return
    _serve_stdio()


def _serve_stdio() -> None:
    """pygls's stdio loop (`start_io`) reading through the GuardedReader."""
    from pygls.io_ import StdoutWriter, run_async

    stop = server._stop_event = threading.Event()
    reader = GuardedReader(sys.stdin.buffer, server.thread_pool, lambda text: server.log(text, types.MessageType.Error))
    server.protocol.set_writer(StdoutWriter(sys.stdout.buffer))
    try:
        asyncio.run(
            run_async(
                stop_event=stop,
                reader=reader,
                protocol=server.protocol,
                logger=logging.getLogger("pygls.server"),
                error_handler=server.report_server_error,
            )
        )
    except BrokenPipeError:
        pass  # the client is gone
    except (KeyboardInterrupt, SystemExit):
        pass
    finally:
        server.shutdown()
