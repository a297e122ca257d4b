"""Draw docs/images/blender-graph-editor.png: examples/aircraft.graphics imported into Blender,
in the Graph Editor. Needs a Blender with a window (a display, or Xvfb) and targetcurves and lark
importable by Blender's Python (docs/blender.md):

    PYTHONPATH=.:LARK_DIR xvfb-run -s "-screen 0 1600x900x24" blender --factory-startup BLANK.blend \\
        --python docs/images/make_blender.py

(a .blend file named on the command line keeps Blender's splash screen away; save an empty one
first: `blender -b --factory-startup --python-expr "import bpy; bpy.ops.wm.save_as_mainfile(filepath='BLANK.blend')"`.
With pyenv or a venv first on PATH, give Blender `PATH=/usr/bin:/bin`: its Python finds its
home along PATH.)
"""

import os

import bpy

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLE = os.path.join(ROOT, "examples", "aircraft.graphics")
PICTURE = os.path.join(ROOT, "docs", "images", "blender-graph-editor.png")


def graph_editor():
    window = bpy.context.window_manager.windows[0]
    area = max(window.screen.areas, key=lambda a: a.width * a.height)
    return window, area


def setup():
    import targetcurves.blender

    targetcurves.blender.register()
    bpy.ops.import_anim.targetware(filepath=EXAMPLE)
    window, area = graph_editor()
    area.type = "GRAPH_EDITOR"
    space = area.spaces.active
    space.use_normalization = True  # curves of very different ranges, side by side
    space.show_region_ui = False
    return None


def frame_all():
    window, area = graph_editor()
    region = next(r for r in area.regions if r.type == "WINDOW")
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.anim.channels_expand(all=True)
        bpy.ops.anim.channels_select_all(action="SELECT")
        bpy.ops.graph.select_all(action="SELECT")
        bpy.ops.graph.view_all()
    return None


def shoot():
    window, area = graph_editor()
    with bpy.context.temp_override(window=window, area=area):
        bpy.ops.screen.screenshot_area(filepath=PICTURE)
    bpy.ops.wm.quit_blender()
    return None


bpy.app.timers.register(setup, first_interval=1.0)
bpy.app.timers.register(frame_all, first_interval=3.0)
bpy.app.timers.register(shoot, first_interval=5.0)
