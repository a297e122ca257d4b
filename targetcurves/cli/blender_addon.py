"""`targetcurves blender-addon -o targetcurves_blender.zip`: write the Blender add-on as a zip for
Blender's Preferences › Add-ons › Install (docs/blender.md).

Exit 0 when the zip was written, 2 when it could not be.
"""

from __future__ import annotations

import argparse
import sys

from . import EXIT_ERROR, EXIT_OK

DEFAULT_OUTPUT = "targetcurves_blender.zip"


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "-o",
        "--output",
        default=DEFAULT_OUTPUT,
        metavar="ZIP",
        help=f"where to write the zip (default: {DEFAULT_OUTPUT})",
    )


def run(args: argparse.Namespace) -> int:
    from ..blender.package import addon_zip
    from ..core.fileio import write_atomic

    try:
        write_atomic(args.output, addon_zip())
    except OSError as error:
        print(f"targetcurves: error: cannot write {args.output}: {error.strerror or error}", file=sys.stderr)
        return EXIT_ERROR
    print(f"wrote {args.output}: install it in Blender with Preferences > Add-ons > Install")
    return EXIT_OK
