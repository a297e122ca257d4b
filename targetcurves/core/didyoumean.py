"""Did-you-mean: the choice a mistyped word most likely means, and whether that is certain.

Used by the rules (a fix for a misspelt behaviour), the configuration readers and the CLI (an
unknown rule or curve). Pure Python; imports nothing of the project.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

#: A suggestion is certain (safe to apply as a fix) when it is the only choice this similar.
CERTAIN_RATIO = 0.8
#: ...and every other choice is less similar than this.
RIVAL_RATIO = 0.6
#: Below this, nothing is suggested.
SUGGEST_RATIO = 0.6


def suggest(value: str, choices: Sequence[str]) -> tuple[str | None, bool]:
    """(the choice `value` most likely means, or None; whether that is certain).

    Certain: `value` differs from the choice only in case, surrounding blanks, or `-`/blank
    for `_`; or it is an abbreviation (3 characters or more) of exactly one choice; or it is
    one typing slip (a letter added, left out, changed, or two neighbours swapped) away from
    exactly one choice, 4 characters or longer; or exactly one choice has a difflib similarity
    ratio of at least 0.8 and every other is below 0.6.
    """
    normal = re.sub(r"[\s-]+", "_", value.strip().lower())
    if normal in choices:
        return normal, True
    if len(normal) >= 3:
        prefixed = [c for c in choices if c.startswith(normal)]
        if len(prefixed) == 1:
            return prefixed[0], True
    if len(normal) >= 4:
        slips = [c for c in choices if _one_slip(normal, c)]
        if len(slips) == 1:
            return slips[0], True
    import difflib  # only when no cheaper test decides (start-up time: docs/lint.md#start-up-time)

    ranked = sorted(((difflib.SequenceMatcher(None, normal, c).ratio(), c) for c in choices), reverse=True)
    if not ranked or ranked[0][0] < SUGGEST_RATIO:
        return None, False
    best_ratio, best = ranked[0]
    rival = ranked[1][0] if len(ranked) > 1 else 0.0
    return best, best_ratio >= CERTAIN_RATIO and rival < RIVAL_RATIO


def _one_slip(a: str, b: str) -> bool:
    """Whether `a` becomes `b` by one insertion, deletion, substitution or adjacent swap."""
    if a == b or abs(len(a) - len(b)) > 1:
        return False
    if len(a) == len(b):
        diff = [i for i in range(len(a)) if a[i] != b[i]]
        return len(diff) == 1 or (
            len(diff) == 2 and diff[1] == diff[0] + 1 and a[diff[0]] == b[diff[1]] and a[diff[1]] == b[diff[0]]
        )
    short, long_ = (a, b) if len(a) < len(b) else (b, a)
    i = next((k for k in range(len(short)) if short[k] != long_[k]), len(short))
    return short[i:] == long_[i + 1 :]


#: Letters typed for the digits they look like, in a code (`TC1O6` is `TC106`).
_LOOKALIKES = str.maketrans({"O": "0", "I": "1", "L": "1"})
# compiled where it is used, on the first run that needs it (re keeps it): docs/lint.md#start-up-time
_CODE_LIKE = r"([A-Z]*?)([0-9OIL]{1,4})\Z"


def suggest_code(text: str, codes: Sequence[str], names: Sequence[str] = ()) -> str | None:
    """The code (`TC106`) or name (`input-order`) a mistyped one most likely means, or None.

    A code is matched by edit distance after the letters that look like digits are read as
    them (`TC1O6`, `tc1o6` and `106` mean TC106); the nearest code within two edits wins, the
    lower code on a tie; without its letters (`106`) a code is matched by its digits. Anything
    else is matched against the names as `suggest` does."""
    shown = text.strip().upper()
    looks = re.compile(_CODE_LIKE).match(shown)
    if looks is not None:
        prefix, digits = looks.group(1), looks.group(2).translate(_LOOKALIKES)
        ranked = sorted(
            (edit_distance(prefix + digits, code if prefix else code.lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ")), code)
            for code in codes
        )
        if ranked and ranked[0][0] <= 2:
            return ranked[0][1]
    by_lower = {name.lower(): name for name in names}
    found = suggest(text.lower(), list(by_lower))[0]
    return by_lower[found] if found is not None else None


def edit_distance(a: str, b: str) -> int:
    """Insertions, deletions, substitutions and swaps of neighbours that make `a` into `b`
    (the optimal string alignment distance)."""
    previous2: list[int] = []
    previous = list(range(len(b) + 1))
    for i in range(1, len(a) + 1):
        current = [i] + [0] * len(b)
        for j in range(1, len(b) + 1):
            cost = 0 if a[i - 1] == b[j - 1] else 1
            current[j] = min(previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost)
            if i > 1 and j > 1 and a[i - 1] == b[j - 2] and a[i - 2] == b[j - 1]:
                current[j] = min(current[j], previous2[j - 2] + 1)
        previous2, previous = previous, current
    return previous[len(b)]


def did_you_mean(suggestion: str | None) -> str:
    return f"; did you mean `{suggestion}`?" if suggestion else ""


__all__ = ["CERTAIN_RATIO", "RIVAL_RATIO", "SUGGEST_RATIO", "did_you_mean", "edit_distance", "suggest", "suggest_code"]
