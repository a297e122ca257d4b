"""`targetcurves eval FILE [--curve NAME] (--at X [X ...] | --range A B [--samples N])`.

Prints the curve's outputs at the inputs (`--format table`, the default; `json`:
`{"curve": NAME, "input": [...], "output": [...]}`; `csv`). `--curve` may be left out when the
file has one curve; it takes the dotted path or a unique last part of it (cli/curves.py
`resolve_curve`, as `plot` does). A name the file lacks is a usage error (exit 2) that lists
the file's curves; a file without curves is exit 1 (as for `curves` and `plot`); a curve with
error-level findings cannot be evaluated: its findings are printed and the exit code is 1, as
`lint` would give; a curve that lacks what a failed include holds is exit 2 (the file could not
be read whole). Warnings of a usable curve go to standard error.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from typing import TYPE_CHECKING, Any

from ..facts.spacing import evenly_spaced
from . import EXIT_FINDINGS, UsageError
from .common import print_diagnostics
from .curvefiles import add_include_root, label, listing, no_curves, print_table, read_file_curves, resolve_curve

if TYPE_CHECKING:  # pragma: no cover
    from ..curves.reader import CurveRecord

#: The most inputs `--range A B --samples N` evaluates at (as `plot`'s --samples).
MAX_SAMPLES = 1_000_000

# argparse takes `-1e3` for an option (it knows only `-1` and `-1.5` as negative numbers).
_NEGATIVE_NUMBER = re.compile(r"^-(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?$")


def configure(parser: argparse.ArgumentParser) -> None:
    parser._negative_number_matcher = _NEGATIVE_NUMBER  # a private hook, stable since argparse began
    parser.add_argument("input", metavar="FILE", help="a Targetware file")
    parser.add_argument(
        "--curve", metavar="NAME", help="the curve's dotted path (`targetcurves curves FILE` lists them)"
    )
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--at", nargs="+", type=float, metavar="X", help="inputs to evaluate at")
    where.add_argument("--range", nargs=2, type=float, metavar=("A", "B"), help="evenly spaced inputs from A to B")
    parser.add_argument(
        "--samples", type=int, default=11, metavar="N", help="number of inputs with --range (default: 11)"
    )
    parser.add_argument(
        "--format", choices=("table", "json", "csv"), default="table", help="output format (default: table)"
    )
    add_include_root(parser)


def inputs(args: argparse.Namespace) -> list[float]:
    if args.at is not None:
        xs = list(args.at)
    else:
        if not 1 <= args.samples <= MAX_SAMPLES:
            raise UsageError(f"--samples must be between 1 and {MAX_SAMPLES:,}")
        a, b = args.range
        n = args.samples
        xs = evenly_spaced(a, b, n)
    if not all(math.isfinite(x) for x in xs):
        raise UsageError("the inputs must be finite numbers")
    return xs


def choose(records: list[CurveRecord], name: str | None, path: str) -> CurveRecord:
    """The record the user asked for, or a UsageError that lists what the file has."""
    if name is None:
        if len(records) == 1:
            return records[0]
        names = listing([r.path for r in records])
        raise UsageError(f"{path} has {len(records)} curves; choose one with --curve: {names}")
    wanted = resolve_curve(name, [r.path for r in records], path)
    return next(r for r in records if r.path == wanted)


def run(args: argparse.Namespace) -> int:
    xs = inputs(args)
    found = read_file_curves(args.input, args)
    if isinstance(found, int):
        return found
    if not found.records:
        return no_curves(args.input)
    record = choose(found.records, args.curve, args.input)
    lacking = found.lacking.get(record.path)
    if lacking is not None:
        print(
            f"targetcurves: the curve `{label(record.path)}` cannot be evaluated: it lacks what an include "
            f"that failed holds ({lacking.filename}:{lacking.line}:{lacking.column}, above)",
            file=sys.stderr,
        )
        return EXIT_FINDINGS
    if not record.usable:
        print(f"targetcurves: the curve `{label(record.path)}` cannot be evaluated:", file=sys.stderr)
        print_diagnostics(record.errors)
        return EXIT_FINDINGS
    if record.warnings:
        print_diagnostics(record.warnings, full=False)
    import numpy as np

    curve = record.to_curve()  # usable: the rules' word, which the evaluator keeps
    try:
        with np.errstate(all="ignore"):  # an overflow is the ValueError below, not a warning
            values = curve(np.asarray(xs, dtype=float))
    except ValueError as error:  # a behaviour takes the values beyond the floats there (which input, why)
        raise UsageError(f"cannot evaluate `{label(record.path)}`: {error}") from None
    outputs = [_number(v) for v in values] if values.ndim == 1 else [[_number(v) for v in row] for row in values]
    write(args.format, record.path, xs, outputs)
    return found.status  # an include that failed is an error finding, though this curve is fine


def _number(value: Any) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def write(form: str, name: str, xs: list[float], outputs: list[Any]) -> None:
    if form == "json":
        json.dump({"curve": name, "input": xs, "output": outputs}, sys.stdout)
        sys.stdout.write("\n")
        return
    scalar = not outputs or not isinstance(outputs[0], list)
    header = ["input", "output"] if scalar else ["input", *(f"output_{d}" for d in range(1, len(outputs[0]) + 1))]
    rows = [[_text(x), *([_text(y)] if scalar else [_text(v) for v in y])] for x, y in zip(xs, outputs, strict=True)]
    if form == "csv":
        import csv

        writer = csv.writer(sys.stdout, lineterminator="\n")
        writer.writerow(header)
        writer.writerows(rows)
        return
    print_table([tuple(header), *map(tuple, rows)], right_aligned=set(range(len(header))))


def _text(value: float | None) -> str:
    return "nan" if value is None else repr(value)
