"""`targetcurves eval FILE [--curve NAME] (--at X [X ...] | --range A B [--samples N])`.

Prints the curve's outputs at the inputs (`--format table`, the default; `json`:
`{"curve": NAME, "input": [...], "output": [...]}`; `csv`). `--curve` may be left out when the
file has one curve. A name the file lacks is a usage error (exit 2) that lists the file's
curves; a curve with error-level findings cannot be evaluated: its findings are printed and the
exit code is 1, as `lint` would give. Warnings of a usable curve go to standard error.
"""

from __future__ import annotations

import contextlib
import json
import math
import re
import sys

from . import EXIT_FINDINGS, EXIT_OK, UsageError
from .common import print_diagnostics
from .curves import add_include_root, label, load_records, print_table

#: Most curves a usage error lists by name.
LISTED = 20


# argparse takes `-1e3` for an option (it knows only `-1` and `-1.5` as negative numbers).
_NEGATIVE_NUMBER = re.compile(r"^-(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?$")


def configure(parser) -> None:
    parser._negative_number_matcher = _NEGATIVE_NUMBER  # a private hook, stable since argparse began
    parser.add_argument("input", metavar="FILE", help="a Targetware file")
    parser.add_argument("--curve", metavar="NAME", help="the curve's dotted path (`targetcurves curves FILE` lists them)")
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--at", nargs="+", type=float, metavar="X", help="inputs to evaluate at")
    where.add_argument("--range", nargs=2, type=float, metavar=("A", "B"), help="evenly spaced inputs from A to B")
    parser.add_argument("--samples", type=int, default=11, metavar="N", help="number of inputs with --range (default: 11)")
    parser.add_argument("--format", choices=("table", "json", "csv"), default="table", help="output format (default: table)")
    add_include_root(parser)


def inputs(args) -> list[float]:
    if args.at is not None:
        xs = list(args.at)
    else:
        if args.samples < 1:
            raise UsageError("--samples must be at least 1")
        a, b = args.range
        n = args.samples
        xs = [a] if n == 1 else [a + (b - a) * i / (n - 1) for i in range(n)]
        if n > 1:
            xs[-1] = b
    if not all(math.isfinite(x) for x in xs):
        raise UsageError("the inputs must be finite numbers")
    return xs


def choose(records: list, name: str | None, path: str):
    """The record the user asked for, or a UsageError that lists what the file has."""
    from ..curvereader import format_path, parse_path

    if not records:
        raise UsageError(f"{path} has no curves (a curve is a table with `input` or `output`)")
    names = [r.path for r in records]
    shown = ", ".join(label(n) for n in names[:LISTED]) + (f" and {len(names) - LISTED} more" if len(names) > LISTED else "")
    if name is None:
        if len(records) == 1:
            return records[0]
        raise UsageError(f"{path} has {len(records)} curves; choose one with --curve: {shown}")
    wanted = name
    with contextlib.suppress(ValueError):
        wanted = format_path(parse_path(name))
    for record in records:
        if record.path in (name, wanted):
            return record
    from ..didyoumean import suggest

    suggestion = suggest(name, [n for n in names if n])[0]
    hint = f" (did you mean `{suggestion}`?)" if suggestion else ""
    raise UsageError(f"no curve `{name}` in {path}{hint}; its curves: {shown}")


def run(args) -> int:
    xs = inputs(args)
    records = load_records(args.input, args.include_root)
    if isinstance(records, int):
        return records
    record = choose(records, args.curve, args.input)
    if not record.usable:
        print(f"targetcurves: the curve `{label(record.path)}` cannot be evaluated:", file=sys.stderr)
        print_diagnostics(record.errors)
        return EXIT_FINDINGS
    if record.warnings:
        print_diagnostics(record.warnings, full=False)
    import numpy as np

    curve = record.to_curve()
    values = curve(np.asarray(xs, dtype=float))
    outputs = [_number(v) for v in values] if values.ndim == 1 else [[_number(v) for v in row] for row in values]
    write(args.format, record.path, xs, outputs)
    return EXIT_OK


def _number(value) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def write(form: str, name: str, xs: list[float], outputs: list) -> None:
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
