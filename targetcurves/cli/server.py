"""`targetcurves server`: the language server, over standard input and output (or `--tcp`).

Needs the `lsp` extra (pygls); pygls is imported here only, so other commands never load it.
"""

from __future__ import annotations

import argparse

from . import EXIT_OK, UsageError


def _address(text: str) -> tuple[str, int]:
    host, _, port = text.rpartition(":")
    if not port.isdigit() or not 0 < int(port) < 65536:
        raise argparse.ArgumentTypeError(f"expected HOST:PORT (a port from 1 to 65535), not {text!r}")
    return host or "127.0.0.1", int(port)


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--stdio", action="store_true", help="talk over standard input and output (the default)")
    parser.add_argument("--tcp", metavar="HOST:PORT", type=_address, help="listen on a TCP address instead")
    parser.add_argument(
        "--check",
        action="store_true",
        help="check that the server can start (its dependencies are installed), and exit",
    )


def run(args: argparse.Namespace) -> int:
    try:
        import lsprotocol  # noqa: F401
        import pygls  # noqa: F401
    except ImportError as error:
        raise UsageError(
            f"the language server needs pygls and lsprotocol ({error}): pip install 'targetcurves[lsp]'"
        ) from None
    if args.stdio and args.tcp:
        raise UsageError("give --stdio or --tcp, not both")
    if args.check:
        from importlib.metadata import version

        print(f"targetcurves server: ready (pygls {version('pygls')}, lsprotocol {version('lsprotocol')})")
        return EXIT_OK
    from ..server.app import serve

    serve(args.tcp)
    return EXIT_OK
