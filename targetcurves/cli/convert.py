"""`targetcurves convert IN... [--to FORMAT] [-o OUT]`: between Targetware, JSON and USD.

Formats come from file names (`--from` / `--to` where they can't); each converter's options
appear as flags. Several inputs or a folder convert in batch into the folder `-o DIR`, with a
progress bar on a terminal. Outputs are written atomically, and an existing file only with
`--force`: every output is checked before anything is written.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from . import EXIT_OK, UsageError, exit_status
from .common import Progress, add_configuration, configuration, print_diagnostics, resolver_for

if TYPE_CHECKING:  # the registry is imported when the command runs, not for `--help` of others
    from ..converter import Converter, Option
    from ..core.diagnostics import Diagnostic

STDIN = "-"


def _converters() -> list[Converter]:
    from ..converter import all_converters

    return all_converters()


def _checked(convert: Callable[[str], Any]) -> Callable[[str], Any]:
    """An argparse `type` that shows the converter's own message for a bad value."""

    def parse(text: str) -> Any:
        try:
            return convert(text)
        except ValueError as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    parse.__name__ = getattr(convert, "__name__", "value")
    return parse


def configure(parser: argparse.ArgumentParser) -> None:
    converters = _converters()
    readers = [c.name for c in converters if c.can_read()]
    writers = [c.name for c in converters if c.can_write()]
    parser.add_argument(
        "inputs", nargs="+", metavar="IN", help="files or folders to convert (`-` for standard input, with --from)"
    )
    parser.add_argument(
        "--to",
        choices=writers,
        metavar="FORMAT",
        help=f"output format: {', '.join(writers)} (default: from the name of OUT)",
    )
    parser.add_argument(
        "--from",
        dest="from_format",
        choices=readers,
        metavar="FORMAT",
        help=f"input format: {', '.join(readers)} (default: from each input's name)",
    )
    parser.add_argument(
        "-o", "--output", metavar="OUT", help="output file, or folder for several inputs (default: standard output)"
    )
    parser.add_argument("--force", action="store_true", help="overwrite outputs that exist")
    add_configuration(parser)
    # each option once, in a group named after the formats that declare it ("usda, usdc options")
    declared: dict[str, tuple[Option, list[str]]] = {}
    for converter in converters:
        for option in converter.options:
            declared.setdefault(option.name, (option, []))[1].append(converter.name)
    groups: dict[str, Any] = {}
    for option, owners in declared.values():
        title = f"{', '.join(owners)} options"
        group = groups.get(title)
        if group is None:
            group = groups[title] = parser.add_argument_group(title)
        flag = "--" + option.name.replace("_", "-")
        if option.flag:
            group.add_argument(flag, dest=option.name, action="store_true", help=option.help)
        elif option.repeat:
            group.add_argument(
                flag,
                dest=option.name,
                action="append",
                default=[],
                type=_checked(option.type),
                choices=option.choices,
                metavar=option.metavar,
                help=option.help,
            )
        else:
            group.add_argument(
                flag,
                dest=option.name,
                type=_checked(option.type),
                choices=option.choices,
                nargs=option.nargs,
                metavar=option.metavar,
                default=option.default,
                help=option.help,
            )


@dataclass
class Job:
    source: Path | None  # None: standard input
    reader: Converter
    target: Path | None  # None: standard output
    #: the target's name is ours to choose (an output folder), not the user's (`-o FILE`)
    named: bool = False

    @property
    def name(self) -> str:
        return str(self.source) if self.source is not None else "<stdin>"


def _head(path: Path) -> bytes:
    from ..core.reading import read_head

    try:  # a FIFO or a device is not opened for reading here (it would block): TC902 later
        return read_head(path, 512)
    except OSError:
        return b""


def _reader_for(path: Path, args: argparse.Namespace) -> Converter:
    from ..converter import converter_for_path, get_converter

    if args.from_format:
        return get_converter(args.from_format)
    found = converter_for_path(path, reading=True, head=_head(path))
    # Targetware files come with many endings: take what no other format claims as Targetware
    return found or get_converter("targetware")


def _folder_files(folder: Path, args: argparse.Namespace) -> list[Path]:
    """The files in a folder (recursively, hidden ones left out) that some reader claims by
    their name, or all of them with --from."""
    from ..converter import converter_for_path

    files = []
    for root, dirs, names in os.walk(folder):
        dirs[:] = sorted(d for d in dirs if not d.startswith("."))
        for name in sorted(names):
            path = Path(root) / name
            if name.startswith("."):
                continue
            if args.from_format or converter_for_path(path, reading=True) is not None:
                files.append(path)
    return files


def plan(args: argparse.Namespace) -> tuple[list[Job], Converter]:
    """The conversions to make, and the writer; UsageError for anything inconsistent."""
    from ..converter import converter_for_path, get_converter

    out = Path(args.output) if args.output else None
    # `-o out/` names a folder (made if missing), whether or not it exists yet
    out_is_folder = out is not None and (args.output.endswith(("/", os.sep)) or out.is_dir())
    batch = len(args.inputs) > 1 or any(Path(p).is_dir() for p in args.inputs if p != STDIN)
    writer: Converter | None
    if args.to:
        writer = get_converter(args.to)
    elif out is not None and not batch and not out_is_folder:
        found = converter_for_path(out, reading=False)
        if found is None:
            raise UsageError(f"can't tell the output format from the name {out}; give --to FORMAT")
        writer = found
    else:
        raise UsageError("give the output format with --to FORMAT")
    if batch:
        if out is None:
            raise UsageError("several inputs or a folder convert into a folder: give -o DIR")
        if out.exists() and not out.is_dir():
            raise UsageError(f"{out} is a file; several inputs or a folder convert into a folder")
    sources: list[tuple[Path | None, Path | None]] = []  # (file, the folder it was found in)
    for text in args.inputs:
        if text == STDIN:
            if not args.from_format:
                raise UsageError("reading standard input needs --from FORMAT")
            if batch:
                raise UsageError("standard input can't be part of a batch")
            sources.append((None, None))
            continue
        path = Path(text)
        if path.is_dir():
            files = _folder_files(path, args)
            if not files:
                raise UsageError(f"{path}: no file to convert in this folder")
            sources.extend((f, path) for f in files)
        else:  # a file, or what is not one: the reader says why it cannot be read (TC902)
            sources.append((path, None))
    jobs = []
    for source, folder in sources:
        reader = get_converter(args.from_format) if source is None else _reader_for(source, args)
        if not reader.can_read():
            raise UsageError(f"{reader.name} can't be read")
        target: Path | None
        named = True
        if batch and source is not None and out is not None:  # (standard input is never a batch)
            relative = source.relative_to(folder).parent if folder is not None else Path()
            target = out / relative / writer.output_name(source, reader)
        elif out is not None and out_is_folder:
            name = writer.output_name(source or Path("stdin"), reader)
            target = out / name
        else:
            target, named = out, False
        jobs.append(Job(source, reader, target, named))
    if out is None and writer.binary:
        raise UsageError(f"{writer.name} is binary: give the output file with -o OUT")
    _check_targets(jobs, args.force)
    return jobs, writer


def _check_targets(jobs: list[Job], force: bool) -> None:
    targets: dict[Path, Job] = {}
    existing = []
    for job in jobs:
        if job.target is None:
            continue
        resolved = job.target.resolve()
        if job.source is not None and resolved == job.source.resolve():
            raise UsageError(f"{job.target}: the output would replace its own input")
        if resolved in targets:
            raise UsageError(f"{targets[resolved].name} and {job.name} would both be written to {job.target}")
        targets[resolved] = job
        if os.path.lexists(job.target) and not force:  # a broken link is something there too
            existing.append(str(job.target))
    if existing:
        shown = ", ".join(existing[:5]) + (f" and {len(existing) - 5} more" if len(existing) > 5 else "")
        raise UsageError(f"{shown} exist{'s' if len(existing) == 1 else ''}; pass --force to overwrite")


def _option_values(args: argparse.Namespace) -> dict[str, Any]:
    values = {}
    for converter in _converters():
        for option in converter.options:
            values[option.name] = getattr(args, option.name, option.default)
    return values


def convert_one(
    job: Job, writer: Converter, values: dict[str, Any], taken: set[Path] | None = None, force: bool = False
) -> list[Diagnostic]:
    """Convert one file; returns the diagnostics (warnings) it gave. ConversionError on failure.
    `taken`: the outputs of the run (an output named after its input's record takes none of them)."""
    from ..converter import ConversionError, Options
    from ..core.reading import check_file, io_error

    options = Options(values, source_name=job.name)
    if job.source is not None:
        try:  # what every command can read (core/reading.py), whatever reads it then
            check_file(job.source)
        except (OSError, ValueError) as error:
            raise ConversionError([io_error(job.name, error)]) from None
    source = job.source if job.source is not None else sys.stdin.buffer.read()
    table = job.reader.read(source, options)
    if taken is not None:
        _name_after_the_record(job, writer, options.recorded_name, taken, force)
    write_options = Options(values, source_name=job.name)
    if job.target is None:
        text = writer.dumps(table, write_options)
        if text is None:
            raise UsageError(f"{writer.name} can't be written to standard output: give -o OUT")
        sys.stdout.write(text)
    else:
        job.target.parent.mkdir(parents=True, exist_ok=True)
        writer.write(table, job.target, write_options)
    return options.diagnostics + write_options.diagnostics


def _name_after_the_record(job: Job, writer: Converter, recorded: str | None, taken: set[Path], force: bool) -> None:
    """The way back into a folder names its output after the file the input records it was made
    from (`plane.usda` made of `aircraft.graphics` gives `aircraft.graphics`), when that is a
    plain name of the output's format and takes no other file's place (docs/usd.md#the-way-back)."""
    if not (job.named and writer.keep_name and recorded and job.target is not None):
        return
    name = Path(recorded).name
    if name in ("", ".", "..") or "\0" in name or not name.lower().endswith(tuple(writer.extensions)):
        return
    target = job.target.parent / name
    if target != job.target and target.resolve() not in taken and (force or not os.path.lexists(target)):
        taken.add(target.resolve())
        job.target = target


def run(args: argparse.Namespace) -> int:
    from ..converter import ConversionError

    jobs, writer = plan(args)
    values = _option_values(args)
    resolver = resolver_for(args)  # the configuration `lint` reads, each file's once
    taken = {job.target.resolve() for job in jobs if job.target is not None}  # planned: none is renamed onto
    progress = Progress(len(jobs))
    failed = 0
    status = EXIT_OK
    printed: set = set()  # a file included by several inputs: its findings once in the run
    for done, job in enumerate(jobs):
        progress.show(done, job.name)
        # the configuration `lint` reads for this file (the current folder's for standard input):
        # its include roots (with --include-root), its curve declarations (docs/schema.md)
        settings = configuration(args, str(job.source) if job.source is not None else None, resolver)
        values = {**values, "include_root": list(settings.include_roots)}
        values["allow_outside_roots"] = settings.allow_outside_roots
        try:
            diagnostics = convert_one(job, writer, {**values, "curve_declarations": settings.curves}, taken, args.force)
        except ConversionError as error:
            progress.clear()
            print_diagnostics(error.diagnostics, seen=printed)
            failed += 1
            status = max(status, exit_status(error.diagnostics))
            continue
        except ImportError as error:
            raise UsageError(f"{writer.name}: {error} (install the extra: pip install 'targetcurves[usd]')") from None
        status = max(status, exit_status(diagnostics))
        if diagnostics:
            progress.clear()
            print_diagnostics(diagnostics, seen=printed)
    progress.show(len(jobs), "")
    progress.clear()
    if failed and len(jobs) > 1:
        print(f"targetcurves: {failed} of {len(jobs)} files could not be converted", file=sys.stderr)
    return status
