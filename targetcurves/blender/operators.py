"""The Blender side of the add-on (imports bpy: load it only inside Blender).

File › Import › Targetware curves (`bpy.ops.import_anim.targetware`) and File › Export ›
Targetware curves (`bpy.ops.export_anim.targetware`), in the manner of Blender's own io add-ons
(io_anim_bvh): ImportHelper/ExportHelper operators, `filter_glob`, menu entries. The mapping
itself is targetcurves.blender.mapping (plain Python); this module moves its data in and out of
bpy: the Empty with one custom property per curve, its Action and F-curves, and the state
property that keeps the document.
"""

from __future__ import annotations

import os
from typing import Any

import bpy
from bpy.props import FloatProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

from targetcurves.blender.mapping import (
    COMMON_MODIFIER_FIELDS,
    MODIFIER_FIELDS,
    STATE_PROPERTY,
    ExportRefused,
    ExportResult,
    FCurveData,
    Key,
    Modifier,
    data_path,
    export_document,
    parse_state,
    plan_import,
    state_json,
)
from targetcurves.core.diagnostics import ParseError
from targetcurves.core.fileio import write_atomic
from targetcurves.data.loader import Loader
from targetcurves.rewrite.format import line_ending
from targetcurves.rewrite.writer import WriteError

FILE_GLOB = "*.graphics;*.particles;*.curve;*.curves"


class TargetcurvesError(Exception):
    """A file or object the add-on can't work with: the message goes to the info area."""


def scene_fps(scene: Any) -> float:
    return float(scene.render.fps) / float(scene.render.fps_base)


# ---- F-curves <-> plain data ------------------------------------------------------------------


def read_modifier(m: Any) -> Modifier:
    settings: dict[str, Any] = {}
    for name in COMMON_MODIFIER_FIELDS + MODIFIER_FIELDS.get(m.type, ()):
        value = getattr(m, name)
        settings[name] = [float(v) for v in value] if name == "coefficients" else value
    return Modifier(m.type, settings)


def read_fcurve(fc: Any) -> FCurveData:
    keys = [
        Key(
            k.co[0],
            k.co[1],
            k.interpolation,
            (k.handle_left[0], k.handle_left[1]),
            (k.handle_right[0], k.handle_right[1]),
            k.easing,
        )
        for k in fc.keyframe_points
    ]
    return FCurveData(fc.array_index, keys, fc.extrapolation, [read_modifier(m) for m in fc.modifiers], fc.mute)


def write_fcurve(fc: Any, data: FCurveData) -> None:
    points = fc.keyframe_points
    points.add(len(data.keys))
    for point, key in zip(points, data.keys, strict=True):
        point.co = (key.frame, key.value)
        point.interpolation = key.interpolation
        point.handle_left_type = "FREE"
        point.handle_right_type = "FREE"
        point.handle_left = key.left
        point.handle_right = key.right
    fc.extrapolation = data.extrapolation
    for spec in data.modifiers:
        m = fc.modifiers.new(spec.type)
        settings = dict(spec.settings)
        if "frame_start" in settings:
            # Blender keeps start <= end as each is set: open the range fully first
            m.frame_start, m.frame_end = -1048574.0, 1048574.0
        for name, value in settings.items():
            setattr(m, name, value)
    fc.update()


# ---- import -------------------------------------------------------------------------------------


def import_file(context: Any, filepath: str, fps: float = 0.0) -> tuple[Any, list[tuple[str, str]]]:
    """Import a Targetware file: the Empty (named after the file) and its Action; the messages
    for the info area. TargetcurvesError when the file can't be read."""
    loaded = Loader().load(filepath)
    if loaded.errors:
        raise TargetcurvesError("; ".join(d.concise() for d in loaded.errors))
    name = os.path.basename(filepath)
    fps = fps or scene_fps(context.scene)
    top = next(iter(loaded.documents.values()), None)  # the file itself: its layout is kept on export
    newline = line_ending(top.source.text) if top is not None else "\n"
    bom = top.source.has_bom if top is not None else False
    try:
        plan = plan_import(loaded.table, fps, name, newline=newline, bom=bom)
    except ParseError as error:  # a number with no JSON form (inf, NaN) can't ride along
        raise TargetcurvesError("; ".join(d.concise() for d in error.diagnostics)) from None
    obj = bpy.data.objects.new(name, None)
    context.scene.collection.objects.link(obj)
    action = bpy.data.actions.new(f"{name} curves")
    obj.animation_data_create().action = action
    snapshots: dict[str, list[FCurveData]] = {}
    for curve in plan.curves:
        obj[curve.property] = curve.default
        read_back = []
        for data in curve.fcurves:
            fc = action.fcurves.new(curve.data_path, index=data.index, action_group=curve.property)
            write_fcurve(fc, data)
            back = read_fcurve(fc)
            back.helpers = data.helpers
            read_back.append(back)
        snapshots[curve.path] = read_back
    # where the file came from: the export's file browser starts there
    obj[STATE_PROPERTY] = state_json({**plan.state, "path": os.path.abspath(filepath)}, snapshots)
    for other in context.view_layer.objects.selected:
        other.select_set(False)
    context.view_layer.objects.active = obj
    obj.select_set(True)
    return obj, plan.messages


# ---- export -------------------------------------------------------------------------------------


def imported_object(context: Any, name: str = "") -> Any:
    """The object to export: by name, else the active one if imported, else the only imported one."""
    if name:
        obj = bpy.data.objects.get(name)
        if obj is None or STATE_PROPERTY not in obj:
            raise TargetcurvesError(f"no imported Targetware object named {name!r}")
        return obj
    active = context.view_layer.objects.active
    if active is not None and STATE_PROPERTY in active:
        return active
    found = [o for o in context.scene.objects if STATE_PROPERTY in o]
    if len(found) != 1:
        raise TargetcurvesError(
            "select the object a Targetware file was imported into"
            if not found
            else "several imported objects: make the one to export active"
        )
    return found[0]


def export_object(obj: Any) -> ExportResult:
    """The document of an imported object with its F-curves written back (not yet saved)."""
    try:
        state = parse_state(obj[STATE_PROPERTY])
    except (ValueError, KeyError, TypeError) as error:
        raise TargetcurvesError(f"{obj.name}: the stored Targetware document can't be read ({error})") from None
    by_property = {entry["property"]: entry for entry in state["curves"]}
    paths = {entry["property"]: data_path(entry["property"]) for entry in state["curves"]}
    fcurves: dict[str, list[FCurveData]] = {}
    foreign = []
    action = obj.animation_data.action if obj.animation_data is not None else None
    for fc in action.fcurves if action is not None else ():
        name = next((n for n, p in paths.items() if p == fc.data_path), None)
        if name is None or name not in by_property:
            foreign.append(f"{fc.data_path}[{fc.array_index}]")
            continue
        fcurves.setdefault(name, []).append(read_fcurve(fc))
    try:
        return export_document(state, fcurves, foreign)
    except (ExportRefused, WriteError) as error:
        raise TargetcurvesError(str(error)) from None


# ---- operators ----------------------------------------------------------------------------------


class ImportTargetware(bpy.types.Operator, ImportHelper):
    """Load the curves of a Targetware file as F-curves of an Empty"""

    bl_idname = "import_anim.targetware"
    bl_label = "Import Targetware curves"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".graphics"
    filter_glob: StringProperty(default=FILE_GLOB, options={"HIDDEN"})  # type: ignore[valid-type]
    fps: FloatProperty(  # type: ignore[valid-type]
        name="Frames per Unit",
        description="Frames per unit of curve input (a second, mostly); 0: the scene's frame rate",
        default=0.0,
        min=0.0,
    )

    def execute(self, context: Any) -> set[str]:
        try:
            obj, messages = import_file(context, self.filepath, self.fps)
        except (TargetcurvesError, OSError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        for level, text in messages:
            self.report({level}, text)
        return {"FINISHED"}


class ExportTargetware(bpy.types.Operator, ExportHelper):
    """Write the F-curves of an imported Targetware object back into its file"""

    bl_idname = "export_anim.targetware"
    bl_label = "Export Targetware curves"

    filename_ext = ".graphics"
    check_extension = None  # any of the format's endings
    filter_glob: StringProperty(default=FILE_GLOB, options={"HIDDEN"})  # type: ignore[valid-type]
    object_name: StringProperty(  # type: ignore[valid-type]
        name="Object",
        description="The imported object to export (empty: the active one)",
        default="",
    )

    def invoke(self, context: Any, event: Any) -> set[str]:
        if not self.filepath:  # type: ignore[has-type]
            try:
                state = parse_state(imported_object(context, self.object_name)[STATE_PROPERTY])
                self.filepath = state.get("path") or state["source"]
            except (TargetcurvesError, ValueError, KeyError):
                pass
        return ExportHelper.invoke(self, context, event)

    def execute(self, context: Any) -> set[str]:
        try:
            obj = imported_object(context, self.object_name)
            result = export_object(obj)
            write_atomic(self.filepath, result.text)
        except (TargetcurvesError, OSError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        for text in result.messages:
            self.report({"WARNING"}, text)
        edited = f" ({len(result.edited)} edited: {', '.join(result.edited)})" if result.edited else ""
        self.report({"INFO"}, f"wrote {os.path.basename(self.filepath)}{edited}")
        return {"FINISHED"}


def menu_import(self: Any, context: Any) -> None:
    self.layout.operator(ImportTargetware.bl_idname, text="Targetware curves")


def menu_export(self: Any, context: Any) -> None:
    self.layout.operator(ExportTargetware.bl_idname, text="Targetware curves")


CLASSES = (ImportTargetware, ExportTargetware)


def register() -> None:
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.TOPBAR_MT_file_import.append(menu_import)
    bpy.types.TOPBAR_MT_file_export.append(menu_export)


def unregister() -> None:
    bpy.types.TOPBAR_MT_file_export.remove(menu_export)
    bpy.types.TOPBAR_MT_file_import.remove(menu_import)
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
