"""What the commands that read a file's curves share (`curves`, `eval`, `plot`;
docs/curves.md, "Curves in files"):

- reading a file's curves (`read_file_curves`) with the configuration `lint` reads
  (`common.configuration`: its include roots): a file that cannot be read (TC902: missing, a
  folder, a FIFO or a device, too large) is exit 2, one that does not parse (TC001) exit 1; an
  include that failed is reported and the rest goes on (exit 1 at the end, an error finding):
  the curves that lack what it holds (`Loaded.failure_in`) are unusable, the others are used;
- one resolution of curve names (`resolve_curve`): the dotted path, in any spelling that
  `parse_path` reads, or a unique last part of it (`deflection` for `parts.1.deflection`);
- one way of saying that a file has no curves (`no_curves`): a message, exit 1.

A module of its own, so that no subcommand imports another.
"""

from __future__ import annotations

import argparse
import difflib
import sys
from collections.abc import Container, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from . import EXIT_FINDINGS, EXIT_OK, UsageError, exit_status
from .common import add_configuration, configuration, print_diagnostics

if TYPE_CHECKING:  # pragma: no cover
    from ..core.diagnostics import Diagnostic
    from ..curves.reader import CurveRecord

#: How the file itself is shown when it is a curve (its dotted path is empty).
FILE_CURVE_LABEL = "(the file)"


def add_include_root(parser: argparse.ArgumentParser) -> None:
    """`--include-root` (over the configuration's `include-roots`), `--config`, `--isolated`."""
    parser.add_argument(
        "--include-root",
        action="append",
        default=[],
        metavar="DIR",
        help="a folder to resolve includes against (repeatable; added to the configuration's include-roots)",
    )
    add_configuration(parser)


@dataclass
class FileCurves:
    """The curves of one file, read."""

    records: list[CurveRecord] = field(default_factory=list)
    #: curve path -> the include error whose entries the curve lacks (it is unusable)
    lacking: dict[str, Diagnostic] = field(default_factory=dict)

    #: EXIT_FINDINGS when an error-level finding was reported while reading (an include failed)
    status: int = EXIT_OK

    def usable(self, record: CurveRecord) -> bool:
        return record.usable and record.path not in self.lacking


def read_file_curves(path: str, args: argparse.Namespace) -> FileCurves | int:
    """The curves of a file, read with its configuration (`args`: --include-root, --config,
    --isolated); or the exit code after reporting why the file can't be read."""
    from ..curves.reader import read_curves
    from ..data.loader import Loader

    settings = configuration(args, path)
    loaded = Loader(settings.include_roots, None, settings.allow_outside_roots).load(path)
    if loaded.read_error is not None or (loaded.errors and not loaded.documents):
        print_diagnostics(loaded.errors)
        return exit_status(loaded.errors)
    found = FileCurves(read_curves(loaded.table))
    if loaded.errors:  # includes that failed: what does not depend on them goes on
        found.status = exit_status(loaded.errors)
        print_diagnostics(loaded.errors)
        for record in found.records:
            failure = loaded.failure_in(record.table)
            if failure is not None:
                found.lacking[record.path] = failure
        print(
            f"targetcurves: warning: {path}: an include failed (above); "
            f"{len(found.lacking)} of {len(found.records)} curves lack what it holds and cannot be used",
            file=sys.stderr,
        )
    return found


def no_curves(path: str) -> int:
    """What `curves`, `eval` and `plot` say of a file without curves: one message, exit 1."""
    print(f"{path}: no curves (a curve is a table with `input` or `output`)", file=sys.stderr)
    return EXIT_FINDINGS


#: Most curves a message lists by name.
LISTED = 20


def listing(names: list[str]) -> str:
    shown = ", ".join(label(n) for n in names[:LISTED])
    return shown + (f" and {len(names) - LISTED} more" if len(names) > LISTED else "")


def resolve_curve(wanted: str, names: list[str], file: str) -> str:
    """The curve `wanted` names among `names`: its dotted path (in any spelling parse_path
    reads: `parts[1].rotation`, `fx."muzzle flash"`), or a unique last part of it. A name
    that fits several, or none, is a UsageError saying which, or what the file has."""
    from ..curves.reader import format_path, parse_path

    if wanted in names:
        return wanted
    try:
        canonical = format_path(parse_path(wanted))
    except ValueError:
        canonical = wanted
    if canonical in names:
        return canonical
    ends = [n for n in names if n.endswith("." + canonical)]
    if len(ends) == 1:
        return ends[0]
    if ends:
        raise UsageError(f"`{wanted}` names several curves of {file}: {listing(ends)}; give the whole path")
    # a suggestion from the whole paths and from their last parts (`deflect` -> parts.1.deflection)
    candidates = {n: n for n in names if n} | {n.rsplit(".", 1)[-1]: n for n in names if "." in n}
    close = difflib.get_close_matches(wanted, list(candidates), n=1)
    hint = f" (did you mean `{candidates[close[0]]}`?)" if close else ""
    raise UsageError(f"no curve `{wanted}` in {file}{hint}; its curves: {listing(names)}")


def label(path: str) -> str:
    return path if path else FILE_CURVE_LABEL


def print_table(rows: Sequence[Sequence[str]], right_aligned: Container[int] = frozenset()) -> None:
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    for row in rows:
        cells = [
            cell.rjust(w) if i in right_aligned else cell.ljust(w)
            for i, (cell, w) in enumerate(zip(row, widths, strict=True))
        ]
        print("  ".join(cells).rstrip())
