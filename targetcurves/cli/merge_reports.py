"""`targetcurves merge-reports REPORT...`: the reports of a sharded lint run, as one
(docs/lint.md#shards)."""

from __future__ import annotations

import argparse
import sys

from . import EXIT_OK, UsageError


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("reports", nargs="+", metavar="REPORT", help="JSON or SARIF reports of `lint --shard`")
    parser.add_argument(
        "-o", "--output", metavar="FILE", help="write the merged report here (default: standard output)"
    )


def run(args) -> int:
    from ..core.fileio import write_atomic
    from ..core.reading import cannot_read, read_text
    from ..core.source import DecodeError
    from ..lint.merging import MergeError, merge_reports

    reports = []
    for name in args.reports:
        try:
            reports.append((name, read_text(name)))
        except (OSError, ValueError) as error:
            raise UsageError(f"{name}: {cannot_read(error, 'the report')}") from None
        except DecodeError as error:
            raise UsageError(f"{name}: not a JSON or SARIF report ({error})") from None
    try:
        merged = merge_reports(reports)
    except MergeError as error:
        raise UsageError(str(error)) from None
    if args.output:
        try:
            write_atomic(args.output, merged)
        except OSError as error:
            raise UsageError(f"cannot write {args.output}: {error.strerror or error}") from None
    else:
        sys.stdout.write(merged)
    return EXIT_OK
