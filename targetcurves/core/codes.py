"""Message codes: one class per code, declared where the code is reported.

Every code a user can see (the rules' TC0xx-TC1xx, the converters' TC8xx, the lint engine's
TC9xx) is a subclass of `Code` with its code, kebab-case name, default severity, whether it has
a fix, and a docstring that is its documentation (first line: the summary). Declaring a class
registers it; the catalogue (`targetcurves.catalogue`) collects them all, so `targetcurves rule`,
docs/rules/ and the linter's selection never hold a copy of this metadata.

Pure Python, imports nothing of the project: every layer may declare codes.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from contextlib import AbstractContextManager, contextmanager
from typing import Any, ClassVar

#: a code: a prefix of capital letters and three digits. The project's own are `TC`; a
#: plugin's have a prefix of their own.
CODE_PATTERN = re.compile(r"[A-Z]{1,8}[0-9]{3}\Z")
BUILTIN_PREFIX = "TC"
NAME_PATTERN = re.compile(r"[a-z]+(?:-[a-z]+)*\Z")
SEVERITIES = ("error", "warning")
#: what an editor may show of a finding beyond its severity (LSP's DiagnosticTag):
#: "unnecessary" (it names something that does nothing: faded) and "deprecated" (struck through)
TAGS = frozenset({"unnecessary", "deprecated"})

_DECLARED: dict[str, type[Code]] = {}
_NAMES: dict[str, str] = {}
#: bumped whenever the set of codes changes: what is computed from the codes is cached by it
_GENERATION = [0]


class DeclarationError(TypeError):
    """A code class that cannot be declared: a bad code or name, or one that is taken."""


class Code:
    """One message code. Subclasses set `code`, `name`, `severity`, `fixable`, `reporter` and
    a docstring; a class without `code` in its own body is an intermediate base class."""

    code: ClassVar[str]
    #: kebab-case; usable wherever a code is
    name: ClassVar[str]
    #: the default severity: "error" or "warning"
    severity: ClassVar[str] = "error"
    fixable: ClassVar[bool] = False
    #: who reports it, in words ("the linter itself", "the USD converter", ...)
    reporter: ClassVar[str] = "a lint rule"
    #: names (or codes) it had before: they still select, ignore and silence it
    aliases: ClassVar[tuple[str, ...]] = ()
    #: editor tags (a subset of TAGS)
    tags: ClassVar[frozenset[str]] = frozenset()

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "code" not in cls.__dict__:
            return
        if not CODE_PATTERN.match(cls.code) or not NAME_PATTERN.match(cls.name) or cls.severity not in SEVERITIES:
            raise DeclarationError(f"code {cls.__name__}: bad code, name or severity")
        if not set(cls.tags) <= TAGS or not all(NAME_PATTERN.match(a) or CODE_PATTERN.match(a) for a in cls.aliases):
            raise DeclarationError(f"code {cls.code}: tags must be among {sorted(TAGS)}, aliases names or codes")
        known = _DECLARED.get(cls.code)
        same = known is not None and (known.__module__, known.__qualname__) == (cls.__module__, cls.__qualname__)
        # the rule of a code that a lower layer reports (the parser's TC001) is that code's
        # class, refined: it takes the code's place (its page, its check)
        refines = known is not None and issubclass(cls, known) and cls.name == known.name
        if known is not None and not same and not refines:
            raise DeclarationError(f"code {cls.code} is declared twice: by {_where(known)} and by {_where(cls)}")
        for name in (cls.name, *(a.lower() for a in cls.aliases)):
            if _NAMES.get(name, cls.code) != cls.code or (name.upper() in _DECLARED and name.upper() != cls.code):
                raise DeclarationError(
                    f"code {cls.code}: the name `{name}` is taken by {_NAMES.get(name, name.upper())}"
                )
        _DECLARED[cls.code] = cls
        _NAMES[cls.name] = cls.code
        for alias in cls.aliases:
            _NAMES[alias.lower()] = cls.code
        _GENERATION[0] += 1

    @classmethod
    def summary(cls) -> str:
        """The docstring's first line."""
        # what inspect.cleandoc's first line is, without importing inspect (ast, dis, tokenize:
        # several ms of lint's start-up, docs/lint.md#start-up-time)
        return (cls.__doc__ or "").strip().partition("\n")[0].strip()

    @classmethod
    def explanation(cls) -> str:
        """The docstring after its first line (Markdown)."""
        import inspect  # only a rule's page needs it (docs/lint.md#start-up-time)

        return inspect.cleandoc(cls.__doc__ or "").partition("\n")[2].strip()


def _where(declared_code: type[Code]) -> str:
    return f"{declared_code.__module__}.{declared_code.__qualname__}"


def renamed(token: str) -> type[Code] | None:
    """The code that `token` names by one of its aliases (a name or code it had before), or None."""
    code = _NAMES.get(token.strip().lower())
    found = _DECLARED.get(code) if code is not None else None
    if found is None or token.strip().lower() == found.name:
        return None
    return found


def generation() -> int:
    """A number that changes whenever a code is declared or taken away."""
    return _GENERATION[0]


@contextmanager
def restored(*registries: dict[Any, Any]) -> Iterator[None]:
    """Put each dict back as it was at the start of the `with` block (the registries of codes
    and rules, for a test that declares some for a while)."""
    saved = [dict(registry) for registry in registries]
    declared_before = set(_DECLARED)
    try:
        yield
    finally:
        # What the project's own modules declared meanwhile stays: such a module declares its
        # codes once, when first imported (the USD converter's, on first use), and stays imported.
        ours = [
            cls
            for code, cls in _DECLARED.items()
            if code not in declared_before and cls.__module__.partition(".")[0] == "targetcurves"
        ]
        for registry, before in zip(registries, saved, strict=True):
            registry.clear()
            registry.update(before)
        for cls in ours:
            _DECLARED[cls.code] = cls
            for name in (cls.name, *(alias.lower() for alias in cls.aliases)):
                _NAMES[name] = cls.code
        _GENERATION[0] += 1


def registries() -> tuple[dict[str, Any], ...]:
    """The dicts that hold the declared codes (for `restored`)."""
    return _DECLARED, _NAMES


def temporary_codes() -> AbstractContextManager[None]:
    """Codes declared inside the `with` block are forgotten at its end."""
    return restored(*registries())


def code_of(code: str) -> type[Code]:
    """The class that declares `code` (a string such as `TC106`); TypeError for a code no class
    declares: a Diagnostic can only be made of a declared code."""
    found = _DECLARED.get(code)
    if found is None:
        raise TypeError(f"{code!r} is not a declared code: declare it as a `targetcurves.core.codes.Code` class")
    return found


def declared() -> list[type[Code]]:
    """Every code class declared so far (in the modules imported so far), in code order."""
    return [_DECLARED[code] for code in sorted(_DECLARED)]


__all__ = [
    "BUILTIN_PREFIX",
    "CODE_PATTERN",
    "NAME_PATTERN",
    "SEVERITIES",
    "Code",
    "DeclarationError",
    "code_of",
    "declared",
    "generation",
    "registries",
    "renamed",
    "restored",
    "TAGS",
    "temporary_codes",
]
