"""The add-on in a real Blender (Debian's blender 3.4, headless): import, `fcurve.evaluate`
against `targetcurves.Curve`, export without and with edits.

One Blender process runs every check (tests/blender_session.py); the examples and
hypothesis-generated documents (every behaviour pair, interpolation mixes, dimensions 1-3 and
scalar, regressive handles) go in, numbers and exported texts come out.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from itertools import product
from pathlib import Path

import lark
import numpy as np
import pytest
from hypothesis import Phase, given, settings

import targetcurves
from convert_strategies import BEHAVIOURS, curve_tables
from oracle import need_executable
from targetcurves.curves.reader import find_curve_tables, find_curves, read_curve
from targetcurves.data.model import Table
from targetcurves.rewrite.writer import write_table

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
FPS = 24.0
#: fcurve.evaluate equals the curve within this fraction of the sampled output range (float32)
TOLERANCE = 1e-5
PAIRS = list(product(BEHAVIOURS, BEHAVIOURS))
CURVES_PER_PAIR = 2
CURVES_PER_FILE = 5
FLOAT32_EPSILON = 2.0**-23
FLOAT32_TINY = 1e-30
LOOP_OF_MODE = {"REPEAT": "cycle", "REPEAT_OFFSET": "cycle_relative", "MIRROR": "oscillate", "NONE": None}


def float32(values) -> np.ndarray:
    return np.asarray(values, dtype=np.float32).astype(float)


def generated_curves() -> list[Table]:
    """Curve tables from the project's strategy (regressive handles included), then given
    every behaviour pair in turn."""
    found: list[Table] = []

    @settings(max_examples=len(PAIRS) * CURVES_PER_PAIR, derandomize=True, database=None, phases=[Phase.generate])
    @given(curve_tables(max_points=5, allow_ints=True))
    def collect(table: Table) -> None:
        found.append(table)

    collect()
    for k, table in enumerate(found):
        for key in ("pre_behaviour", "pre_behavior", "post_behaviour", "post_behavior"):
            if key in table:
                table._delete(key)
        pre, post = PAIRS[k % len(PAIRS)]
        table._set("pre_behaviour", pre)
        table._set("post_behaviour", post)
    return found


def write_documents(folder: Path) -> list[Path]:
    """Files of a few generated curves each, at several depths, with plain data riding along."""
    curves = generated_curves()
    paths = []
    for start in range(0, len(curves), CURVES_PER_FILE):
        document = Table()
        document._set("name", f"generated {start}")
        document._set("lod", Table([1, 2.5, "x"]))
        for k, curve in enumerate(curves[start : start + CURVES_PER_FILE]):
            if k == 0:
                document._set("parts", Table([Table({"name": "part"}), Table({"motion": curve})]))
            elif k == 1:
                document._set("fx", Table({'muzzle "flash"': curve}))
            else:
                document._set(f"curve_{k}", curve)
        path = folder / f"generated_{start}.graphics"
        path.write_text(write_table(document), encoding="utf-8")
        paths.append(path)
    # a file that is one curve, and a curve whose path is too long for a Blender property name
    lone = folder / "lone.curve"
    lone.write_text(write_table(curves[3]), encoding="utf-8")
    deep = Table(
        {
            "a_rather_long_table_name": Table(
                {"with_a_longer_inner_table_name": Table({"and_the_curve_itself": curves[7]})}
            )
        }
    )
    long_path = folder / "long.curves"
    long_path.write_text(write_table(deep), encoding="utf-8")
    return [*paths, lone, long_path]


def lark_folder(folder: Path) -> Path:
    """A folder holding only lark (Blender's Python must not see this Python's numpy)."""
    place = folder / "lark-only"
    place.mkdir()
    (place / "lark").symlink_to(Path(lark.__file__).parent)
    return place


def blender_environment(*python_path: Path, cache: Path | None = None) -> dict[str, str]:
    """The environment for Blender: its own Python. An embedded Python looks for its home along
    PATH, so the folders of this Python (pyenv, a venv) are left out of it."""
    ours = {os.path.realpath(p) for p in (sys.prefix, sys.base_prefix, os.environ.get("VIRTUAL_ENV", "")) if p}
    kept = [
        d
        for d in os.environ.get("PATH", "").split(os.pathsep)
        if d and "pyenv" not in d and not any(os.path.realpath(d).startswith(o) for o in ours)
    ]
    env = dict(os.environ, PATH=os.pathsep.join(kept), PYTHONPATH=os.pathsep.join(map(str, python_path)))
    if cache is not None:
        env["XDG_CACHE_HOME"] = str(cache)
    return env


#: `_targetcurves` properties a hand or a script damaged (issue 20): each must be refused with a
#: message in the info area, no exception escaping the operator
DAMAGES = {
    "nested": "[" * 100_000 + "]" * 100_000,
    "fps-zero": '{"version": 1, "fps": 0, "source": "x", "document": {}, "curves": []}',
    "no-curves": '{"version": 1, "fps": 24, "source": "x", "document": {}}',
    "fps-text": '{"version": 1, "fps": "fast", "source": "x", "document": {}, "curves": []}',
    "bad-snapshot": '{"version": 1, "fps": 24, "source": "x", "document": {"c": {"input": [0, 1], "output": [0, 1]}},'
    ' "curves": [{"path": "c", "property": "c", "dimension": 1, "snapshot": [{"index": 0, "keys": [[1]]}]}]}',
    "not-json": "{{{",
}


@pytest.fixture(scope="module")
def session(tmp_path_factory) -> dict:
    blender = need_executable("blender", "Debian's blender package: apt-get install -y blender python3-numpy")
    folder = tmp_path_factory.mktemp("blender")
    files = [EXAMPLES / "aircraft.graphics", *write_documents(folder)]
    broken = folder / "broken.graphics"
    broken.write_text("a = { input = {0, 1}, output = {0, 1}\n", encoding="utf-8")
    job = {
        "cases": [{"file": str(path), "fps": FPS} for path in files],
        "unsupported": {
            "file": str(EXAMPLES / "aircraft.graphics"),
            "fps": FPS,
            "bezier_curve": '["parts.2.deflection"]',
            "target": str(folder / "unsupported.graphics"),
            "broken": str(broken),
        },
        "reload": {"file": str(EXAMPLES / "aircraft.graphics"), "fps": FPS, "blend": str(folder / "saved.blend")},
        "damaged": {
            "file": str(EXAMPLES / "aircraft.graphics"),
            "fps": FPS,
            "target": str(folder / "damaged.graphics"),
            "damages": DAMAGES,
        },
    }
    (folder / "job.json").write_text(json.dumps(job), encoding="utf-8")
    env = blender_environment(ROOT, lark_folder(folder), cache=folder / "cache")
    command = [blender, "-b", "--factory-startup", "--python", str(ROOT / "tests" / "blender_session.py"), "--"]
    run = subprocess.run(
        [*command, str(folder / "job.json"), str(folder / "result.json")],
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert (folder / "result.json").is_file(), f"Blender wrote no result:\n{run.stdout[-4000:]}\n{run.stderr[-4000:]}"
    result = json.loads((folder / "result.json").read_text(encoding="utf-8"))
    result["stdout"] = run.stdout
    result["target"] = job["unsupported"]["target"]
    return result


def test_blender_ran_every_check(session):
    assert session["errors"] == []
    assert len(session["cases"]) >= len(PAIRS) * CURVES_PER_PAIR // CURVES_PER_FILE + 1


def boundary_mask(curve, x: np.ndarray) -> np.ndarray:
    """False where x is within 2e-3 frames of a knot or of a knot moved by whole periods:
    Blender snaps a time within 1e-4 frames of a key to the key, and at a loop's period
    boundary (a jump), or where oscillate mirrors a knot, the two sides differ by definition
    (docs/blender.md)."""
    xs = np.asarray(curve.input, dtype=float)
    period = xs[-1] - xs[0]
    knots = np.concatenate([xs, xs[0] + xs[-1] - xs])  # and mirrored, for oscillate
    marks = knots[None, :] + period * np.arange(-4, 5)[:, None]
    distance = np.min(np.abs(x[:, None] - marks.ravel()[None, :]), axis=1)
    return distance * FPS > 2e-3


#: (largest error / output range, file, curve) of every compared F-curve, for the summary printed
WORST: list[tuple[float, str, str]] = []
MIXED_METHODS = re.compile(r"`(.*)`: the components' keys at frame \S+ differ in interpolation")
MIXED = re.compile(r"`(.*)`: the components have different extrapolations or loops")
STALE = re.compile(r"`(.*)`\[(\d+)\]: the (pre|post) (?:Generator's|extrapolation follows the end key's handle)")


def stale_sides(messages: list[str]) -> set[tuple[str, int, str]]:
    """(curve, component, side) where an edit left Blender's extrapolation off the end keys (a
    Generator, or a Bezier end handle, does not follow a moved key): the export writes the
    behaviour through the new end keys and says so (docs/blender.md)."""
    found = set()
    for message in messages:
        split = MIXED.search(message)
        if split:  # one curve has one pre and one post behaviour: the other components' are lost
            found |= {(split.group(1), d, side) for d in range(8) for side in ("pre", "post")}
        split = MIXED_METHODS.search(message)
        if split:  # one method per point for all components: the others' are lost
            found |= {(split.group(1), d, "all") for d in range(8)}
        match = STALE.search(message)
        if match:
            found.add((match.group(1), int(match.group(2)), match.group(3)))
    return found


def compare(samples: list[dict], curves: dict, paths: dict[str, str], where: str, stale=frozenset()) -> list[str]:
    """Each sampled F-curve against its curve; the failures as text. `stale`: sides not compared."""
    failures = []
    for sample in samples:
        path = paths[sample["data_path"]]
        curve = curves[path]
        frames = float32(sample["frames"])
        x = frames / FPS
        expected = curve(x)
        if expected.ndim > 1:
            expected = expected[:, sample["index"]]
        got = np.asarray(sample["values"], dtype=float)
        keep = boundary_mask(curve, x)
        shown = path or "curve"
        if (shown, sample["index"], "all") in stale:
            continue
        if (shown, sample["index"], "pre") in stale:
            keep &= x >= curve.domain[0]
        if (shown, sample["index"], "post") in stale:
            keep &= x <= curve.domain[1]
        # within 1e-5 of the range, beyond the float32 rounding of the values themselves and of
        # the times (Blender's loop arithmetic is float32 too)
        span = float(np.ptp(expected))
        slope = curve(x, nu=1)
        slope = np.abs(slope[:, sample["index"]] if slope.ndim > 1 else slope)
        time_error = 8 * FLOAT32_EPSILON * np.maximum(np.abs(frames), np.max(np.abs(frames))) / FPS
        allowed = TOLERANCE * span + 4 * FLOAT32_EPSILON * float(np.max(np.abs(expected))) + slope * time_error
        allowed += FLOAT32_TINY  # far below float32's normal range (1.2e-38) digits are lost
        allowed = allowed[keep]
        error = np.abs(got - expected)[keep] / max(span, 1e-300)
        if error.size and span > 0:
            WORST.append((float(error.max()), where, path))
        if error.size and (np.abs(got - expected)[keep] > np.nan_to_num(allowed, nan=0.0, posinf=np.inf)).any():
            worst = int(np.flatnonzero(keep)[np.argmax(error)])
            failures.append(
                f"{where} {path}[{sample['index']}] ({curve.pre}/{curve.post}, {curve.segment_interpolation}): "
                f"{error.max():.3g} of the range at x={x[worst]!r}: Blender {got[worst]!r}, curve {expected[worst]!r}"
            )
    return failures


def test_fcurve_evaluate_equals_curve_everywhere(session):
    failures = []
    checked = set()
    shapes: set[str] = set()
    for case in session["cases"]:
        curves = find_curves(targetcurves.load(case["file"]))
        failures += compare(case["samples"], curves, case["curves"], Path(case["file"]).name)
        checked |= {(curves[p].pre, curves[p].post) for p in case["curves"].values()}
        for path in case["curves"].values():
            curve = curves[path]
            shapes.add("scalar" if curve.is_scalar else f"dim {curve.dim}")
            shapes.add("mixed" if len(set(curve.segment_interpolation)) > 1 else "one method")
            shapes.add("regressive" if curve.regressive_segments() else "regular")
    assert not failures, "\n".join(failures[:20])
    # every behaviour pair, dimension, interpolation mix and regressive handles were compared
    assert set(PAIRS) <= checked
    assert {"scalar", "dim 1", "dim 2", "dim 3", "mixed", "regressive"} <= shapes
    errors = sorted(WORST)
    print(
        f"\n{len(errors)} F-curves: median error {errors[len(errors) // 2][0]:.2g} of the output range, "
        f"largest {errors[-1]}"
    )


def test_every_curve_imported_with_its_name(session):
    for case in session["cases"]:
        table = targetcurves.load(case["file"])
        paths = sorted(path for path, _ in find_curve_tables(table))
        assert sorted(case["curves"].values()) == paths
        assert all(len(name.encode()) <= 63 for name in case["property_names"])


def test_export_without_edits_is_the_same_document(session):
    for case in session["cases"]:
        exported = case["export"]
        assert exported["edited"] == [] and exported["messages"] == [], case["file"]
        assert targetcurves.loads(exported["text"]) == targetcurves.load(case["file"]), case["file"]


def exported_records(edit: dict) -> dict:
    assert "refused" not in edit, edit.get("refused")
    table = targetcurves.loads(edit["text"])
    return {path: read_curve(curve_table, path) for path, curve_table in find_curve_tables(table)}


def check_edit(session, name: str, check) -> None:
    failures = []
    for case in session["cases"]:
        edit = case["edits"][name]
        records = exported_records(edit)
        curves = {path: record.to_curve() for path, record in records.items()}
        stale = stale_sides(edit["messages"])
        where = f"{Path(case['file']).name} after {name}:"
        failures += compare(edit["samples"], curves, case["curves"], where, stale)
        for data_path, done in edit["done"].items():
            check(records[case["curves"][data_path]], done)
    assert not failures, "\n".join(failures[:20])


def test_a_moved_key_reaches_the_file(session):
    def check(record, done):
        frames = list(float32(np.asarray(record.input, dtype=float) * FPS))
        for d, (frame, value) in enumerate(done["keys"]):
            i = frames.index(float32(frame))
            assert float32(record.outputs[i][d]) == float32(value)

    check_edit(session, "move", check)


def test_an_added_key_reaches_the_file(session):
    def check(record, done):
        frames = float32(np.asarray(record.input, dtype=float) * FPS)
        assert float32(done["frame"]) in frames

    check_edit(session, "add", check)


def test_a_changed_cycles_mode_reaches_the_file(session):
    changed = 0

    def check(record, done):
        nonlocal changed
        before, after = (LOOP_OF_MODE[mode] for mode in done["modes"])
        if before is not None:
            assert record.pre == before
        if after is not None:
            assert record.post == after
        changed += 1

    check_edit(session, "cycles", check)
    assert changed >= 10


def test_a_changed_interpolation_reaches_the_file(session):
    method = {"CONSTANT": "step", "LINEAR": "linear", "BEZIER": "bezier"}

    def check(record, done):
        if len(record.input) > 1:
            assert record.segment_interpolation[0] == method[done["interpolation"]]

    check_edit(session, "interpolation", check)


def test_what_the_format_cannot_hold_is_reported_by_name(session):
    unsupported = session["unsupported"]
    text = "\n".join(unsupported["messages"])
    assert "Elastic" in text
    assert "Noise modifier" in text
    assert "location[0]" in text
    assert "extrapolation" in text
    assert unsupported["operator"] == ["FINISHED"]
    assert Path(session["target"]).is_file()
    assert "broken.graphics:1:5: TC001" in unsupported["broken"], unsupported["broken"]
    # the operator puts the same messages in the info area (printed by a headless Blender)
    assert "Warning: `parts.2.deflection`[0]: the key at frame" in session["stdout"]


def test_a_saved_and_reloaded_blend_file_exports_the_same_document(session):
    reload = session["reload"]
    assert reload["edited"] == [] and reload["messages"] == []
    assert targetcurves.loads(reload["text"]) == targetcurves.load(EXAMPLES / "aircraft.graphics")


def test_a_damaged_state_is_refused_in_the_info_area(session):
    """Each damage is an ERROR report of the operator (what bpy.ops gives a script as
    RuntimeError("Error: ...")), naming the damage; no exception of ours escapes."""
    outcomes = session["damaged"]
    assert set(outcomes) == set(DAMAGES)
    for name, outcome in outcomes.items():
        assert outcome[0] == "reported", (name, outcome)
        assert "the state is damaged" in outcome[1] or "not a targetcurves state" in outcome[1], (name, outcome)
    assert not Path(session["target"]).with_name("damaged.graphics").exists()
