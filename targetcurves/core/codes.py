"""Message codes: one class per code, declared where the code is reported.

Every code a user can see (the rules' TC0xx-TC1xx, the converters' TC8xx, the lint engine's
TC9xx) is a subclass of `Code` with its code, kebab-case name, default severity, whether it has
a fix, and a docstring that is its documentation (first line: the summary). Declaring a class
registers it; the catalogue (`targetcurves.catalogue`) collects them all, so `targetcurves rule`,
docs/rules/ and the linter's selection never hold a copy of this metadata.

Pure Python, imports nothing of the project: every layer may declare codes.
"""

from __future__ import annotations

import inspect
import re
from collections.abc import Iterator
from contextlib import AbstractContextManager, contextmanager
from typing import Any, ClassVar

CODE_PATTERN = re.compile(r"TC[0-9]{3}\Z")
NAME_PATTERN = re.compile(r"[a-z]+(?:-[a-z]+)*\Z")
SEVERITIES = ("error", "warning")

_DECLARED: dict[str, type[Code]] = {}
_NAMES: dict[str, str] = {}
#: bumped whenever the set of codes changes: what is computed from the codes is cached by it
_GENERATION = [0]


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

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "code" not in cls.__dict__:
            return
        if not CODE_PATTERN.match(cls.code) or not NAME_PATTERN.match(cls.name) or cls.severity not in SEVERITIES:
            raise TypeError(f"code {cls.__name__}: bad code, name or severity")
        known = _DECLARED.get(cls.code)
        same = known is not None and (known.__module__, known.__qualname__) == (cls.__module__, cls.__qualname__)
        if (known is not None and not same) or _NAMES.get(cls.name, cls.code) != cls.code:
            raise TypeError(f"code {cls.code} {cls.name} is declared twice")
        _DECLARED[cls.code] = cls
        _NAMES[cls.name] = cls.code
        _GENERATION[0] += 1

    @classmethod
    def summary(cls) -> str:
        """The docstring's first line."""
        return inspect.cleandoc(cls.__doc__ or "").partition("\n")[0].strip()

    @classmethod
    def explanation(cls) -> str:
        """The docstring after its first line (Markdown)."""
        return inspect.cleandoc(cls.__doc__ or "").partition("\n")[2].strip()


def generation() -> int:
    """A number that changes whenever a code is declared or taken away."""
    return _GENERATION[0]


@contextmanager
def restored(*registries: dict[Any, Any]) -> Iterator[None]:
    """Put each dict back as it was at the start of the `with` block (the registries of codes
    and rules, for a test that declares some for a while)."""
    saved = [dict(registry) for registry in registries]
    try:
        yield
    finally:
        for registry, before in zip(registries, saved, strict=True):
            registry.clear()
            registry.update(before)
        _GENERATION[0] += 1


def registries() -> tuple[dict[str, Any], ...]:
    """The dicts that hold the declared codes (for `restored`)."""
    return _DECLARED, _NAMES


def temporary_codes() -> AbstractContextManager[None]:
    """Codes declared inside the `with` block are forgotten at its end."""
    return restored(*registries())


def declared() -> list[type[Code]]:
    """Every code class declared so far (in the modules imported so far), in code order."""
    return [_DECLARED[code] for code in sorted(_DECLARED)]


__all__ = [
    "CODE_PATTERN",
    "NAME_PATTERN",
    "SEVERITIES",
    "Code",
    "declared",
    "generation",
    "registries",
    "restored",
    "temporary_codes",
]
