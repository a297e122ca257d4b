"""Lint throughput of `targetcurves lint` on a generated asset repository, in one run.

    python bench/lint.py                 # 5,000 files, about 50 MB
    python bench/lint.py --files 500     # a smaller repository, for a quick look
    python bench/lint.py --legacy        # the legacy repository of issue 15 (1,000 files, 43 MB)
    python bench/lint.py --legacy --files 200 --megabytes 8.6   # the same mix, smaller
    python bench/lint.py --legacy --suppressions --files 600 --megabytes 26   # issue 23's figures

Measured, each as the wall time of the real command in a fresh subprocess (best of --repeat):
- cold, 1 process and 2 processes (`--no-cache --jobs N`): files per second, and their ratio;
- warm: a second run that finds every file in the cache, against the cold run that filled it;
- one small file (the pre-commit case) beside `python -c pass` (median of --small-runs), with
  bytecode caches as an installed package has them (this machine sets PYTHONDONTWRITEBYTECODE,
  which alone costs ~60 ms of compiling per run);
- where the time of one process goes: parsing, loading into the data model, the rules and the
  engine, measured in this process on a sample of the files.

Targets (issue 4): 2 processes >= 1.7x one; warm <= 10% of cold; one small file <= 200 ms. The
machine is shared: compare the ratios, which are measured side by side, more than the seconds.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COMMAND = [sys.executable, "-m", "targetcurves", "lint"]


# ---- the repository ------------------------------------------------------------------------------


def _numbers(rng: random.Random, count: int, increasing: bool) -> list[str]:
    if increasing:
        value, out = 0.0, []
        for _ in range(count):
            value += rng.uniform(0.01, 1.0)
            out.append(f"{value:.6g}")
        return out
    return [f"{rng.uniform(-100, 100):.6g}" for _ in range(count)]


def curve_text(rng: random.Random, name: str, points: int, flaw: str | None) -> str:
    xs = _numbers(rng, points, True)
    if flaw == "order":
        xs[points // 2], xs[points // 2 + 1] = xs[points // 2 + 1], xs[points // 2]
    ys = _numbers(rng, points, False)
    lines = [f"\t{name} =", "\t{", f"\t\tinput = {{ {', '.join(xs)} }}", f"\t\toutput = {{ {', '.join(ys)} }}"]
    if rng.random() < 0.5:
        lines.append('\t\tinterpolation = "bezier"')
        for key in ("in_tangent", "out_tangent"):
            rows = [f"{{ {x}, {y} }}" for x, y in zip(xs, ys, strict=True)]
            lines.append(f"\t\t{key} = {{ {', '.join(rows)} }}")
    else:
        lines.append('\t\tinterpolation = "linear"')
    behaviour = "pre_behavior" if flaw == "spelling" else "pre_behaviour"
    lines.append(f'\t\t{behaviour} = "{rng.choice(["constant", "cycle", "gradient"])}"')
    lines.append("\t}")
    return "\n".join(lines)


def file_text(rng: random.Random, index: int, target_size: int) -> str:
    parts = [f"-- generated asset {index}", f'model = "asset{index}.mesh"', "scale = 1.0", "parts =", "{"]
    size = sum(len(p) for p in parts)
    curve = 0
    while size < target_size:
        flaw = None
        roll = rng.random()
        if roll < 0.01:
            flaw = "order"
        elif roll < 0.03:
            flaw = "spelling"
        text = curve_text(rng, f"curve_{curve}", rng.randint(40, 90), flaw)
        if curve and size + len(text) > target_size * 1.1:
            break
        parts.append(text)
        size += len(text)
        curve += 1
    parts.append("}")
    return "\n".join(parts) + "\n"


def make_repository(root: Path, files: int, total_mb: float, seed: int = 4) -> int:
    rng = random.Random(seed)
    size = int(total_mb * 1_000_000 / files)
    written = 0
    for index in range(files):
        folder = root / f"area{index % 20:02}" / f"set{index % 7}"
        folder.mkdir(parents=True, exist_ok=True)
        suffix = (".graphics", ".particles", ".curves")[index % 3]
        text = file_text(rng, index, size)
        (folder / f"asset{index:05}{suffix}").write_text(text)
        written += len(text)
    (root / ".git").mkdir()  # a project root, for the cache
    return written


def legacy_curve_text(rng: random.Random, name: str, points: int) -> str:
    """A bezier curve as a DCC exported it years ago: about one segment in three has handles
    that overreach (TC114, regressive tangent), a few have a handle on the wrong side."""
    xs = [float(v) for v in _numbers(rng, points, True)]
    ys = [float(v) for v in _numbers(rng, points, False)]
    ins, outs = [], []
    for i, (x, y) in enumerate(zip(xs, ys, strict=True)):
        before = xs[i] - xs[i - 1] if i else 1.0
        after = xs[i + 1] - xs[i] if i + 1 < points else 1.0
        reach_in, reach_out = 0.3, 0.3
        roll = rng.random()
        if roll < 0.36:
            reach_out = rng.uniform(1.1, 1.6)  # overreach into the next segment
        elif roll < 0.39:
            reach_in = -0.2  # on the wrong side of its point
        ins.append(f"{{ {x - reach_in * before:.6g}, {y - rng.uniform(-5, 5):.6g} }}")
        outs.append(f"{{ {x + reach_out * after:.6g}, {y + rng.uniform(-5, 5):.6g} }}")
    return "\n".join(
        [
            f"\t{name} =",
            "\t{",
            f"\t\tinput = {{ {', '.join(f'{x:.6g}' for x in xs)} }}",
            f"\t\toutput = {{ {', '.join(f'{y:.6g}' for y in ys)} }}",
            '\t\tinterpolation = "bezier"',
            f"\t\tin_tangent = {{ {', '.join(ins)} }}",
            f"\t\tout_tangent = {{ {', '.join(outs)} }}",
            f'\t\tpre_behaviour = "{rng.choice(["constant", "cycle", "gradient"])}"',
            "\t}",
        ]
    )


def make_legacy_repository(root: Path, files: int, total_mb: float, seed: int = 15) -> int:
    """The legacy asset repository of issue 15: most curves have findings (~150 per 43 KB)."""
    rng = random.Random(seed)
    size = int(total_mb * 1_000_000 / files)
    written = 0
    for index in range(files):
        folder = root / f"area{index % 20:02}" / f"set{index % 7}"
        folder.mkdir(parents=True, exist_ok=True)
        parts = [f"-- exported asset {index}", f'model = "legacy{index}.mesh"', "parts =", "{"]
        total = 0
        curve = 0
        while total < size:
            text = legacy_curve_text(rng, f"curve_{curve}", rng.randint(40, 90))
            parts.append(text)
            total += len(text)
            curve += 1
        parts.append("}")
        text = "\n".join(parts) + "\n"
        suffix = (".graphics", ".particles", ".curves")[index % 3]
        (folder / f"legacy{index:05}{suffix}").write_text(text)
        written += len(text)
    (root / ".git").mkdir()
    return written


# ---- measuring -------------------------------------------------------------------------------------


#: As an installed package runs: with bytecode caches (kept in a folder of the bench's own, so
#: that no __pycache__ lands in the checkout, and written even where PYTHONDONTWRITEBYTECODE is set).
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def wall(argv: list[str], cwd: Path) -> tuple[float, float]:
    """(wall seconds, CPU seconds of the command and its worker processes)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    done = subprocess.run(argv, cwd=cwd, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    elapsed = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(argv)} failed ({done.returncode}): {done.stderr.decode()[-2000:]}")
    if b"internal error" in done.stderr:
        raise SystemExit(f"{' '.join(argv)} met an internal error: {done.stderr.decode()[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return elapsed, cpu


def peak(argv: list[str], cwd: Path) -> tuple[float, float, int]:
    """(wall seconds, peak resident memory in MB of that one process, lines it printed),
    measured with wait4 on that process alone."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        started = time.perf_counter()
        process = subprocess.Popen(argv, cwd=cwd, env=ENV, stdout=out, stderr=err)
        _, status, usage = os.wait4(process.pid, 0)
        elapsed = time.perf_counter() - started
        process.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        lines = out.read().count(b"\n")
        if process.returncode not in (0, 1):
            err.seek(0)
            raise SystemExit(f"{' '.join(argv)} failed ({process.returncode}): {err.read().decode()[-2000:]}")
    return elapsed, usage.ru_maxrss / 1024, lines


def legacy_memory(files: int, megabytes: float) -> None:
    """Only the peak memory of one process on the legacy repository (`--legacy --memory-only`)."""
    folder = Path(tempfile.mkdtemp(prefix="targetcurves-legacy-memory-"))
    ENV["PYTHONPYCACHEPREFIX"] = str(folder / "pycache")
    try:
        repo = folder / "repo"
        repo.mkdir()
        size = make_legacy_repository(repo, files, megabytes)
        print(f"legacy repository: {files} files, {size / 1e6:.1f} MB; peak memory of one process:")
        for fmt in ("full", "concise"):  # full: the default, and a team's first run
            lint = [*COMMAND, "--no-cache", "--output-format", fmt, "--exit-zero", "--jobs", "1", "."]
            seconds, rss, lines = peak(lint, repo)
            print(f"  --output-format {fmt}: {rss:.0f} MB ({lines} lines of output, {seconds:.1f} s)", flush=True)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


_SPLIT = """
import inspect, json, resource, time
from targetcurves.lint import LintOptions, lint_paths
extra = {"fixes": False} if "fixes" in inspect.signature(LintOptions).parameters else {}
own = time.process_time()
lint_paths(["."], LintOptions(jobs=2, cache=False, **extra))
children = resource.getrusage(resource.RUSAGE_CHILDREN)
print(json.dumps([time.process_time() - own, children.ru_utime + children.ru_stime]))
"""


def cpu(argv: list[str], cwd: Path) -> float:
    """CPU seconds (user + system) of one process that starts no other: far steadier than wall
    time on a shared machine."""
    with tempfile.TemporaryFile() as err:
        process = subprocess.Popen(argv, cwd=cwd, env=ENV, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(process.pid, 0)
        if os.waitstatus_to_exitcode(status) not in (0, 1):
            err.seek(0)
            raise SystemExit(f"{' '.join(argv)} failed: {err.read().decode()[-2000:]}")
    return usage.ru_utime + usage.ru_stime


def split(cwd: Path) -> tuple[float, float]:
    """(CPU of the coordinating process, CPU of its 2 workers) of a 2-process lint."""
    done = subprocess.run([sys.executable, "-c", _SPLIT], cwd=cwd, env=ENV, capture_output=True, text=True, check=True)
    parent, workers = json.loads(done.stdout.splitlines()[-1])
    return parent, workers


def legacy_main(args) -> None:
    """Issue 15's three figures on the legacy repository, side by side in one run."""
    folder = Path(tempfile.mkdtemp(prefix="targetcurves-legacy-bench-"))
    ENV["PYTHONPYCACHEPREFIX"] = str(folder / "pycache")
    try:
        repo = folder / "repo"
        repo.mkdir()
        size = make_legacy_repository(repo, args.files, args.megabytes)
        print(f"legacy repository: {args.files} files, {size / 1e6:.1f} MB in {repo}", flush=True)
        lint = [*COMMAND, "--no-cache", "--output-format", "concise", "-q", "--exit-zero"]
        convert = [
            sys.executable,
            "-m",
            "targetcurves",
            "convert",
            ".",
            "--to",
            "json",
            "-o",
            str(folder / "out"),
            "--force",
        ]
        wall([*lint, "--jobs", "1", "area00/set0"], repo)  # bytecode caches
        _, rss, lines = peak([*lint, "--jobs", "1", "."], repo)
        print(f"peak memory, 1 process: {rss:.0f} MB ({lines} findings)", flush=True)
        runs: dict[str, list[float]] = {
            "convert": [],
            "1": [],
            "2": [],
            "counted": [],
            "convert cpu": [],
            "1 cpu": [],
            "parent": [],
            "workers": [],
        }
        for _ in range(args.repeat):  # interleaved, best of each: the machine is shared
            shutil.rmtree(folder / "out", ignore_errors=True)
            runs["convert"].append(wall(convert, repo)[0])
            runs["1"].append(wall([*lint, "--jobs", "1", "."], repo)[0])
            runs["2"].append(wall([*lint, "--jobs", "2", "."], repo)[0])
            # with the summary line, whose fixable count makes every fix be built
            runs["counted"].append(wall([a for a in lint if a != "-q"] + ["--jobs", "1", "."], repo)[0])
            runs["convert cpu"].append(cpu(convert, repo))
            runs["1 cpu"].append(cpu([*lint, "--jobs", "1", "."], repo))
            parent, workers = split(repo)
            runs["parent"].append(parent)
            runs["workers"].append(workers)
            print(
                f"convert {runs['convert'][-1]:.2f} s, lint 1 process {runs['1'][-1]:.2f} s, "
                f"2 processes {runs['2'][-1]:.2f} s, 1 process with the fixable count "
                f"{runs['counted'][-1]:.2f} s",
                flush=True,
            )
        convert_s, one, two = min(runs["convert"]), min(runs["1"]), min(runs["2"])
        counted = min(runs["counted"])
        convert_cpu, one_cpu = min(runs["convert cpu"]), min(runs["1 cpu"])
        best = min(range(len(runs["parent"])), key=lambda i: runs["parent"][i] + runs["workers"][i])
        parent, workers = runs["parent"][best], runs["workers"][best]
        implied = (parent + workers) / (parent + workers / 2)
        print()
        print("| measurement (legacy repository) | value | target |")
        print("|---|---|---|")
        print(f"| files, size, findings | {args.files}, {size / 1e6:.1f} MB, {lines} | |")
        print(f"| convert --to json / lint, 1 process | {convert_s:.2f} s / {one:.2f} s | |")
        print(f"| lint, 1 process / convert --to json | {one / convert_s:.2f}x | <= 2x |")
        print(f"| the same with the summary's fixable count (every fix built) | {counted / convert_s:.2f}x | |")
        print(
            f"| lint / convert in CPU time of the one process (steadier under load) | "
            f"{one_cpu:.2f} s / {convert_cpu:.2f} s = {one_cpu / convert_cpu:.2f}x | <= 2x |"
        )
        print(
            f"| peak memory, 1 process | {rss:.0f} MB ({rss * 43e6 / size:.0f} MB scaled to 43 MB) | <= 400 MB at 43 MB |"
        )
        print(f"| speed-up, 2 processes / 1 (wall) | {one / two:.2f}x | >= 1.7x |")
        print(f"| 2 processes: CPU of the coordinating process / of the workers | {parent:.2f} s / {workers:.2f} s | |")
        print(f"| speed-up on two free cores implied by that split (Amdahl) | {implied:.2f}x | >= 1.7x |")
        print(f"| machine load (1-min average) | {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores | |")
    finally:
        if args.keep:
            print(f"kept {folder}")
        else:
            shutil.rmtree(folder, ignore_errors=True)


def profile_one_process(root: Path, sample: int) -> dict[str, float]:
    """CPU seconds spent per stage on a sample of the files, in this process."""
    sys.path.insert(0, str(ROOT))
    from targetcurves.data.loader import Loader
    from targetcurves.lint.config import ConfigResolver
    from targetcurves.lint.engine import check_text
    from targetcurves.text.parser import parse

    paths = sorted(root.rglob("asset*"))[:sample]
    data = [p.read_bytes() for p in paths]
    settings = ConfigResolver(cwd=root).for_folder(root)
    parse(data[0], str(paths[0]))  # warm the parser
    work = {
        "parse": lambda p, b: parse(b, p),
        "parse + load": lambda p, b: Loader().loads(b, p),
        "lint (parse + load + rules + engine)": lambda p, b: check_text(b, p, settings),
    }
    stages = {name: float("inf") for name in work}
    for _ in range(3):  # interleaved rounds, best of each: the machine is shared
        for name, step in work.items():
            started = time.process_time()
            for path, blob in zip(paths, data, strict=True):
                step(str(path), blob)
            stages[name] = min(stages[name], time.process_time() - started)
    return stages


def parallel_split(root: Path) -> tuple[float, float]:
    """(CPU of the coordinating process, CPU of the 2 workers) for a cold 2-process run, in this
    process: what Amdahl's law needs to tell the speed-up on two free cores."""
    sys.path.insert(0, str(ROOT))
    from targetcurves.lint import LintOptions, lint_paths

    cwd = os.getcwd()
    os.chdir(root)
    try:
        own, children = time.process_time(), resource.getrusage(resource.RUSAGE_CHILDREN)
        lint_paths(["."], LintOptions(jobs=2, cache=False))
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        return time.process_time() - own, (after.ru_utime - children.ru_utime) + (after.ru_stime - children.ru_stime)
    finally:
        os.chdir(cwd)


def legacy_suppressions(args) -> None:
    """Issue 23's figures: `targetcurves lint .` as a user runs it (the default output with its
    summary line, one process) on the legacy repository, without and after `--suppress-all`,
    each against `convert --to json` of the same tree in the same run (CPU time of the one
    process: steadier than wall time on a shared machine; best of --repeat)."""
    folder = Path(tempfile.mkdtemp(prefix="targetcurves-suppressions-bench-"))
    ENV["PYTHONPYCACHEPREFIX"] = str(folder / "pycache")
    try:
        repo = folder / "repo"
        repo.mkdir()
        size = make_legacy_repository(repo, args.files, args.megabytes)
        convert = [sys.executable, "-m", "targetcurves", "convert", ".", "--to", "json", "-o", str(folder / "out")]
        convert.append("--force")
        lint = [*COMMAND, "--no-cache", "--jobs", "1", "."]
        _, _, lines = peak(lint, repo)  # bytecode caches, and the count of lines printed
        runs: dict[str, list[float]] = {"convert": [], "lint": [], "suppressed": []}
        suppressions = repo / "targetcurves-suppressions.json"
        for _ in range(args.repeat):  # interleaved: a change in the machine's load hits all alike
            shutil.rmtree(folder / "out", ignore_errors=True)
            runs["convert"].append(cpu(convert, repo))
            suppressions.unlink(missing_ok=True)
            runs["lint"].append(cpu(lint, repo))
            wall([*COMMAND, "--no-cache", "-q", "--suppress-all", "."], repo)
            runs["suppressed"].append(cpu(lint, repo))
        convert_s, plain, suppressed = min(runs["convert"]), min(runs["lint"]), min(runs["suppressed"])
        per_file = lines / max(1, args.files)
        print(f"legacy repository: {args.files} files, {size / 1e6:.1f} MB, {lines} lines of output")
        print()
        print(
            "| `targetcurves lint .` (default output, 1 process), CPU time | seconds | / convert --to json | target |"
        )
        print("|---|---|---|---|")
        print(f"| convert --to json (the peer) | {convert_s:.2f} | 1.00x | |")
        print(
            f"| lint, no suppressions ({per_file:.0f} lines of output a file) | {plain:.2f} | {plain / convert_s:.2f}x | <= 2x |"
        )
        print(f"| lint after --suppress-all | {suppressed:.2f} | {suppressed / convert_s:.2f}x | <= 1.5x |")
        print(f"| machine load (1-min average) | {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores | | |")
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--legacy",
        action="store_true",
        help="the legacy repository of issue 15: lint against convert, peak memory, 2 processes",
    )
    parser.add_argument("--memory-only", action="store_true", help="with --legacy: measure only the peak memory")
    parser.add_argument(
        "--suppressions",
        action="store_true",
        help="with --legacy: lint as a user runs it, without and after --suppress-all, against convert",
    )
    parser.add_argument("--files", type=int, default=None, help="default: 5,000 (legacy: 1,000)")
    parser.add_argument("--megabytes", type=float, default=None, help="default: 50 (legacy: 43)")
    parser.add_argument("--repeat", type=int, default=2, help="rounds of the repository measurements (best is kept)")
    parser.add_argument("--small-runs", type=int, default=15, help="runs of the one-small-file case (median)")
    parser.add_argument("--keep", action="store_true", help="keep the generated repository")
    args = parser.parse_args()
    if args.legacy:
        args.files = args.files or 1000
        args.megabytes = args.megabytes or 43.0
        if args.memory_only:
            legacy_memory(args.files, args.megabytes)
        elif args.suppressions:
            legacy_suppressions(args)
        else:
            legacy_main(args)
        return
    args.files = args.files or 5000
    args.megabytes = args.megabytes or 50.0

    folder = Path(tempfile.mkdtemp(prefix="targetcurves-lint-bench-"))
    ENV["PYTHONPYCACHEPREFIX"] = str(folder / "pycache")
    try:
        repo = folder / "repo"
        repo.mkdir()
        size = make_repository(repo, args.files, args.megabytes)
        print(f"repository: {args.files} files, {size / 1e6:.1f} MB in {repo}", flush=True)
        cache = folder / "cache"

        def clear_cache():
            shutil.rmtree(cache, ignore_errors=True)

        base = [*COMMAND, "-q", "--output-format", "concise"]
        load_before = os.getloadavg()[0]
        # 1 and 2 processes alternate, so that a change in the machine's load hits both alike
        runs: dict[str, list[tuple[float, float]]] = {"1": [], "2": [], "fill": [], "warm": []}
        for _ in range(args.repeat):
            for jobs in ("1", "2"):
                runs[jobs].append(wall([*base, "--no-cache", "--jobs", jobs, "."], repo))
                print(
                    f"cold, {jobs} process(es): {runs[jobs][-1][0]:.2f} s wall, {runs[jobs][-1][1]:.2f} s CPU",
                    flush=True,
                )
            clear_cache()
            runs["fill"].append(wall([*base, "--cache-dir", str(cache), "--jobs", "2", "."], repo))
            for _ in range(3):
                runs["warm"].append(wall([*base, "--cache-dir", str(cache), "--jobs", "2", "."], repo))
            print(
                f"cache: filling {runs['fill'][-1][0]:.2f} s, warm {min(r[0] for r in runs['warm']):.2f} s", flush=True
            )
        load_after = os.getloadavg()[0]
        (cold1, cpu1), (cold2, cpu2) = min(runs["1"]), min(runs["2"])
        filling, warm = min(runs["fill"])[0], min(runs["warm"])[0]

        small = folder / "small"
        small.mkdir()
        (small / ".git").mkdir()
        (small / "edited.curve").write_text(
            'input = { 0, 0.5, 1 }\noutput = { 0, 2, 1 }\npre_behaviour = "constant"\ninterpolation = "linear"\n'
        )
        wall([*COMMAND, "edited.curve"], small)  # writes the bytecode caches and the lint cache
        cached = [wall([*COMMAND, "edited.curve"], small)[0] for _ in range(args.small_runs)]
        # the pre-commit case: the file was just edited, so it is not in the cache
        one = [wall([*COMMAND, "--no-cache", "edited.curve"], small)[0] for _ in range(args.small_runs)]
        bare = [wall([sys.executable, "-c", "pass"], small)[0] for _ in range(args.small_runs)]
        one_ms, bare_ms = statistics.median(one) * 1000, statistics.median(bare) * 1000
        cached_ms = statistics.median(cached) * 1000
        parent_cpu, workers_cpu = parallel_split(repo)
        implied = (parent_cpu + workers_cpu) / (parent_cpu + workers_cpu / 2)

        sample = min(args.files, 500)
        stages = profile_one_process(repo, sample)

        print()
        print("| measurement | value | target |")
        print("|---|---|---|")
        print(
            f"| cold, 1 process | {cold1:.2f} s, {args.files / cold1:.0f} files/s, {size / 1e6 / cold1:.1f} MB/s"
            f" (CPU {cpu1:.2f} s) | |"
        )
        print(
            f"| cold, 2 processes | {cold2:.2f} s, {args.files / cold2:.0f} files/s (CPU {cpu2:.2f} s, all processes) | |"
        )
        print(f"| speed-up, 2 processes / 1 (wall) | {cold1 / cold2:.2f}x | >= 1.7x |")
        print(f"| CPU of 2 processes / CPU of 1 (1.00 = no work added by going parallel) | {cpu2 / cpu1:.2f} | |")
        print(
            f"| 2-process run: CPU of the coordinating process / of the workers | {parent_cpu:.2f} s / {workers_cpu:.2f} s | |"
        )
        print(f"| speed-up on two free cores implied by that split (Amdahl) | {implied:.2f}x | >= 1.7x |")
        print(
            f"| machine load (1-min average) before / after | {load_before:.1f} / {load_after:.1f} on {os.cpu_count()} cores | |"
        )
        print(f"| cold run filling the cache (2 processes) | {filling:.2f} s | |")
        print(f"| warm re-run (all cached) | {warm:.2f} s = {100 * warm / filling:.1f}% of the cold run | <= 10% |")
        print(
            f"| one small file, just edited (not cached), median of {args.small_runs} | {one_ms:.0f} ms | <= 200 ms |"
        )
        print(f"| one small file, cached, median of {args.small_runs} | {cached_ms:.0f} ms | |")
        print(f"| `python -c pass`, median of {args.small_runs} | {bare_ms:.0f} ms | |")
        print(f"| one small file minus interpreter start | {one_ms - bare_ms:.0f} ms | |")
        print()
        total = stages["lint (parse + load + rules + engine)"]
        print(f"Where one process spends its time ({sample} files, in this process, CPU time, best of 3):")
        print("| stage | CPU seconds | share of lint |")
        print("|---|---|---|")
        for name, seconds in stages.items():
            print(f"| {name} | {seconds:.2f} | {100 * seconds / total:.0f}% |")
        print(
            f"| (rules + engine alone) | {total - stages['parse + load']:.2f} | "
            f"{100 * (total - stages['parse + load']) / total:.0f}% |"
        )
    finally:
        if args.keep:
            print(f"kept {folder}")
        else:
            shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
