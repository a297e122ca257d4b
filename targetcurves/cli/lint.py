"""`targetcurves lint PATH...`: check files for problems in their curves (docs/lint.md).
`-` (or `--stdin-filename PATH`) lints standard input as the file PATH; with --fix the fixed
text goes to standard output and the findings to standard error.

Exit status: 0 clean or warnings only; 1 an error-level finding, more warnings than
--max-warnings, or (--diff) fixes to make; 2 bad usage or configuration, a file that could not
be read, or an internal error.
"""

from __future__ import annotations

import argparse
import os
import sys

from . import EXIT_ERROR, EXIT_FINDINGS, EXIT_OK, UsageError, exit_status

FORMATS = ("full", "concise", "json", "sarif", "github", "gitlab", "junit", "rdjson", "pylint")


def _codes(text: str) -> list[str]:
    return [part.strip() for part in text.replace(" ", ",").split(",") if part.strip()]


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "paths",
        nargs="*",
        metavar="PATH",
        help="files and folders to lint (default: the current folder); - for standard input",
    )
    parser.add_argument(
        "--stdin-filename",
        metavar="PATH",
        help="lint standard input as the file PATH: findings name it, its configuration applies",
    )

    output = parser.add_argument_group("output")
    output.add_argument(
        "--output-format",
        choices=FORMATS,
        default=None,
        help="how findings are shown (default: full, or `output-format` of the configuration)",
    )
    output.add_argument(
        "-o", "--output-file", metavar="FILE", help="write the findings to FILE instead of standard output"
    )
    output.add_argument(
        "--statistics", action="store_true", help="show the number of findings per rule instead of the findings"
    )
    output.add_argument("-q", "--quiet", action="store_true", help="show the findings, nothing else (no summary)")
    output.add_argument("-s", "--silent", action="store_true", help="show nothing; only the exit status speaks")
    output.add_argument("--show-files", action="store_true", help="list the files that would be linted, and stop")
    output.add_argument(
        "--show-settings",
        action="store_true",
        help="show the settings that apply to the first file (where each comes from), and stop",
    )
    output.add_argument(
        "--color",
        choices=("auto", "always", "never"),
        default="auto",
        help="colour the text formats: auto (a terminal, unless NO_COLOR; FORCE_COLOR forces), always, never",
    )
    output.add_argument(
        "--plot", metavar="DIR", help="write a plot of each curve with findings into DIR (needs the plot extra)"
    )

    fixing = parser.add_argument_group("fixes")
    fixing.add_argument("--fix", action="store_true", help="apply the safe fixes, then report what remains")
    fixing.add_argument("--unsafe-fixes", action="store_true", help="with --fix or --diff, apply the unsafe fixes too")
    fixing.add_argument(
        "--diff",
        action="store_true",
        help="show the fixes as a unified diff, change no file (exit 1 if there is a fix to make)",
    )
    fixing.add_argument(
        "--add-noqa",
        action="store_true",
        help="add a `-- noqa: CODE` comment for every current finding (a baseline), and report how many",
    )
    fixing.add_argument(
        "--exit-non-zero-on-fix", action="store_true", help="exit 1 when --fix changed a file, even if nothing remains"
    )

    status = parser.add_argument_group("exit status")
    status.add_argument("--exit-zero", action="store_true", help="exit 0 even with findings (2 still means trouble)")
    status.add_argument(
        "--max-warnings", type=int, metavar="N", help="exit 1 when there are more than N warnings (as ESLint)"
    )

    config = parser.add_argument_group("configuration")
    config.add_argument(
        "--config",
        action="append",
        metavar="PATH|KEY=VALUE",
        help='a configuration file for every file, or one setting as TOML (`select = ["TC1"]`) '
        "over the configuration (repeatable)",
    )
    config.add_argument("--isolated", action="store_true", help="read no configuration file")
    config.add_argument(
        "--select",
        action="append",
        type=_codes,
        metavar="CODES",
        help="the rules to enable, replacing the configuration's (codes, names, prefixes, ALL; comma-separated)",
    )
    config.add_argument("--extend-select", action="append", type=_codes, metavar="CODES", help="more rules to enable")
    config.add_argument("--ignore", action="append", type=_codes, metavar="CODES", help="rules to disable")
    config.add_argument(
        "--exclude",
        action="append",
        metavar="GLOB",
        help="exclude these files and folders, replacing the configuration's",
    )
    config.add_argument("--extend-exclude", action="append", metavar="GLOB", help="exclude these too")
    config.add_argument(
        "--include-root", action="append", metavar="DIR", help="a folder to resolve includes against (repeatable)"
    )
    config.add_argument(
        "--force-exclude",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="apply the excludes to files named on the command line too (pre-commit passes this)",
    )
    config.add_argument(
        "--respect-gitignore",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="skip files that .gitignore ignores when searching folders (default: yes)",
    )

    baseline = parser.add_argument_group("suppressions file (docs/lint.md#suppressions-file)")
    baseline.add_argument(
        "--suppress-all",
        action="store_true",
        help="record every finding in targetcurves-suppressions.json (no file is changed)",
    )
    baseline.add_argument(
        "--suppress-rule", action="append", type=_codes, metavar="CODES", help="record the findings of these codes"
    )
    baseline.add_argument(
        "--prune-suppressions", action="store_true", help="drop the recorded findings that no longer occur"
    )
    baseline.add_argument(
        "--suppressions-location",
        metavar="PATH",
        help="the suppressions file (default: targetcurves-suppressions.json at the project root)",
    )

    selecting = parser.add_argument_group("which files (docs/lint.md#linting-what-changed)")
    selecting.add_argument(
        "--changed-since",
        metavar="REV",
        help="lint only the files changed since the git revision REV, and the files that include them",
    )
    selecting.add_argument("--shard", metavar="K/N", help="lint only the K-th of N shards of the files (from 1)")

    run = parser.add_argument_group("running")
    run.add_argument(
        "-j",
        "--jobs",
        type=int,
        metavar="N",
        help="lint with N processes (default: one per core; never more than the files or cores)",
    )
    run.add_argument("--watch", action="store_true", help="lint again whenever a file changes (needs the watch extra)")
    run.add_argument("--no-cache", action="store_true", help="neither read nor write the cache")
    run.add_argument(
        "--cache-dir", metavar="DIR", help="where the cache lives (default: .targetcurves_cache at the project root)"
    )


def _flatten(groups) -> list[str] | None:
    if groups is None:
        return None
    return [code for group in groups for code in group]


def _overrides(args) -> dict:
    overrides: dict = {}
    for key, value in (
        ("select", _flatten(args.select)),
        ("extend-select", _flatten(args.extend_select)),
        ("ignore", _flatten(args.ignore)),
        ("exclude", args.exclude),
        ("extend-exclude", args.extend_exclude),
        ("include-roots", args.include_root),
    ):
        if value is not None:
            overrides[key] = value
    return overrides


def _colour(stream, choice: str = "auto") -> bool:
    if choice != "auto":
        return choice == "always"
    if os.environ.get("NO_COLOR"):
        return False
    if os.environ.get("FORCE_COLOR") or os.environ.get("CLICOLOR_FORCE"):
        return True
    try:
        return stream.isatty() and os.environ.get("TERM") != "dumb"
    except (AttributeError, ValueError):
        return False


def _split_config(values: list[str] | None) -> tuple[str | None, dict]:
    """--config values: one configuration file, and settings in TOML (`key = value`), as ruff
    reads them: an existing file is a file, anything else must be a setting."""
    from ..settings.project import ConfigError, parse_override

    path = None
    settings: dict = {}
    for value in values or ():
        if "=" not in value or os.path.isfile(value):
            if path is not None:
                raise UsageError(f"--config names two configuration files ({path}, {value}); give one")
            path = value
            continue
        try:
            settings.update(parse_override(value))
        except ConfigError as error:
            raise UsageError(str(error)) from None
    return path, settings


def _suppress_mode(args) -> str | None:
    chosen = [
        name
        for name, given in (
            ("--suppress-all", args.suppress_all),
            ("--suppress-rule", args.suppress_rule),
            ("--prune-suppressions", args.prune_suppressions),
        )
        if given
    ]
    if len(chosen) > 1:
        raise UsageError(f"{chosen[0]} and {chosen[1]} cannot be given together")
    if not chosen:
        return None
    if args.fix or args.diff or args.add_noqa or args.watch or args.show_files or _reads_stdin(args):
        raise UsageError(
            f"{chosen[0]} records findings of files: not with --fix, --diff, --add-noqa, --watch, --show-files or standard input"
        )
    return {"--suppress-all": "all", "--suppress-rule": "rule", "--prune-suppressions": "prune"}[chosen[0]]


def run(args) -> int:
    _load_plugins()
    if args.jobs is not None and args.jobs < 1:
        raise UsageError("--jobs must be 1 or more")
    if args.max_warnings is not None and args.max_warnings < 0:
        raise UsageError("--max-warnings must be 0 or more")
    config_path, config_settings = _split_config(args.config)
    args.config_path = config_path
    args.overrides = {**config_settings, **_overrides(args)}  # dedicated flags win, as in ruff
    if args.watch:
        if _reads_stdin(args) or args.fix or args.diff:
            raise UsageError("--watch lints files: not with standard input, --fix or --diff")
        import importlib.util

        if importlib.util.find_spec("watchfiles") is None:
            raise UsageError("--watch needs watchfiles: pip install 'targetcurves[watch]'")
        from ..lint.watch import watch

        return watch(args.paths or ["."], lambda: _run_watched(args))
    return _run_once(args)


def _load_plugins() -> None:
    """The rule plugins, first: one that cannot be used stops the run (exit 2) before any file."""
    from ..rules.plugins import PluginError, load_plugins

    try:
        load_plugins()
    except PluginError as error:
        raise UsageError(str(error)) from None


def _run_watched(args) -> int:
    """One run of --watch: a configuration broken by an edit is reported, and watching goes on."""
    try:
        return _run_once(args)
    except UsageError as error:
        print(f"targetcurves: error: {error}", file=sys.stderr, flush=True)
        return EXIT_ERROR


def _run_once(args) -> int:
    from ..lint import ConfigError, LintOptions, lint_paths, output

    options = LintOptions(
        fix=args.fix and not args.diff,
        unsafe_fixes=args.unsafe_fixes,
        diff=args.diff,
        jobs=args.jobs,
        cache=not args.no_cache,
        cache_dir=args.cache_dir,
        config=args.config_path,
        isolated=args.isolated,
        overrides=args.overrides,
        force_exclude=args.force_exclude,
        respect_gitignore=args.respect_gitignore,
        suppressions_location=args.suppressions_location,
        suppress=_suppress_mode(args),
        suppress_codes=frozenset(_flatten(args.suppress_rule) or ()),
        changed_since=args.changed_since,
        shard=_shard(args.shard),
    )
    fmt = args.output_format  # the configuration's output-format is known after the run: see _needs_fixes
    options.fixes = _needs_fixes(args, fmt)
    options.fix_edits = _needs_edits(args, fmt)
    from .common import Progress

    shown: list[Progress] = []
    if not (args.silent or args.quiet):

        def progress(done: int, total: int, path: str) -> None:
            if not shown:  # on a terminal only, and only for runs longer than a few seconds
                shown.append(Progress(total, sys.stderr, delay=3.0))
            shown[0].show(done, path)
            if done == total:
                shown[0].clear()

        options.progress = progress
    stdin = _reads_stdin(args)
    if args.add_noqa and (stdin or args.fix or args.diff or args.show_files):
        raise UsageError("--add-noqa works on files: not with standard input, --fix, --diff or --show-files")
    paths = args.paths or ["."]
    data = b""
    try:
        if args.show_files:
            if stdin:
                print(args.stdin_filename or "-")
                return EXIT_OK
            return _show_files(paths, options)
        if args.show_settings:
            return _show_settings(args.stdin_filename if stdin else paths[0], options)
        if stdin:
            from ..lint import lint_stdin

            options.cache = False
            data = sys.stdin.buffer.read()
            report = lint_stdin(data, args.stdin_filename, options)
        else:
            report = lint_paths(paths, options)
    except ConfigError as error:
        raise UsageError(str(error)) from None

    if args.add_noqa:
        return _add_noqa(report, args)
    fmt = args.output_format or report.resolver.root.output_format or "full"
    # --fix on standard input: the fixed text goes to standard output, the findings to
    # standard error (as ruff does)
    fixing_stdin = stdin and options.fix
    try:
        # an --output-file stays open while the report is written, and is closed after it
        stream = (
            open(args.output_file, "w", encoding="utf-8")  # noqa: SIM115
            if args.output_file
            else sys.stderr
            if fixing_stdin
            else sys.stdout
        )
    except OSError as error:
        raise UsageError(f"cannot write {args.output_file}: {error.strerror or error}") from None
    try:
        _write(report, fmt, stream, args, output)
    finally:
        if args.output_file:
            stream.close()
    if fixing_stdin:
        fixed = report.results[0].text
        sys.stdout.flush()
        sys.stdout.buffer.write(fixed.encode("utf-8") if fixed is not None else data)
        sys.stdout.flush()

    for message in report.messages:
        print(f"targetcurves: warning: {message}", file=sys.stderr)
    _tell_suppressions(report, args, fmt in ("full", "concise"))
    for problem in report.internal_errors:
        print(f"targetcurves: internal error {problem}\n  (please report it)", file=sys.stderr)
    if args.plot:
        _plot(report, args.plot)

    found = exit_status(report.findings)  # the findings' status, as in every command
    if report.internal_errors or found == EXIT_ERROR:
        return EXIT_ERROR
    if args.diff:
        return EXIT_FINDINGS if report.diffs else EXIT_OK
    if args.exit_zero:
        return EXIT_OK
    if found == EXIT_FINDINGS:
        return EXIT_FINDINGS
    warnings = report.count("warning")
    if args.max_warnings is not None and warnings > args.max_warnings:
        if not args.silent:
            print(f"targetcurves: too many warnings ({warnings}; at most {args.max_warnings} allowed)", file=sys.stderr)
        return EXIT_FINDINGS
    if args.exit_non_zero_on_fix and report.fixed:
        return EXIT_FINDINGS
    return EXIT_OK


def _shard(text: str | None) -> tuple[int, int] | None:
    if text is None:
        return None
    from ..lint.selection import parse_shard

    try:
        return parse_shard(text)
    except ValueError as error:
        raise UsageError(str(error)) from None


def _shown_path(path) -> str:
    """A path as a person reads it: relative to the current folder when it is inside it."""
    relative = os.path.relpath(os.path.abspath(path))
    return str(path) if relative.startswith("..") else relative


def _tell_suppressions(report, args, summary: bool) -> None:
    """What the suppressions file did, on standard error; how many it suppressed, beside the
    summary line (the text formats, not with -q)."""
    outcome = report.suppressions
    if outcome is None or args.silent:
        return
    where = _shown_path(report.suppressions_path)
    if outcome.written is not None:
        if args.prune_suppressions:
            print(f"targetcurves: pruned {where}", file=sys.stderr)
        else:
            n = outcome.recorded_now
            print(f"targetcurves: recorded {n} finding{'s' if n != 1 else ''} in {where}", file=sys.stderr)
        return
    if outcome.suppressed and summary and not args.quiet:
        n = outcome.suppressed
        print(f"{n} finding{'s' if n != 1 else ''} suppressed by {where}.", file=sys.stderr)
    if outcome.unused:
        n = outcome.unused
        print(
            f"targetcurves: warning: {n} suppression{'s' if n != 1 else ''} in {where} no longer "
            f"occur{'s' if n == 1 else ''}; drop {'them' if n != 1 else 'it'} with `targetcurves lint --prune-suppressions`",
            file=sys.stderr,
        )


def _add_noqa(report, args) -> int:
    """--add-noqa: write the baseline, say how many directives were added (as ruff does)."""
    from ..lint.baseline import add_noqa

    baseline = add_noqa(report.findings)
    for message in [*report.messages, *baseline.messages]:
        print(f"targetcurves: warning: {message}", file=sys.stderr)
    for problem in report.internal_errors:
        print(f"targetcurves: internal error {problem}\n  (please report it)", file=sys.stderr)
    if not args.silent:
        added, files = baseline.added, baseline.files
        where = f" to {files} file{'s' if files != 1 else ''}" if added else ""
        print(f"Added {added} noqa directive{'s' if added != 1 else ''}{where}.", file=sys.stderr)
    return EXIT_ERROR if report.internal_errors or report.unreadable or baseline.failed else EXIT_OK


def _needs_fixes(args, fmt: str | None) -> bool:
    """Whether the findings must carry their fixes: for --fix and --diff, the formats that show
    fixes (full's `[*]` and help, json, sarif, rdjson), --statistics, and the summary line's
    fixable count (full and concise). The CI formats print no fix: their runs skip building them."""
    if args.fix or args.diff or args.statistics:
        return True
    if args.silent:
        return False
    if fmt is None:  # the configuration's output-format decides, known only after the run
        return True
    if fmt in ("full", "json", "sarif", "rdjson"):
        return True
    return fmt == "concise" and not (args.quiet or args.silent)


def _needs_edits(args, fmt: str | None) -> bool | None:
    """Whether the fixes must carry their edits: for --fix and --diff, and the formats that show
    them (output.SHOWS_EDITS); None: as the configuration's output-format asks. The full view,
    the summary line and --statistics show only a fix's title and whether it applies."""
    from ..lint.output import SHOWS_EDITS

    if args.fix or args.diff:
        return True
    return None if fmt is None else fmt in SHOWS_EDITS


def _reads_stdin(args) -> bool:
    """`-` alone, or --stdin-filename with `-` or no path: lint standard input."""
    stdin = args.paths == ["-"] or (args.stdin_filename is not None and not args.paths)
    if "-" in args.paths and not stdin:
        raise UsageError("`-` (standard input) cannot be mixed with other paths")
    if args.stdin_filename is not None and not stdin:
        raise UsageError("--stdin-filename names standard input: give `-` (or no path) with it")
    if stdin and args.plot:
        raise UsageError("--plot cannot draw standard input: lint the file itself")
    return stdin


def _write(report, fmt: str, stream, args, output) -> None:
    from ..lint import registry

    findings = report.findings
    unsafe = args.unsafe_fixes
    if args.diff:
        for diff in report.diffs:
            stream.write(diff)
        problems = [f for f in findings if f.code == registry.IO_ERROR]
        if problems and not args.silent:
            sys.stderr.write(output.render_concise(problems))
        if not (args.quiet or args.silent):
            would = sum(r.fixed for r in report.results)
            print(
                f"Would fix {would} problem{'s' if would != 1 else ''}." if would else "No fixes available.",
                file=sys.stderr,
            )
        return
    if args.silent:
        return
    text_format = fmt in ("full", "concise")
    if args.statistics:
        stream.write(output.render_statistics(findings, "json" if fmt == "json" else "text", unsafe=unsafe))
    else:
        successful = not (report.internal_errors or report.unreadable)
        output.write(
            findings,
            fmt,
            stream,
            unsafe=unsafe,
            color=_colour(stream, args.color),
            successful=successful,
            sources=report.sources,
            docs_url=report.resolver.root.docs_url,
        )
    if text_format and not args.quiet:
        if not report.results:  # "All checks passed!" would say something was checked
            stream.write("No files found: nothing was checked (`--show-files` lists what a run would lint).\n")
        else:
            stream.write(output.summary(findings, fixed=report.fixed, fixing=args.fix, unsafe=unsafe) + "\n")


def _show_files(paths, options) -> int:
    from ..lint.config import ConfigResolver
    from ..lint.runner import select
    from ..settings.files import discover

    resolver = ConfigResolver(config=options.config, isolated=options.isolated, overrides=options.overrides)
    found = discover(paths, resolver, force_exclude=options.force_exclude, respect_gitignore=options.respect_gitignore)
    select(found, options, resolver)  # --changed-since, --shard
    for path, _ in sorted(found.files):
        print(path)
    from ..core.reading import io_error

    for path, message in found.problems:  # worded as every command words them (TC902)
        print(io_error(path, message).concise(), file=sys.stderr)
    return EXIT_ERROR if found.problems else EXIT_OK


def _show_settings(path: str | None, options) -> int:
    """The settings that apply to one file (or folder), and where each comes from: valid TOML
    (a targetcurves.toml of the settings as resolved), where comments say where each comes from
    and a setting without a value is a comment."""
    from ..lint.config import ConfigResolver, shown_settings

    resolver = ConfigResolver(config=options.config, isolated=options.isolated, overrides=options.overrides)
    target = path or "."
    settings = resolver.for_folder(target) if os.path.isdir(target) else resolver.for_file(target)
    print(f"# Resolved settings for: {target if target.isprintable() else _toml(target)}")
    for name, value, origin in shown_settings(settings):
        if name in ("configuration", "extends", "base"):  # where the settings come from, not settings
            shown = "none" if value in (None, []) else _toml(value)
            print(f"# {name}: {shown} ({origin})")
        elif value is None:
            print(f"# {name} is not set  # {origin}")
        elif name == "curves" and isinstance(value, dict):  # the declarations, by where each is written
            print(f"# curves: {len(value)} declared ({origin})")
            for pattern, where in value.items():
                print(f"#   {_toml(pattern)} at {where}")
        else:
            print(f"{name} = {_toml(value)}  # {origin}")
    return EXIT_OK


def _toml(value: object) -> str:
    """A value as TOML writes it: JSON's strings are TOML's basic strings; tables are inline."""
    import json

    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (str, int, float)):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml(item) for item in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_toml(str(k))} = {_toml(v)}" for k, v in value.items()) + "}"
    raise TypeError(f"no TOML form for a {type(value).__name__}")  # a setting of a new kind: say so


def _plot(report, out_dir: str) -> None:
    from .lint_plots import write_plots

    written, messages = write_plots(report.findings, out_dir, report.resolver.for_file)
    for message in messages:
        print(f"targetcurves: {message}", file=sys.stderr)
    if written:
        print(
            f"targetcurves: wrote {len(written)} plot{'s' if len(written) != 1 else ''} to {out_dir}", file=sys.stderr
        )
