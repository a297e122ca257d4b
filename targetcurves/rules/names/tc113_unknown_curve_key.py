"""TC113 `unknown-curve-key`: a key that a curve does not use."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ...core.didyoumean import did_you_mean, suggest
from ...facts.constants import CURVE_KEYS
from ...text.syntax import Positional
from ..base import CurveRule, key_text

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts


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

    messages = {
        "positional": "a curve has no positional entries: this value is not used",
        "unknown": "a curve does not use the key `{key}`{did_you_mean}",
    }

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        if not facts.unknown_keys:
            return
        absent = [k for k in CURVE_KEYS if k not in facts.table and not _spelt_otherwise(facts, k)]
        for key in facts.unknown_keys:
            if isinstance(key, int):  # never a bool: table keys are int or str
                if isinstance(facts.table.entry(key), Positional):
                    yield self.at(facts, self.message("positional"), facts.value_span(key))
                    continue
                yield self.at(facts, self.message("unknown", key=key_text(key), did_you_mean=""), facts.key_span(key))
                continue
            suggestion = suggest(key, absent)[0] if absent else None
            yield self.at(
                facts, self.message("unknown", key=key, did_you_mean=did_you_mean(suggestion)), facts.key_span(key)
            )


def _spelt_otherwise(facts: CurveFacts, key: str) -> bool:
    return key.endswith("_behaviour") and key.replace("behaviour", "behavior") in facts.table
