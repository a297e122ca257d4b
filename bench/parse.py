"""Parse throughput, peak memory and start-up of targetcurves, beside its peers, in one run.

    python bench/parse.py            # 1 MB and 10 MB files
    python bench/parse.py --quick    # 1 MB only, fewer repeats
    python bench/parse.py --speed    # only the speed table (1 MB and 10 MB)

The same generated content is written three ways: Targetware as real files are laid out (keys on
their own lines, one-line arrays with commas, rows on separate lines), its Lua-compatible form
(a comma after every field) and JSON (`json.dumps`, one line, about the same size). Each peer reads the
form it understands:

- targetcurves: text -> data model (`targetcurves.loads`), and the same plus `Table.to_python()`
- json.loads on the JSON form
- lupa (real Lua 5.4): `execute("return {...}")` plus conversion to Python objects
- slpp (pure-Python Lua-table decoder) on the Lua-compatible form (1 MB only: it is slow)

A recovery table (`--recovery`; part of every run) times files full of mistakes of about
400 KB (runs of `[`, of `}`, keys with no values, a soup of random tokens, unclosed strings,
`= =`; each as one long line and as one mistake a line) against a valid file of the same size:
the time per byte of each as a multiple of the valid file's (at most 3, docs/format.md#limits).
A parse reports one error a line and stops after MAX_ERRORS of them.

A second table measures peak memory by kind of content (`--memory`; part of every run): a file
made of nothing but one kind (strings, keys, empty tables, `{1}, `, comments ...), each read in
its own subprocess, tracemalloc's peak and the growth of the resident set (ru_maxrss) both
divided by the file's size. docs/format.md (Limits) states the bound these stay under, and
tests/test_parse_memory.py holds it on small files of the same kinds (MEMORY_KINDS below).

Every measurement runs in a fresh subprocess: time is the best of several runs, in CPU time of
the process (the machine is shared: wall time measures the neighbours too); peak memory is
tracemalloc's peak during one more run (what parsing allocates at most, the result it keeps
included; the input text is not counted). Lua's own heap is invisible to tracemalloc, so lupa's
figure counts only the Python side. Ratios are against json.loads measured in this same run;
speed is never asserted by a test.
"""

from __future__ import annotations

import argparse
import json
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


# ---- content -----------------------------------------------------------------------------------

#: One kind of content each, about `n` bytes: what costs the parser most per byte of input.
MEMORY_KINDS = {
    "numbers `1, `": lambda n: "t = { " + "1, " * (n // 3) + "}",
    "mixed numerals `1, .5, `": lambda n: "t = { " + "1, .5, " * (n // 7) + "}",
    'strings `"ab", `': lambda n: "t = { " + '"ab", ' * (n // 6) + "}",
    "distinct strings": lambda n: "t = { " + "".join(f'"s{i}", ' for i in range(n // 10)) + "}",
    "booleans `true, `": lambda n: "t = { " + "true, " * (n // 6) + "}",
    "keys `k1 = 1`": lambda n: "".join(f"k{i} = 1\n" for i in range(n // 10)),
    "tables of one `{1}, `": lambda n: "t = { " + "{1}, " * (n // 5) + "}",
    "rows `{1, 2}, `": lambda n: "t = { " + "{1, 2}, " * (n // 8) + "}",
    "empty tables `{}, `": lambda n: "t = { " + "{}, " * (n // 4) + "}",
    "keyed tables `{a=1}, `": lambda n: "t = { " + "{a=1}, " * (n // 7) + "}",
    "comments `--c`": lambda n: "--c\n" * (n // 4) + "a = 1",
    "one line of a curve file": lambda n: " ".join(
        f'c{i} = {{ input = {{ 0, 1 }} output = {{ 0, 1 }} interpolation = "bezier" }}' for i in range(n // 70)
    ),
}


#: Files full of mistakes, about `n` bytes each: what error recovery must pass over.
_SOUP_TOKENS = ["{", "}", "[", "]", "=", ",", ";", "x", "1", '"s"', "true", "nil", "include", "--c\n", "1.5", "k ="]


def _soup(n: int, line: int | None) -> str:
    import random

    rng = random.Random(3)
    out, size, width = [], 0, 0
    while size < n:
        token = rng.choice(_SOUP_TOKENS)
        out.append(token)
        size += len(token) + 1
        width += len(token) + 1
        if line is not None and width >= line:
            out.append("\n")
            width = 0
    return " ".join(out)


MISTAKES = {
    "runs of `[` (one line)": lambda n: "[" * n,
    "runs of `[` (lines of 80)": lambda n: ("[" * 79 + "\n") * (n // 80),
    "runs of `}` (one line)": lambda n: "}" * n,
    "runs of `}` (lines of 80)": lambda n: ("}" * 79 + "\n") * (n // 80),
    "keys with no values (one line)": lambda n: "".join(f"k{i} = " for i in range(n // 9)),
    "keys with no values (a line each)": lambda n: "".join(f"k{i} =\n" for i in range(n // 8)),
    "soup of random tokens (one line)": lambda n: _soup(n, None),
    "soup of random tokens (lines of 80)": lambda n: _soup(n, 80),
    "unclosed strings (a line each)": lambda n: "".join(f'k{i} = "abc\n' for i in range(n // 12)),
    "unclosed strings (one line)": lambda n: 'k = "' + "abc " * (n // 4),
    "`= =` (one line)": lambda n: "".join(f"k{i} = = {i}, " for i in range(n // 14)),
    "`= =` (a line each)": lambda n: "".join(f"k{i} = = {i}\n" for i in range(n // 13)),
    "a valid file with 40 mistakes spread": None,  # made from the valid file (recovery_table)
}


def _with_mistakes(valid: str, count: int) -> str:
    lines = valid.split("\n")
    step = max(1, len(lines) // count)
    for i in range(step // 2, len(lines), step):
        lines[i] = lines[i] + " = ="
    return "\n".join(lines)


def _recovery_child(path: str, repeats: int) -> None:
    sys.path.insert(0, str(ROOT))
    from targetcurves import ParseError, loads

    text = Path(path).read_text(encoding="utf-8")
    loads("a = 1")  # Lark's tables are set up once, not counted
    times, errors = [], 0
    for _ in range(repeats):
        start = time.process_time()
        try:
            loads(text)
            errors = 0
        except ParseError as error:
            errors = len(error.diagnostics)
        times.append(time.process_time() - start)
    print(json.dumps({"seconds": min(times), "errors": errors}))


def recovery_table(size: int, repeats: int = 3) -> None:
    """Files full of mistakes against a valid file of the same size, in time per byte."""
    print(f"\n## error recovery: files full of mistakes, {size / 1e3:.0f} KB each, best of {repeats}")
    valid = to_targetware(generate(size))
    files = {"a valid file (the bench's content)": valid}
    for kind, make in MISTAKES.items():
        files[kind] = _with_mistakes(valid, 40) if make is None else make(size)
    print(f"{'content':<40} {'KB':>6} {'time':>8} {'errors':>6} {'time per byte ÷ valid':>22}")
    base = None
    with tempfile.TemporaryDirectory() as folder:
        for kind, text in files.items():
            path = Path(folder) / "mistakes.graphics"
            path.write_text(text, encoding="utf-8")
            done = subprocess.run(
                [sys.executable, __file__, "--recovery-child", str(path), str(repeats)],
                capture_output=True,
                text=True,
                check=False,
            )
            if done.returncode != 0:
                raise SystemExit(f"{kind} failed:\n{done.stderr}")
            result = json.loads(done.stdout)
            per_byte = result["seconds"] / len(text)
            base = base or per_byte
            print(
                f"{kind:<40} {len(text) / 1e3:6.0f} {result['seconds'] * 1e3:6.1f}ms {result['errors']:6d}"
                f" {per_byte / base:21.2f}x"
            )


def memory_of(kind: str, size: int) -> dict:
    """Peak memory of `targetcurves.loads` on `size` bytes of one kind, in this process:
    tracemalloc's peak and the resident set's growth, each as a multiple of the input."""
    import resource
    import tracemalloc

    import targetcurves

    text = MEMORY_KINDS[kind](size)
    targetcurves.loads("a = 1")  # Lark's tables are set up once, not counted
    start = time.process_time()
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    result = targetcurves.loads(text)
    seconds = time.process_time() - start
    rss = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) * 1024
    del result
    tracemalloc.start()
    _kept = targetcurves.loads(text)  # alive while the peak is read
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return {"bytes": len(text), "traced": peak / len(text), "rss": rss / len(text), "seconds": seconds}


def _numeral(rng: random.Random, scale: float) -> float | int:
    kind = rng.random()
    if kind < 0.15:
        return rng.randint(-5, 400)
    value = rng.uniform(-scale, scale)
    if kind < 0.5:
        return round(value, rng.randint(1, 4))
    return float(f"{value:.17g}")


def _curve(rng: random.Random) -> dict:
    points = rng.randint(8, 120)
    dims = rng.choice((1, 1, 3))
    xs, x = [], 0.0
    for _ in range(points):
        x += rng.uniform(0.01, 2.0)
        xs.append(float(f"{x:.17g}") if rng.random() < 0.6 else round(x, 3))
    curve: dict = {
        "pre_behaviour": rng.choice(("constant", "gradient", "cycle")),
        "post_behaviour": rng.choice(("constant", "gradient", "oscillate", "cycle_relative")),
        "input": xs,
    }
    if dims == 1:
        curve["output"] = [_numeral(rng, 100.0) for _ in range(points)]
    else:
        curve["output"] = [[_numeral(rng, 1.0) for _ in range(dims)] for _ in range(points)]
    if rng.random() < 0.6:
        width = 2 * dims
        curve["in_tangent"] = [[_numeral(rng, 10.0) for _ in range(width)] for _ in range(points)]
        curve["out_tangent"] = [[_numeral(rng, 10.0) for _ in range(width)] for _ in range(points)]
        curve["interpolation"] = "bezier"
    elif rng.random() < 0.5:
        curve["interpolation"] = [rng.choice(("step", "linear")) for _ in range(points)]
    else:
        curve["interpolation"] = "linear"
    return curve


def generate(size: int, seed: int = 1) -> dict:
    """A curve-heavy document of about `size` bytes of Targetware text."""
    rng = random.Random(seed)
    doc: dict = {"model": "bench.mesh", "scale": 1.0, "lod_distances": [50, 200, 800]}
    parts: list = []
    doc["parts"] = parts
    written = 0
    index = 0
    while written < size:
        part = {
            "name": f"part_{index}",
            "visible": rng.random() < 0.8,
            "colour": [round(rng.random(), 3) for _ in range(3)],
            "rotation": _curve(rng),
        }
        if rng.random() < 0.5:
            part["translation"] = _curve(rng)
        parts.append(part)
        written += len(to_targetware({"p": part}))
        index += 1
    return doc


def _format_number(value) -> str:
    return repr(value) if type(value) is float else str(value)


def _is_number_list(value) -> bool:
    return isinstance(value, list) and all(type(v) in (int, float) for v in value)


def to_targetware(value: dict, lua: bool = False) -> str:
    """Real files' layout; with `lua`, a comma after every field (the Lua-compatible form)."""
    out: list[str] = []
    sep = "," if lua else ""

    def scalar(v) -> str:
        if type(v) is bool:
            return "true" if v else "false"
        if type(v) is str:
            return json.dumps(v)
        return _format_number(v)

    def inline(values) -> str:
        return "{ " + ", ".join(scalar(v) for v in values) + " }"

    def body(items, depth: int) -> None:
        pad = "\t" * depth
        for key, v in items:
            lead = pad if key is None else f"{pad}{key} = "
            if isinstance(v, list) and (_is_number_list(v) or all(type(x) is str for x in v)):
                out.append(f"{lead}{inline(v)}{sep}")
            elif isinstance(v, list) and all(_is_number_list(x) for x in v):
                out.append(lead.rstrip(" ") if key is not None else pad.rstrip())
                out.append(pad + "{")
                out.extend(f"{pad}\t{inline(row)}{sep}" for row in v)
                out.append(f"{pad}}}{sep}")
            elif isinstance(v, (list, dict)):
                if key is not None:
                    out.append(f"{pad}{key} =")
                out.append(pad + "{")
                inner = v.items() if isinstance(v, dict) else ((None, x) for x in v)
                body(inner, depth + 1)
                out.append(f"{pad}}}{sep}")
            else:
                out.append(f"{lead}{scalar(v)}{sep}")

    body(value.items(), 0)
    return "\n".join(out) + "\n"


def to_json(value: dict) -> str:
    return json.dumps(value)


# ---- the measured jobs (run in a child process) -------------------------------------------------


def _lua_to_python(lua_type, value):
    if lua_type(value) != "table":
        return value
    keys = list(value.keys())
    if keys == list(range(1, len(keys) + 1)):
        return [_lua_to_python(lua_type, value[k]) for k in keys]
    return {k: _lua_to_python(lua_type, value[k]) for k in keys}


def _job(tool: str):
    """(reader, callable(text)) of one tool; imports happen before the baseline."""
    if tool == "targetcurves":
        import targetcurves

        return lambda text: targetcurves.loads(text)
    if tool == "targetcurves+to_python":
        import targetcurves

        return lambda text: targetcurves.loads(text).to_python()
    if tool == "json.loads":
        return json.loads
    if tool == "lupa (Lua 5.4)":
        from lupa import lua54

        runtime = lua54.LuaRuntime()
        lua_type = lua54.lua_type
        return lambda text: _lua_to_python(lua_type, runtime.execute("return {" + text + "}"))
    if tool == "slpp":
        from slpp import slpp

        return lambda text: slpp.decode("{" + text + "}")
    raise ValueError(tool)


def memory_table(size: int) -> None:
    print(f"\n## peak memory by kind of content, {size / 1e6:.1f} MB each (a subprocess per kind)")
    print(f"{'content':<28} {'MB/s':>7} {'traced peak ÷ file':>19} {'RSS growth ÷ file':>18}")
    for kind in MEMORY_KINDS:
        done = subprocess.run(
            [sys.executable, __file__, "--memory-child", kind, str(size)], capture_output=True, text=True, check=False
        )
        if done.returncode != 0:
            raise SystemExit(f"{kind} failed:\n{done.stderr}")
        result = json.loads(done.stdout)
        speed = result["bytes"] / 1e6 / max(result["seconds"], 1e-9)
        print(f"{kind:<28} {speed:7.1f} {result['traced']:18.1f}x {result['rss']:17.1f}x")


def _child(tool: str, path: str, repeats: int) -> None:
    import tracemalloc

    sys.path.insert(0, str(ROOT))
    run = _job(tool)
    text = Path(path).read_text(encoding="utf-8")
    # a warm-up on a tiny text, so that one-time set-up (Lark's tables) is not counted as memory
    run({"json.loads": "[1]"}.get(tool, "a = 1"))
    times = []
    for _ in range(repeats):
        start = time.process_time()
        result = run(text)
        times.append(time.process_time() - start)
        del result
    tracemalloc.start()
    result = run(text)  # kept alive until the peak is read
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    del result
    print(json.dumps({"seconds": min(times), "peak_bytes": peak}))


def measure(tool: str, path: Path, repeats: int) -> dict:
    done = subprocess.run(
        [sys.executable, __file__, "--child", tool, str(path), str(repeats)],
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        raise SystemExit(f"{tool} failed:\n{done.stderr}")
    return json.loads(done.stdout)


def startup(runs: int) -> list[tuple[str, float]]:
    tiny = 'curve = { input = { 0, 1 }, output = { 0, 1 } }\nname = "x"\n'
    commands = [
        ("python -c pass", [sys.executable, "-c", "pass"]),
        (
            "import targetcurves + parse a tiny file",
            [sys.executable, "-c", f"import targetcurves; targetcurves.loads({tiny!r})"],
        ),
    ]
    rows = []
    for label, command in commands:
        walls = []
        for _ in range(runs):
            start = time.perf_counter()
            subprocess.run(command, check=True, cwd=ROOT)
            walls.append(time.perf_counter() - start)
        rows.append((label, statistics.median(walls)))
    return rows


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        _child(sys.argv[2], sys.argv[3], int(sys.argv[4]))
        return
    if len(sys.argv) > 1 and sys.argv[1] == "--recovery-child":
        _recovery_child(sys.argv[2], int(sys.argv[3]))
        return
    if len(sys.argv) > 1 and sys.argv[1] == "--memory-child":
        sys.path.insert(0, str(ROOT))
        print(json.dumps(memory_of(sys.argv[2], int(sys.argv[3]))))
        return
    cli = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    cli.add_argument("--quick", action="store_true", help="1 MB only, fewer repeats")
    cli.add_argument("--sizes", default=None, help="comma-separated sizes in MB (default 1,10)")
    cli.add_argument("--memory", type=float, default=None, metavar="MB", help="only the memory table, MB per kind")
    cli.add_argument("--recovery", action="store_true", help="only the error-recovery table")
    cli.add_argument("--speed", action="store_true", help="only the speed table (of --sizes)")
    args = cli.parse_args()
    if args.memory is not None:
        memory_table(int(args.memory * 1_000_000))
        return
    if args.recovery:
        recovery_table(400_000)
        return
    sizes = [float(s) for s in (args.sizes or ("1" if args.quick else "1,10")).split(",")]
    from deps import missing_peers

    absent = missing_peers("bench/parse.py", "lupa", "slpp")
    tools = ["json.loads", "targetcurves", "targetcurves+to_python", "lupa (Lua 5.4)", "slpp"]
    tools = [t for t in tools if {"lupa (Lua 5.4)": "lupa", "slpp": "slpp"}.get(t) not in absent]
    with tempfile.TemporaryDirectory() as folder:
        for mb in sizes:
            doc = generate(int(mb * 1_000_000))
            forms = {
                "targetware": to_targetware(doc),
                "lua": to_targetware(doc, lua=True),
                "json": to_json(doc),
            }
            paths = {}
            for name, text in forms.items():
                paths[name] = Path(folder) / f"bench.{name}"
                paths[name].write_text(text, encoding="utf-8")
            size = len(forms["targetware"].encode())
            repeats = 5 if mb >= 5 else (5 if args.quick else 9)
            print(f"\n## {size / 1e6:.1f} MB Targetware file ({len(doc['parts'])} parts), best of {repeats}")
            print(
                f"{'tool':<26} {'input':>10} {'MB/s':>8} {'time':>9} {'speed vs json':>13} {'peak MB':>8} {'peak ÷ file':>11}"
            )
            results = {}
            for tool in tools:
                if tool == "slpp" and mb > 1:
                    continue
                form = {"json.loads": "json", "lupa (Lua 5.4)": "lua", "slpp": "lua"}.get(tool, "targetware")
                reps = 1 if tool == "slpp" else repeats
                result = measure(tool, paths[form], reps)
                nbytes = len(forms[form].encode())
                results[tool] = (result, nbytes)
                json_seconds = results["json.loads"][0]["seconds"]
                seconds = result["seconds"]
                peak_mb = result["peak_bytes"] / 1e6
                print(
                    f"{tool:<26} {form:>10} {nbytes / 1e6 / seconds:8.1f} {seconds * 1e3:7.0f}ms"
                    f" {'1/%.2f' % (seconds / json_seconds):>13} {peak_mb:8.1f} {peak_mb * 1e6 / nbytes:10.1f}x"
                )
    if args.speed:
        return
    memory_table(1_000_000 if args.quick else 2_000_000)
    recovery_table(400_000)
    print("\n## start-up (median of 15 runs, wall)")
    for label, wall in startup(15):
        print(f"{label:<42} {wall * 1e3:6.0f} ms")


if __name__ == "__main__":
    main()
