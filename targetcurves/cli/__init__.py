"""The `targetcurves` command: a thin shell over the library.

Each subcommand lives in its own module with `configure(parser)` and `run(args) -> int`; only
the module of the command being run is imported, so `lint` and `format` start without numpy,
usd-core or matplotlib. Exit codes follow ESLint and ruff, the same in every command (decided
by `exit_status` for findings): 0 clean (or warnings only), 1 an error-level finding (a syntax
error too) or a failed check, 2 bad usage, bad configuration, unreadable input (TC902),
internal error.
"""

from __future__ import annotations

import argparse
import atexit
import contextlib
import functools
import importlib
import os
import re
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import Any, NoReturn

from ..core.didyoumean import did_you_mean, suggest
from ..core.gcpause import StartUp

#: name -> (module, one-line help)
COMMANDS = {
    "lint": ("targetcurves.cli.lint", "check files for problems in their curves"),
    "format": ("targetcurves.cli.format", "rewrite files in the canonical style"),
    "convert": ("targetcurves.cli.convert", "convert between Targetware, JSON and USD"),
    "eval": ("targetcurves.cli.eval", "evaluate a curve at given inputs"),
    "curves": ("targetcurves.cli.curves", "list the curves of a file"),
    "plot": ("targetcurves.cli.plot", "draw curves with their knots, handles and behaviours"),
    "rule": ("targetcurves.cli.rule", "show the documentation of a lint rule"),
    "config-schema": ("targetcurves.cli.config_schema", "print the JSON Schema of the configuration"),
    "merge-reports": ("targetcurves.cli.merge_reports", "merge the JSON or SARIF reports of a sharded lint run"),
    "completion": ("targetcurves.cli.completion", "print a shell completion script (bash, zsh, fish)"),
    "server": ("targetcurves.cli.server", "run the language server for editors (LSP, needs the lsp extra)"),
    "blender-addon": ("targetcurves.cli.blender_addon", "write the Blender add-on as an installable zip"),
}

EXIT_OK, EXIT_FINDINGS, EXIT_ERROR = 0, 1, 2


def exit_status(findings: Iterable[Any]) -> int:
    """The exit status findings give, the same in every command (README, Exit codes): 2 when a
    file could not be read (TC902), 1 for an error-level finding (a syntax error is one), else
    0. Findings are Diagnostics or lint Findings: anything with `code` and `severity`."""
    from ..core.reading import IoError

    status = EXIT_OK
    for finding in findings:
        if finding.code == IoError.code:
            return EXIT_ERROR
        if finding.severity == "error":
            status = EXIT_FINDINGS
    return status


class UsageError(Exception):
    """Bad arguments or configuration: printed as `targetcurves: error: ...`, exit 2."""


def _version() -> str:
    from targetcurves import __version__

    return __version__


# compiled where it is used, on the first run that needs it (re keeps it): docs/lint.md#start-up-time
_INVALID_CHOICE = r"invalid choice: '(.*)' \(choose from (.*)\)\Z"


@functools.cache
def _columns() -> int:
    """The terminal's width as shutil.get_terminal_size finds it ($COLUMNS, then the terminal
    of standard output, else 80), asked once: argparse makes a formatter for every option."""
    try:
        columns = int(os.environ.get("COLUMNS", "0"))
    except ValueError:
        columns = 0
    if columns <= 0:
        try:
            columns = os.get_terminal_size(sys.__stdout__.fileno()).columns  # type: ignore[union-attr]
        except (AttributeError, ValueError, OSError):
            columns = 0
    return columns if columns > 0 else 80


class _Formatter(argparse.HelpFormatter):
    """argparse's help layout, the width found without importing shutil: argparse makes a
    formatter for every option added, and its own imports shutil (bz2, lzma, fnmatch: start-up
    time, docs/lint.md#start-up-time)."""

    def __init__(self, prog: str, indent_increment: int = 2, max_help_position: int = 24, width: int | None = None):
        super().__init__(prog, indent_increment, max_help_position, _columns() - 2 if width is None else width)


class _Parser(argparse.ArgumentParser):
    """argparse's parser, whose mistyped choices (a subcommand, `--animation bakd`) get a
    "did you mean" from the one did-you-mean of the project (core/didyoumean)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", _Formatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        found = re.compile(_INVALID_CHOICE, re.DOTALL).search(message)
        if found is not None:
            choices = [choice.strip().strip("'") for choice in found.group(2).split(",")]
            message += did_you_mean(suggest(found.group(1), choices)[0])
        super().error(message)


def _unknown_options(parser: argparse.ArgumentParser, words: list[str]) -> str:
    """argparse's "unrecognized arguments" message, with the option each mistyped one means."""
    options = {option.lstrip("-").replace("-", "_"): option for option in parser._option_string_actions}
    hints = []
    for word in words:
        name = word.split("=", 1)[0]
        if name.startswith("--"):
            meant = suggest(name.lstrip("-").replace("-", "_"), list(options))[0]
            if meant is not None:
                hints.append(f"`{name}`: did you mean `{options[meant]}`?")
    return "unrecognized arguments: " + " ".join(words) + "".join(f"; {hint}" for hint in hints)


def build_parser(command: str | None, *, every_command: bool = False, alone: bool = False) -> argparse.ArgumentParser:
    """The parser, with the options of `command` (or of every command: shell completion).
    `alone`: the arguments start with `command`, so the other commands' parsers are not made
    (only the top `--help` lists them, and it comes before a command)."""
    parser = _Parser(
        prog="targetcurves",
        description="Parse, lint, evaluate and convert the curves of Targetware configuration files.",
    )
    parser.add_argument("--version", action="version", version=f"targetcurves {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    # start-up time: docs/lint.md#start-up-time
    names = [command] if alone and command is not None and not every_command else list(COMMANDS)
    for name in names:
        module_name, help_text = COMMANDS[name]
        sub_parser = sub.add_parser(name, help=help_text, description=help_text[0].upper() + help_text[1:] + ".")
        if name == command or every_command:
            module = importlib.import_module(module_name)
            module.configure(sub_parser)
            sub_parser.set_defaults(_run=module.run)
    return parser


def broken_module(error: BaseException) -> str | None:
    """The project's module whose import raised `error` (None when no import of ours failed).

    Our own modules are imported unconditionally, so a broken one (a bad edit, a broken install)
    fails the run naming it, instead of leaving, say, the rules out and passing every file."""
    package = Path(__file__).resolve().parent.parent
    roots = {package: "targetcurves", package.parent / "converters": "targetcurves.converters"}
    if isinstance(error, SyntaxError) and error.filename:  # the module never ran: name it by its file
        named = _module_of(Path(error.filename), roots)
        if named is not None:
            return named
    found = None
    trace = error.__traceback__
    while trace is not None:  # the innermost module body of ours that was running
        frame = trace.tb_frame
        name = str(frame.f_globals.get("__name__", ""))
        if frame.f_code.co_name == "<module>" and (name == "targetcurves" or name.startswith("targetcurves.")):
            found = name
        trace = trace.tb_next
    return found


def _subcommand(parser: argparse.ArgumentParser, command: str | None) -> argparse.ArgumentParser:
    """The parser of `command` (the top one without a command)."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction) and command in action.choices:
            return action.choices[command]
    return parser


def _module_of(path: Path, roots: dict[Path, str]) -> str | None:
    resolved = path.resolve()
    for root, prefix in roots.items():
        if resolved.is_relative_to(root):
            parts = list(resolved.relative_to(root).with_suffix("").parts)
            if parts and parts[-1] == "__init__":
                parts.pop()
            return ".".join([prefix, *parts])
    return None


def main(argv: list[str] | None = None, *, start_up: StartUp | None = None) -> int:
    # Run as the command (argv None: the console script, `python -m targetcurves`, through
    # targetcurves/__main__.py, which made `start_up` before importing this): start-up pauses
    # the collector (core/gcpause.StartUp), and the process ends here (`_exit_now`). Called
    # with arguments (tests, other programs), the process is not ours: its collector is left
    # alone and the status is returned.
    if argv is not None:
        start_up = None  # not the command's process
    elif start_up is None:  # called as `main()` by another entry than targetcurves/__main__.py
        start_up = StartUp()
    try:
        status = _main(sys.argv[1:] if argv is None else list(argv), start_up)
    finally:
        if start_up is not None:
            start_up.done()
    if argv is None:
        _exit_now(status)
    return status


def _exit_now(status: int) -> None:
    """End the command's process with `status` once its output is out and the exit functions
    (atexit: another library's, a coverage tool's) have run, without tearing down every module
    and object one by one: a few milliseconds of each run (docs/lint.md#start-up-time). Returns
    (the interpreter then exits as usual) when that cannot be done safely: the output cannot be
    flushed, a thread of the program is still running, or this Python lacks the means."""
    run_exit_functions = getattr(atexit, "_run_exitfuncs", None)
    threading = sys.modules.get("threading")
    if run_exit_functions is None or sys.flags.inspect:
        return
    if threading is not None:
        main_thread = threading.main_thread()
        if any(t is not main_thread and t.is_alive() and not t.daemon for t in threading.enumerate()):
            return
    try:
        for stream in (sys.stdout, sys.stderr):
            if stream is not None:
                stream.flush()
    except (OSError, ValueError):  # a closed pipe, a closed stream: the usual exit reports it
        return
    run_exit_functions()
    with contextlib.suppress(OSError, ValueError):
        for stream in (sys.stdout, sys.stderr):  # what the exit functions printed
            if stream is not None:
                stream.flush()
    os._exit(status)


def _main(argv: list[str], start_up: StartUp | None) -> int:
    command = next((a for a in argv if not a.startswith("-")), None)
    if command not in COMMANDS:
        command = None
    try:
        parser = build_parser(command, alone=bool(argv) and argv[0] == command)
        args, unknown = parser.parse_known_args(argv)
        if unknown:
            _subcommand(parser, command).error(_unknown_options(_subcommand(parser, command), unknown))
        if getattr(args, "_run", None) is None:
            # no subcommand is a usage error (as git and ruff): the help, then status 2
            parser.print_help(sys.stderr)
            return EXIT_ERROR
        if start_up is not None:
            start_up.done()
        return int(args._run(args) or 0)
    except UsageError as error:
        print(f"targetcurves: error: {error}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("targetcurves: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # `targetcurves ... | head`: the reader left; say nothing more.
        with contextlib.suppress(OSError):
            # left open: it stands in for stdout until the interpreter exits
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115
        return EXIT_OK
    except SystemExit:
        raise
    except Exception as error:  # the last line of defence: never a bare traceback
        if os.environ.get("TARGETCURVES_DEBUG"):
            raise
        broken = broken_module(error)
        if broken is not None:
            print(
                f"targetcurves: error: the module {broken} failed to import: {type(error).__name__}: {error}\n"
                "  (a broken edit or installation; set TARGETCURVES_DEBUG=1 for the traceback)",
                file=sys.stderr,
            )
            return EXIT_ERROR
        print(
            f"targetcurves: internal error: {type(error).__name__}: {error}\n"
            "  (set TARGETCURVES_DEBUG=1 for the traceback, and please report it)",
            file=sys.stderr,
        )
        return EXIT_ERROR


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
