"""`targetcurves curves FILE`: list the curves of a file with their points, dimension,
interpolation, behaviours and whether they can be evaluated.

Exit 0 when the file could be read (unusable curves are listed as such: `lint` is the command
that fails on them), 2 when it could not.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Container, Sequence

from . import EXIT_ERROR, EXIT_OK
from .common import print_diagnostics

#: How the file itself is shown when it is a curve (its dotted path is empty).
FILE_CURVE_LABEL = "(the file)"


def configure(parser) -> None:
    parser.add_argument("input", metavar="FILE", help="a Targetware file")
    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format (default: text)")
    add_include_root(parser)


def add_include_root(parser) -> None:
    parser.add_argument(
        "--include-root", action="append", default=[], metavar="DIR", help="a folder to resolve includes against (repeatable)"
    )


def load_records(path: str, include_roots) -> list | int:
    """The curves of a file, read; or the exit code after reporting why the file can't be read."""
    from ..curvereader import read_curves
    from ..loader import Loader

    loaded = Loader(include_roots).load(path)
    if loaded.errors:
        print_diagnostics(loaded.errors)
        return EXIT_ERROR
    return read_curves(loaded.table)


def label(path: str) -> str:
    return path if path else FILE_CURVE_LABEL


def interpolation_summary(record) -> str:
    """`linear`, `bezier`, or `mixed (bezier, step)` for a per-point table."""
    if isinstance(record.interpolation, str):
        return record.interpolation
    methods = sorted({m for m in record.segment_interpolation if isinstance(m, str)})
    if len(methods) == 1:
        return methods[0]
    return f"mixed ({', '.join(methods)})" if methods else "-"


def status(record) -> str:
    codes = sorted({d.code for d in record.errors})
    if codes:
        return "unusable: " + ", ".join(codes)
    warnings = sorted({d.code for d in record.warnings})
    return "ok" + (f" (warnings: {', '.join(warnings)})" if warnings else "")


def run(args) -> int:
    records = load_records(args.input, args.include_root)
    if isinstance(records, int):
        return records
    if args.format == "json":
        json.dump([_json_entry(r) for r in records], sys.stdout, indent=2, ensure_ascii=False)
        sys.stdout.write("\n")
        return EXIT_OK
    if not records:
        print(f"{args.input}: no curves (a curve is a table with `input` or `output`)", file=sys.stderr)
        return EXIT_OK
    rows = [("CURVE", "POINTS", "DIM", "INTERPOLATION", "PRE", "POST", "STATUS")]
    for r in records:
        rows.append(
            (
                label(r.path),
                _count(r.point_count),
                _count(r.dimension),
                interpolation_summary(r),
                r.pre,
                r.post,
                status(r),
            )
        )
    print_table(rows, right_aligned={1, 2})
    return EXIT_OK


def _count(value) -> str:
    return "?" if value is None else str(value)


def print_table(rows: Sequence[Sequence[str]], right_aligned: Container[int] = frozenset()) -> None:
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    for row in rows:
        cells = [cell.rjust(w) if i in right_aligned else cell.ljust(w) for i, (cell, w) in enumerate(zip(row, widths, strict=True))]
        print("  ".join(cells).rstrip())


def _json_entry(record) -> dict:
    return {
        "curve": record.path,
        "points": record.point_count,
        "dimension": record.dimension,
        "interpolation": record.interpolation if isinstance(record.interpolation, str) else [
            m if isinstance(m, str) else None for m in record.interpolation
        ],
        "pre": record.pre,
        "post": record.post,
        "usable": record.usable,
        "findings": [
            {
                "code": d.code,
                "name": d.name,
                "severity": d.severity,
                "message": d.message,
                "filename": d.filename,
                "location": {"row": d.line, "column": d.column},
            }
            for d in record.diagnostics
        ],
    }
