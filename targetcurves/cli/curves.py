"""`targetcurves curves FILE`: list the curves of a file with their points, dimension,
interpolation, behaviours and whether they can be evaluated.

Reading, naming and "no curves" are shared with `eval` and `plot` (`cli/curvefiles.py`).

Exit 0 when the file could be read (unusable curves are listed as such: `lint` is the command
that fails on them), 1 when it has no curves, 2 when it could not be read.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING, Any

from . import EXIT_FINDINGS, EXIT_OK
from .curvefiles import FileCurves, add_include_root, label, no_curves, print_table, read_file_curves

if TYPE_CHECKING:  # pragma: no cover
    from ..core.diagnostics import Diagnostic
    from ..curves.reader import CurveRecord


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("input", metavar="FILE", help="a Targetware file")
    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format (default: text)")
    add_include_root(parser)


def interpolation_summary(record: CurveRecord) -> str:
    """`linear`, `bezier`, or `mixed (bezier, step)` for a per-point table."""
    if isinstance(record.interpolation, str):
        return record.interpolation
    methods = sorted({m for m in record.segment_interpolation if isinstance(m, str)})
    if len(methods) == 1:
        return methods[0]
    return f"mixed ({', '.join(methods)})" if methods else "-"


def status(record: CurveRecord, lacking: Diagnostic | None = None) -> str:
    if lacking is not None:
        return f"unusable: {lacking.code} (an include it holds failed)"
    codes = sorted({d.code for d in record.errors})
    if codes:
        return "unusable: " + ", ".join(codes)
    warnings = sorted({d.code for d in record.warnings})
    return "ok" + (f" (warnings: {', '.join(warnings)})" if warnings else "")


def run(args: argparse.Namespace) -> int:
    found = read_file_curves(args.input, args)
    if isinstance(found, int):
        return found
    records = found.records
    if args.format == "json":
        entries = [_json_entry(r, found.lacking.get(r.path)) for r in records]
        json.dump(entries, sys.stdout, indent=2, ensure_ascii=False)
        sys.stdout.write("\n")
        return _status(found) if records else no_curves(args.input)
    if not records:
        return no_curves(args.input)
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
                status(r, found.lacking.get(r.path)),
            )
        )
    print_table(rows, right_aligned={1, 2})
    return _status(found)


def _status(found: FileCurves) -> int:
    """1 when a curve is unusable (an error-level finding) or an include failed, as in every
    command; warnings alone are 0."""
    unusable = any(not found.usable(record) for record in found.records)
    return max(found.status, EXIT_FINDINGS if unusable else EXIT_OK)


def _count(value: int | None) -> str:
    return "?" if value is None else str(value)


def _json_entry(record: CurveRecord, lacking: Diagnostic | None = None) -> dict[str, Any]:
    diagnostics = list(record.diagnostics) + ([lacking] if lacking is not None else [])
    return {
        "curve": record.path,
        "points": record.point_count,
        "dimension": record.dimension,
        "interpolation": record.interpolation
        if isinstance(record.interpolation, str)
        else [m if isinstance(m, str) else None for m in record.interpolation],
        "pre": record.pre,
        "post": record.post,
        "usable": record.usable and lacking is None,
        "findings": [
            {
                "code": d.code,
                "name": d.name,
                "severity": d.severity,
                "message": d.message,
                "filename": d.filename,
                "location": {"row": d.line, "column": d.column},
                "notes": list(d.notes),
            }
            for d in diagnostics
        ],
    }
