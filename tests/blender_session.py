"""Run inside Blender by tests/test_blender.py: `blender -b --factory-startup --python
tests/blender_session.py -- JOB.json RESULT.json`.

One Blender process does every check of the module (Blender takes a second or two to start,
and the machine is shared): for each file of the job it imports through the operator, samples
every F-curve with `fcurve.evaluate`, exports without edits, then on fresh imports makes each
edit (a moved key, an added key, a changed cycles mode, a changed interpolation) and exports
again, sampling the edited F-curves. The test compares the numbers against `targetcurves.Curve`.
"""

from __future__ import annotations

import json
import sys
import traceback

import bpy

import targetcurves.blender
from targetcurves.blender import mapping, operators

SAMPLES = 241
CYCLE_NEXT = {"REPEAT": "MIRROR", "MIRROR": "REPEAT_OFFSET", "REPEAT_OFFSET": "REPEAT"}
IPO_NEXT = {"CONSTANT": "LINEAR", "LINEAR": "BEZIER", "BEZIER": "CONSTANT"}


def sample(fc) -> dict:
    frames = [k.co[0] for k in fc.keyframe_points]
    f0, f1 = frames[0], frames[-1]
    period = max(f1 - f0, 1.0)
    lo, hi = f0 - 2.3 * period, f1 + 2.3 * period
    grid = [lo + (hi - lo) * i / (SAMPLES - 1) for i in range(SAMPLES)]
    return {
        "data_path": fc.data_path,
        "index": fc.array_index,
        "frames": grid,
        "values": [fc.evaluate(f) for f in grid],
    }


def curves_of(obj) -> dict[str, list]:
    """The F-curves of each animated property, by data path, in component order."""
    found: dict[str, list] = {}
    for fc in obj.animation_data.action.fcurves:
        found.setdefault(fc.data_path, []).append(fc)
    return {path: sorted(fcs, key=lambda f: f.array_index) for path, fcs in found.items()}


def common_frames(fcs) -> list[float]:
    """The frames of the curve's points: keys every component has (a component may hold keys the
    import added to show a segment exactly)."""
    frames = [{k.co[0] for k in fc.keyframe_points} for fc in fcs]
    return sorted(set.intersection(*frames))


def import_file(path: str, fps: float):
    result = bpy.ops.import_anim.targetware(filepath=path, fps=fps)
    assert result == {"FINISHED"}, result
    return bpy.context.view_layer.objects.active


def edit_move(obj) -> dict:
    """The middle key of every curve: a little later (if a key follows) and higher; its handles
    move with it, as a grab in the Graph Editor moves them."""
    done = {}
    for path, fcs in curves_of(obj).items():
        frames = common_frames(fcs)
        n = len(frames)
        i = n // 2
        dx = 0.3 * (frames[i + 1] - frames[i]) if i + 1 < n else 0.0
        moved = []
        for fc in fcs:
            values = [k.co[1] for k in fc.keyframe_points]
            dy = 0.25 * ((max(values) - min(values)) or 1.0)
            key = next(k for k in fc.keyframe_points if k.co[0] == frames[i])
            key.co = (key.co[0] + dx, key.co[1] + dy)
            key.handle_left = (key.handle_left[0] + dx, key.handle_left[1] + dy)
            key.handle_right = (key.handle_right[0] + dx, key.handle_right[1] + dy)
            fc.update()
            moved.append([key.co[0], key.co[1]])
        done[path] = {"index": i, "keys": moved}
    return done


def edit_add(obj) -> dict:
    """A new key in every curve: halfway through the first segment (after the last key for one point)."""
    done = {}
    for path, fcs in curves_of(obj).items():
        frames = common_frames(fcs)
        frame = (frames[0] + frames[1]) / 2 if len(frames) > 1 else frames[0] + 7.0
        for fc in fcs:
            values = [k.co[1] for k in fc.keyframe_points]
            span = (max(values) - min(values)) or 1.0
            fc.keyframe_points.insert(frame, fc.evaluate(frame) + 0.1 * span)
            fc.update()
        done[path] = {"frame": frame}
    return done


def edit_cycles(obj) -> dict:
    """Every curve whose Cycles modifier is first: the next mode before and after."""
    done = {}
    for path, fcs in curves_of(obj).items():
        modes = None
        for fc in fcs:
            if not fc.modifiers or fc.modifiers[0].type != "CYCLES":
                break
            m = fc.modifiers[0]
            m.mode_before = CYCLE_NEXT.get(m.mode_before, "NONE")
            m.mode_after = CYCLE_NEXT.get(m.mode_after, "REPEAT")
            modes = [m.mode_before, m.mode_after]
        if modes is not None:
            done[path] = {"modes": modes}
    return done


def edit_interpolation(obj) -> dict:
    """The first key of every curve: the next of constant, linear, Bezier."""
    done = {}
    for path, fcs in curves_of(obj).items():
        for fc in fcs:
            key = fc.keyframe_points[0]
            key.interpolation = IPO_NEXT[key.interpolation]
            fc.update()
        done[path] = {"interpolation": fcs[0].keyframe_points[0].interpolation}
    return done


EDITS = {"move": edit_move, "add": edit_add, "cycles": edit_cycles, "interpolation": edit_interpolation}


def check_file(case: dict) -> dict:
    path, fps = case["file"], case["fps"]
    obj = import_file(path, fps)
    out: dict = {"file": path, "samples": [sample(fc) for fc in obj.animation_data.action.fcurves]}
    out["property_names"] = sorted(k for k in obj.keys() if not k.startswith("_"))  # noqa: SIM118 - an ID
    state = mapping.parse_state(obj[mapping.STATE_PROPERTY])
    out["curves"] = {mapping.data_path(entry["property"]): entry["path"] for entry in state["curves"]}
    result = operators.export_object(obj)
    out["export"] = {"text": result.text, "messages": result.messages, "edited": result.edited}
    out["edits"] = {}
    for name in case.get("edits", list(EDITS)):
        obj = import_file(path, fps)
        done = EDITS[name](obj)
        try:
            result = operators.export_object(obj)
            exported = {"text": result.text, "messages": result.messages, "edited": result.edited}
        except operators.TargetcurvesError as error:
            exported = {"refused": str(error)}
        exported["done"] = done
        exported["samples"] = [sample(fc) for fc in obj.animation_data.action.fcurves]
        out["edits"][name] = exported
    return out


def check_unsupported(case: dict) -> dict:
    """What has no Targetware form is reported by name: an Elastic key, a Noise modifier,
    Linear extrapolation off the end handle, an F-curve on another property."""
    obj = import_file(case["file"], case["fps"])
    fcs = curves_of(obj)
    first = fcs[case["bezier_curve"]][0]
    first.keyframe_points[0].interpolation = "ELASTIC"
    first.modifiers.new("NOISE")
    first.extrapolation = "LINEAR"
    last = first.keyframe_points[-1]
    last.handle_right = (last.co[0] + 5.0, last.co[1] + 3.0)
    obj.location = (1.0, 2.0, 3.0)
    obj.keyframe_insert("location", index=0, frame=1)
    result = operators.export_object(obj)
    operator = bpy.ops.export_anim.targetware(filepath=case["target"])
    try:  # a file that does not parse: the operator reports the error with its place, imports nothing
        bpy.ops.import_anim.targetware(filepath=case["broken"])
        broken = "imported"
    except RuntimeError as error:
        broken = str(error)
    return {"messages": result.messages, "text": result.text, "operator": sorted(operator), "broken": broken}


def check_reload(case: dict) -> dict:
    """The state survives a save and a reload of the .blend file: export from the reloaded file."""
    obj = import_file(case["file"], case["fps"])
    name = obj.name
    bpy.ops.wm.save_as_mainfile(filepath=case["blend"])
    bpy.ops.wm.open_mainfile(filepath=case["blend"])
    result = operators.export_object(bpy.data.objects[name])
    return {"text": result.text, "messages": result.messages, "edited": result.edited}


def check_damaged(case: dict) -> dict:
    """The export operator with a damaged `_targetcurves` property: for each damage, what the
    operator returned (and what it reported), or the exception that escaped it."""
    done = {}
    for name, text in case["damages"].items():
        obj = import_file(case["file"], case["fps"])
        obj[mapping.STATE_PROPERTY] = text
        try:
            outcome = sorted(bpy.ops.export_anim.targetware(filepath=case["target"], object_name=obj.name))
        except RuntimeError as error:  # how bpy.ops hands a script the operator's ERROR report
            text = str(error)
            outcome = ["reported", text[:300]] if text.startswith("Error:") else [f"escaped: {text[:300]}"]
        except Exception as error:  # noqa: BLE001 - what escaped is the finding
            outcome = [f"escaped {type(error).__name__}: {error}"[:300]]
        done[name] = outcome
    return done


def main() -> None:
    job_path, result_path = sys.argv[sys.argv.index("--") + 1 :]
    with open(job_path, encoding="utf-8") as handle:
        job = json.load(handle)
    targetcurves.blender.register()
    results: dict = {"cases": [], "errors": []}
    for case in job["cases"]:
        try:
            results["cases"].append(check_file(case))
        except Exception:  # noqa: BLE001 - reported to the test, which fails with it
            results["errors"].append(f"{case['file']}: {traceback.format_exc()}")
    if "unsupported" in job:
        try:
            results["unsupported"] = check_unsupported(job["unsupported"])
        except Exception:  # noqa: BLE001
            results["errors"].append(f"unsupported: {traceback.format_exc()}")
    if "reload" in job:
        try:
            results["reload"] = check_reload(job["reload"])
        except Exception:  # noqa: BLE001
            results["errors"].append(f"reload: {traceback.format_exc()}")
    if "damaged" in job:
        try:
            results["damaged"] = check_damaged(job["damaged"])
        except Exception:  # noqa: BLE001
            results["errors"].append(f"damaged: {traceback.format_exc()}")
    with open(result_path, "w", encoding="utf-8") as handle:
        json.dump(results, handle)


main()
