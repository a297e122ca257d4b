"""The rule framework: the `Rule` base class, the registry, and what rules share.

A rule is one class: its code, name, severity, whether it has a fix, a docstring that is its
documentation (with a failing and a passing example), and `check`. Document rules (TC001–TC004)
look at a `Loaded` document; curve rules look at one curve (`targetcurves.curves.CurveFacts`).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from ..diagnostics import Diagnostic, Edit, Fix
from ..source import Span

if TYPE_CHECKING:  # pragma: no cover
    from ..curves import CurveFacts
    from ..loader import Loaded

_REGISTRY: dict[str, type[Rule]] = {}
_BY_NAME: dict[str, type[Rule]] = {}
_CODE = re.compile(r"TC[0-9]{3}\Z")
_NAME = re.compile(r"[a-z]+(?:-[a-z]+)*\Z")


class Rule:
    """One lint rule. Subclasses set the class attributes and implement `check`."""

    code: ClassVar[str]
    #: kebab-case; usable wherever a code is
    name: ClassVar[str]
    #: the default severity: "error" (makes a curve unusable) or "warning"
    severity: ClassVar[str] = "error"
    fixable: ClassVar[bool] = False
    #: "document": `check(loaded)`; "curve": `check(facts)` once per curve
    scope: ClassVar[str] = "curve"

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if "code" not in cls.__dict__:
            return  # an intermediate base class
        if not _CODE.match(cls.code) or not _NAME.match(cls.name) or cls.severity not in ("error", "warning"):
            raise TypeError(f"rule {cls.__name__}: bad code, name or severity")
        if cls.code in _REGISTRY or cls.name in _BY_NAME:
            raise TypeError(f"rule {cls.code} {cls.name} is defined twice")
        _REGISTRY[cls.code] = cls
        _BY_NAME[cls.name] = cls

    def check(self, context) -> Iterable[Diagnostic]:  # pragma: no cover - abstract
        raise NotImplementedError

    def finding(
        self,
        message: str,
        span: Span | None,
        *,
        notes: Sequence[str] = (),
        fix: Fix | None = None,
        path: str | None = None,
        fix_later: Callable[[], Fix | None] | None = None,
    ) -> Diagnostic:
        """A Diagnostic of this rule at `span`; `fix_later` builds its fix when asked for."""
        return Diagnostic(self.code, message, span, self.severity, tuple(notes), fix, path=path, name=self.name,
                          fix_later=fix_later)

    @classmethod
    def documentation(cls) -> RuleDoc:
        return RuleDoc.of(cls)


class CurveRule(Rule):
    scope = "curve"

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:  # pragma: no cover - abstract
        raise NotImplementedError

    def at(self, facts: CurveFacts, message: str, span: Span | None, fix: Fix | None = None, *,
           fix_later: Callable[[], Fix | None] | None = None) -> Diagnostic:
        """A finding in a curve: at `span`, or at the curve when the value has no position."""
        return self.finding(message, span or facts.curve_span, notes=facts.notes, fix=fix, fix_later=fix_later)


class DocumentRule(Rule):
    """A rule whose findings the loader makes (TC001–TC004): `check` passes them through."""

    scope = "document"

    def check(self, loaded: Loaded) -> Iterator[Diagnostic]:
        for diagnostic in (*loaded.errors, *loaded.notes):
            if diagnostic.code == self.code:
                diagnostic.name = self.name
                diagnostic.severity = self.severity
                yield diagnostic


def all_rules() -> list[type[Rule]]:
    """Every rule class, in code order."""
    return [_REGISTRY[code] for code in sorted(_REGISTRY)]


def get_rule(code_or_name: str) -> type[Rule]:
    """A rule by code (`TC106`, any case) or name (`input-order`). Raises KeyError, whose
    message suggests the closest rule."""
    all_rules()
    text = code_or_name.strip()
    rule = _REGISTRY.get(text.upper()) or _BY_NAME.get(text.lower())
    if rule is not None:
        return rule
    suggestion = suggest(text.lower(), [*_BY_NAME, *(c.lower() for c in _REGISTRY)])[0]
    hint = f"; did you mean `{suggestion.upper() if _CODE.match(suggestion.upper()) else suggestion}`?" if suggestion else ""
    raise KeyError(f"no rule `{code_or_name}`{hint} (`targetcurves rule --all` lists them)")


# ---- did-you-mean ----------------------------------------------------------------------------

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
    import difflib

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
        return len(diff) == 1 or (len(diff) == 2 and diff[1] == diff[0] + 1 and a[diff[0]] == b[diff[1]] and a[diff[1]] == b[diff[0]])
    short, long_ = (a, b) if len(a) < len(b) else (b, a)
    i = next((k for k in range(len(short)) if short[k] != long_[k]), len(short))
    return short[i:] == long_[i + 1 :]


def did_you_mean(suggestion: str | None) -> str:
    return f"; did you mean `{suggestion}`?" if suggestion else ""


def replace_string_fix(span: Span | None, text: str, message: str) -> Fix | None:
    """A fix writing the string `text` (quoted) over the string literal at `span`."""
    if span is None:
        return None
    return Fix(message, (Edit(span.path, span.start, span.end, f'"{text}"'),))


# ---- documentation from docstrings -----------------------------------------------------------

_SECTION = re.compile(r"^\*\*(Failing|Passing) example\*\*\s*$", re.MULTILINE)
_FENCE = re.compile(r"```[a-z]*\n(.*?)\n```", re.DOTALL)


@dataclass(frozen=True)
class RuleDoc:
    code: str
    name: str
    severity: str
    fixable: bool
    #: the docstring's first line
    summary: str
    #: the paragraphs between the summary and the examples (Markdown)
    explanation: str
    failing_example: str
    passing_example: str

    @classmethod
    def of(cls, rule: type[Rule]) -> RuleDoc:
        import inspect

        doc = inspect.cleandoc(rule.__doc__ or "")
        summary, _, rest = doc.partition("\n")
        parts = _SECTION.split(rest)
        examples = {}
        for heading, body in zip(parts[1::2], parts[2::2]):
            fence = _FENCE.search(body)
            examples[heading.lower()] = fence.group(1) if fence else ""
        if set(examples) != {"failing", "passing"}:
            raise ValueError(f"{rule.code}: the docstring needs a failing and a passing example")
        return cls(
            rule.code,
            rule.name,
            rule.severity,
            rule.fixable,
            summary.strip(),
            parts[0].strip(),
            examples["failing"],
            examples["passing"],
        )


def describe(value) -> str:
    """What a value is, in words: "a string (`"x"`)", "a number", "nil", "a table"."""
    kind = type(value)
    if value is None:
        return "nil"
    if kind is bool:
        return f"a boolean (`{'true' if value else 'false'}`)"
    if kind is int or kind is float:
        return "a number"
    if kind is str:
        shown = value if len(value) <= 40 else value[:37] + "..."
        return f'a string (`"{shown}"`)'
    return "a table"


def key_text(key) -> str:
    """A table key as a person writes it: `name`, or `[3]` for an integer key."""
    return f"[{key}]" if type(key) is int else str(key)
