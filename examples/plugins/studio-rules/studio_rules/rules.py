"""The studio's rules: codes ST101 and ST102 (the prefix `ST` is the studio's own)."""

from __future__ import annotations

from collections.abc import Iterator

from targetcurves.rules import CurveFacts, CurveRule, Diagnostic, Edit, Fix


class LightCycles(CurveRule):
    """A light's curve that does not cycle.

    The studio's lights flicker, pulse or rotate for as long as the scene runs, so a curve in
    a part named `light` (anywhere in its path) repeats: its `post_behaviour` is `"cycle"`.
    The finding is at the behaviour (the fix writes `"cycle"`; it is unsafe, as the curve
    then means something else after its last input), or at the curve when it has none.

    **Failing example**

    ```lua
    light = {
      input = { 0, 1 }
      output = { 0, 1 }
      post_behaviour = "constant"
    }
    ```

    **Passing example**

    ```lua
    light = {
      input = { 0, 1 }
      output = { 0, 1 }
      post_behaviour = "cycle"
    }
    ```
    """

    code = "ST101"
    name = "light-cycles"
    severity = "warning"
    fixable = True
    messages = {
        "other": 'a light\'s curve cycles: its post_behaviour is "{value}", not "cycle"',
        "none": 'a light\'s curve cycles: give it post_behaviour = "cycle"',
    }
    fix_titles = {"cycle": 'write "cycle"'}

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        if "light" not in facts.path.lower():
            return
        post = facts.behaviour("post")
        if post.key is None:
            yield self.at(facts, self.message("none"), facts.curve_span)
        elif post.value != "cycle" and isinstance(post.value, str):
            span = facts.value_span(post.key)
            # unsafe: the curve then means something else after its last input (lint --fix
            # applies it with --unsafe-fixes; an editor offers it, not preferred)
            edit = Edit(span.path, span.start, span.end, '"cycle"') if span else None
            fix = Fix(self.fix_title("cycle"), (edit,), "unsafe") if edit else None
            yield self.at(facts, self.message("other", value=post.value), span, fix=fix)


class RotationStartsAtZero(CurveRule):
    """A rotation whose first output is not 0.

    The studio's parts are modelled in their rest pose, so a curve named `rotation` (in
    degrees) starts at 0: its first output is 0. The finding is at the first output.

    **Failing example**

    ```lua
    rotation = { input = { 0, 1 } output = { 90, 180 } }
    ```

    **Passing example**

    ```lua
    rotation = { input = { 0, 1 } output = { 0, 180 } }
    ```
    """

    code = "ST102"
    name = "rotation-starts-at-zero"
    severity = "warning"
    aliases = ("rotation-from-zero",)
    messages = {"first": "a rotation starts at 0 (the rest pose), not at {first} degrees"}

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        if facts.path.rpartition(".")[2] != "rotation" or not facts.output.scalar or not facts.output.items:
            return
        first = facts.output.items[0]
        if isinstance(first, int | float) and first != 0:
            yield self.at(
                facts, self.message("first", first=facts.item_text("output", 1)), facts.item_span("output", 1)
            )
