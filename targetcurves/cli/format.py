"""`targetcurves format PATH...`: rewrite files in the canonical style (docs/style.md).

Files are found as `lint` finds them (folders searched for *.graphics, *.particles, *.curve,
*.curves; `exclude` and .gitignore honoured), formatted in parallel processes, and reported in
the order found. A file is written (atomically) only when it changes, and only after the result
has been parsed again and found to hold the same data and comments. A file that does not parse
is reported with its diagnostics and left as it is (exit 2); the others are still formatted.
`-` (or `--stdin-filename`) formats standard input to standard output.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING

from . import EXIT_ERROR, EXIT_FINDINGS, EXIT_OK, UsageError, exit_status

if TYPE_CHECKING:
    from ..rewrite.format import FormatOptions

#: One file to format: its absolute path, the name shown, its options, the mode.
_Job = tuple[str, str, "FormatOptions", str]

#: Below this much work, starting processes costs more than it saves.
_PARALLEL_FILES = 16
_PARALLEL_BYTES = 1_000_000


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "paths",
        nargs="*",
        metavar="PATH",
        help="files or folders to format (default: the current folder); - for standard input",
    )
    add = parser.add_argument
    add("--check", action="store_true", help="write nothing; exit 1 if a file would be reformatted")
    add("--diff", action="store_true", help="write nothing; print a unified diff of the changes, exit 1 if any")
    add(
        "--stdin-filename",
        metavar="NAME",
        help="the name of the file read from standard input (for messages and configuration)",
    )
    add("--line-length", type=int, metavar="N", help="the line length (default 100, or the configuration's)")
    add("--indent", metavar="INDENT", help='one level of indentation: "tab" or a number of spaces (default "tab")')
    add("--config", metavar="PATH", help="use this configuration file for every file")
    add("--isolated", action="store_true", help="read no configuration file")
    add("--force-exclude", action="store_true", help="apply `exclude` to files given by name too (for pre-commit)")
    parser.add_argument("-q", "--quiet", action="store_true", help="print no summary")


@dataclass(frozen=True, slots=True)
class _Outcome:
    display: str
    #: "unchanged", "changed" or "error"
    status: str
    message: str = ""
    diff: str = ""
    #: for an error: the exit status it gives (cli.exit_status: 1 for a syntax error, TC001;
    #: 2 for a file that cannot be read or written, or an internal error)
    exit: int = EXIT_ERROR


def run(args: argparse.Namespace) -> int:
    from ..lint.config import ConfigResolver  # lint's: every setting checked, as in every command
    from ..settings.format import FormatConfig, FormatConfigError
    from ..settings.project import ConfigError

    overrides = {}
    if args.line_length is not None:
        overrides["line-length"] = args.line_length
    if args.indent is not None:
        overrides["indent"] = int(args.indent) if args.indent.isdigit() else args.indent
    stdin = args.paths == ["-"] or (args.stdin_filename is not None and not args.paths)
    if "-" in args.paths and not stdin:
        raise UsageError("`-` (standard input) cannot be mixed with other paths")
    paths = args.paths or ["."]  # no path: the current folder, as `lint`
    try:
        resolver = ConfigResolver(config=args.config, isolated=args.isolated)
        formats = FormatConfig(resolver, overrides)
        if stdin:
            name = args.stdin_filename or "<stdin>"
            return _run_stdin(name, formats.for_file(args.stdin_filename or "stdin"), args)
        from ..settings.files import discover

        found = discover(paths, resolver, force_exclude=args.force_exclude or None)
        mode = "diff" if args.diff else "check" if args.check else "write"
        jobs = [(os.path.abspath(display), display, formats.for_file(display), mode) for display, _ in found.files]
    except (ConfigError, FormatConfigError) as error:
        raise UsageError(str(error)) from None
    from ..core.reading import io_error

    for display, message in found.problems:
        print(io_error(display, message).render(), file=sys.stderr)
    outcomes = _format_all(jobs)
    return _report(outcomes, mode, args.quiet, bool(found.problems))


def _format_all(jobs: list[_Job]) -> list[_Outcome]:
    size = 0
    for path, *_ in jobs:
        with contextlib.suppress(OSError):
            size += os.path.getsize(path)
    workers = min(os.cpu_count() or 1, len(jobs))
    if workers > 1 and (len(jobs) >= _PARALLEL_FILES or size >= _PARALLEL_BYTES):
        with ProcessPoolExecutor(max_workers=workers) as pool:
            # map keeps the order of the jobs: the report reads the same on every run
            return list(pool.map(_format_file, jobs, chunksize=max(1, len(jobs) // (workers * 4))))
    return [_format_file(job) for job in jobs]


def _format_file(job: _Job) -> _Outcome:
    from ..core.reading import io_error, read_bytes

    path, display, options, mode = job
    try:
        data = read_bytes(path)
    except (OSError, ValueError) as error:
        return _Outcome(display, "error", io_error(display, error).render())
    outcome = _format_bytes(data, display, options, mode == "diff")
    if outcome.status == "changed" and mode == "write":
        from ..core.fileio import ChangedError, write_atomic

        try:
            write_atomic(path, outcome.message, expected=data)
        except ChangedError as error:
            return _Outcome(display, "error", f"targetcurves: error: {display}: {error}")
        except OSError as error:
            return _Outcome(
                display, "error", f"targetcurves: error: {display}: cannot write: {error.strerror or error}"
            )
    if outcome.status == "changed":  # the new text stays here: only the diff travels back
        return _Outcome(display, "changed", diff=outcome.diff)
    return outcome


def _format_bytes(data: bytes, display: str, options: FormatOptions, want_diff: bool) -> _Outcome:
    """Format one file's bytes. A change carries the new text as `message` (and the diff)."""
    from ..core.diagnostics import ParseError
    from ..gate.verify import RewriteRefused, verify
    from ..rewrite.format import format_document
    from ..text.parser import parse

    try:
        document = parse(data, display)
    except ParseError as error:
        return _Outcome(display, "error", error.render(), exit=exit_status(error.diagnostics))
    text = format_document(document, options)
    if text.encode("utf-8") == data:
        return _Outcome(display, "unchanged")
    try:  # the rewrite gate: the layout only, and formatting the result again changes nothing
        verify(document, text, "layout", path=display, again=lambda t: format_document(parse(t, display), options))
    except RewriteRefused as refused:  # a bug in the formatter: never write what it would lose
        return _Outcome(
            display,
            "error",
            f"targetcurves: error: {display}: internal error: formatting would change more than the layout "
            f"({refused.reason}); the file is left as it is. Please report this.",
        )
    diff = _unified_diff(data.decode("utf-8", errors="replace"), text, display) if want_diff else ""
    return _Outcome(display, "changed", text, diff)


def _unified_diff(before: str, after: str, name: str) -> str:
    import difflib

    lines = difflib.unified_diff(before.splitlines(keepends=True), after.splitlines(keepends=True), name, name)
    out = []
    for line in lines:
        out.append(line)
        if not line.endswith(("\n", "\r")):
            out.append("\n\\ No newline at end of file\n")
    return "".join(out)


def _run_stdin(name: str, options: FormatOptions, args: argparse.Namespace) -> int:
    data = sys.stdin.buffer.read()
    outcome = _format_bytes(data, name, options, args.diff)
    if outcome.status == "error":
        print(outcome.message, file=sys.stderr)
        return outcome.exit
    changed = outcome.status == "changed"
    if args.diff:
        sys.stdout.write(outcome.diff)
    elif args.check:
        if changed:
            print(f"Would reformat: {name}")
    else:
        sys.stdout.flush()
        sys.stdout.buffer.write(outcome.message.encode("utf-8") if changed else data)
    return EXIT_FINDINGS if changed and (args.check or args.diff) else EXIT_OK


def _report(outcomes: list[_Outcome], mode: str, quiet: bool, problems: bool) -> int:
    changed = unchanged = failed = 0
    status = EXIT_ERROR if problems else EXIT_OK
    for outcome in outcomes:
        if outcome.status == "error":
            failed += 1
            status = max(status, outcome.exit)
            print(outcome.message, file=sys.stderr)
            print(file=sys.stderr)
        elif outcome.status == "changed":
            changed += 1
            if mode == "check":
                print(f"Would reformat: {outcome.display}")
            elif mode == "diff":
                sys.stdout.write(outcome.diff)
        else:
            unchanged += 1
    if not quiet:
        parts = []
        verb = "reformatted" if mode == "write" else "would be reformatted"
        if changed or not (unchanged or failed):
            parts.append(f"{_files(changed)} {verb}")
        if unchanged:
            parts.append(f"{_files(unchanged)} {'left unchanged' if mode == 'write' else 'already formatted'}")
        if failed:
            parts.append(f"{_files(failed)} could not be formatted")
        # with --diff, standard output is the patch alone
        print(", ".join(parts), file=sys.stderr if mode == "diff" else sys.stdout)
    if changed and mode != "write":
        status = max(status, EXIT_FINDINGS)
    return status


def _files(count: int) -> str:
    return f"{count} file{'s' if count != 1 else ''}"
