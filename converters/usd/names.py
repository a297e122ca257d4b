"""USD names for key paths: identifiers, prim and attribute names unique among siblings
(docs/usd.md).
"""

from __future__ import annotations

import functools
from typing import Any

from targetcurves.data.model import Table

from ..curvedata import (
    get_path,
)
from .layout import Keys

#: component attribute suffixes for D <= 4 (beyond: c0, c1, ...)
XYZW = "xyzw"


# ---- names ----------------------------------------------------------------------------------


@functools.lru_cache(maxsize=4096)
def _is_identifier(text: str) -> bool:
    """USD's own rule (Sdf.Path.IsValidIdentifier: UTF-8, XID_Start or `_` then XID_Continue),
    by USD's Unicode tables, which can be newer than Python's."""
    from pxr import Sdf

    return bool(Sdf.Path.IsValidIdentifier(text))


def identifier(key: int | str) -> str:
    """A USD identifier for a key: kept where USD allows it (`größe` stays `größe`); other
    characters become `_`, and a name that can't start an identifier gets a leading `_`."""
    if type(key) is int:
        return f"_{key}" if key >= 0 else f"_m{-key}"
    if type(key) is not str:
        raise TypeError(f"a key is a string or an integer, not {type(key).__name__}")
    if _is_identifier(key):
        return key
    name = "".join(c if _is_identifier("_" + c) else "_" for c in key)
    if not _is_identifier(name):
        name = "_" + name
    return name


def name_parts(keys: Keys, element_names: dict[Keys, str] | None = None) -> list[tuple[str, int]]:
    """The names of a key path, each with the number of keys it stands for so far: an array
    position joins the name before it (`parts_3`, or `parts_propeller` when the element has a
    unique `name`, given in `element_names` by its keys); one at the top of the document is
    `item_3`."""
    names: list[tuple[str, int]] = []
    for end, key in enumerate(keys, 1):
        if type(key) is int:
            base = names.pop()[0] if names else "item"
            given = element_names.get(keys[:end]) if element_names else None
            names.append((base + ("_" + identifier(given) if given else identifier(key)), end))
        else:
            names.append((identifier(key), end))
    return names


def element_names(document: Table, key_paths: list[Keys]) -> dict[Keys, str]:
    """For every array element on the way to a curve: its `name` field, where the array's
    elements all have distinct string names."""
    out: dict[Keys, str] = {}
    arrays: set[Keys] = {keys[:end] for keys in key_paths for end, key in enumerate(keys) if type(key) is int}
    for parent_keys in arrays:
        parent = get_path(document, parent_keys) if parent_keys else document
        if type(parent) is not Table:
            continue
        named = {}
        for key, value in parent.items():
            if type(key) is int and type(value) is Table:
                name = value.get("name")
                if type(name) is str and name:
                    named[key] = name
        if named and len(set(named.values())) == len(named):
            for key, name in named.items():
                out[parent_keys + (key,)] = name
    return out


def component_names(dim: int) -> list[str]:
    return list(XYZW[:dim]) if dim <= 4 else [f"c{d}" for d in range(dim)]


class SiblingNames:
    """Unique names among siblings, given in document order (`a_b`, `a_b_2`, ...)."""

    def __init__(self) -> None:
        self._given: dict[Any, dict[Any, str]] = {}
        self._used: dict[Any, set[str]] = {}

    def name(self, parent: Any, wanted: str, identity: Any) -> str:
        given = self._given.setdefault(parent, {})
        if identity in given:
            return given[identity]
        used = self._used.setdefault(parent, set())
        name, suffix = wanted, 2
        while name in used:
            name, suffix = f"{wanted}_{suffix}", suffix + 1
        given[identity] = name
        used.add(name)
        return name
