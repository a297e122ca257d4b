"""Format throughput beside parsing alone, measured in one run on the same generated text.

    python bench/format.py            # a 10 MB curve-heavy file
    python bench/format.py --quick    # 1 MB, fewer repeats

The content is bench/parse.py's generated document (parts with scalar and 3-D curves, tangent
tables, per-point interpolation), with a comment before every curve and after every part's
name, written two ways:

- "as exported": the generator's layout: arrays on one line however long (most must wrap);
- "canonical": that file formatted once: what a pre-commit run sees on files it formatted before.

For each: the parse alone (`parse`), the formatter's own work on the parsed tree
(`format_document`), and the whole of `format_text` (parse + format), each the best of several
runs, interleaved; and what `targetcurves format` adds on a file that changes (parsing the
result again and comparing it with the original, its safety check). The target is
format_text ≤ 2 × parse. Nothing here is asserted: the ratios are printed.
"""

from __future__ import annotations

import argparse
import importlib.util
import re
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from targetcurves.rewrite.format import difference, format_document, format_text  # noqa: E402 - after the path is set
from targetcurves.text.parser import parse  # noqa: E402 - after the path is set


def _generator():
    spec = importlib.util.spec_from_file_location("bench_parse", Path(__file__).with_name("parse.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def exported_text(size: int) -> str:
    generator = _generator()
    text = generator.to_targetware(generator.generate(size))
    text = re.sub(r"(?m)^(\t*)(rotation|translation) =$", r"\1-- the \2 curve, in degrees\n\1\2 =", text)
    return re.sub(r'(?m)^(\t*name = "part_\d+")$', r"\1 -- exported", text)


def best(function, text, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function(text)
        times.append(time.perf_counter() - start)
    return min(times)


def measure(name: str, text: str, repeats: int) -> None:
    document = parse(text)
    formatted = format_document(document)
    jobs = {
        "parse": lambda t: parse(t),
        "format_document (tree → text)": lambda t: format_document(document),
        "format_text (parse + format)": lambda t: format_text(t),
    }
    results = {label: [] for label in jobs}
    for _ in range(repeats):  # interleaved, so that a busy machine slows every job alike
        for label, job in jobs.items():
            results[label].append(best(job, text, 1))
    parse_seconds = min(results["parse"])
    size = len(text.encode("utf-8"))
    print(f"\n## {name}: {size / 1e6:.1f} MB, best of {repeats}")
    print(f"{'job':<34} {'time':>9} {'MB/s':>8} {'÷ parse':>8}")
    for label, times in results.items():
        seconds = min(times)
        print(f"{label:<34} {seconds * 1e3:7.0f}ms {size / 1e6 / seconds:8.1f} {seconds / parse_seconds:8.2f}")
    if formatted != text:
        start = time.perf_counter()
        assert difference(document, parse(formatted)) is None
        check = time.perf_counter() - start
        print(f"{'+ safety check (re-parse, compare)':<34} {check * 1e3:7.0f}ms {'':>8} {check / parse_seconds:8.2f}")
    else:
        print("(already canonical: `targetcurves format` compares the bytes and stops there)")


def main() -> None:
    cli = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    cli.add_argument("--quick", action="store_true", help="1 MB, fewer repeats")
    cli.add_argument("--size", type=float, default=None, help="size in MB (default 10)")
    args = cli.parse_args()
    size = args.size or (1.0 if args.quick else 10.0)
    repeats = 3 if args.quick else 5
    exported = exported_text(int(size * 1_000_000))
    parse("a = 1")  # the grammar's tables, built once, are not what is measured
    measure("as exported", exported, repeats)
    measure("canonical", format_text(exported), repeats)


if __name__ == "__main__":
    main()
