"""Start-up of `targetcurves lint` on one small file, installed as a user installs it, in one run.

    python bench/startup.py                  # build the wheel, install it, 21 runs of each
    python bench/startup.py --runs 41        # more runs
    python bench/startup.py --venv /tmp/v    # reuse a virtual environment made by an earlier run
    python bench/startup.py --venv /tmp/v --against /tmp/old   # beside another version's install

The checkout is built into a wheel (`pip wheel --no-deps --no-build-isolation`) and installed
with its dependencies into a fresh virtual environment, whose site-packages is then compiled
(`compileall`: an installer writes the bytecode, but PYTHONDONTWRITEBYTECODE, set on this
machine, would make every run compile instead). The Lark grammar cache is warmed by one run.
`--against DIR` runs the commands of another environment (an older version installed the same
way) in the same loop: each version in a folder of its own, with its own lint cache and user
cache folder (Lark's grammar cache), so neither spoils the other's.

Then `targetcurves lint small.graphics` on the file just edited (the pre-commit case: parsed and
checked), the same again (found in the lint cache), `python -c pass` and `python -c "import lark"`
(what Lark's import alone costs: the floor under any parse, as Lark stays the parser) run
alternately (the machine is shared: neighbours slow all alike), and the table gives the median user + system CPU time of
each (os.wait4 of that one process: steadier than wall time) and its least, with their ratios. Target (issue 19):
lint at most 100 ms. Last, `-X importtime` of lint
on the file just edited: each module's least self time over several runs, summed by who owns
the module (the standard library, targetcurves, lark), and the largest.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SMALL = 'curve =\n{\n\tinput = { 0, 1, 2 },\n\toutput = { 0, 0.5, 1 },\n\tinterpolation = "linear",\n}\n'
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def install(venv: Path) -> None:
    """A fresh virtual environment with the wheel of this checkout, its bytecode compiled."""
    with tempfile.TemporaryDirectory() as wheels:
        subprocess.run(
            [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w", wheels, str(ROOT)],
            check=True,
        )
        subprocess.run([sys.executable, "-m", "venv", "--clear", str(venv)], check=True)
        wheel = next(Path(wheels).glob("*.whl"))
        subprocess.run([str(venv / "bin" / "pip"), "install", "-q", str(wheel)], check=True)
    subprocess.run([str(venv / "bin" / "python"), "-m", "compileall", "-q", *site_packages(venv)], check=True)


def site_packages(venv: Path) -> list[str]:
    return [str(p) for p in (venv / "lib").glob("python*/site-packages")]


def cpu(argv: list[str], cwd: Path) -> float:
    """User + system CPU seconds of one process (os.wait4 of that process alone), in `cwd`
    with its own user cache folder (Lark's grammar cache: one per version measured)."""
    env = {**ENV, "XDG_CACHE_HOME": str(cwd / "user-cache")}
    process = subprocess.Popen(argv, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    assert process.stderr is not None
    error = process.stderr.read()
    process.stderr.close()
    if os.waitstatus_to_exitcode(status) not in (0, 1):
        raise SystemExit(f"{' '.join(argv)} failed: {error.decode()[-2000:]}")
    return usage.ru_utime + usage.ru_stime


def owner(module: str) -> str:
    top = module.split(".")[0]
    if top in ("targetcurves", "lark"):
        return top
    return "stdlib" if top in sys.stdlib_module_names or top.startswith("_") else "other"


def importtime(
    python: Path, lint: list[str], cwd: Path, runs: int, before: Callable[[int], None]
) -> tuple[dict[str, float], list[tuple[float, str]]]:
    """Self time of every module `-X importtime` lists for a lint run, the least of `runs` runs
    (the machine is shared: the least is the module's own cost), summed by owner (ms), and the
    list of (ms, module)."""
    least: dict[str, float] = {}
    for run in range(runs):
        before(run)
        for module, ms in _importtime_once(python, lint, cwd).items():
            least[module] = min(ms, least.get(module, ms))
    by_owner: dict[str, float] = {}
    for module, ms in least.items():
        by_owner[owner(module)] = by_owner.get(owner(module), 0.0) + ms
    return by_owner, sorted(((ms, module) for module, ms in least.items()), reverse=True)


def _importtime_once(python: Path, lint: list[str], cwd: Path) -> dict[str, float]:
    done = subprocess.run(
        [
            str(python),
            "-X",
            "importtime",
            "-m",
            "targetcurves",
            *lint,
        ],
        cwd=cwd,
        env={**ENV, "XDG_CACHE_HOME": str(cwd / "user-cache")},
        capture_output=True,
        text=True,
    )
    modules: dict[str, float] = {}
    for line in done.stderr.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        self_us, _cumulative, name = line.removeprefix("import time:").split("|")
        modules[name.strip()] = modules.get(name.strip(), 0.0) + int(self_us) / 1000
    return modules


def lint_commands(venv: Path, name: str, work: Path) -> dict[str, tuple[list[str], Path]]:
    """The two lint commands of an environment, each version in a folder of its own (its lint
    cache, its Lark grammar cache)."""
    command = str(venv / "bin" / "targetcurves")
    (work / "user-cache").mkdir(parents=True, exist_ok=True)
    (work / "small.graphics").write_text(SMALL, encoding="utf-8")
    return {
        f"{name}`targetcurves lint small.graphics`, the file just edited": ([command, "lint", "small.graphics"], work),
        f"{name}`targetcurves lint small.graphics`, cached": ([command, "lint", "small.graphics"], work),
    }


def breakdown(python: Path, work: Path, runs: int, top: int, title: str) -> None:
    small = work / "small.graphics"

    def edit(run: int) -> None:
        small.write_text(f"-- edit for importtime {run}\n{SMALL}", encoding="utf-8")

    by_owner, modules = importtime(python, ["lint", "small.graphics"], work, runs, edit)
    print(f"\n{title}`-X importtime` of lint on the file just edited, least self time of {runs} runs (ms):")
    for who, ms in sorted(by_owner.items(), key=lambda item: -item[1]):
        print(f"  {who:<13} {ms:6.1f}")
    print(f"largest self times ({len(modules)} modules):")
    for ms, module in modules[:top]:
        print(f"  {ms:6.1f}  {module}")


def main() -> None:
    cli = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    cli.add_argument("--runs", type=int, default=21, help="runs of each command (median)")
    cli.add_argument("--venv", type=Path, default=None, help="use this environment as it is (made when absent)")
    cli.add_argument("--against", type=Path, default=None, help="an environment of another version, run alongside")
    cli.add_argument("--top", type=int, default=15, help="modules of largest self time listed")
    cli.add_argument("--import-runs", type=int, default=7, help="-X importtime runs (the least of each module)")
    args = cli.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        work = Path(folder)
        venv = args.venv or work / "venv"
        if not (venv / "bin" / "targetcurves").exists():
            install(venv)
        python = venv / "bin" / "python"
        commands = {}
        if args.against is not None:
            commands.update(lint_commands(args.against, "against: ", work / "against"))
        commands.update(lint_commands(venv, "", work / "this"))
        commands["`python -c pass`"] = ([str(python), "-c", "pass"], work)
        # what Lark's import alone costs (Lark stays the parser): the floor under a parse
        commands["`python -c 'import lark'`"] = ([str(python), "-c", "import lark"], work)
        for argv, cwd in commands.values():
            cpu(argv, cwd)  # warms the Lark grammar cache and fills the lint cache
        runs: dict[str, list[float]] = {label: [] for label in commands}
        for run in range(args.runs):
            for label, (argv, cwd) in commands.items():
                if label.endswith("just edited"):  # not in the lint cache: parsed and checked
                    (cwd / "small.graphics").write_text(f"-- edit {run}\n{SMALL}", encoding="utf-8")
                runs[label].append(cpu(argv, cwd))
        medians = {label: statistics.median(times) * 1000 for label, times in runs.items()}
        least = {label: min(times) * 1000 for label, times in runs.items()}
        bare, bare_least = medians["`python -c pass`"], least["`python -c pass`"]
        print(f"| CPU (user + sys) of {args.runs} alternating runs | median ms | x python -c pass | least ms | x |")
        print("|---|---|---|---|---|")
        for label, ms in medians.items():
            print(f"| {label} | {ms:.0f} | {ms / bare:.1f} | {least[label]:.0f} | {least[label] / bare_least:.1f} |")
        if args.against is not None:
            breakdown(args.against / "bin" / "python", work / "against", args.import_runs, args.top, "against: ")
        breakdown(python, work / "this", args.import_runs, args.top, "")


if __name__ == "__main__":
    main()
