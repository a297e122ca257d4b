"""The rule framework: the `Rule` base class, the registry, and what rules share.

A rule is one class in a module of its own (`rules/<topic>/tc106_input_order.py`): its code,
name, severity, whether it has a fix, its editor tags and former names, a docstring that is
its documentation (with a failing and a passing example), the messages and fix titles it can
give (declared templates, as ruff's `Violation::message`/`fix_title`), and `check`. Document
rules (TC001–TC004) look at a `Loaded` document; curve rules look at one curve
(`targetcurves.facts.curvefacts.CurveFacts`). The public API for plugins is docs/plugins.md.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import AbstractContextManager
from typing import TYPE_CHECKING, Any, ClassVar

from ..core.codes import Code, DeclarationError, registries, restored
from ..core.diagnostics import Diagnostic, Edit, Fix
from ..core.didyoumean import did_you_mean, suggest_code
from ..core.records import FrozenRecord
from ..core.records import set_field as _set
from ..core.source import Span
from ..facts.methods import segment_methods

if TYPE_CHECKING:  # pragma: no cover
    from ..data.loader import Loaded
    from ..facts.curvefacts import CurveFacts, PlainCurve

_REGISTRY: dict[str, type[Rule]] = {}
_BY_NAME: dict[str, type[Rule]] = {}


class Rule(Code):
    """One lint rule (a `targetcurves.core.codes.Code` with a check). Subclasses set the class
    attributes and implement `check`; the default severity "error" makes a curve unusable."""

    #: "document": `check(loaded)`; "curve": `check(facts)` once per curve
    scope: ClassVar[str] = "curve"
    #: what the rule can say, by key: `str.format` templates (`self.message(key, **fields)`)
    messages: ClassVar[Mapping[str, str]] = {}
    #: the titles of its fixes, by key, likewise (`self.fix_title(key, **fields)`)
    fix_titles: ClassVar[Mapping[str, str]] = {}

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)  # validates and declares the code
        if "code" not in cls.__dict__:
            return  # an intermediate base class
        if cls.fix_titles and not cls.fixable:
            raise DeclarationError(f"rule {cls.code}: it declares fix titles but is not `fixable`")
        _REGISTRY[cls.code] = cls
        _BY_NAME[cls.name] = cls
        for alias in cls.aliases:
            _BY_NAME[alias.lower()] = cls

    @classmethod
    def message(cls, key: str, /, **fields: Any) -> str:
        """The message template `key` of `messages`, filled in (KeyError for an undeclared key
        or a missing field: a rule says only what it declares)."""
        return _filled(cls, "messages", cls.messages, key, fields)

    @classmethod
    def fix_title(cls, key: str, /, **fields: Any) -> str:
        """The fix title template `key` of `fix_titles`, filled in."""
        return _filled(cls, "fix_titles", cls.fix_titles, key, fields)

    def check(self, context) -> Iterable[Diagnostic]:  # pragma: no cover - abstract
        raise NotImplementedError

    def plainly_fine(self, plain: PlainCurve) -> bool:
        """Whether `check` (a document rule's `check_curve`) certainly finds nothing in the curve,
        told cheaply from its plain view (`targetcurves.facts.curvefacts.PlainCurve`). False means "no
        quick verdict: run `check`".

        The readers' fast path for well-formed curves asks every error-level rule this and takes
        the path only when all say True; a rule that does not answer (this default) keeps every
        curve on the slow path, where `check` runs: a new rule can be slow, never missed."""
        return False

    def finding(
        self,
        message: str,
        span: Span | None,
        *,
        notes: Sequence[str] = (),
        fix: Fix | None = None,
        path: str | None = None,
        fix_later: Callable[[bool], Fix | None] | None = None,
    ) -> Diagnostic:
        """A Diagnostic of this rule at `span`; `fix_later(edits)` builds its fix when asked for
        (`Diagnostic.fix_later`: without `edits`, its title and applicability are enough)."""
        return Diagnostic(
            self.code, message, span, self.severity, tuple(notes), fix, path=path, name=self.name, fix_later=fix_later
        )

    @classmethod
    def documentation(cls) -> RuleDoc:
        return RuleDoc.of(cls)


class CurveRule(Rule):
    scope = "curve"

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:  # pragma: no cover - abstract
        raise NotImplementedError

    def at(
        self,
        facts: CurveFacts,
        message: str,
        span: Span | None,
        fix: Fix | None = None,
        *,
        fix_later: Callable[[bool], Fix | None] | None = None,
    ) -> Diagnostic:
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


def _filled(rule: type[Rule], kind: str, templates: Mapping[str, str], key: str, fields: dict[str, Any]) -> str:
    template = templates.get(key)
    if template is None:
        raise KeyError(f"rule {rule.code} declares no {kind} `{key}` (it has: {', '.join(templates) or 'none'})")
    try:
        return template.format(**fields)
    except (KeyError, IndexError) as error:
        raise KeyError(f"rule {rule.code}, {kind} `{key}`: no value for {error}") from None


def temporary_rules() -> AbstractContextManager[None]:
    """Rules defined inside the `with` block are forgotten at its end: a scratch registry for
    tests (say, one that adds an error-level rule and shows every reader refuses the curve)."""
    return restored(_REGISTRY, _BY_NAME, *registries())


def rule_registries() -> tuple[dict[str, type[Rule]], dict[str, type[Rule]]]:
    """The dicts that hold the declared rules (by code, by name), for `restored`."""
    return _REGISTRY, _BY_NAME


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
    suggestion = suggest_code(text, list(_REGISTRY), list(_BY_NAME))
    raise KeyError(f"no rule `{code_or_name}`{did_you_mean(suggestion)} (`targetcurves rule --all` lists them)")


def replace_string_fix(span: Span | None, text: str, message: str) -> Fix | None:
    """A fix writing the string `text` (quoted) over the string literal at `span`."""
    if span is None:
        return None
    return Fix(message, (Edit(span.path, span.start, span.end, f'"{text}"'),))


# ---- documentation from docstrings -----------------------------------------------------------

# compiled where it is used, on the first run that needs it (re keeps it): docs/lint.md#start-up-time
_SECTION = r"^\*\*(Failing|Passing) example\*\*\s*$"
_FENCE = r"```[a-z]*\n(.*?)\n```"


class RuleDoc(FrozenRecord):
    __slots__ = ("code", "name", "severity", "fixable", "summary", "explanation", "failing_example", "passing_example")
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

    def __init__(
        self,
        code: str,
        name: str,
        severity: str,
        fixable: bool,
        summary: str,
        explanation: str,
        failing_example: str,
        passing_example: str,
    ) -> None:
        _set(self, "code", code)
        _set(self, "name", name)
        _set(self, "severity", severity)
        _set(self, "fixable", fixable)
        _set(self, "summary", summary)
        _set(self, "explanation", explanation)
        _set(self, "failing_example", failing_example)
        _set(self, "passing_example", passing_example)

    @classmethod
    def of(cls, rule: type[Rule]) -> RuleDoc:
        import inspect

        doc = inspect.cleandoc(rule.__doc__ or "")
        summary, _, rest = doc.partition("\n")
        parts = re.compile(_SECTION, re.MULTILINE).split(rest)
        examples = {}
        for heading, body in zip(parts[1::2], parts[2::2], strict=True):
            fence = re.compile(_FENCE, re.DOTALL).search(body)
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


# ---- shared by the rules' `plainly_fine` predicates ------------------------------------------


def plain_point_count(plain: PlainCurve) -> int | None:
    """n when `input` is plainly readable (a list of numbers), else None."""
    inputs = plain.inputs
    return len(inputs) if type(inputs) is list else None


def plain_parts_readable(plain: PlainCurve) -> bool:
    """Every part the curve has is plainly readable (none is None)."""
    return None not in (plain.inputs, plain.outputs, plain.in_tangent, plain.out_tangent, plain.interpolation)


def plain_segment_methods(plain: PlainCurve) -> list[str] | None:
    """The method of each segment, as written, when it can be told plainly."""
    n = plain_point_count(plain)
    interpolation = plain.interpolation
    if n is None or interpolation is None:
        return None
    if type(interpolation) is str or type(interpolation) is list:
        return segment_methods(interpolation, n)
    return segment_methods(None, n)  # not given: the default


def describe(value) -> str:
    """What a value is, in words: "a string (`"x"`)", "a number", "nil", "a table"."""
    kind = type(value)
    if value is None:
        return "nil"
    if kind is bool:
        return f"a boolean (`{'true' if value else 'false'}`)"
    if kind is int or kind is float:
        return "a number"
    if kind is complex:  # only from the API (`Curve([0, 1j], ...)`): no file holds one
        return f"a complex number (`{value!r}`)"
    if kind is str:
        shown = value if len(value) <= 40 else value[:37] + "..."
        return f'a string (`"{shown}"`)'
    return "a table"


def key_text(key) -> str:
    """A table key as a person writes it: `name`, or `[3]` for an integer key."""
    return f"[{key}]" if type(key) is int else str(key)
