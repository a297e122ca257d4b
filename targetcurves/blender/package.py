"""The add-on as a zip Blender's Preferences › Add-ons › Install accepts.

The zip holds one folder, `targetcurves_blender/`: an `__init__.py` with the `bl_info` Blender
reads without running the file, and `vendor/` with targetcurves itself (pure Python, its grammar
and converters inside, as in the wheel) and lark. numpy is Blender's own (Debian's python3-numpy
for Debian's blender; official builds bundle it).
"""

from __future__ import annotations

import importlib
import io
import zipfile
from pathlib import Path

from targetcurves.blender import bl_info
from targetcurves.text.parser import grammar_path

ADDON_MODULE = "targetcurves_blender"
_SKIPPED = ("__pycache__",)

_INIT = '''"""Targetware curves for Blender: the targetcurves add-on, with targetcurves and lark vendored.

Written by `targetcurves blender-addon`; see targetcurves' docs/blender.md.
"""

import os
import sys

bl_info = {bl_info!r}

_VENDOR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "vendor")


def _vendored():
    if _VENDOR not in sys.path:
        sys.path.insert(0, _VENDOR)
    import targetcurves.blender

    return targetcurves.blender


def register():
    _vendored().register()


def unregister():
    _vendored().unregister()
'''


def _files(folder: Path, prefix: str) -> list[tuple[str, Path]]:
    """(name in the zip, file) for the files below folder, caches left out."""
    found = []
    for path in sorted(folder.rglob("*")):
        cached = any(part in _SKIPPED for part in path.relative_to(folder).parts) or path.suffix == ".pyc"
        if path.is_file() and not cached:
            found.append((f"{prefix}/{path.relative_to(folder).as_posix()}", path))
    return found


def addon_files() -> list[tuple[str, Path]]:
    """What the zip vendors: targetcurves (with grammar/ and converters/ inside) and lark."""
    import lark

    package = Path(importlib.import_module("targetcurves").__file__ or "").parent
    converters = Path(importlib.import_module("targetcurves.converters").__file__ or "").parent
    vendor = f"{ADDON_MODULE}/vendor"
    files = _files(package, f"{vendor}/targetcurves")
    names = {name for name, _ in files}
    grammar = f"{vendor}/targetcurves/grammar/{grammar_path().name}"
    if grammar not in names:
        files.append((grammar, grammar_path()))
    if not any(name.startswith(f"{vendor}/targetcurves/converters/") for name in names):
        files += _files(converters, f"{vendor}/targetcurves/converters")
    files += _files(Path(lark.__file__).parent, f"{vendor}/lark")
    return files


def addon_zip() -> bytes:
    """The add-on zip's bytes."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr(f"{ADDON_MODULE}/__init__.py", _INIT.format(bl_info=bl_info))
        for name, path in addon_files():
            archive.write(path, name)
    return buffer.getvalue()


__all__ = ["ADDON_MODULE", "addon_files", "addon_zip"]
