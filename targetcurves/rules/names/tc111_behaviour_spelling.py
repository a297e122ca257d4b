"""TC111 `behaviour-spelling`: `pre_behavior` / `post_behavior` instead of the canonical spelling."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic, Edit, Fix
from ..base import CurveRule

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts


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

    tags = frozenset({"deprecated"})
    messages = {"other-spelling": "`{key}` is the other spelling of `{canonical}`: write `{canonical}`"}
    fix_titles = {"rename": "rename the key to `{canonical}`"}

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        for side in ("pre", "post"):
            behaviour = facts.behaviour(side)
            if behaviour.keys != [f"{side}_behavior"]:
                continue  # canonical, absent, or both (conflicting-spelling)
            key = behaviour.keys[0]
            span = facts.key_span(key)
            yield self.at(
                facts,
                self.message("other-spelling", key=key, canonical=behaviour.canonical),
                span,
                _rename_fix(span, self.fix_title("rename", canonical=behaviour.canonical)),
            )


def _rename_fix(span, title: str) -> Fix | None:
    """Rename `*_behavior` to `*_behaviour` inside the key as written (`name`, `"name"` or
    `["name"]` alike)."""
    if span is None:
        return None
    at = span.text.find("behavior")
    if at < 0:
        return None  # written with escapes: leave it to a person
    start = span.start + at
    return Fix(title, (Edit(span.path, start, start + len("behavior"), "behaviour"),))
