"""The names in a curve: its keys, its behaviours and its interpolation methods."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ..core.diagnostics import Diagnostic, Edit, Fix
from ..core.didyoumean import did_you_mean, suggest
from ..facts.constants import BEHAVIOURS, CURVE_KEYS, INTERPOLATIONS
from ..facts.curvefacts import ABSENT
from ..text.syntax import Positional
from .base import CurveRule, key_text, replace_string_fix

if TYPE_CHECKING:  # pragma: no cover
    from ..facts.curvefacts import CurveFacts, PlainCurve


_KNOWN_INTERPOLATIONS = frozenset(INTERPOLATIONS)


class UnknownBehaviour(CurveRule):
    """A behaviour that is not one of the five.

    `pre_behaviour` and `post_behaviour` say what the curve does before its first and after
    its last input: `"constant"`, `"gradient"`, `"cycle"`, `"oscillate"` or
    `"cycle_relative"`. The finding is at the string, with the closest name; the fix writes
    that name where it is certain: the string differs only in case, blanks or `-` for `_`
    (`"Cycle-Relative"`), is an abbreviation of exactly one name (`"osc"`), is one typing slip
    (a letter added, left out, changed, or two neighbours swapped) from exactly one name
    (`"cycel"`), or is a near miss of exactly one name (difflib similarity 0.8 or more, every
    other name below 0.6). Otherwise the finding only suggests.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      post_behaviour = "cycel"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      post_behaviour = "cycle"
    }
    ```
    """

    code = "TC107"
    name = "unknown-behaviour"
    fixable = True

    def plainly_fine(self, plain: PlainCurve) -> bool:
        table = plain.table
        for key in ("pre_behaviour", "pre_behavior", "post_behaviour", "post_behavior"):
            value = table.get(key)
            if type(value) is str and value not in BEHAVIOURS:
                return False
        return True

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        for side in ("pre", "post"):
            for key in facts.behaviour(side).keys:
                value = facts.table.get(key)
                if type(value) is str and value not in BEHAVIOURS:
                    suggestion, certain = suggest(value, BEHAVIOURS)
                    span = facts.value_span(key)
                    fix = (
                        replace_string_fix(span, suggestion, f'write "{suggestion}"')
                        if certain and suggestion
                        else None
                    )
                    yield self.at(
                        facts,
                        f'unknown {key} `"{value}"`{did_you_mean(suggestion)} (known: {", ".join(BEHAVIOURS)})',
                        span,
                        fix,
                    )


class UnknownInterpolation(CurveRule):
    """An interpolation that is not one of the three.

    `interpolation` is `"step"`, `"linear"` or `"bezier"`, for the whole curve or, in a table,
    for each point. The finding is at the string, with the closest name; the fix writes that
    name where it is certain, as for unknown-behaviour (TC107): `"Linear"`, `"lin"`, `"linaer"`,
    `"stpe"`.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "linaer"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "linear"
    }
    ```
    """

    code = "TC108"
    name = "unknown-interpolation"
    fixable = True

    def plainly_fine(self, plain: PlainCurve) -> bool:
        interpolation = plain.interpolation
        if interpolation is ABSENT:
            return True
        if type(interpolation) is str:
            return interpolation in INTERPOLATIONS
        return type(interpolation) is list and _KNOWN_INTERPOLATIONS.issuperset(interpolation)

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        for position, value in facts.unknown_interpolations:
            suggestion, certain = suggest(value, INTERPOLATIONS)
            if position is None:
                span = facts.value_span("interpolation")
                where = "interpolation"
            else:
                span = facts.item_span("interpolation", position)
                where = f"interpolation of point {position}"
            fix = replace_string_fix(span, suggestion, f'write "{suggestion}"') if certain and suggestion else None
            yield self.at(
                facts,
                f'unknown {where} `"{value}"`{did_you_mean(suggestion)} (known: {", ".join(INTERPOLATIONS)})',
                span,
                fix,
            )


class BehaviourSpelling(CurveRule):
    """`pre_behavior` / `post_behavior` instead of the canonical spelling.

    The original documentation spells the keys both ways, and both are read; `pre_behaviour`
    and `post_behaviour` are the canonical spellings, so that searching and tooling find one
    name. The finding is at the key; the fix renames it.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      pre_behavior = "cycle"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      pre_behaviour = "cycle"
    }
    ```
    """

    code = "TC111"
    name = "behaviour-spelling"
    severity = "warning"
    fixable = True

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        for side in ("pre", "post"):
            behaviour = facts.behaviour(side)
            if behaviour.keys != [f"{side}_behavior"]:
                continue  # canonical, absent, or both (conflicting-spelling)
            key = behaviour.keys[0]
            span = facts.key_span(key)
            yield self.at(
                facts,
                f"`{key}` is the other spelling of `{behaviour.canonical}`: write `{behaviour.canonical}`",
                span,
                _rename_fix(span, behaviour.canonical),
            )


def _rename_fix(span, canonical: str) -> Fix | None:
    """Rename `*_behavior` to `*_behaviour` inside the key as written (`name`, `"name"` or
    `["name"]` alike)."""
    if span is None:
        return None
    at = span.text.find("behavior")
    if at < 0:
        return None  # written with escapes: leave it to a person
    start = span.start + at
    return Fix(f"rename the key to `{canonical}`", (Edit(span.path, start, start + len("behavior"), "behaviour"),))


class ConflictingSpelling(CurveRule):
    """Both spellings of one behaviour key in one curve.

    `pre_behaviour` and `pre_behavior` are the same setting; a curve that gives both leaves it
    unclear which one is meant (and tools disagree about which wins). The finding is at the
    one written later; keep one of them.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      pre_behaviour = "cycle"
      pre_behavior = "constant"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      pre_behaviour = "cycle"
    }
    ```
    """

    code = "TC112"
    name = "conflicting-spelling"

    def plainly_fine(self, plain: PlainCurve) -> bool:
        table = plain.table
        return not ("pre_behaviour" in table and "pre_behavior" in table) and not (
            "post_behaviour" in table and "post_behavior" in table
        )

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        for side in ("pre", "post"):
            keys = facts.behaviour(side).keys
            if len(keys) == 2:
                first, later = keys
                span = facts.key_span(first)
                notes = facts.notes + (
                    (f"`{first}` is given at line {span.line}, column {span.column}",) if span else ()
                )
                yield self.finding(
                    f"both `{first}` and `{later}` are given: they are one setting, keep one",
                    facts.key_span(later) or facts.curve_span,
                    notes=notes,
                )


class UnknownCurveKey(CurveRule):
    """A key that a curve does not use.

    A curve uses `input`, `output`, `in_tangent`, `out_tangent`, `interpolation`,
    `pre_behaviour` and `post_behaviour` (and the spellings `pre_behavior`, `post_behavior`);
    anything else is ignored, which is most often a misspelling whose setting silently does not
    apply. The finding is at the key, with the closest key the curve lacks.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      intepolation = "step"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "step"
    }
    ```
    """

    code = "TC113"
    name = "unknown-curve-key"
    severity = "warning"

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        if not facts.unknown_keys:
            return
        absent = [k for k in CURVE_KEYS if k not in facts.table and not _spelt_otherwise(facts, k)]
        for key in facts.unknown_keys:
            if isinstance(key, int):  # never a bool: table keys are int or str
                if isinstance(facts.table.entry(key), Positional):
                    yield self.at(
                        facts, "a curve has no positional entries: this value is not used", facts.value_span(key)
                    )
                    continue
                yield self.at(facts, f"a curve does not use the key `{key_text(key)}`", facts.key_span(key))
                continue
            suggestion = suggest(key, absent)[0] if absent else None
            yield self.at(facts, f"a curve does not use the key `{key}`{did_you_mean(suggestion)}", facts.key_span(key))


def _spelt_otherwise(facts: CurveFacts, key: str) -> bool:
    return key.endswith("_behaviour") and key.replace("behaviour", "behavior") in facts.table


class BehaviourWithoutEffect(CurveRule):
    """A cycle, oscillate, cycle_relative or gradient behaviour on a single-point curve.

    A curve with one point is constant everywhere: there is no range to repeat and no two
    points to take a gradient from, so these behaviours do nothing. Usually the curve was
    meant to have more points, or the behaviour is left over. The finding is at the behaviour.

    **Failing example**

    ```lua
    curve = {
      input = { 0 }
      output = { 1 }
      post_behaviour = "cycle"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 1, 2 }
      post_behaviour = "cycle"
    }
    ```
    """

    code = "TC116"
    name = "behaviour-without-effect"
    severity = "warning"

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        if facts.point_count != 1 or not facts.input.clean:
            return
        for side in ("pre", "post"):
            for key in facts.behaviour(side).keys:
                value = facts.table.get(key)
                if value in ("gradient", "cycle", "oscillate", "cycle_relative"):
                    yield self.at(
                        facts,
                        f'"{value}" has no effect on a curve with one point: it is constant everywhere',
                        facts.value_span(key),
                    )
