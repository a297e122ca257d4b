"""The Blender add-on: Targetware curves as F-curves, imported and exported exactly.

Importable with or without Blender: the mapping (targetcurves.blender.mapping) is plain
Python; the operators (targetcurves.blender.operators) import bpy and are loaded by
`register()` only. In Blender, with targetcurves importable::

    import targetcurves.blender; targetcurves.blender.register()

or install the zip `targetcurves blender-addon -o targetcurves_blender.zip` writes
(docs/blender.md).
"""

from __future__ import annotations

import importlib

bl_info = {
    "name": "Targetware curves",
    "author": "targetcurves developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "File > Import-Export > Targetware curves",
    "description": "Targetware curves (.graphics, .particles, .curve, .curves) as F-curves, both ways",
    "warning": "",
    "doc_url": "",
    "support": "COMMUNITY",
    "category": "Import-Export",
}


def register() -> None:
    importlib.import_module("targetcurves.blender.operators").register()


def unregister() -> None:
    importlib.import_module("targetcurves.blender.operators").unregister()


__all__ = ["bl_info", "register", "unregister"]
