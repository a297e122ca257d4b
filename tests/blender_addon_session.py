"""Run inside Blender by tests/test_blender_addon.py: install the add-on zip the way
Preferences › Add-ons › Install does, enable it, import and export an example through the
operators. `blender -b --factory-startup --python tests/blender_addon_session.py -- ZIP FILE OUT RESULT.json`
"""

from __future__ import annotations

import json
import sys
import traceback

import bpy

zip_path, example, exported, result_path = sys.argv[sys.argv.index("--") + 1 :]
result: dict = {}
try:
    result["install"] = sorted(bpy.ops.preferences.addon_install(filepath=zip_path))
    result["enable"] = sorted(bpy.ops.preferences.addon_enable(module="targetcurves_blender"))
    import targetcurves

    result["targetcurves_from"] = targetcurves.__file__
    result["user_scripts"] = bpy.utils.script_path_user()
    result["import"] = sorted(bpy.ops.import_anim.targetware(filepath=example))
    obj = bpy.context.view_layer.objects.active
    result["object"] = obj.name
    result["fcurves"] = len(obj.animation_data.action.fcurves)
    result["export"] = sorted(bpy.ops.export_anim.targetware(filepath=exported))
    # the draw functions of File › Import and File › Export
    menus = (bpy.types.TOPBAR_MT_file_import, bpy.types.TOPBAR_MT_file_export)
    result["menus"] = [getattr(draw, "__name__", "") for menu in menus for draw in menu._dyn_ui_initialize()]
except Exception:  # noqa: BLE001 - the test fails with it
    result["error"] = traceback.format_exc()
with open(result_path, "w", encoding="utf-8") as handle:
    json.dump(result, handle)
