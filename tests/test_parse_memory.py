"""The parser's peak memory stays under the multiple of the input that docs/format.md (Limits)
documents, for every kind of content bench/parse.py measures (here on small files, traced)."""

from __future__ import annotations

import importlib.util
import tracemalloc

import pytest
from conftest import ROOT

import targetcurves

#: docs/format.md, Limits: "peak memory at most 200 × the size of the file".
BOUND = 200

_spec = importlib.util.spec_from_file_location("bench_parse", ROOT / "bench" / "parse.py")
assert _spec is not None and _spec.loader is not None
bench = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench)


@pytest.mark.parametrize("kind", list(bench.MEMORY_KINDS))
def test_peak_memory_is_bounded_by_a_multiple_of_the_input(kind):
    text = bench.MEMORY_KINDS[kind](40_000)
    targetcurves.loads("a = 1")  # one-time set-up is not what is measured
    tracemalloc.start()
    try:
        targetcurves.loads(text)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak <= BOUND * len(text), f"{kind}: {peak / len(text):.0f}x the input"


def test_the_documented_bound_is_this_one():
    text = " ".join((ROOT / "docs" / "format.md").read_text(encoding="utf-8").replace("**", "").split())
    assert f"at most {BOUND} × the size of the file" in text
