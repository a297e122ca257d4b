"""Golden tests of the canonical style: each construct (tests/golden/*.before) and the examples.

`UPDATE_GOLDEN=1 pytest tests/test_format_golden.py` rewrites the expected files; review the
diff before committing it.
"""

import os
from pathlib import Path

import pytest
from conftest import EXAMPLES, ROOT

from targetcurves.gate.verify import layout_difference
from targetcurves.rewrite.format import format_text
from targetcurves.text.parser import parse

GOLDEN = ROOT / "tests" / "golden"
CASES = sorted(GOLDEN.glob("*.before"))
EXAMPLE_FILES = sorted(EXAMPLES.rglob("*.graphics"))


def _check(source: Path, expected_path: Path) -> None:
    data = source.read_bytes()
    formatted = format_text(data, source.name)
    if os.environ.get("UPDATE_GOLDEN"):
        expected_path.write_bytes(formatted.encode("utf-8"))
    expected = expected_path.read_bytes().decode("utf-8")
    assert formatted == expected
    assert format_text(formatted) == formatted  # the golden output is itself canonical
    assert layout_difference(parse(data), parse(formatted)) is None


def test_every_construct_has_a_golden_case():
    names = {case.name.removesuffix(".before") for case in CASES}
    assert {
        "nested_tables",
        "long_arrays",
        "comments",
        "includes",
        "quoted_keys",
        "empty_tables",
        "interpolation",
        "outputs_3d",
        "numbers_and_separators",
    } <= names


@pytest.mark.parametrize("case", CASES, ids=lambda p: p.name.removesuffix(".before"))
def test_construct(case: Path):
    _check(case, case.with_suffix(".after"))


@pytest.mark.parametrize("example", EXAMPLE_FILES, ids=lambda p: p.name)
def test_example(example: Path):
    _check(example, GOLDEN / f"example_{example.name}.after")


def _style_examples():
    """The (before, after) pairs of docs/style.md: a `-- Before` code block and the next one."""
    import re

    blocks = re.findall(r"```lua\n(.*?)```", (ROOT / "docs" / "style.md").read_text(), re.DOTALL)
    pairs = []
    for block, following in zip(blocks, blocks[1:], strict=False):
        if block.startswith("-- Before") and following.startswith("-- After"):
            pairs.append((block.split("\n", 1)[1], following.split("\n", 1)[1]))
    return pairs


def test_the_examples_of_the_style_guide_are_true():
    pairs = _style_examples()
    assert len(pairs) >= 2
    for before, after in pairs:
        assert format_text(before) == after
