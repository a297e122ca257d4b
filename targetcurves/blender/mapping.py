"""Curves ↔ Blender F-curves, as plain data (no bpy): what the add-on writes and reads back.

A curve of D components becomes D F-curves (array index = component) of keys with `FREE`
handles at the handles the evaluator uses (regressive ones corrected the Ts way; a segment whose
handles Blender would clamp is split into pieces of the same cubic), frame = input × fps.
Behaviours: the loops are the Cycles modifier (`cycle` REPEAT, `cycle_relative` REPEAT_OFFSET,
`oscillate` MIRROR, before and after separately); `gradient` is Blender's LINEAR extrapolation
carried by the parts the format never uses (the last key's interpolation, the first key's left
handle), or a Generator where the first segment can't carry it (`apply_behaviours`). Then
`fcurve.evaluate(frame)` equals the curve before, inside and after its range (docs/blender.md).

The way back starts from the document the import kept: a curve whose F-curves are as the import
left them (its *snapshot*) is written back untouched; in an edited curve every number Blender
still holds keeps its original value (full precision, uncorrected handles where the segment is
untouched), the rest comes from Blender (the shortest decimals that give its float32 numbers).
Whatever the format cannot hold is named in the messages and written as the nearest exact form.
"""

from __future__ import annotations

import copy
import json
import math
from array import array
from dataclasses import dataclass, field
from typing import Any

from targetcurves.curves.reader import CurveRecord, find_curve_tables, parse_path, read_curve
from targetcurves.data.jsonform import encode_key, from_json_value, to_json_value
from targetcurves.data.model import Table
from targetcurves.facts.timecodes import seconds, time_code
from targetcurves.gate.verify import RewriteRefused, at_paths, verify
from targetcurves.rewrite.writer import write_table
from targetcurves.text.lexer import MAX_DEPTH

#: a document JSON object (targetcurves.data.jsonform) or a plain settings dict
Json = dict[str, Any]

#: Blender's frame range (MINAFRAMEF, MAXFRAMEF): a Generator's restricted range can't reach beyond
FRAME_MIN = -1048574.0
FRAME_MAX = 1048574.0
#: an ID property or action group name holds at most 63 bytes (MAX_IDPROP_NAME)
MAX_NAME_BYTES = 63
#: the custom property of the imported object holding the document and the snapshots
STATE_PROPERTY = "_targetcurves"
STATE_VERSION = 1
#: the property name of a file that is itself one curve (its path is "")
WHOLE_FILE_CURVE = "curve"

IPO_OF_METHOD = {"step": "CONSTANT", "linear": "LINEAR", "bezier": "BEZIER"}
METHOD_OF_IPO = {ipo: method for method, ipo in IPO_OF_METHOD.items()}
LOOP_MODES = {"cycle": "REPEAT", "cycle_relative": "REPEAT_OFFSET", "oscillate": "MIRROR"}
BEHAVIOUR_OF_LOOP = {mode: behaviour for behaviour, mode in LOOP_MODES.items()}
CANONICAL_BEHAVIOUR_KEYS = {"pre": "pre_behaviour", "post": "post_behaviour"}
COMMON_MODIFIER_FIELDS = (
    "mute",
    "use_restricted_range",
    "frame_start",
    "frame_end",
    "blend_in",
    "blend_out",
    "use_influence",
    "influence",
)
MODIFIER_FIELDS = {
    "CYCLES": ("mode_before", "mode_after", "cycles_before", "cycles_after"),
    "GENERATOR": ("mode", "poly_order", "use_additive", "coefficients"),
}


# ---- plain F-curve data ---------------------------------------------------------------------


@dataclass
class Key:
    """One keyframe: `co` and the absolute handles in frames; `interpolation` as Blender's enum."""

    frame: float
    value: float
    interpolation: str
    left: tuple[float, float]
    right: tuple[float, float]
    easing: str = "AUTO"

    def to_json(self) -> list[Any]:
        return [self.frame, self.value, self.interpolation, *self.left, *self.right, self.easing]

    @classmethod
    def from_json(cls, item: list[Any]) -> Key:
        frame, value, ipo, lx, ly, rx, ry, easing = item
        return cls(frame, value, ipo, (lx, ly), (rx, ry), easing)


@dataclass
class Modifier:
    """An F-curve modifier: its type (`CYCLES`, `GENERATOR`, `NOISE`, ...) and settings by RNA name."""

    type: str
    settings: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> Json:
        return {"type": self.type, **self.settings}

    @classmethod
    def from_json(cls, item: Json) -> Modifier:
        settings = dict(item)
        return cls(settings.pop("type"), settings)


@dataclass
class FCurveData:
    """One F-curve: array index (the curve's component), keys, extrapolation, modifiers."""

    index: int
    keys: list[Key]
    extrapolation: str = "CONSTANT"
    modifiers: list[Modifier] = field(default_factory=list)
    mute: bool = False
    #: positions of the keys the import added to split a segment Blender would clamp (not stored
    #: with the keys: the state keeps their frames)
    helpers: list[int] = field(default_factory=list, compare=False)

    def to_json(self) -> Json:
        return {
            "index": self.index,
            "keys": [key.to_json() for key in self.keys],
            "extrapolation": self.extrapolation,
            "modifiers": [m.to_json() for m in self.modifiers],
            "mute": self.mute,
        }

    @classmethod
    def from_json(cls, item: Json) -> FCurveData:
        return cls(
            item["index"],
            [Key.from_json(k) for k in item["keys"]],
            item["extrapolation"],
            [Modifier.from_json(m) for m in item["modifiers"]],
            item["mute"],
        )


# ---- names ----------------------------------------------------------------------------------


def property_name(path: str, used: set[str]) -> str:
    """The custom property of a curve: its dotted path, shortened (with `~N`) to Blender's 63 bytes."""
    name = path or WHOLE_FILE_CURVE
    if len(name.encode("utf-8")) <= MAX_NAME_BYTES and name not in used:
        used.add(name)
        return name
    stem = name.encode("utf-8")[: MAX_NAME_BYTES - 6].decode("utf-8", "ignore")
    number = 1
    while f"{stem}~{number}" in used:
        number += 1
    used.add(f"{stem}~{number}")
    return f"{stem}~{number}"


_ESCAPES = {"\\": "\\\\", '"': '\\"', "\t": "\\t", "\n": "\\n", "\r": "\\r", "\a": "\\a", "\b": "\\b", "\f": "\\f"}


def data_path(name: str) -> str:
    """The RNA path of a custom property, escaped as Blender's BLI_str_escape does: `["a.b"]`."""
    return '["' + "".join(_ESCAPES.get(c, c) for c in name) + '"]'


# ---- float32, and the shortest decimals that are Blender's numbers ----------------------------


def float32(value: float) -> float:
    """The float32 nearest to value (what Blender stores), as a Python float."""
    return array("f", [value])[0]


def shortest(value: float, target: float | None = None, scale: float = 1.0) -> float:
    """The shortest decimal d with float32(d * scale) == float32(target) (target defaults to
    value * scale): a number read from Blender, written without float32 noise. Shortest as the
    file shows it (`repr`, the writer's form), not in significant digits: 1e12 has one digit
    but is written `1000000000000.0`, longer than `999999995904.0`, which float32 also holds."""
    wanted = float32(value * scale if target is None else target)
    best: float | None = None
    for digits in range(1, 18):
        candidate = float(f"{value:.{digits}g}")
        if float32(candidate * scale) == wanted and (best is None or len(repr(candidate)) < len(repr(best))):
            best = candidate  # the fewest digits wins a tie: the first found
    return value if best is None else best


# ---- curves to F-curves ---------------------------------------------------------------------


def component(record: CurveRecord, d: int) -> list[float]:
    """The outputs of component d (a scalar curve has one)."""
    return [float(row[d]) for row in record.outputs]


def default_handles(xs: list[float], ys: list[float]) -> tuple[list[tuple[float, float]], list[tuple[float, float]]]:
    """Handles at a third of each neighbouring segment along its chord (a curve without tangents):
    switching a key to Bezier in Blender then keeps the segment straight."""
    n = len(xs)
    left, right = [], []
    for i in range(n):
        if n == 1:
            left.append((xs[i] - 1.0, ys[i]))
            right.append((xs[i] + 1.0, ys[i]))
            continue
        a = i - 1 if i > 0 else 0
        b = i + 1 if i < n - 1 else n - 1
        dx_in, dy_in = (xs[i] - xs[a], ys[i] - ys[a]) if i > 0 else (xs[1] - xs[0], ys[1] - ys[0])
        dx_out, dy_out = (xs[b] - xs[i], ys[b] - ys[i]) if i < n - 1 else (xs[i] - xs[i - 1], ys[i] - ys[i - 1])
        left.append((xs[i] - dx_in / 3.0, ys[i] - dy_in / 3.0))
        right.append((xs[i] + dx_out / 3.0, ys[i] + dy_out / 3.0))
    return left, right


def _generator(side: str, c0: float, c1: float, start: float, end: float) -> Modifier:
    """A line value = c0 + c1 · frame on the frames beyond one end (Blender's whole range)."""
    settings: Json = {"mode": "POLYNOMIAL", "poly_order": 1, "use_additive": False, "coefficients": [c0, c1]}
    return Modifier("GENERATOR", {**settings, "use_restricted_range": True, "frame_start": start, "frame_end": end})


def apply_behaviours(record: CurveRecord, d: int, fps: float, keys: list[Key]) -> tuple[str, list[Modifier]]:
    """(extrapolation, modifiers) of one component, adjusting what the format never uses (the
    last key's interpolation, the first key's left handle) so that Blender's own extrapolation
    follows the keys when they are edited.

    Loops: the Cycles modifier, first in the stack (Blender applies it nowhere else). With a
    `gradient` side the extrapolation is LINEAR: after the last key it follows that key's
    interpolation, set to LINEAR (`gradient`: the line through the two end keys) or CONSTANT;
    before the first key it follows the first segment's: a linear one is the gradient, a step
    one is constant, a Bezier one follows the first key's left handle, put on the line or flat.
    Where the first segment disagrees (`gradient` before a step, `constant` before a straight
    line) a Generator restricted to the frames before the first key draws the line.
    """
    modifiers = []
    pre, post = record.pre, record.post
    if pre in LOOP_MODES or post in LOOP_MODES:
        modes = {"mode_before": LOOP_MODES.get(pre, "NONE"), "mode_after": LOOP_MODES.get(post, "NONE")}
        modifiers.append(Modifier("CYCLES", {**modes, "cycles_before": 0, "cycles_after": 0}))
    if len(keys) < 2 or "gradient" not in (pre, post):
        return "CONSTANT", modifiers
    first, second, last = keys[0], keys[1], keys[-1]
    if post in ("gradient", "constant"):
        last.interpolation = "LINEAR" if post == "gradient" else "CONSTANT"
    if pre in ("gradient", "constant"):
        width = second.frame - first.frame
        slope = (second.value - first.value) / width if pre == "gradient" else 0.0
        if first.interpolation == "BEZIER":
            first.left = (first.frame - width / 3.0, first.value - slope * width / 3.0)
        elif (first.interpolation == "CONSTANT") != (pre == "constant"):
            modifiers.append(_generator("pre", first.value - slope * first.frame, slope, FRAME_MIN, first.frame))
    return "LINEAR", modifiers


def fcurves_of(record: CurveRecord, fps: float) -> list[FCurveData]:
    """The F-curves of a usable curve, one per component."""
    curve = record.to_curve()
    xs = [float(x) for x in record.input or []]
    methods = list(record.point_interpolation)
    corrected = curve.corrected_handles()
    result = []
    for d in range(record.dimension or 1):
        ys = component(record, d)
        if corrected is None:
            left, right = default_handles(xs, ys)
        else:
            tin, tout = corrected
            left = [(float(row[2 * d]), float(row[2 * d + 1])) for row in tin]
            right = [(float(row[2 * d]), float(row[2 * d + 1])) for row in tout]
        keys = [
            Key(time_code(x, fps), y, IPO_OF_METHOD[m], (time_code(lh[0], fps), lh[1]), (time_code(rh[0], fps), rh[1]))
            for x, y, m, lh, rh in zip(xs, ys, methods, left, right, strict=True)
        ]
        extrapolation, modifiers = apply_behaviours(record, d, fps, keys)
        keys, helpers = split_wide_segments(keys)
        result.append(FCurveData(d, keys, extrapolation, modifiers, helpers=helpers))
    return result


# ---- Bezier segments Blender would clamp --------------------------------------------------------
#
# Blender scales back a handle wider than its segment (BKE_fcurve_correct_bezpart); Ts, and so the
# curve, keeps it while X(t) stays monotonic (a handle up to 4/3 of the width). Such a segment is
# imported as pieces of the same cubic (de Casteljau), each with handles within its width: the
# extra keys are *helpers*, left out again on export while their segment is untouched.

Point = tuple[float, float]


def _lerp(p: Point, q: Point, t: float) -> Point:
    return (p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t)


def subdivide(p0: Point, p1: Point, p2: Point, p3: Point, t: float) -> tuple[Point, Point, Point, Point, Point]:
    """de Casteljau at t: (new out handle of p0, in handle of the middle point, the middle point,
    its out handle, new in handle of p3); both pieces trace the same curve."""
    a, b, c = _lerp(p0, p1, t), _lerp(p1, p2, t), _lerp(p2, p3, t)
    ab, bc = _lerp(a, b, t), _lerp(b, c, t)
    return a, ab, _lerp(ab, bc, t), bc, c


def _too_wide(a: Key, b: Key) -> bool:
    width = b.frame - a.frame
    return a.right[0] - a.frame > width * (1 + 1e-7) or b.frame - b.left[0] > width * (1 + 1e-7)


#: the narrowest piece a split makes (frames): no helper key sits closer than this to another key
MIN_PIECE_FRAMES = 1e-3


def _split_point(p0: Point, p1: Point, p2: Point, p3: Point) -> float:
    """Where X'(t) is least (a near-vertical tangent: both pieces then end with a handle of no
    width there), else the middle."""
    a0, a1, a2 = p1[0] - p0[0], p2[0] - p1[0], p3[0] - p2[0]
    curvature = a0 - 2 * a1 + a2
    if curvature > 0:
        t = (a0 - a1) / curvature
        if 0.02 < t < 0.98:
            return t
    return 0.5


def split_wide_segments(keys: list[Key], depth: int = 8) -> tuple[list[Key], list[int]]:
    """The keys with every Bezier segment whose handles Blender would clamp split in halves
    (again, up to `depth` times) until none would be; and the positions of the added keys."""
    out = [keys[0]] if keys else []
    for b in keys[1:]:
        pending = [(b, depth)]
        while pending:
            target, left = pending.pop()
            a = out[-1]
            if a.interpolation != "BEZIER" or left == 0 or not _too_wide(a, target):
                out.append(target)
                continue
            p0, p3 = (a.frame, a.value), (target.frame, target.value)
            h1, h2, mid, h3, h4 = subdivide(p0, a.right, target.left, p3, _split_point(p0, a.right, target.left, p3))
            if min(mid[0] - a.frame, target.frame - mid[0]) < MIN_PIECE_FRAMES:
                out.append(target)  # a sliver at a vertical tangent: Blender's clamp can't matter there
                continue
            out[-1] = Key(a.frame, a.value, a.interpolation, a.left, h1, a.easing)
            middle = Key(mid[0], mid[1], "BEZIER", h2, h3)
            end = Key(target.frame, target.value, target.interpolation, h4, target.right, target.easing)
            pending.append((end, left - 1))
            pending.append((middle, left - 1))
    real = {k.frame for k in keys}
    helpers = [position for position, key in enumerate(out) if key.frame not in real]
    return out, helpers


# ---- the import: a document's curves and what rides along ------------------------------------


@dataclass
class ImportedCurve:
    """A curve as the add-on creates it: its property (a float, or D floats) and F-curves."""

    path: str
    property: str
    data_path: str
    default: float | list[float]
    fcurves: list[FCurveData]


@dataclass
class ImportPlan:
    curves: list[ImportedCurve]
    #: the object's state property without snapshots (add them with `state_json`)
    state: Json
    #: messages for the info area: (level, text), level "INFO" / "WARNING"
    messages: list[tuple[str, str]]


def plan_import(table: Table, fps: float, source: str, *, newline: str = "\n", bom: bool = False) -> ImportPlan:
    """What importing a document creates. Unusable curves (error-level findings) are reported and
    ride along in the document untouched. `newline` and `bom`: the file's line ending and BOM,
    which the export keeps."""
    used: set[str] = set()
    curves, messages, entries = [], [], []
    for path, curve_table in find_curve_tables(table):
        record = read_curve(curve_table, path)
        shown = path or WHOLE_FILE_CURVE
        if not record.usable:
            findings = "; ".join(d.concise() for d in record.errors)
            messages.append(("WARNING", f"curve `{shown}` is not imported ({findings}); it is kept in the document"))
            continue
        name = property_name(path, used)
        dim = record.dimension or 1
        first = component(record, 0) if record.is_scalar else [float(v) for v in record.outputs[0]]
        default: float | list[float] = first[0] if record.is_scalar else first
        curves.append(ImportedCurve(path, name, data_path(name), default, fcurves_of(record, fps)))
        entries.append({"path": path, "property": name, "dimension": dim, "scalar": record.is_scalar})
    state = {
        "version": STATE_VERSION,
        "source": source,
        "fps": fps,
        "document": to_json_value(table),
        "curves": entries,
        "newline": newline,
        "bom": bom,
    }
    messages.append(("INFO", f"imported {len(curves)} curve(s) from {source} at {fps:g} frames per unit"))
    return ImportPlan(curves, state, messages)


def state_json(state: Json, snapshots: dict[str, list[FCurveData]]) -> str:
    """The state property's text, with each curve's F-curves as Blender holds them after the import
    (and the frames of the helper keys, `helpers` set on them)."""
    entries = [
        {
            **entry,
            "snapshot": [f.to_json() for f in snapshots[entry["path"]]],
            "helpers": [[f.keys[i].frame for i in f.helpers] for f in snapshots[entry["path"]]],
        }
        for entry in state["curves"]
    ]
    return json.dumps({**state, "curves": entries}, ensure_ascii=False, allow_nan=False)


# ---- F-curves back to curves ------------------------------------------------------------------


class ExportRefused(ValueError):
    """The F-curves can't be written as a Targetware curve at all (the message says why)."""


def _close(a: float, b: float, scale: float) -> bool:
    return abs(a - b) <= 1e-6 * max(scale, abs(a), abs(b), 1e-30)


@dataclass
class _Side:
    behaviour: str
    notes: list[str]


def _generator_side(m: Modifier) -> str | None:
    """`pre`/`post` when a modifier is a gradient Generator as the import writes them."""
    s = m.settings
    if m.type != "GENERATOR" or s.get("mode") != "POLYNOMIAL" or s.get("poly_order") != 1 or s.get("use_additive"):
        return None
    if not s.get("use_restricted_range"):
        return None
    if s.get("frame_start", 0.0) <= FRAME_MIN + 0.5:
        return "pre"
    if s.get("frame_end", 0.0) >= FRAME_MAX - 0.5:
        return "post"
    return None


def _slopes_agree(slope: float, chord: float, a: Key, b: Key, span: float) -> bool:
    """Two slopes (per frame) equal to float32 precision: the keys' frames and values are float32."""
    width = abs(b.frame - a.frame)
    width_error = 4 * 2.0**-24 * max(abs(a.frame), abs(b.frame)) / width
    return abs(slope - chord) <= abs(chord) * (1e-5 + 4 * width_error) + 1e-6 * span / width


def _extrapolated(fc: FCurveData, side: str, where: str) -> _Side:
    """A side without a loop or Generator: Blender's own extrapolation."""
    keys = fc.keys
    if fc.extrapolation != "LINEAR" or len(keys) < 2:
        return _Side("constant", [])
    end, other = (keys[0], keys[1]) if side == "pre" else (keys[-1], keys[-2])
    if end.interpolation == "CONSTANT":
        return _Side("constant", [])
    if end.interpolation == "LINEAR":
        return _Side("gradient", [])
    chord = (other.value - end.value) / (other.frame - end.frame)
    handle = end.left if side == "pre" else end.right
    if handle[0] == end.frame or handle[1] == end.value:
        return _Side("constant", [])  # Blender holds the value along a flat or zero-width handle
    slope = (end.value - handle[1]) / (end.frame - handle[0])
    span = max(abs(k.value) for k in keys) or 1.0
    if _slopes_agree(slope, chord, end, other, span):
        return _Side("gradient", [])
    note = (
        f"{where}: the {side} extrapolation follows the end key's handle (slope {slope:.6g} per frame); "
        f"Targetware's `gradient` is the line through the two end keys (slope {chord:.6g}): written as `gradient`"
    )
    return _Side("gradient", [note])


def read_behaviours(fc: FCurveData, where: str, messages: list[str]) -> tuple[str, str]:
    """(pre, post) of one F-curve from its modifiers and extrapolation; whatever has no
    Targetware form is named in `messages` (and left out)."""
    sides: dict[str, str | None] = {"pre": None, "post": None}
    generators: dict[str, Modifier] = {}
    for position, m in enumerate(fc.modifiers):
        s = m.settings
        label = f"{where}: the {m.type.title()} modifier"
        if s.get("mute"):
            messages.append(f"{label} is muted: left out")
            continue
        if m.type == "CYCLES":
            if position != 0:
                messages.append(f"{label} is not first in the stack (Blender ignores it there): left out")
                continue
            for extra in ("use_restricted_range", "use_influence"):
                if s.get(extra):
                    messages.append(
                        f"{label}'s {extra.replace('use_', '').replace('_', ' ')} has no Targetware form: ignored"
                    )
            for side, mode_key, count_key in (
                ("pre", "mode_before", "cycles_before"),
                ("post", "mode_after", "cycles_after"),
            ):
                mode = s.get(mode_key, "NONE")
                if mode == "NONE":
                    continue
                sides[side] = BEHAVIOUR_OF_LOOP[mode]
                if s.get(count_key):
                    messages.append(
                        f"{label} repeats {s[count_key]} times {'before' if side == 'pre' else 'after'}; "
                        "Targetware loops are endless: written endless"
                    )
            continue
        generator_side = _generator_side(m)
        if generator_side is None or generator_side in generators:
            messages.append(f"{label} has no Targetware form: left out")
            continue
        if s.get("use_influence") or s.get("blend_in") or s.get("blend_out"):
            messages.append(f"{label}'s influence or blending has no Targetware form: ignored")
        generators[generator_side] = m
    result = []
    for side in ("pre", "post"):
        loop = sides[side]
        if loop is not None:
            if side in generators:
                messages.append(f"{where}: a {side} Generator after the loop has no Targetware form: left out")
            result.append(loop)
        elif side in generators:
            result.append(_generator_behaviour(fc, side, generators[side], where, messages))
        else:
            found = _extrapolated(fc, side, where)
            messages.extend(found.notes)
            result.append(found.behaviour)
    return result[0], result[1]


def _generator_behaviour(fc: FCurveData, side: str, m: Modifier, where: str, messages: list[str]) -> str:
    """`gradient` for a sloped Generator line, `constant` for a flat one; a line that no longer
    runs through the end keys (they were moved: Blender does not move it along) is named."""
    keys = fc.keys
    c0, c1 = m.settings.get("coefficients", [0.0, 0.0])[:2]
    behaviour = "constant" if c1 == 0.0 else "gradient"
    if len(keys) < 2:
        return behaviour
    a, b = (keys[0], keys[1]) if side == "pre" else (keys[-2], keys[-1])
    chord = (b.value - a.value) / (b.frame - a.frame) if behaviour == "gradient" else 0.0
    end = a if side == "pre" else b
    span = max(abs(k.value) for k in keys) or 1.0
    level = max(span, abs(c0), abs(c1 * end.frame))
    if not (_slopes_agree(c1, chord, a, b, span) and _close(c0 + c1 * end.frame, end.value, level)):
        what = (
            "line no longer runs through the end keys"
            if behaviour == "gradient"
            else "no longer holds the end key's value"
        )
        messages.append(f"{where}: the {side} Generator's {what}; written as `{behaviour}`")
    return behaviour


@dataclass
class _Component:
    fc: FCurveData
    snapshot: FCurveData | None


def _edited(current: Key, original: Key | None) -> bool:
    return original is None or current != original


def _method_of(key: Key, where: str, messages: list[str]) -> str:
    method = METHOD_OF_IPO.get(key.interpolation)
    if method is None:
        messages.append(
            f"{where}: the key at frame {key.frame:g} has {key.interpolation.title()} interpolation"
            f" ({key.easing.lower().replace('_', '-')}), which Targetware doesn't have: written as `linear`"
        )
        return "linear"
    return method


def insert_key_at(keys: list[Key], frame: float) -> list[Key]:
    """The keys with one more at `frame` (inside their range) that changes nothing Blender shows:
    a Bezier segment split by de Casteljau where X(t) = frame, a step or straight one cut."""
    i = max(p for p, k in enumerate(keys) if k.frame < frame)
    a, b = keys[i], keys[i + 1]
    if a.interpolation == "BEZIER":
        lefts, rights = blender_handles([a, b], ["bezier", "bezier"])
        ra, lb = rights[0], lefts[1]
        p0, p3 = (a.frame, a.value), (b.frame, b.value)
        lo, hi = 0.0, 1.0
        for _ in range(80):  # X(t) is monotonic once Blender's clamp is applied
            t = 0.5 * (lo + hi)
            if subdivide(p0, ra, lb, p3, t)[2][0] < frame:
                lo = t
            else:
                hi = t
        h1, h2, mid, h3, h4 = subdivide(p0, ra, lb, p3, 0.5 * (lo + hi))
        new = [Key(a.frame, a.value, a.interpolation, a.left, h1, a.easing), Key(frame, mid[1], "BEZIER", h2, h3)]
        return [*keys[:i], *new, Key(b.frame, b.value, b.interpolation, h4, b.right, b.easing), *keys[i + 2 :]]
    if a.interpolation == "CONSTANT":
        value = a.value
    else:
        value = a.value + (b.value - a.value) * (frame - a.frame) / (b.frame - a.frame)
    third = (b.frame - a.frame) / 3.0
    key = Key(
        frame,
        value,
        "CONSTANT" if a.interpolation == "CONSTANT" else "LINEAR",
        (frame - third, value),
        (frame + third, value),
    )
    return [*keys[: i + 1], key, *keys[i + 1 :]]


def _resolve_helpers(
    fcurves: list[FCurveData], snapshots: list[FCurveData], helper_frames: list[list[float]], where: str
) -> tuple[list[FCurveData], list[FCurveData]]:
    """Leave out the helper keys of untouched segments; keep the others as points of the curve
    (then every component gets a key at their frames, changing nothing Blender shows). Returns the
    F-curves and the snapshots without helpers."""
    by_index = {s.index: s for s in snapshots}
    result, clean = [], []
    for fc in fcurves:
        snap = by_index.get(fc.index)
        frames = set(helper_frames[fc.index]) if snap is not None and fc.index < len(helper_frames) else set()
        if snap is None or not frames:
            result.append(fc)
            if snap is not None:
                clean.append(snap)
            continue
        real = [k for k in snap.keys if k.frame not in frames]
        keys = list(fc.keys)
        for r in range(len(real) - 1):
            inside = [k for k in snap.keys if real[r].frame < k.frame < real[r + 1].frame]
            if not inside:
                continue
            try:
                start = keys.index(real[r])
            except ValueError:
                continue
            run = keys[start : start + len(inside) + 2]
            if run == [real[r], *inside, real[r + 1]]:
                del keys[start + 1 : start + 1 + len(inside)]
        result.append(FCurveData(fc.index, keys, fc.extrapolation, fc.modifiers, fc.mute))
        clean.append(FCurveData(snap.index, real, snap.extrapolation, snap.modifiers, snap.mute))
    everywhere = sorted({k.frame for fc in result for k in fc.keys})
    for fc in result:
        have = {k.frame for k in fc.keys}
        for frame in everywhere:
            if frame not in have and fc.keys and fc.keys[0].frame < frame < fc.keys[-1].frame:
                fc.keys = insert_key_at(fc.keys, frame)
    return result, clean


def rebuild_curve(
    original: CurveRecord | None,
    fcurves: list[FCurveData],
    snapshots: list[FCurveData] | None,
    fps: float,
    where: str,
    messages: list[str],
    helper_frames: list[list[float]] | None = None,
) -> Json | None:
    """The curve table (as document JSON) the F-curves of one curve stand for; None when they
    are exactly what the import wrote (the document's copy stays). ExportRefused when no curve
    can hold them (components with keys at different frames, no keys, two keys on one frame)."""
    fcurves = sorted(fcurves, key=lambda f: f.index)
    if snapshots is not None and [f.to_json() for f in fcurves] == [
        s.to_json() for s in sorted(snapshots, key=lambda f: f.index)
    ]:
        return None
    if snapshots is not None and helper_frames:
        fcurves, snapshots = _resolve_helpers(fcurves, snapshots, helper_frames, where)
    dim = len(fcurves)
    if any(f.index != d for d, f in enumerate(fcurves)):
        raise ExportRefused(
            f"{where}: components {[f.index for f in fcurves]} are animated; a curve needs 0..{dim - 1}"
        )
    frames = [k.frame for k in fcurves[0].keys]
    if not frames:
        raise ExportRefused(f"{where}: the F-curve has no keys")
    for f in fcurves[1:]:
        if [k.frame for k in f.keys] != frames:
            raise ExportRefused(
                f"{where}: component {f.index} has keys at other frames than component 0; one curve can't hold them"
            )
    if len(set(frames)) != len(frames):
        raise ExportRefused(f"{where}: two keys sit on the same frame; a curve's inputs must increase")
    for f in fcurves:
        if f.mute:
            messages.append(f"{where}[{f.index}]: the F-curve is muted; written as if it were not")
    comps = [_Component(f, None) for f in fcurves]
    if snapshots is not None:
        by_index = {s.index: s for s in snapshots}
        for c in comps:
            c.snapshot = by_index.get(c.fc.index)
    n = len(frames)
    # the original key (index) at each frame, where a snapshot key sat on that exact frame
    origin: list[int | None] = [None] * n
    if original is not None and comps[0].snapshot is not None:
        at = {k.frame: j for j, k in enumerate(comps[0].snapshot.keys)}
        origin = [at.get(frame) for frame in frames]

    def snapshot_key(c: _Component, i: int) -> Key | None:
        j = origin[i]
        return None if j is None or c.snapshot is None else c.snapshot.keys[j]

    untouched = [[not _edited(c.fc.keys[i], snapshot_key(c, i)) for i in range(n)] for c in comps]
    xs: list[float] = []
    for i, frame in enumerate(frames):
        j = origin[i]
        known = original is not None and original.input is not None and j is not None
        xs.append(original.input[j] if known else shortest(seconds(frame, fps), frame, fps))  # type: ignore[index,union-attr]
    methods = []
    orig_methods = list(original.point_interpolation) if original is not None else []
    for i in range(n):
        j = origin[i]
        if j is not None and all(untouched[d][i] for d in range(dim)):
            methods.append(orig_methods[j])
            continue
        found = [_method_of(c.fc.keys[i], f"{where}[{c.fc.index}]", messages) for c in comps]
        if len(set(found)) > 1:
            messages.append(
                f"{where}: the components' keys at frame {frames[i]:g} differ in interpolation; "
                "component 0's is written"
            )
        methods.append(found[0])
    outputs: list[list[float]] = []
    orig_rows = original.outputs if original is not None else []
    for i in range(n):
        row = []
        for d, c in enumerate(comps):
            # the original number wherever Blender still holds it (its handles may have changed)
            was, j = snapshot_key(c, i), origin[i]
            if was is not None and j is not None and was.value == c.fc.keys[i].value:
                row.append(orig_rows[j][d])
            else:
                row.append(shortest(c.fc.keys[i].value))
        outputs.append(row)
    tangents = _rebuild_tangents(original, comps, origin, untouched, methods, fps)
    pre, post = _rebuild_behaviours(comps, where, messages)
    untouched_setup = all(
        c.snapshot is not None
        and c.fc.extrapolation == c.snapshot.extrapolation
        and [m.to_json() for m in c.fc.modifiers] == [m.to_json() for m in c.snapshot.modifiers]
        for c in comps
    )
    if original is not None and untouched_setup:
        # loops and extrapolation as imported: a behaviour Blender can't tell from the original's,
        # for these points, stays as written
        pre = original.pre if _same_effect(original.pre, pre, n, outputs[:2]) else pre
        post = original.post if _same_effect(original.post, post, n, outputs[-2:]) else post
        # a flat end imported as Blender's constant extrapolation (the same curve), no longer flat
        # after an edit: Blender holds it constant now, and the file says so; tell the user
        for end, before, now in (("pre", original.pre, pre), ("post", original.post, post)):
            if now != before:
                messages.append(
                    f"{where}: the {end} behaviour `{before}` is written `{now}`, as Blender extrapolates the edited keys"
                )
    scalar = original.is_scalar if original is not None and original.dimension == dim else dim == 1
    return _curve_json(original, xs, outputs, scalar, methods, tangents, pre, post)


def blender_handles(keys: list[Key], methods: list[str]) -> tuple[list[tuple[float, float]], list[tuple[float, float]]]:
    """The handles (left, right per key) as Blender evaluates its Bezier segments: a handle reaching
    beyond the segment's width is scaled back along itself (BKE_fcurve_correct_bezpart). Written so,
    the curve evaluates as Blender shows it and needs no correction of its own."""
    left = [k.left for k in keys]
    right = [k.right for k in keys]
    for i in range(len(keys) - 1):
        if methods[i] != "bezier":
            continue
        a, b = keys[i], keys[i + 1]
        width = b.frame - a.frame
        out_dx, out_dy = a.frame - right[i][0], a.value - right[i][1]
        in_dx, in_dy = b.frame - left[i + 1][0], b.value - left[i + 1][1]
        if abs(out_dx) > width:
            fac = width / abs(out_dx)
            right[i] = (a.frame - fac * out_dx, a.value - fac * out_dy)
        if abs(in_dx) > width:
            fac = width / abs(in_dx)
            left[i + 1] = (b.frame - fac * in_dx, b.value - fac * in_dy)
    return left, right


def _rebuild_tangents(
    original: CurveRecord | None,
    comps: list[_Component],
    origin: list[int | None],
    untouched: list[list[bool]],
    methods: list[str],
    fps: float,
) -> tuple[list[list[Any]], list[list[Any]]] | None:
    """(in rows, out rows), or None when the curve keeps having none."""
    n = len(origin)
    given: tuple[list[Any], list[Any]] | None = None
    if original is not None and original.in_tangent is not None and original.out_tangent is not None:
        given = (original.in_tangent, original.out_tangent)
    if given is None and "bezier" not in methods[:-1]:
        return None
    shown = [blender_handles(c.fc.keys, methods) for c in comps]
    tin, tout = [], []
    for i in range(n):
        in_row: list[Any] = []
        out_row: list[Any] = []
        for d in range(len(comps)):
            j = origin[i]
            for side, rows in (("in", in_row), ("out", out_row)):
                neighbour = i - 1 if side == "in" else i + 1
                used = 0 <= neighbour < n and methods[min(i, neighbour)] == "bezier"
                # a handle keeps its original numbers when its key is untouched and so is the
                # segment it shapes (the same two keys, both untouched): Blender shows the
                # corrected handle, which evaluates as the original does
                keep = given is not None and j is not None and untouched[d][i]
                if keep and used:
                    k = origin[neighbour]
                    keep = k is not None and j is not None and untouched[d][neighbour] and k == j + (neighbour - i)
                if keep and given is not None and j is not None:
                    source = given[0] if side == "in" else given[1]
                    rows += source[j][2 * d : 2 * d + 2]
                else:
                    hx, hy = shown[d][0][i] if side == "in" else shown[d][1][i]
                    rows += [shortest(seconds(hx, fps), hx, fps), shortest(hy)]
        tin.append(in_row)
        tout.append(out_row)
    return tin, tout


def _same_effect(written: str, shown: str, n: int, end_rows: list[list[Any]]) -> bool:
    """Whether two behaviours give the same curve: any two for a single point; `gradient` and
    `constant` where the end points have the same outputs."""
    if written == shown or n == 1:
        return True
    flat = len(end_rows) == 2 and all(float(a) == float(b) for a, b in zip(end_rows[0], end_rows[1], strict=True))
    return {written, shown} == {"gradient", "constant"} and flat


def _rebuild_behaviours(comps: list[_Component], where: str, messages: list[str]) -> tuple[str, str]:
    """The behaviours Blender shows (the import's set-up reads back as the original ones)."""
    found = [read_behaviours(c.fc, f"{where}[{c.fc.index}]", messages) for c in comps]
    chosen = []
    for k, side in enumerate(("pre", "post")):
        shown = {f[k] for f in found}
        if shown == {"gradient", "constant"} and all(
            f[k] == "gradient" or _flat_end(c.fc.keys, side) for f, c in zip(found, comps, strict=True)
        ):
            shown = {"gradient"}  # a flat end is both: the components agree on `gradient`
        if len(shown) > 1:
            messages.append(
                f"{where}: the components have different extrapolations or loops; component 0's are written"
            )
        chosen.append(found[0][k] if len(shown) > 1 else shown.pop())
    return chosen[0], chosen[1]


def _flat_end(keys: list[Key], side: str) -> bool:
    if len(keys) < 2:
        return True
    a, b = (keys[0], keys[1]) if side == "pre" else (keys[-2], keys[-1])
    return a.value == b.value


def _curve_json(
    original: CurveRecord | None,
    xs: list[Any],
    outputs: list[list[Any]],
    scalar: bool,
    methods: list[str],
    tangents: tuple[list[list[Any]], list[list[Any]]] | None,
    pre: str,
    post: str,
) -> Json:
    """The curve's document JSON: the original table with the curve keys that changed replaced
    (other keys, key spellings, and unchanged values as they were)."""
    old: Json = {}
    if original is not None:
        value = to_json_value(original.table)
        old = value if isinstance(value, dict) else {}
    new = dict(old)
    new["input"] = list(xs)
    new["output"] = [row[0] for row in outputs] if scalar else [list(row) for row in outputs]
    if tangents is not None:
        new["in_tangent"], new["out_tangent"] = tangents
    old_methods = list(original.point_interpolation) if original is not None else None
    if methods != old_methods:
        new["interpolation"] = methods[0] if len(set(methods)) == 1 else methods
    for side, behaviour in (("pre", pre), ("post", post)):
        key = (getattr(original, f"{side}_key", None) if original is not None else None) or CANONICAL_BEHAVIOUR_KEYS[
            side
        ]
        was = getattr(original, side) if original is not None else "constant"
        if behaviour != was or (original is None and behaviour != "constant"):
            new[key] = behaviour
    return new


# ---- the export: the document with the F-curves' curves in it ---------------------------------


@dataclass
class ExportResult:
    text: str
    document: Table
    #: messages for the info area: what had no Targetware form, how it was written
    messages: list[str]
    edited: list[str]


def _json_get(container: Any, key: int | str) -> Any:
    if isinstance(container, list):
        return container[key - 1] if type(key) is int and 1 <= key <= len(container) else None
    if isinstance(container, dict):
        return container.get(encode_key(key))
    return None


def _json_set(document: Any, keys: tuple[int | str, ...], value: Any) -> Any:
    """The document JSON with `value` at `keys` (the curve's place exists: it was read there)."""
    if not keys:
        return value
    parent = document
    for key in keys[:-1]:
        parent = _json_get(parent, key)
    last = keys[-1]
    if isinstance(parent, list) and type(last) is int:
        parent[last - 1] = value
    else:
        parent[encode_key(last)] = value
    return document


def export_document(state: Json, fcurves: dict[str, list[FCurveData]], foreign: list[str]) -> ExportResult:
    """The document of an imported object, with its F-curves (by property name) written back.

    `foreign`: the data paths of the object's other F-curves (named in the messages, not exported).
    ExportRefused when a curve's F-curves can't be a curve, or the result isn't a valid document."""
    fps = float(state["fps"])
    document_json = copy.deepcopy(state["document"])
    stored = from_json_value(document_json)
    originals = {path: read_curve(table, path) for path, table in find_curve_tables(stored)}
    messages = [f"F-curve {path} animates nothing this file holds: not exported" for path in foreign]
    edited: list[str] = []
    edited_paths: list[str] = []
    for entry in state["curves"]:
        path, name = entry["path"], entry["property"]
        shown = path or WHOLE_FILE_CURVE
        current = fcurves.get(name)
        if not current:
            messages.append(f"curve `{shown}` has no F-curves any more: written as imported")
            continue
        snapshots = [FCurveData.from_json(s) for s in entry.get("snapshot", [])] or None
        original = originals.get(path)
        if len(current) != entry["dimension"]:
            raise ExportRefused(f"curve `{shown}` has {entry['dimension']} component(s) but {len(current)} F-curve(s)")
        value = rebuild_curve(original, current, snapshots, fps, f"`{shown}`", messages, entry.get("helpers"))
        if value is None:
            continue
        checked = read_curve(from_json_value(value), path)
        if not checked.usable:
            raise ExportRefused(f"curve `{shown}`: " + "; ".join(d.message for d in checked.errors))
        document_json = _json_set(document_json, parse_path(path), value)
        edited.append(shown)
        edited_paths.append(path)
    document = from_json_value(document_json)
    # the file's line ending and BOM as imported (a state from before they were kept: LF, none)
    newline = state.get("newline", "\n")
    newline = newline if newline in ("\n", "\r\n", "\r") else "\n"  # the state is the user's to edit
    text = write_table(document, newline=newline, bom=state.get("bom") is True)
    try:  # the rewrite gate: only the edited curves change, and the text holds exactly that
        verify(stored, document, "data", allowed=at_paths(*(parse_path(e) for e in edited_paths)))
        verify(document, text.removeprefix("\ufeff"), "data")
    except RewriteRefused as refused:
        raise ExportRefused(f"not exported: {refused}") from None
    return ExportResult(text, document, messages, edited)


def parse_state(text: str) -> Json:
    """The state property of an imported object, checked (docs/blender.md, "A damaged state"):
    ValueError, saying what is wrong, when it isn't one or is damaged (edited by hand, by a
    script, cut short), so that the export refuses with a message in Blender's info area
    instead of failing somewhere inside (RecursionError, KeyError, ZeroDivisionError...)."""
    if not isinstance(text, str):
        raise ValueError(f"the state is a {type(text).__name__}, not the text targetcurves stored")
    try:
        state = json.loads(text)
    except RecursionError:
        raise ValueError("the state is damaged: nested deeper than it can be read") from None
    except json.JSONDecodeError as error:
        raise ValueError(f"the state is damaged: not JSON ({error.msg} at character {error.pos})") from None
    if not isinstance(state, dict) or state.get("version") != STATE_VERSION:
        raise ValueError("not a targetcurves state (or one of another version)")
    problem = _state_problem(state)
    if problem is not None:
        raise ValueError(f"the state is damaged: {problem}; import the file again")
    return state


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _state_problem(state: Json) -> str | None:
    """What in a state is not as the import wrote it, in words, or None."""
    if not _number(state.get("fps")) or state["fps"] <= 0:
        return "`fps` is not a positive number"
    for key in ("source", "path"):
        if key in state and not isinstance(state[key], str):
            return f"`{key}` is not a file name"
    if not isinstance(state.get("document"), (dict, list)):
        return "`document` is not a JSON object or array"
    if _too_deep(state["document"]):
        return f"`document` nests deeper than {MAX_DEPTH} levels"
    try:
        curve_paths = {path for path, _ in find_curve_tables(from_json_value(state["document"]))}
    except ValueError as error:
        return f"`document` is not a document ({error})"
    curves = state.get("curves")
    if not isinstance(curves, list):
        return "`curves` is not a list"
    for number, entry in enumerate(curves):
        where = f"`curves[{number}]`"
        if not isinstance(entry, dict) or not isinstance(entry.get("path"), str):
            return f"{where} has no curve path"
        if entry["path"] not in curve_paths:
            return f"{where} names `{entry['path']}`, which is no curve of the stored document"
        if not isinstance(entry.get("property"), str) or not entry["property"]:
            return f"{where} has no property name"
        dimension = entry.get("dimension")
        if type(dimension) is not int or not 1 <= dimension <= 64:
            return f"{where}: `dimension` is not a whole number from 1 to 64"
        snapshots = entry.get("snapshot", [])
        if not isinstance(snapshots, list) or any(_fcurve_problem(s) for s in snapshots):
            found = next((_fcurve_problem(s) for s in snapshots), None) if isinstance(snapshots, list) else None
            return f"{where}: `snapshot` {found or 'is not a list'}"
        helpers = entry.get("helpers", [])
        if not isinstance(helpers, list) or not all(
            isinstance(frames, list) and all(_number(f) for f in frames) for frames in helpers
        ):
            return f"{where}: `helpers` is not a list of lists of frames"
    if "newline" in state and not isinstance(state["newline"], str):
        return "`newline` is not a line ending"
    return None


def _fcurve_problem(item: Any) -> str | None:
    """What in one stored F-curve is not as the import wrote it, or None."""
    if not isinstance(item, dict):
        return "holds something that is not an F-curve"
    if type(item.get("index")) is not int or item["index"] < 0:
        return "has an F-curve without its index"
    keys = item.get("keys")
    if not isinstance(keys, list):
        return "has an F-curve without its keys"
    for key in keys:
        if not (isinstance(key, list) and len(key) == 8 and all(_number(key[i]) for i in (0, 1, 3, 4, 5, 6))):
            return "has a key that is not [frame, value, interpolation, 4 handle numbers, easing]"
        if not isinstance(key[2], str) or not isinstance(key[7], str):
            return "has a key whose interpolation or easing is not a name"
    if not isinstance(item.get("extrapolation"), str) or not isinstance(item.get("mute"), bool):
        return "has an F-curve without its extrapolation or mute"
    modifiers = item.get("modifiers")
    if not isinstance(modifiers, list) or not all(
        isinstance(m, dict) and isinstance(m.get("type"), str) for m in modifiers
    ):
        return "has a modifier without its type"
    for modifier in modifiers:
        for name, value in modifier.items():
            plain = isinstance(value, (str, bool)) or _number(value)
            if not plain and not (isinstance(value, list) and all(_number(v) for v in value)):
                return f"has a {modifier['type']} modifier whose `{name}` is not a setting"
        if any(field not in modifier for field in MODIFIER_FIELDS.get(modifier["type"], ())):
            return f"has a {modifier['type']} modifier without its settings"
    return None


def _too_deep(value: Any) -> bool:
    """Does a JSON value nest deeper than the format's tables may (text.lexer.MAX_DEPTH)?
    Without recursion, so any depth is safe to ask about."""
    stack: list[tuple[Any, int]] = [(value, 1)]
    while stack:
        item, depth = stack.pop()
        if depth > MAX_DEPTH:
            return True
        children = item.values() if isinstance(item, dict) else item if isinstance(item, list) else ()
        stack.extend((child, depth + 1) for child in children if isinstance(child, (dict, list)))
    return False
