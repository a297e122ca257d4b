"""`targetcurves convert IN --to FORMAT [-o OUT]`.

This first version converts a Targetware file to the document JSON form; the converter
registry (USD, curves JSON, the way back) plugs in here.
"""

from __future__ import annotations

import sys
from pathlib import Path

from . import EXIT_ERROR, EXIT_OK, UsageError
from .common import print_diagnostics


def configure(parser) -> None:
    parser.add_argument("input", metavar="IN", help="the file to convert")
    parser.add_argument("--to", required=True, metavar="FORMAT", help="output format: json")
    parser.add_argument("-o", "--output", metavar="OUT", help="output file (default: standard output)")
    parser.add_argument("--force", action="store_true", help="overwrite OUT if it exists")
    parser.add_argument("--include-root", action="append", default=[], metavar="DIR", help="a folder to resolve includes against (repeatable)")


def run(args) -> int:
    from ..diagnostics import ParseError
    from ..fileio import write_atomic
    from ..jsonform import dumps
    from ..loader import Loader

    if args.to != "json":
        raise UsageError(f"unknown output format `{args.to}` (known: json)")
    loaded = Loader(args.include_root).load(args.input)
    if loaded.errors:
        print_diagnostics(loaded.errors)
        return EXIT_ERROR
    try:
        text = dumps(loaded.table)
    except ParseError as error:
        print_diagnostics(error.diagnostics)
        return EXIT_ERROR
    if args.output:
        out = Path(args.output)
        if out.exists() and not args.force:
            raise UsageError(f"{out} exists; pass --force to overwrite it")
        write_atomic(out, text)
    else:
        sys.stdout.write(text)
    return EXIT_OK
