"""The readers' fast path (`read_curve(..., warnings=False)` on a curve every error-level rule
calls plainly fine) against the rules themselves: whenever it is taken, the rules find no error
and the slow path gives the same record. The fast path is derived from the rules' own
`plainly_fine` predicates, so a rule without one is never skipped (tests/test_validity.py)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from convert_strategies import curve_tables
from targetcurves.curves.reader import CurveRecord, _plain_record, find_curve_tables, read_curve
from targetcurves.data.loader import Loader
from targetcurves.data.model import Table
from targetcurves.facts.curvefacts import PlainCurve
from targetcurves.rules import all_rules, plainly_fine


def read_clean_curve(table: Table, path: str = "") -> CurveRecord | None:
    """The record the fast path gives, or None when it is not taken."""
    plain = PlainCurve(table)
    return _plain_record(plain, path) if plainly_fine(plain) else None


FIELDS = (
    "path",
    "input",
    "output",
    "dimension",
    "is_scalar",
    "in_tangent",
    "out_tangent",
    "interpolation",
    "pre",
    "post",
    "pre_key",
    "post_key",
)


def check_agrees(table: Table, path: str = "c") -> bool:
    """Compare the two readings; True when the fast path gave a record."""
    fast = read_clean_curve(table, path)
    slow = read_curve(table, path)
    if fast is None:
        return False
    assert read_curve(table, path, warnings=False) == fast
    assert slow.usable, [d.code for d in slow.errors]
    assert fast.table is slow.table and fast.diagnostics == []
    for name in FIELDS:
        # repr tells 1 from 1.0 and -0.0 from 0.0
        assert repr(getattr(fast, name)) == repr(getattr(slow, name)), name
    return True


@given(curve_tables())
def test_valid_curves_take_the_fast_path(table):
    assert check_agrees(table)


@given(curve_tables(allow_ints=False))
def test_valid_curves_in_text_take_the_fast_path(table):
    from targetcurves.rewrite.writer import write_table

    document = Table()
    document.set("c", table)
    loaded = Loader().loads(write_table(document), "c.graphics")
    ((path, curve),) = find_curve_tables(loaded.table)
    assert check_agrees(curve, path)


# ---- curves with something wrong, written as text (the lexer's number tables) and as tables --

NUMBERS = ["0", "1", "2.5", "-3", "1e999", "-1e999", '"1"', "true", "{ 1 }", "0x10", "1e308"]
ROW_ITEMS = ["0", "1", "2.5", "-1", "1e999", '"x"', "{ }", "k = 1"]
NAMES = ['"step"', '"linear"', '"bezier"', '"Bezier"', "1", "{ }"]
BEHAVIOUR_VALUES = ['"constant"', '"gradient"', '"cycle"', '"oscillate"', '"cycle_relative"', '"cycel"', "2", "{ }"]


@st.composite
def curve_texts(draw) -> str:
    """A curve that is mostly right, each of its parts wrong now and then."""
    n = draw(st.integers(0, 4))
    parts = []

    def slip() -> bool:
        return draw(st.integers(0, 12)) == 0

    def items(choices, count, good):
        values = [draw(st.sampled_from(choices[:good])) for _ in range(count)]
        if count and slip():
            values[draw(st.integers(0, count - 1))] = draw(st.sampled_from(choices))
        return values

    def length():
        return draw(st.integers(0, 5)) if slip() else n

    if not slip():
        xs = [str(i) if draw(st.booleans()) else f"{i}.5" for i in range(length())]
        if xs and slip():
            xs[draw(st.integers(0, len(xs) - 1))] = draw(st.sampled_from(NUMBERS))
        if slip():
            xs.append("extra = 1")
        parts.append("input = { " + ", ".join(xs) + " }")
    dim = draw(st.integers(0, 3))
    if not slip():
        if dim == 0:
            ys = items(NUMBERS, length(), 4)
        else:
            ys = [
                "{ " + ", ".join(items(ROW_ITEMS, draw(st.integers(0, 4)) if slip() else dim, 4)) + " }"
                for _ in range(length())
            ]
        if ys and slip():
            ys[0] = draw(st.sampled_from(["3", "{ 1, 2 }", '"y"']))
        parts.append("output = { " + ", ".join(ys) + " }")
    width = 2 * max(dim, 1)
    tangents = draw(st.sampled_from(["in", "out"])) if slip() else draw(st.sampled_from(["none", "both"]))
    for key in ("in_tangent", "out_tangent"):
        if tangents == "both" or tangents == key[:-8]:
            rows = [
                "{ " + ", ".join(items(ROW_ITEMS, draw(st.integers(0, 5)) if slip() else width, 4)) + " }"
                for _ in range(length())
            ]
            if slip():
                rows.append("3")
            parts.append(f"{key} = {{ " + ", ".join(rows) + " }")
    interpolation = draw(st.sampled_from(["none", "string", "table", "table"]))
    if interpolation == "string":
        parts.append("interpolation = " + draw(st.sampled_from(NAMES if slip() else NAMES[:3])))
    elif interpolation == "table":
        parts.append("interpolation = { " + ", ".join(items(NAMES, length(), 3)) + " }")
    for side in ("pre", "post"):
        spellings = (
            [("behaviour", "behavior"), ("behavior", "behaviour")] if slip() else [(), ("behaviour",), ("behavior",)]
        )
        for spelling in draw(st.sampled_from(spellings)):
            parts.append(
                f"{side}_{spelling} = " + draw(st.sampled_from(BEHAVIOUR_VALUES if slip() else BEHAVIOUR_VALUES[:5]))
            )
    if slip():
        parts.append(draw(st.sampled_from(["speed = 2", '"loose"', "[1] = 3"])))
    order = draw(st.permutations(parts))
    return "c = { " + "\n".join(order) + " }\n"


def as_code(table: Table) -> Table:
    """The same curve built in code (no number tokens: every row its own Table)."""
    copy = Table()
    for key, value in table.items():
        copy.set(key, as_code(value) if type(value) is Table else value)
    return copy


@settings(max_examples=400)
@given(curve_texts())
def test_the_fast_path_never_disagrees_with_the_rules(text):
    loaded = Loader().loads(text, "c.graphics")
    if loaded.errors:
        return
    for path, curve in find_curve_tables(loaded.table):
        check_agrees(curve, path)
        check_agrees(as_code(curve), path)


def test_every_documented_rule_example():
    taken = 0
    for rule in all_rules():
        doc = rule.documentation()
        for text in (doc.failing_example, doc.passing_example):
            loaded = Loader().loads(text, "example.graphics")
            for path, curve in find_curve_tables(loaded.table):
                taken += check_agrees(curve, path)
                check_agrees(as_code(curve), path)
    assert taken > 10  # the passing examples are clean


def test_what_needs_the_rules_is_left_to_them():
    texts = {
        "no points": "c = { input = { }, output = { } }",
        "an overflow": "c = { input = { 0, 1e999 }, output = { 0, 1 } }",
        "a huge sum": "c = { input = { 0, 1 }, output = { 1e308, 1e308 } }",
        "both spellings": 'c = { input = { 0, 1 }, output = { 0, 1 }, pre_behaviour = "cycle", pre_behavior = "cycle" }',
        "a bezier without handles": 'c = { input = { 0, 1 }, output = { 0, 1 }, interpolation = "bezier" }',
        "an unknown name": 'c = { input = { 0, 1 }, output = { 0, 1 }, interpolation = { "linear", "curve" } }',
        "a boolean": "c = { input = { 0, true }, output = { 0, 1 } }",
        "rows of two lengths": "c = { input = { 0, 1 }, output = { { 0, 1 }, { 1 } } }",
    }
    for what, text in texts.items():
        ((path, curve),) = find_curve_tables(Loader().loads(text, "c.graphics").table)
        assert read_clean_curve(curve, path) is None, what
        assert read_clean_curve(as_code(curve), path) is None, what
    # a huge sum of finite numbers is a doubt, not an error: read_curve decides
    ((path, curve),) = find_curve_tables(Loader().loads(texts["a huge sum"], "c.graphics").table)
    assert read_curve(curve, path).usable
