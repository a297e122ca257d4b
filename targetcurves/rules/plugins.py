"""Rules from other packages: the entry point group `targetcurves.rules` (docs/plugins.md).

A package registers rules as pylint's and flake8's plugins do:

    [project.entry-points."targetcurves.rules"]
    studio = "studio_rules"                  # a module: its CurveRule / DocumentRule subclasses
    light-cycles = "studio_rules:LightCycles" # or one such class

`load_plugins()` imports every registered plugin, once per process; importing a rule class
declares it (`targetcurves.core.codes.Code`), so from then on it is linted, selected, silenced,
documented and served like a built-in one. A plugin that fails to import, declares no rule,
claims a code or name that is taken, uses the project's own prefix `TC`, or has a docstring not
in the built-ins' form (a summary, **Failing example** and **Passing example**) is a
`PluginError` naming the plugin and the reason: the command stops (exit 2), it never goes on
without the rules the user installed. Such a plugin declares nothing (the registries are put
back as they were before it).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable
from types import ModuleType
from typing import TYPE_CHECKING

from ..core.codes import BUILTIN_PREFIX, DeclarationError, registries
from ..core.reading import read_bytes
from ..core.records import FrozenRecord
from ..core.records import set_field as _set
from .base import Rule, RuleDoc, rule_registries

if TYPE_CHECKING:  # pragma: no cover
    import importlib.metadata

GROUP = "targetcurves.rules"


class PluginError(Exception):
    """Rule plugins that cannot be used; the message names each and why."""


class Plugin(FrozenRecord):
    """One loaded plugin: its entry point, the distribution that registered it, its rules."""

    __slots__ = ("name", "value", "distribution", "version", "codes")
    name: str
    value: str
    distribution: str
    version: str
    codes: tuple[str, ...]

    def __init__(self, name: str, value: str, distribution: str, version: str, codes: tuple[str, ...]) -> None:
        _set(self, "name", name)
        _set(self, "value", value)
        _set(self, "distribution", distribution)
        _set(self, "version", version)
        _set(self, "codes", codes)


class _State:
    """What loading gave in this process: the plugins, or the error (None before loading)."""

    plugins: tuple[Plugin, ...] | None = None
    error: PluginError | None = None


def load_plugins(entry_points: Iterable[importlib.metadata.EntryPoint] | None = None) -> tuple[Plugin, ...]:
    """Import every rule plugin (once per process; `entry_points`: the ones to use instead of
    the installed ones, for tests). Raises PluginError, each time it is asked, when one cannot
    be used."""
    if _State.error is not None:
        raise _State.error
    if _State.plugins is not None:
        return _State.plugins
    if entry_points is not None:
        found: Iterable[importlib.metadata.EntryPoint] = entry_points
    elif _may_be_registered():
        import importlib.metadata

        found = importlib.metadata.entry_points(group=GROUP)
    else:
        found = ()
    loaded: list[Plugin] = []
    problems: list[str] = []
    for entry in sorted(found, key=lambda e: (e.name, e.value)):
        try:
            loaded.append(_load(entry))
        except _Refused as refused:
            problems.append(f"the rule plugin `{entry.name}` ({entry.value}{_from(entry)}) {refused}")
    if problems:
        _State.error = PluginError("; ".join(problems))
        raise _State.error
    _State.plugins = tuple(loaded)
    return _State.plugins


def _may_be_registered() -> bool:
    """Whether an installed distribution may register a plugin: an `entry_points.txt` of the
    `*.dist-info` / `*.egg-info` folders on sys.path names the group, or something is there that
    only importlib.metadata can look into (a zip on the path, a finder of distributions). Only
    then is importlib.metadata imported (with email, zipfile, csv: a tenth of `lint`'s start-up)."""
    if any(hasattr(finder, "find_distributions") and not _is_path_finder(finder) for finder in sys.meta_path):
        return True
    needle = f"[{GROUP}]"
    for entry in sys.path:
        folder = entry or "."
        try:
            with os.scandir(folder) as listing:
                names = [item.name for item in listing if item.name.endswith((".dist-info", ".egg-info"))]
        except NotADirectoryError:
            return True  # a zip file: importlib.metadata reads it
        except OSError:
            continue
        for name in names:
            try:
                if needle.encode() in read_bytes(os.path.join(folder, name, "entry_points.txt")):
                    return True
            except OSError:
                continue
    return False


def _is_path_finder(finder: object) -> bool:
    from importlib.machinery import PathFinder

    return finder is PathFinder or isinstance(finder, type) and issubclass(finder, PathFinder)


def forget_plugins() -> None:
    """Load the plugins afresh at the next `load_plugins` (for tests; their rules stay declared
    unless declared inside `temporary_rules()`)."""
    _State.plugins = _State.error = None


def fingerprint() -> str:
    """What the lint cache keys on besides the linter: each plugin, its distribution's version."""
    try:
        plugins = load_plugins()
    except PluginError as error:
        return f"broken: {error}"
    return "\n".join(f"{p.name}={p.value} {p.distribution} {p.version} {','.join(p.codes)}" for p in plugins)


class _Refused(Exception):
    pass


def _from(entry: importlib.metadata.EntryPoint) -> str:
    dist = entry.dist
    return f", from {dist.name} {dist.version}" if dist is not None else ""


def _load(entry: importlib.metadata.EntryPoint) -> Plugin:
    saved = [dict(registry) for registry in (*registries(), *rule_registries())]
    try:
        rules = _rules_of(entry)
    except BaseException:
        for registry, before in zip((*registries(), *rule_registries()), saved, strict=True):
            registry.clear()
            registry.update(before)
        raise
    dist = entry.dist
    return Plugin(
        entry.name,
        entry.value,
        dist.name if dist is not None else "",
        dist.version if dist is not None else "",
        tuple(rule.code for rule in rules),
    )


def _rules_of(entry: importlib.metadata.EntryPoint) -> list[type[Rule]]:
    try:
        value = entry.load()
    except DeclarationError as error:
        raise _Refused(f"cannot declare its rules: {error}") from None
    except Exception as error:
        raise _Refused(f"failed to import: {type(error).__name__}: {error}") from None
    if isinstance(value, ModuleType):
        rules = [
            v
            for v in vars(value).values()
            if isinstance(v, type) and issubclass(v, Rule) and "code" in v.__dict__ and v.__module__ == value.__name__
        ]
    elif isinstance(value, type) and issubclass(value, Rule) and "code" in value.__dict__:
        rules = [value]
    else:
        raise _Refused("is neither a module of rules nor a rule class (a CurveRule or DocumentRule subclass)")
    if not rules:
        raise _Refused("declares no rule (no CurveRule or DocumentRule subclass with a `code`)")
    for rule in rules:
        if rule.code.startswith(BUILTIN_PREFIX):
            raise _Refused(
                f"claims the code {rule.code}: `{BUILTIN_PREFIX}` codes are the project's own; use a prefix of yours"
            )
        try:
            RuleDoc.of(rule)
        except ValueError as error:
            raise _Refused(f"has a rule whose docstring is not in the built-ins' form: {error}") from None
    return sorted(rules, key=lambda r: r.code)


__all__ = ["GROUP", "Plugin", "PluginError", "fingerprint", "forget_plugins", "load_plugins"]
