"""OpenUSD (`.usda`, `.usdc`): curves as Ts spline attributes or time samples, both ways
(docs/usd.md).

Writing: stage metadata (timeCodesPerSecond = framesPerSecond = --fps, metersPerUnit, upAxis,
defaultPrim, doc), one `Scope` prim per table that holds curves, and per curve component a
`double` attribute in the `targetcurves:` namespace (`targetcurves:position:x`, ...) holding a
Ts spline (`--animation splines`, knots authored with anti-regression off), time samples at
every frame and knot (`samples`, plus the vector attribute), or both (a variant set
`animation`). Every attribute carries `customData.targetcurves` (path, component, ...); the root
prim's keeps the whole document as document JSON, so that file -> USD -> file loses nothing;
an edited spline or sample wins over the stored copy of its curve.

Reading: every animated attribute of the composed stage, time codes divided by its
timeCodesPerSecond. Ours become their curves again; splines and time samples of other tools
(xformOps included) become curves named by their prim path and attribute name. Whatever USD
can express and Targetware cannot is reported by name (TC802), never dropped; every value of
our customData is checked (TC805) before use, and USD's own messages are caught and escaped.

usd-core is imported only when a USD file is read or written.
"""

from __future__ import annotations

import fnmatch
import functools
import io
import json
import math
import os
import re
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from decimal import Decimal, InvalidOperation
from pathlib import Path
from typing import Any

from targetcurves.converter import ConversionError, Converter, Option, Options
from targetcurves.core.diagnostics import Diagnostic
from targetcurves.core.fileio import write_atomic
from targetcurves.core.gcpause import gc_paused
from targetcurves.core.reading import check_file, io_error, read_bytes, read_head
from targetcurves.curves.reader import CurveRecord, read_curve
from targetcurves.data.model import Table
from targetcurves.facts.constants import BEHAVIOURS, KNOWN_KEYS
from targetcurves.facts.paths import find_curve_tables, parse_path

from .curvedata import (
    CANONICAL_KEYS,
    curve_records,
    curve_table,
    get_path,
    keys_of,
    make_record,
    point_methods,
    set_path,
)

#: a spline (or stage) feature with no Targetware equivalent, converted as told in the message
USD_UNSUPPORTED = "TC802"
#: a curve feature a Ts spline can't hold (a vertical handle), written as told in the message
USD_UNREPRESENTABLE = "TC803"
#: samples mode would write more samples than MAX_SAMPLES for one curve
USD_TOO_MANY_SAMPLES = "TC804"
#: customData of ours that is out of range or of the wrong type (a hostile or damaged layer)
USD_BAD_METADATA = "TC805"
#: a layer with animation that gives no curve at all
USD_NO_CURVES = "TC806"

#: 2: times in seconds (timeCodesPerSecond), attributes in the `targetcurves:` namespace
FORMAT_VERSION = 2
DICT_KEY = "targetcurves"
#: component attribute suffixes for D <= 4 (beyond: c0, c1, ...)
XYZW = "xyzw"
_METHOD_OF_INTERP = {"Held": "step", "Linear": "linear", "Curve": "bezier"}
_LOOPS = {"cycle": "LoopReset", "cycle_relative": "LoopRepeat", "oscillate": "LoopOscillate"}
_BEHAVIOUR_OF_LOOP = {mode: behaviour for behaviour, mode in _LOOPS.items()}
# Ts diagnostics that say nothing to our users (we author no inner loops; crate upgrades are
# what a spline needs)
_QUIET = ("inner looping is deprecated", "Upgrading crate file")


#: the largest frame rate (and sampling rate) accepted: knot times stay far inside a double's
#: exact range, and --time-scale 1e308 is refused rather than written as infinity
MAX_RATE = 1e6
#: the most time samples one curve may get (samples mode): beyond, a message instead of a file
#: of gigabytes (`--bake 1e9`)
MAX_SAMPLES = 1_000_000
DEFAULT_FPS = 24.0
ANIMATION_MODES = ("splines", "samples", "both")
#: the namespace of every curve attribute: no curve name can meet a schema's attribute
NAMESPACE = "targetcurves"
#: the variant set of `--animation both`
VARIANT_SET = "animation"


def _rate(text: str) -> float:
    value = float(text)
    if not (math.isfinite(value) and 0 < value <= MAX_RATE):
        raise ValueError(f"expected a number above 0 and at most {MAX_RATE:g}, got {text}")
    return value


def _positive(text: str) -> float:
    value = float(text)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"expected a positive number, got {text}")
    return value


def _finite(unit: str) -> Callable[[str], float]:
    """The parser of an option value: a finite number of `unit` (at most 10¹² in size)."""

    def parse(text: str) -> float:
        value = float(text)
        if not math.isfinite(value) or abs(value) > 1e12:
            raise ValueError(f"expected a finite {unit}, got {text}")
        return value

    return parse


_seconds = _finite("number of seconds")
_frames = _finite("frame number")


def _tolerance(text: str) -> float:
    value = float(text)
    if not (math.isfinite(value) and value >= 0):
        raise ValueError(f"expected a tolerance of 0 or more, got {text}")
    return value


#: Maya-USD's names for the same (`-animationType curves|timesamples`)
_ANIMATION_ALIASES = {"curves": "splines", "timesamples": "samples"}


def _animation(text: str) -> str:
    text = _ANIMATION_ALIASES.get(text, text)
    if text not in ANIMATION_MODES:
        raise ValueError(f"expected one of {', '.join(ANIMATION_MODES)}, got {text!r}")
    return text


def _stride(text: str) -> float:
    value = float(text)
    if not (math.isfinite(value) and 1 / MAX_RATE <= value <= 1e6):
        raise ValueError(f"expected a stride from {1 / MAX_RATE:g} to 1e6 frames, got {text}")
    return value


def _axis(text: str) -> str:
    if text.upper() not in ("Y", "Z"):
        raise ValueError(f"expected Y or Z, got {text!r}")
    return text.upper()


def _kind(text: str) -> str:
    kinds = ("component", "assembly", "group", "subcomponent")
    if text not in kinds:
        raise ValueError(f"expected one of {', '.join(kinds)}, got {text!r}")
    return text


OPTIONS = (
    Option(
        "fps",
        "frames and time codes per second (default 24): writing, a knot at input x seconds is at time code x*FPS and the layer authors timeCodesPerSecond = framesPerSecond = FPS; reading, overrides the layer's timeCodesPerSecond",
        _rate,
        None,
        "both",
        metavar="FPS",
    ),
    Option("time_scale", "the former name of --fps, with the same meaning", _rate, None, "both", metavar="S"),
    Option(
        "animation",
        "splines (Ts splines, default), samples (time samples at every frame: any USD reads them) or both (a variant set `animation`: splines selected, samples beside)",
        _animation,
        None,
        metavar="MODE",
    ),
    Option(
        "bake",
        "samples per second for samples/both (default: FPS, one per frame); given alone it means --animation both",
        _rate,
        None,
        metavar="RATE",
    ),
    Option(
        "bake_range",
        "the range to sample, in seconds of curve input (default: each curve's own range)",
        _seconds,
        None,
        nargs=2,
        metavar=("A", "B"),
    ),
    Option(
        "frame_stride",
        "as Maya-USD's frameStride: a sample every N frames (0.5: two per frame); instead of --bake",
        _stride,
        None,
        metavar="N",
    ),
    Option(
        "frame_range",
        "as Maya-USD's frameRange: the range to sample in frames (at --fps); instead of --bake-range",
        _frames,
        None,
        nargs=2,
        metavar=("START", "END"),
    ),
    Option(
        "untimed",
        "a curve whose input is not time (glob over curve paths, repeatable): converted alike, but not counted in the stage's start/endTimeCode",
        str,
        None,
        repeat=True,
        metavar="PATTERN",
    ),
    Option("meters_per_unit", "the layer's metersPerUnit (default 1)", _positive, None, metavar="M"),
    Option("up_axis", "the layer's upAxis, Y or Z (default Y)", _axis, None, metavar="AXIS"),
    Option(
        "kind",
        "a model kind for the root prim (default: none, so that the layer can be referenced under any model)",
        _kind,
        None,
        metavar="KIND",
    ),
    Option("root_prim", "name of the root prim (default: the input file's name)", str, None, metavar="NAME"),
    Option(
        "no_document",
        "writing, don't keep the whole document in the root prim's customData; reading, ignore it (the curves from the splines alone)",
        direction="both",
        flag=True,
    ),
    Option(
        "fit_tolerance",
        "reading time samples: fit a sparse curve within E of every sample instead of a knot per sample",
        _tolerance,
        None,
        "read",
        metavar="E",
    ),
)


def frame_rate(options: Options) -> float | None:
    """--fps, or its former name --time-scale; None when neither is given."""
    value = options.get("fps")
    if value is None:
        value = options.get("time_scale")
    return None if value is None else float(value)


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


class _Names:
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


def _points(record: CurveRecord) -> tuple[list[Any], list[Any]]:
    """The inputs and outputs of a usable record (read_curve fills both)."""
    if record.input is None or record.output is None:
        raise ValueError(f"curve `{record.path}` has no points to convert")
    return record.input, record.output


# ---- time ----------------------------------------------------------------------------------


def _shorter(a: float, b: float) -> float:
    return a if len(repr(a)) <= len(repr(b)) else b


def time_code(x: float, fps: float) -> float:
    """The time code of input `x` seconds: x * fps, or, where the product of the numbers as
    written is shorter, that (0.1 s at 24 fps is 2.4, not 2.4000000000000004). Both are within
    an ulp of the true product; the short one keeps loop periods exact in Ts, which fails a
    verification evaluating a loop boundary of an inexact period (Ts 26.11)."""
    product = x * fps
    if len(repr(product)) < 16:
        return product  # already short: nothing shorter is within an ulp
    try:
        decimal = float(Decimal(repr(float(x))) * Decimal(repr(float(fps))))
    except (InvalidOperation, ValueError):
        return product
    return _shorter(product, decimal) if math.isfinite(decimal) else product


def seconds(code: float, fps: float) -> float:
    """The input of a time code, the inverse of time_code: 2.4 at 24 fps is 0.1 again."""
    quotient = code / fps
    if code.is_integer() and fps.is_integer() or len(repr(quotient)) < 16:
        return quotient  # a whole frame: the float quotient is the correctly rounded one
    try:
        decimal = float(Decimal(repr(float(code))) / Decimal(repr(float(fps))))
    except (InvalidOperation, ValueError, ZeroDivisionError):
        return quotient
    return _shorter(quotient, decimal) if math.isfinite(decimal) else quotient


# ---- curves to knots ------------------------------------------------------------------------

#: a curve's keys (targetcurves.curves.reader.parse_path)
Keys = tuple[int | str, ...]
#: report(attribute path, message): a warning naming the attribute
Report = Callable[[str, str], None]
#: (time, value, method, pre width, pre slope, post width, post slope), widths in time codes
KnotRow = tuple[float, float, str, float, float, float, float]


def knot_rows(record: CurveRecord, d: int, scale: float, problems: list[str] | None = None) -> list[KnotRow]:
    """The knots of component d by the mapping of docs/usd.md#the-spline-mapping. Only handles a Bezier segment
    uses are written (USD keeps no others: usda drops them). A handle behind its point
    collapses onto it (as evaluation does); a vertical handle (no width, some height) can't
    be a Ts tangent: it is written flat, and said in `problems`."""
    xs, outputs = _points(record)
    methods = point_methods(record)
    ys = outputs if record.is_scalar else [row[d] for row in outputs]
    tin, tout = record.in_tangent or [], record.out_tangent or []  # a Bezier segment has both
    last = len(xs) - 1
    hx_at, hy_at = 2 * d, 2 * d + 1
    rows: list[KnotRow] = []
    append = rows.append
    before = None  # the previous point's method
    for i, x in enumerate(xs):
        y, method = ys[i], methods[i]
        pre_w = pre_s = post_w = post_s = 0.0
        if method == "bezier" and i < last:
            handle = tout[i]
            hx, hy = handle[hx_at], handle[hy_at]
            width = hx - x
            if width > 0:
                post_w = width * scale
                post_s = (hy - y) / post_w
            elif width == 0 and hy != y and problems is not None:
                problems.append(f"the out handle of point {i + 1} is vertical")
        if before == "bezier":
            handle = tin[i]
            hx, hy = handle[hx_at], handle[hy_at]
            width = x - hx
            if width > 0:
                pre_w = width * scale
                pre_s = (y - hy) / pre_w
            elif width == 0 and hy != y and problems is not None:
                problems.append(f"the in handle of point {i + 1} is vertical")
        append((time_code(x, scale), float(y), method, pre_w, pre_s, post_w, post_s))
        before = method
    return rows


def used_tangents_only(rows: list[KnotRow]) -> list[KnotRow]:
    """Rows with the tangents no Bezier segment uses set to zero (as knot_rows writes them)."""
    out = []
    last = len(rows) - 1
    for i, (time, value, method, pre_w, pre_s, post_w, post_s) in enumerate(rows):
        if not (i > 0 and rows[i - 1][2] == "bezier"):
            pre_w = pre_s = 0.0
        if not (i < last and method == "bezier"):
            post_w = post_s = 0.0
        out.append((time, value, method, pre_w, pre_s, post_w, post_s))
    return out


def extrapolations(record: CurveRecord, d: int, scale: float) -> tuple[tuple[str, float], tuple[str, float]]:
    """(mode, slope) before and after the knots: docs/usd.md#the-spline-mapping."""
    xs, ys = _points(record)
    out = []
    for side, behaviour in (("pre", record.pre), ("post", record.post)):
        if behaviour == "constant":
            out.append(("Held", 0.0))
        elif behaviour == "gradient":
            slope = 0.0
            if len(xs) > 1:
                a, b = (0, 1) if side == "pre" else (-2, -1)
                ya, yb = (ys[a], ys[b]) if record.is_scalar else (ys[a][d], ys[b][d])
                slope = (yb - ya) / ((xs[b] - xs[a]) * scale)
            out.append(("Sloped", slope))
        else:
            out.append((_LOOPS[behaviour], 0.0))
    return out[0], out[1]


class _SplineMaker:
    """Ts splines from knot rows with little Python per knot: one `Ts.Knot` is reused (SetKnot
    copies it) through setters bound once, and the extrapolations without a slope are made once."""

    def __init__(self) -> None:
        from pxr import Ts

        self.Ts = Ts
        self.interp = {"step": Ts.InterpHeld, "linear": Ts.InterpLinear, "bezier": Ts.InterpCurve}
        knot = self.knot = Ts.Knot(typeName="double")
        self.setters = (
            knot.SetTime,
            knot.SetValue,
            knot.SetNextInterpolation,
            knot.SetPreTanWidth,
            knot.SetPreTanSlope,
            knot.SetPostTanWidth,
            knot.SetPostTanSlope,
        )
        self.fixed = {mode: Ts.Extrapolation(getattr(Ts, "Extrap" + mode)) for mode in ("Held", *_LOOPS.values())}

    def __call__(self, rows: list[KnotRow], pre: tuple[str, float], post: tuple[str, float]) -> Any:
        Ts, interp, knot = self.Ts, self.interp, self.knot
        set_time, set_value, set_interp, set_pre_w, set_pre_s, set_post_w, set_post_s = self.setters
        spline = Ts.Spline("double")
        spline.SetCurveType(Ts.CurveTypeBezier)
        set_knot = spline.SetKnot
        for time, value, method, pre_w, pre_s, post_w, post_s in rows:
            set_time(time)
            set_value(value)
            set_interp(interp[method])
            set_pre_w(pre_w)
            set_pre_s(pre_s)
            set_post_w(post_w)
            set_post_s(post_s)
            set_knot(knot)
        for (mode, slope), setter in ((pre, spline.SetPreExtrapolation), (post, spline.SetPostExtrapolation)):
            extrapolation = self.fixed.get(mode)
            if extrapolation is None:
                extrapolation = Ts.Extrapolation(getattr(Ts, "Extrap" + mode))
                if mode == "Sloped":
                    extrapolation.slope = slope
            setter(extrapolation)
        return spline


# ---- writing --------------------------------------------------------------------------------


def _root_name(options: Options) -> str:
    name = options.get("root_prim")
    if name is None:
        source = options.source_name
        stem = Path(source).name.split(".")[0] if source and not source.startswith("<") else ""
        name = stem or "Curves"
    return identifier(name)


@dataclass
class _Placed:
    """One curve's place in the layer: its prim, its attribute name (without the namespace) and
    the customData every one of its attributes carries."""

    record: CurveRecord
    prim_parts: tuple[str, ...]
    name: str
    info: dict[str, Any]
    timed: bool


def _animation_mode(options: Options) -> str:
    mode = options.get("animation")
    if mode is None:
        # a sampling option alone: the splines and samples beside them, as --bake always wrote
        sampling = options.get("bake") or options.get("frame_stride") or options.get("frame_range")
        mode = "both" if sampling else "splines"
    return str(mode)


def _is_untimed(path: str, patterns: list[str]) -> bool:
    return any(fnmatch.fnmatchcase(path, pattern) for pattern in patterns)


def build_layer(table: Table, options: Options, extension: str) -> Any:
    """An anonymous Sdf layer with the curves of `table` (and the document, unless told not)."""
    # many small objects, no cycles: the collector's passes over a large document's tables
    # would cost more than the authoring
    with gc_paused():
        return _build_layer(table, options, extension)


def _place(records: list[CurveRecord], table: Table, patterns: list[str]) -> list[_Placed]:
    names = _Names()
    key_paths = [keys_of(record) for record in records]
    named = element_names(table, key_paths)
    placed = []
    for index, (record, keys) in enumerate(zip(records, key_paths, strict=True)):
        # prim names: unique per parent, decided by the key path (document order)
        parts = name_parts(keys, named) or [("curve", 0)]
        prim_parts: tuple[str, ...] = ()
        for part, length in parts[:-1]:
            prim_parts += (names.name(prim_parts, part, keys[:length]),)
        attribute_name = names.name(("attr", prim_parts), parts[-1][0], keys)
        timed = not _is_untimed(record.path, patterns)
        info: dict[str, Any] = {
            "path": record.path,
            "dimension": record.dimension,
            "scalar": record.is_scalar,
            "index": index,
            "pre": record.pre,
            "post": record.post,
            "tangents": record.in_tangent is not None,
        }
        if not timed:
            info["timed"] = False
        for side in ("pre", "post"):
            spelling = getattr(record, side + "_key")
            if spelling not in (None, CANONICAL_KEYS[side]):
                info[side + "Key"] = spelling
        placed.append(_Placed(record, prim_parts, attribute_name, info, timed))
    return placed


def _build_layer(table: Table, options: Options, extension: str) -> Any:
    from pxr import Sdf, Ts

    fps = frame_rate(options) or DEFAULT_FPS
    mode = _animation_mode(options)
    stride = options.get("frame_stride")
    rate = options.get("bake") or (fps / stride if stride else fps)
    window = options.get("bake_range")
    frames = options.get("frame_range")
    if window is None and frames is not None:
        window = [frames[0] / fps, frames[1] / fps]
    if rate > MAX_RATE:
        raise ConversionError(
            [
                Diagnostic(
                    USD_TOO_MANY_SAMPLES, f"{rate:g} samples per second; at most {MAX_RATE:g}", path=options.source_name
                )
            ]
        )
    source = options.source_name
    records = curve_records(table)
    placed = _place(records, table, list(options.get("untimed") or []))
    layer = Sdf.Layer.CreateAnonymous(extension)
    root_name = _root_name(options)
    root = Sdf.PrimSpec(layer, root_name, Sdf.SpecifierDef, "Scope")
    containers = [(root, mode)]
    if mode == "both":
        # time samples beat a spline on the same attribute: the samples go in a variant of
        # their own, with the same attribute names (a pipeline switches with the selection)
        variant_set = Sdf.VariantSetSpec(root, VARIANT_SET)
        containers = [(Sdf.VariantSpec(variant_set, name).primSpec, name) for name in ("splines", "samples")]
        root.variantSelections[VARIANT_SET] = "splines"
        root.variantSetNameList.Prepend(VARIANT_SET)
    start = end = None
    with Sdf.ChangeBlock(), Ts.AntiRegressionAuthoringSelector(Ts.AntiRegressionNone):
        for container, kind in containers:
            prim_spec = _PrimSpecs(Sdf, container)
            if kind == "splines":
                _write_splines(Sdf, placed, prim_spec, fps, options)
            else:
                _write_samples(Sdf, placed, prim_spec, fps, rate, window, options)
        for place in placed:
            if not place.timed:
                continue  # a stick deflection, not a time: it doesn't stretch the shot
            xs = _points(place.record)[0]
            x0, x1 = time_code(xs[0], fps), time_code(xs[-1], fps)
            if mode != "splines" and window:
                x0, x1 = min(x0, time_code(min(window), fps)), max(x1, time_code(max(window), fps))
            start = x0 if start is None else min(start, x0)
            end = x1 if end is None else max(end, x1)
        layer.defaultPrim = root_name
        layer.timeCodesPerSecond = fps
        layer.framesPerSecond = fps
        layer.pseudoRoot.SetInfo("metersPerUnit", float(options.get("meters_per_unit", 1.0)))
        layer.pseudoRoot.SetInfo("upAxis", str(options.get("up_axis", "Y")))
        layer.documentation = (
            f"Curves converted by targetcurves from {Path(source).name}"
            if source
            else "Curves converted by targetcurves"
        )
        kind_name = options.get("kind")
        if kind_name:
            root.SetInfo("kind", kind_name)
        root_info: dict[str, Any] = {"version": FORMAT_VERSION, "fps": float(fps), "animation": mode}
        if source:
            root_info["source"] = Path(source).name
        if not options.get("no_document"):
            document = _document_json(table, options)
            if document is not None:
                root_info["document"] = document
        root.customData = {DICT_KEY: root_info}
        if start is not None:
            layer.startTimeCode = start
            layer.endTimeCode = end
    return layer


class _PrimSpecs:
    """The Scope prim spec of a tuple of names below `container`, made on first use."""

    def __init__(self, Sdf: Any, container: Any) -> None:
        self.Sdf = Sdf
        self.specs: dict[tuple[str, ...], Any] = {(): container}

    def __call__(self, parts: tuple[str, ...]) -> Any:
        spec = self.specs.get(parts)
        if spec is None:
            Sdf = self.Sdf
            spec = self.specs[parts] = Sdf.PrimSpec(self(parts[:-1]), parts[-1], Sdf.SpecifierDef, "Scope")
        return spec


def _attribute_names(place: _Placed) -> list[str]:
    """The attribute of each component: `targetcurves:size`, `targetcurves:drift:x`, ..."""
    base = f"{NAMESPACE}:{place.name}"
    if place.record.is_scalar:
        return [base]
    return [f"{base}:{suffix}" for suffix in component_names(len(place.record.outputs[0]))]


def _write_splines(Sdf: Any, placed: list[_Placed], prim_spec: _PrimSpecs, fps: float, options: Options) -> None:
    make_spline = _SplineMaker()
    attribute_spec, double, varying = Sdf.AttributeSpec, Sdf.ValueTypeNames.Double, Sdf.VariabilityVarying
    for place in placed:
        record, info = place.record, dict(place.info)
        prim = prim_spec(place.prim_parts)
        problems: list[str] = []
        for d, name in enumerate(_attribute_names(place)):
            attribute = attribute_spec(prim, name, double, varying, True)
            attribute.SetSpline(make_spline(knot_rows(record, d, fps, problems), *extrapolations(record, d, fps)))
            info["component"] = d  # (the dictionary is copied into USD)
            attribute.customData = {DICT_KEY: info}
        for problem in dict.fromkeys(problems):
            options.report(
                Diagnostic(
                    USD_UNREPRESENTABLE,
                    f"curve `{record.path}`: {problem}; a Ts tangent has a width and a slope, so it is written flat (width 0)",
                    record.table.span,
                    severity="warning",
                    path=options.source_name,
                )
            )


def sample_times(
    xs: list[float], fps: float, rate: float, window: tuple[float, float] | None
) -> list[tuple[float, float]]:
    """(time code, seconds) of every sample of a curve with inputs `xs`: one every 1/rate
    seconds over its range (or `window`), and one at every knot inside it, so that the values
    there are exact. ValueError when that would be more than MAX_SAMPLES."""
    lo, hi = (min(window), max(window)) if window else (xs[0], xs[-1])
    first, last = math.ceil(lo * rate - 1e-9), math.floor(hi * rate + 1e-9)
    count = last - first + 1
    if count > MAX_SAMPLES:
        raise ValueError(f"{count} samples ({hi - lo:g} s at {rate:g} per second); at most {MAX_SAMPLES}")
    step = fps / rate
    samples = {round(k * step, 9) if step != 1 else float(k): k / rate for k in range(first, last + 1)}
    for x in (lo, *[x for x in xs if lo <= x <= hi], hi):
        code = time_code(x, fps)
        near = round(code, 9)
        samples.pop(near, None)  # a frame on a knot: the knot's own time wins
        samples[code] = x
    return sorted(samples.items())


def _write_samples(
    Sdf: Any,
    placed: list[_Placed],
    prim_spec: _PrimSpecs,
    fps: float,
    rate: float,
    window: tuple[float, float] | None,
    options: Options,
) -> None:
    import numpy as np
    from pxr import Gf, Vt

    vector_types = {
        2: (Sdf.ValueTypeNames.Double2, Gf.Vec2d),
        3: (Sdf.ValueTypeNames.Double3, Gf.Vec3d),
        4: (Sdf.ValueTypeNames.Double4, Gf.Vec4d),
    }
    attribute_spec, double, varying = Sdf.AttributeSpec, Sdf.ValueTypeNames.Double, Sdf.VariabilityVarying
    for place in placed:
        record, info = place.record, dict(place.info)
        info["samples"] = True
        try:
            samples = sample_times(list(_points(record)[0]), fps, rate, window)
        except ValueError as error:
            raise ConversionError(
                [
                    Diagnostic(
                        USD_TOO_MANY_SAMPLES,
                        f"curve `{record.path}`: {error}; give a lower --bake or a shorter --bake-range",
                        record.table.span,
                        path=options.source_name,
                    )
                ]
            ) from None
        codes = [code for code, _ in samples]
        values = np.asarray(record.to_curve()(np.asarray([x for _, x in samples], dtype=float)), dtype=float).reshape(
            len(samples), -1
        )
        rows = values.tolist()
        prim = prim_spec(place.prim_parts)
        layer = prim.layer
        set_sample = layer.SetTimeSample
        for d, name in enumerate(_attribute_names(place)):
            attribute = attribute_spec(prim, name, double, varying, True)
            info["component"] = d
            attribute.customData = {DICT_KEY: info}
            path = attribute.path
            for code, row in zip(codes, rows, strict=True):
                set_sample(path, code, row[d])
        dim = len(rows[0])
        if not record.is_scalar and dim > 1:
            # the vector as one attribute too, as a DCC wants a position or a colour
            type_name, make = vector_types.get(dim, (Sdf.ValueTypeNames.DoubleArray, None))
            attribute = attribute_spec(prim, f"{NAMESPACE}:{place.name}", type_name, varying, True)
            info["component"] = -1
            attribute.customData = {DICT_KEY: info}
            path = attribute.path
            for code, row in zip(codes, rows, strict=True):
                set_sample(path, code, make(*row) if make is not None else Vt.DoubleArray(row))


def _document_json(table: Table, options: Options) -> str | None:
    from targetcurves.core.diagnostics import ParseError
    from targetcurves.data.jsonform import to_json_value

    try:
        # json.dumps checks every float in C (allow_nan=False): no check of our own first
        return json.dumps(to_json_value(table, finite=True), ensure_ascii=False, separators=(",", ":"), allow_nan=False)
    except ValueError:
        pass
    try:
        # a non-finite number: to_json_value's ParseError says where
        return json.dumps(to_json_value(table), ensure_ascii=False, separators=(",", ":"), allow_nan=False)
    except ParseError as error:
        for diagnostic in error.diagnostics:
            diagnostic.message += "; the document is not kept in the USD file (its curves are)"
            diagnostic.severity = "warning"
            diagnostic.code = USD_UNREPRESENTABLE
            options.report(diagnostic)
        return None


def clean_text(text: str, limit: int = 500) -> str:
    """A message from USD made safe to print: bytes that were not UTF-8 (surrogates) and control
    characters escaped, USD's C++ location prefix dropped, at most `limit` characters."""
    text = _LOCATION.sub("", str(text).strip()).strip("'")
    out = "".join(c if c.isprintable() or c == " " else repr(c)[1:-1] for c in text)
    return out if len(out) <= limit else out[: limit - 3] + "..."


#: "Error in 'pxrInternal_...::UsdStage::Open' at line 1287 in file /opt/USD/...cpp : '...'"
_LOCATION = re.compile(r"^(?:Error|Warning|Status|Coding error|Runtime error) in '[^']*' at line \d+ in file \S+ : ")
NOT_UTF8 = "(a message from USD that is not valid UTF-8)"


def commentary(diagnostic: Any) -> str:
    """The text of a Tf diagnostic or error, whatever bytes USD put in it."""
    try:
        text = diagnostic.commentary if not isinstance(diagnostic, str) else diagnostic
    except UnicodeDecodeError:
        return NOT_UTF8
    except AttributeError:
        return clean_text(str(type(diagnostic).__name__))
    return clean_text(text)


def error_text(error: BaseException) -> str:
    """The first message of a Tf.ErrorException (the cause; the last is "Failed to open layer"),
    safe to print."""
    texts = [commentary(arg) for arg in error.args]
    return texts[0] if texts else "(no reason given)"


class _Quiet:
    """Trap Tf diagnostics: drop the noise, report each warning once (TC802, through `report`),
    turn errors into ConversionError (TC001) naming the file. With `report`, whatever USD
    prints itself on the standard error stream (fd 2: crate and memory-mapping messages that
    bypass Tf) is captured too and reported the same way, escaped: never printed raw."""

    #: the most bytes of USD's own printing kept for the messages
    CAPTURE_LIMIT = 64 * 1024

    def __init__(self, name: str, report: Callable[[Diagnostic], None] | None = None):
        self.name = name
        self.report = report
        self._saved: int | None = None

    def __enter__(self) -> _Quiet:
        from pxr import Tf

        if self.report is not None:
            sys.stderr.flush()
            self._capture = tempfile.TemporaryFile()
            self._saved = os.dup(2)
            os.dup2(self._capture.fileno(), 2)
            # what Python itself prints from inside USD's callbacks goes to sys.stderr
            self._python_stderr, sys.stderr = sys.stderr, io.StringIO()
        self._trap = Tf.DiagnosticTrap()
        self.trap = self._trap.__enter__()
        return self

    def _printed(self) -> list[str]:
        if self._saved is None:
            return []
        captured = sys.stderr
        python_text = captured.getvalue() if isinstance(captured, io.StringIO) else ""
        sys.stderr = self._python_stderr
        os.dup2(self._saved, 2)
        os.close(self._saved)
        self._saved = None
        self._capture.seek(0)
        data = self._capture.read(self.CAPTURE_LIMIT)
        self._capture.close()
        text = data.decode("utf-8", "backslashreplace") + python_text[: self.CAPTURE_LIMIT]
        return [clean_text(line) for line in text.splitlines() if line.strip() and not any(q in line for q in _QUIET)]

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None, traceback: Any) -> None:
        trap = self.trap
        try:
            trap.EraseMatching(lambda d: any(q in commentary(d) for q in _QUIET))
            errors = [commentary(e) for e in trap.GetErrors()]
            warnings = [commentary(w) for w in [*trap.GetWarnings(), *trap.GetStatuses()]]
            trap.Clear()
            self._trap.__exit__(None, None, None)
        finally:
            printed = self._printed()
        if self.report is not None:
            for warning in dict.fromkeys(warnings + printed):
                self.report(Diagnostic(USD_UNSUPPORTED, f"USD: {warning}", severity="warning", path=self.name))
        if errors and kind is None:
            raise ConversionError([Diagnostic("TC001", f"USD: {errors[0]}", path=self.name)])


# ---- reading --------------------------------------------------------------------------------

#: the largest curve dimension read from customData (a layer claiming 10^9 is refused)
MAX_DIMENSION = 1024


@dataclass
class _Component:
    attribute_path: str
    info: dict[str, Any]
    spline: Any = None
    #: (time codes, one row of numbers per time) of a time-sampled attribute
    samples: tuple[list[float], list[list[float]]] | None = None


@dataclass
class _DocumentRoot:
    prim_path: str
    info: dict[str, Any]
    curves: dict[str, dict[int, _Component]] = field(default_factory=dict)


def _open_stage(path: str, name: str, report: Callable[[Diagnostic], None] | None = None) -> Any:
    from pxr import Tf, Usd

    try:  # what every command can read (core/reading.py); usd-core then opens the layer itself
        check_file(path)
    except (OSError, ValueError) as error:
        raise ConversionError([io_error(name, error)]) from None
    try:
        with _Quiet(name, report):
            stage = Usd.Stage.Open(path, Usd.Stage.LoadAll)
    except Tf.ErrorException as error:
        raise ConversionError(
            [Diagnostic("TC001", f"not a USD file USD can open: {error_text(error)}", path=name)]
        ) from None
    if stage is None:
        raise ConversionError([Diagnostic("TC001", "not a USD file USD can open", path=name)])
    return stage


def _is_int(value: Any) -> bool:
    return type(value) is int


_ATTRIBUTE_KEYS: dict[str, tuple[Any, str]] = {
    "path": (lambda v: type(v) is str and 0 < len(v) <= 100_000, "a curve path (a string)"),
    "dimension": (lambda v: _is_int(v) and 1 <= v <= MAX_DIMENSION, f"an integer from 1 to {MAX_DIMENSION}"),
    "component": (lambda v: _is_int(v) and -1 <= v < MAX_DIMENSION, "a component number"),
    "index": (lambda v: _is_int(v) and 0 <= v <= 2**53, "a position (an integer from 0)"),
    "scalar": (lambda v: type(v) is bool, "true or false"),
    "tangents": (lambda v: type(v) is bool, "true or false"),
    "timed": (lambda v: type(v) is bool, "true or false"),
    "samples": (lambda v: type(v) is bool, "true or false"),
    "baked": (lambda v: type(v) is bool, "true or false"),
    "pre": (lambda v: v in BEHAVIOURS, "a behaviour"),
    "post": (lambda v: v in BEHAVIOURS, "a behaviour"),
    "preKey": (lambda v: v in ("pre_behaviour", "pre_behavior"), "a key spelling"),
    "postKey": (lambda v: v in ("post_behaviour", "post_behavior"), "a key spelling"),
}

_ROOT_KEYS: dict[str, tuple[Any, str]] = {
    "version": (lambda v: _is_int(v) and 1 <= v <= FORMAT_VERSION, f"a format version from 1 to {FORMAT_VERSION}"),
    "fps": (
        lambda v: type(v) in (int, float) and math.isfinite(v) and 0 < v <= MAX_RATE,
        f"a rate above 0 and at most {MAX_RATE:g}",
    ),
    "timeScale": (
        lambda v: type(v) in (int, float) and math.isfinite(v) and 0 < v <= MAX_RATE,
        f"a scale above 0 and at most {MAX_RATE:g}",
    ),
    "document": (lambda v: type(v) is str, "a string"),
    "source": (lambda v: type(v) is str, "a string"),
    "animation": (lambda v: v in ANIMATION_MODES, "splines, samples or both"),
}


def checked_info(raw: Any, keys: dict[str, tuple[Any, str]], where: str, report: Report) -> dict[str, Any]:
    """The entries of a customData dictionary of ours that have the type and range they must
    have; each other one is reported (naming the attribute and the key) and left out."""
    if not isinstance(raw, dict):
        report(where, f"customData {DICT_KEY} is not a dictionary ({type(raw).__name__}); ignored")
        return {}
    info = {}
    for key, value in raw.items():
        check = keys.get(key)
        if check is None:
            continue
        valid, expected = check
        if valid(value):
            info[key] = value
        else:
            shown = clean_text(repr(value), 60)
            report(where, f"customData {DICT_KEY}.{key}: expected {expected}, got {shown}; ignored")
    if "component" in info and info.get("component", 0) >= info.get("dimension", 1):
        report(
            where,
            f"customData {DICT_KEY}.component: {info['component']} is not below the dimension {info.get('dimension', 1)}; ignored",
        )
        del info["component"]
    return info


def _stage_rate(stage: Any, roots: dict[str, _DocumentRoot], options: Options, report: Report) -> float:
    """Time codes per second of the stage: --fps if given, else its timeCodesPerSecond, else
    (a file of format 1) the time scale it recorded, else USD's default 24 (said once)."""
    given = frame_rate(options)
    if given:
        return float(given)
    layer = stage.GetRootLayer()
    if layer.HasTimeCodesPerSecond():
        rate = float(stage.GetTimeCodesPerSecond())
        if math.isfinite(rate) and 0 < rate <= MAX_RATE:
            return rate
        report(layer.identifier, f"timeCodesPerSecond {rate!r} is out of range; read at USD's default, 24 per second")
        return DEFAULT_FPS
    scales = {float(root.info["timeScale"]) for root in roots.values() if "timeScale" in root.info}
    if len(scales) == 1:
        return scales.pop()
    report(
        str(stage.GetRootLayer().GetDisplayName()),
        "the layer authors no timeCodesPerSecond; read at USD's default, 24 per second",
    )
    return DEFAULT_FPS


def _sample_rows(attribute: Any, report: Report) -> tuple[list[float], list[list[float]]] | None:
    """The time samples of an attribute as (time codes, rows of numbers); None (reported) for
    values that are not numbers or vectors of numbers of one length, or not finite."""
    where = str(attribute.GetPath())
    codes = [float(t) for t in attribute.GetTimeSamples()]
    get = attribute.Get
    values = [get(code) for code in codes]
    kind = f"time samples of type {attribute.GetTypeName()}"
    if all(type(v) in (float, int, bool) for v in values):
        rows = [[float(v)] for v in values]
    else:
        try:
            rows = [[float(c) for c in v] for v in values]
        except (TypeError, ValueError):
            report(where, f"{kind} are not numbers or vectors of numbers; not converted")
            return None
        width = len(rows[0]) if rows else 0
        if not 0 < width <= MAX_DIMENSION or any(len(row) != width for row in rows):
            report(where, f"{kind} vary in length or are empty or too long; not converted")
            return None
    finite = [all(map(math.isfinite, row)) for row in rows]
    if not all(finite):
        report(where, f"the sample at time {codes[finite.index(False)]!r} is not finite; not converted")
        return None
    return codes, rows


def read_stage(stage: Any, options: Options) -> Table:
    """The document of a stage's animated attributes (see the module docstring)."""
    from pxr import Usd

    name = options.source_name
    roots: dict[str, _DocumentRoot] = {}
    foreign: list[tuple[_DocumentRoot | None, _Component]] = []
    animated = 0

    def report(attribute_path: str, message: str) -> None:
        options.report(Diagnostic(USD_UNSUPPORTED, f"{attribute_path}: {message}", severity="warning", path=name))

    def report_bad(attribute_path: str, message: str) -> None:
        options.report(Diagnostic(USD_BAD_METADATA, f"{attribute_path}: {message}", severity="warning", path=name))

    held = stage.GetInterpolationType() == Usd.InterpolationTypeHeld
    for prim in stage.Traverse(Usd.TraverseInstanceProxies(Usd.PrimAllPrimsPredicate)):
        raw = prim.GetCustomDataByKey(DICT_KEY)
        if isinstance(raw, dict) and "version" in raw:
            prim_info = checked_info(raw, _ROOT_KEYS, str(prim.GetPath()), report_bad)
            if "version" in prim_info:
                roots[str(prim.GetPath())] = _DocumentRoot(str(prim.GetPath()), prim_info)
        for attribute in prim.GetAttributes():
            has_spline = attribute.HasSpline()
            if not has_spline and attribute.GetNumTimeSamples() == 0:
                continue
            animated += 1
            where = str(attribute.GetPath())
            raw = attribute.GetCustomDataByKey(DICT_KEY)
            info = checked_info(raw, _ATTRIBUTE_KEYS, where, report_bad) if raw is not None else None
            if info is not None and (info.get("baked") or info.get("component") == -1):
                continue  # the vector beside a curve's components (or a format-1 bake): not a curve of its own
            if has_spline:
                component = _Component(where, info or {}, spline=attribute.GetSpline())
            else:
                samples = _sample_rows(attribute, report)
                if samples is None:
                    continue
                component = _Component(where, info or {}, samples=samples)
            root = _owning_root(roots, prim.GetPath())
            if not info or "path" not in info or root is None:
                foreign.append((root, component))
                continue
            root.curves.setdefault(info["path"], {})[int(info.get("component", 0))] = component
    rate = _stage_rate(stage, roots, options, report)
    reading = _Reading(rate, "step" if held else "linear", options.get("fit_tolerance"), report)
    documents = {}
    for path, root in roots.items():
        documents[path] = _read_document(root, reading, use_stored=not options.get("no_document"))
    # one converted file: its document; several (referenced into one stage): a table each
    if len(documents) == 1:
        (only,) = documents
        table = documents[only]
    else:
        table = Table()
        for path, document in documents.items():
            table._set(path.rsplit("/", 1)[-1], document)
    for root, component in foreign:
        # an attribute added under a converted file's root goes into that file's document
        keys = _foreign_keys(
            component.attribute_path, root.prim_path if root is not None and len(documents) == 1 else None
        )
        record = reading.record([component], keys, {})
        if record is not None:
            set_path(table, keys, curve_table(record))
    if animated and not find_curve_tables(table):
        message = f"{animated} animated attribute(s) and no curve could be made of any (the warnings say why)"
        raise ConversionError([*options.diagnostics, Diagnostic(USD_NO_CURVES, message, path=name)], exit_status=1)
    return table


@dataclass
class _Reading:
    """How the curves of one stage are read: seconds per time code, the stage's interpolation
    of time samples, the fit tolerance, where to report."""

    rate: float
    interpolation: str
    fit: float | None
    report: Report

    def record(self, components: list[_Component], keys: Keys, info: dict[str, Any]) -> CurveRecord | None:
        if all(c.spline is not None for c in components):
            return _record_from_splines(components, keys, info, self.rate, self.report)
        if all(c.samples is not None for c in components):
            return self.sampled(components, keys, info)
        self.report(components[0].attribute_path, "the components mix splines and time samples; not converted")
        return None

    def sampled(self, components: list[_Component], keys: Keys, info: dict[str, Any]) -> CurveRecord | None:
        """A `step` or `linear` curve through the samples (per the stage's interpolation),
        exactly, in seconds; with a fit tolerance, through as few of them as stay within it."""
        where = components[0].attribute_path
        samples = [c.samples for c in components if c.samples is not None]
        codes = samples[0][0]
        if len(samples) != len(components) or any(s[0] != codes for s in samples):
            self.report(
                where,
                "the components' samples are at different times; one Targetware curve can't hold them; not converted",
            )
            return None
        rows = [[v for s in samples for v in s[1][i]] for i in range(len(codes))]
        xs = [seconds(code, self.rate) for code in codes]
        if len(set(xs)) != len(xs):
            self.report(where, "samples closer than the time resolution; not converted")
            return None
        dim = len(rows[0])
        scalar = bool(info.get("scalar", dim == 1)) and dim == 1
        method, tin, tout = self.interpolation, None, None
        if self.fit is not None and len(xs) > 2:
            if method == "step":
                kept = fit_held(rows, self.fit)
            else:
                fit = fit_bezier(xs, rows, self.fit)
                kept, method = fit.kept, "bezier"
                tin, tout = fit.tangents(xs, rows)
            shape = "held" if method == "step" else "Bezier"
            self.report(
                where, f"fitted within {self.fit:g}: {len(kept)} of {len(xs)} samples kept as knots ({shape} segments)"
            )
            xs, rows = [xs[i] for i in kept], [rows[i] for i in kept]
        return make_record(keys, xs, rows, scalar, [method] * len(xs), tin, tout, "constant", "constant")


def fit_held(rows: list[list[float]], tolerance: float) -> list[int]:
    """The samples to keep so that the held (step) curve through them stays within `tolerance`
    of every sample: each one that moved further than that from the last kept, and the last."""
    kept = [0]
    for i in range(1, len(rows)):
        held = rows[kept[-1]]
        if i == len(rows) - 1 or max(abs(a - b) for a, b in zip(rows[i], held, strict=True)) > tolerance:
            kept.append(i)
    return kept


@dataclass
class BezierFit:
    """A sparse Bezier curve through some of the samples: the kept sample indices and, per
    segment, its two inner control values per component (handles at a third and two thirds of
    the segment's width, so that the segment is a cubic in time, evaluated exactly)."""

    kept: list[int]
    controls: list[tuple[list[float], list[float]]]

    def tangents(self, xs: list[float], rows: list[list[float]]) -> tuple[list[list[float]], list[list[float]]]:
        """in_tangent and out_tangent rows (absolute handles) at the kept samples."""
        knots = [xs[i] for i in self.kept]
        values = [rows[i] for i in self.kept]
        tin = [[c for y in row for c in (x, y)] for x, row in zip(knots, values, strict=True)]
        tout = [list(row) for row in tin]
        for s, (first, second) in enumerate(self.controls):
            x0, x1 = knots[s], knots[s + 1]
            third = (x1 - x0) / 3
            tout[s] = [c for y in first for c in (x0 + third, y)]
            tin[s + 1] = [c for y in second for c in (x1 - third, y)]
        return tin, tout


def _cubic_fit(xs: Any, ys: Any, i: int, j: int) -> tuple[float, list[float], list[float]]:
    """The least-squares cubic Bezier segment from sample i to j (ends on them, handles at the
    thirds): (worst error at the samples, first controls, second controls) per component."""
    import numpy as np

    t = (xs[i : j + 1] - xs[i]) / (xs[j] - xs[i])
    y0, y1 = ys[i], ys[j]
    b0, b1, b2, b3 = (1 - t) ** 3, 3 * (1 - t) ** 2 * t, 3 * (1 - t) * t**2, t**3
    # relative to the straight line (controls at its thirds): a segment with one inner sample
    # bends no more than it must
    line1, line2 = y0 + (y1 - y0) / 3, y0 + 2 * (y1 - y0) / 3
    base = np.outer(b0, y0) + np.outer(b1, line1) + np.outer(b2, line2) + np.outer(b3, y1)
    if j - i > 1:
        design = np.stack([b1[1:-1], b2[1:-1]], axis=1)
        offsets, *_ = np.linalg.lstsq(design, ys[i + 1 : j] - base[1:-1], rcond=None)
    else:
        offsets = np.zeros((2, ys.shape[1]))
    curve = base + np.outer(b1, offsets[0]) + np.outer(b2, offsets[1])
    worst = float(np.max(np.abs(curve - ys[i : j + 1])))
    return worst, (line1 + offsets[0]).tolist(), (line2 + offsets[1]).tolist()


def fit_bezier(xs: list[float], rows: list[list[float]], tolerance: float) -> BezierFit:
    """A sparse Bezier curve within `tolerance` of every sample (the Omniverse "time samples
    to curve" idea): from each kept sample, the longest segment whose least-squares cubic stays
    within the tolerance (found by doubling, then bisection; every segment taken is checked)."""
    import numpy as np

    x, y = np.asarray(xs, dtype=float), np.asarray(rows, dtype=float)
    n = len(xs)
    kept, controls = [0], []
    i = 0
    while i < n - 1:
        good = (i + 1, *_cubic_fit(x, y, i, i + 1)[1:])  # two samples: always exact
        step = 2
        bad = None
        while i + step < n:
            worst, first, second = _cubic_fit(x, y, i, i + step)
            if worst > tolerance:
                bad = i + step
                break
            good = (i + step, first, second)
            step *= 2
        if bad is None and good[0] < n - 1:
            worst, first, second = _cubic_fit(x, y, i, n - 1)
            if worst <= tolerance:
                good = (n - 1, first, second)
            else:
                bad = n - 1
        lo, hi = good[0], bad
        while hi is not None and hi - lo > 1:
            mid = (lo + hi) // 2
            worst, first, second = _cubic_fit(x, y, i, mid)
            if worst <= tolerance:
                good, lo = (mid, first, second), mid
            else:
                hi = mid
        i = good[0]
        kept.append(i)
        controls.append((good[1], good[2]))
    return BezierFit(kept, controls)


def _owning_root(roots: dict[str, _DocumentRoot], prim_path: Any) -> _DocumentRoot | None:
    for path in prim_path.GetPrefixes()[::-1]:
        root = roots.get(str(path))
        if root is not None:
            return root
    return None


def _foreign_keys(attribute_path: str, below: str | None = None) -> Keys:
    """The keys of a spline from another tool: its prim path's names and its attribute name,
    from the root prim `below` on when given."""
    prim_path, _, attribute = attribute_path.rpartition(".")
    if below is not None and prim_path.startswith(below):
        prim_path = prim_path[len(below) :]
    return tuple(part for part in prim_path.split("/") if part) + (attribute,)


def _read_document(root: _DocumentRoot, reading: _Reading, use_stored: bool = True) -> Table:
    """The document of one converted file: the stored document with each curve whose splines
    were edited rebuilt from them (an unedited curve keeps its exact text: integers,
    spellings, extra keys) and each curve whose splines are gone left out."""
    from targetcurves.data.jsonform import from_json_value

    from .jsoninput import parse_json_text

    report, scale = reading.report, reading.rate
    stored = None
    if use_stored and "document" in root.info:
        try:
            stored = from_json_value(parse_json_text(root.info["document"]))
        except ValueError as error:
            report(root.prim_path, f"the stored document can't be read ({error}); only the curves are converted")
    document = stored if stored is not None else Table()
    found: list[tuple[int, CurveRecord | None]] = []
    for path, components in root.curves.items():
        first = components[min(components)]
        try:
            keys = parse_path(str(path))
        except ValueError as error:
            report(first.attribute_path, f"customData targetcurves.path: {error}; read as a curve of its own")
            keys = _foreign_keys(first.attribute_path)
        dim = int(first.info.get("dimension", 1))
        missing = [d for d in range(dim) if d not in components]
        if missing:
            report(
                first.attribute_path, f"curve `{first.info.get('path')}` lacks component(s) {missing}; not converted"
            )
            continue
        record = reading.record([components[d] for d in range(dim)], keys, first.info)
        if record is None:
            continue
        index = first.info.get("index", len(found))
        if stored is not None and _unchanged(stored, keys, record, scale, components):
            found.append((index, None))
            continue
        found.append((index, record))
    if stored is None:
        found.sort(key=lambda item: item[0])
    for _, record in found:
        if record is None:
            continue
        keys = keys_of(record)
        if not keys:
            return curve_table(record)
        old = get_path(stored, keys) if stored is not None else None
        new = curve_table(record)
        if type(old) is Table:
            for key, value in old.items():
                if key not in new and key not in KNOWN_KEYS:
                    new._set(key, value)
        set_path(document, keys, new)
    if stored is not None:
        # a curve whose splines were deleted in USD is deleted from the document too
        for path, _ in find_curve_tables(stored):
            keys = parse_path(path)
            if path not in root.curves and keys:
                get_path(document, keys[:-1])._delete(keys[-1])
                report(root.prim_path, f"curve `{path}` has no spline in the stage; it is left out of the document")
    return document


def _unchanged(stored: Table, keys: Keys, record: CurveRecord, scale: float, components: dict[int, _Component]) -> bool:
    """Whether the splines are exactly what writing the stored curve gives."""
    old = get_path(stored, keys)
    if type(old) is not Table:
        return False
    old_record = read_curve(old, record.path)
    if not old_record.usable or old_record.dimension != record.dimension or old_record.is_scalar != record.is_scalar:
        return False
    if any(c.samples is not None for c in components.values()):
        return _same_samples(old_record, scale, components)
    for d, component in components.items():
        spline = component.spline
        if knot_rows(old_record, d, scale) != used_tangents_only(_spline_rows(spline)):
            return False
        if extrapolations(old_record, d, scale) != (
            _extrapolation(spline.GetPreExtrapolation()),
            _extrapolation(spline.GetPostExtrapolation()),
        ):
            return False
        if (
            component.info.get("pre", old_record.pre) != old_record.pre
            or component.info.get("post", old_record.post) != old_record.post
        ):
            return False
    return True


def _same_samples(record: CurveRecord, scale: float, components: dict[int, _Component]) -> bool:
    """Whether the samples are what sampling the stored curve gives (to rounding: a time code
    divided by the rate is not always the input it came from)."""
    import numpy as np

    for d, component in components.items():
        if component.samples is None:
            return False
        codes, rows = component.samples
        values = np.asarray(record.to_curve()(np.asarray(codes, dtype=float) / scale), dtype=float).reshape(
            len(codes), -1
        )
        if values.shape[1] <= d:
            return False
        got = np.asarray([row[0] for row in rows], dtype=float)
        if not np.allclose(values[:, d], got, rtol=1e-9, atol=1e-12):
            return False
    return True


def _knot_row(knot: Any) -> KnotRow:
    return (
        knot.GetTime(),
        float(knot.GetValue()),
        _METHOD_OF_INTERP.get(knot.GetNextInterpolation().name[6:], "step"),
        knot.GetPreTanWidth(),
        float(knot.GetPreTanSlope()),
        knot.GetPostTanWidth(),
        float(knot.GetPostTanSlope()),
    )


def _spline_rows(spline: Any) -> list[KnotRow]:
    return [_knot_row(knot) for knot in spline.GetKnots().values()]


def _extrapolation(extrapolation: Any) -> tuple[str, float]:
    mode = extrapolation.mode.name[6:]  # ExtrapLoopReset -> LoopReset
    return (mode, float(extrapolation.slope) if mode == "Sloped" else 0.0)


def _end_slope(rows: list[KnotRow], side: str) -> float:
    """The slope Ts's ExtrapLinear continues with: of the end segment, or its tangent if curved."""
    if len(rows) < 2:
        return 0.0
    a, b = (rows[0], rows[1]) if side == "pre" else (rows[-2], rows[-1])
    method = a[2]
    if method == "step":
        return 0.0
    if method == "bezier":
        return a[6] if side == "pre" else b[4]
    return (b[1] - a[1]) / (b[0] - a[0])


def _behaviour(
    side: str, extrapolation: Any, rows: list[KnotRow], stored: str | None, where: str, report: Report
) -> str:
    mode, slope = _extrapolation(extrapolation)
    loop = _BEHAVIOUR_OF_LOOP.get(mode)
    if loop is not None:
        return loop
    if mode == "Held":
        return "constant"
    if mode == "ValueBlock":
        report(where, f"{side} extrapolation is a value block (no value); read as `constant`")
        return "constant"
    if mode == "Linear":
        slope = _end_slope(rows, side)
    chord = 0.0
    if len(rows) > 1:
        a, b = (rows[0], rows[1]) if side == "pre" else (rows[-2], rows[-1])
        chord = (b[1] - a[1]) / (b[0] - a[0])
    if slope == 0.0 and (chord != 0.0 or stored != "gradient"):
        return "constant"  # a flat extrapolation is Held, exactly
    if not math.isclose(slope, chord, rel_tol=1e-9, abs_tol=1e-12):
        report(
            where,
            f"{side} extrapolation continues with slope {slope!r}, Targetware's `gradient` with the "
            f"slope of the {'first' if side == 'pre' else 'last'} two knots ({chord!r}); read as `gradient`",
        )
    return "gradient"


def _record_from_splines(
    components: list[_Component], keys: Keys, info: dict[str, Any], scale: float, report: Report
) -> CurveRecord | None:
    """The curve of one spline per component (knot times must agree)."""
    where = components[0].attribute_path
    per_component = []
    for component in components:
        spline = _knots_of(component, report)
        if spline is None:
            return None
        per_component.append(spline)
    times = [row[0] for row in per_component[0][0]]
    if any([row[0] for row in rows] != times for rows, _, _ in per_component):
        report(
            where, "the components' knots are at different times; one Targetware curve can't hold them; not converted"
        )
        return None
    methods = [row[2] for row in per_component[0][0]]
    if any([row[2] for row in rows] != methods for rows, _, _ in per_component):
        report(where, "the components' knots have different interpolations; the first component's are used")
    rows0, pre0, post0 = per_component[0]
    pre = _behaviour("pre", pre0, rows0, info.get("pre"), where, report)
    post = _behaviour("post", post0, rows0, info.get("post"), where, report)
    xs = [seconds(time, scale) for time in times]
    output, tin, tout = [], [], []
    curved = "bezier" in methods[:-1]
    for i, x in enumerate(xs):
        output.append([rows[i][1] for rows, _, _ in per_component])
        in_row, out_row = [], []
        for rows, _, _ in per_component:
            _, y, _, pre_w, pre_s, post_w, post_s = rows[i]
            in_row += [x - pre_w / scale, y - pre_s * pre_w]
            out_row += [x + post_w / scale, y + post_s * post_w]
        tin.append(in_row)
        tout.append(out_row)
    has_tangents = bool(info.get("tangents", curved)) or curved
    dim = len(components)
    return make_record(
        keys,
        xs,
        output,
        bool(info.get("scalar", dim == 1)) and dim == 1,
        methods,
        tin if has_tangents else None,
        tout if has_tangents else None,
        pre,
        post,
        info.get("preKey"),
        info.get("postKey"),
    )


def _knots_of(component: _Component, report: Report) -> tuple[list[KnotRow], Any, Any] | None:
    """(knot rows, pre extrapolation, post extrapolation) of a spline, with what Targetware
    has no word for reported: inner loops (baked into knots), dual values, value blocks.
    Hermite tangents come with their widths (a third of the segment): Bezier handles, exactly."""
    from pxr import Ts

    spline, where = component.spline, component.attribute_path
    if spline.IsEmpty():
        report(where, "the spline has no knots; not converted")
        return None
    if spline.IsTimeValued():
        report(where, "the spline's values are time codes; read as plain numbers")
    with _Quiet(where):
        inner = spline.HasInnerLoops()
        knots = spline.GetKnotsWithInnerLoopsBaked() if inner else spline.GetKnots()
    if inner:
        report(where, "the spline has an inner loop; Targetware has none, so the loop is baked into knots")
    for knot in knots.values():
        if knot.IsDualValued():
            report(
                where, f"the knot at time {knot.GetTime()!r} is dual-valued (a jump); its value after the jump is used"
            )
        if knot.GetNextInterpolation() == Ts.InterpValueBlock:
            report(where, f"the segment after time {knot.GetTime()!r} is a value block (no value); read as `step`")
    rows = used_tangents_only([_knot_row(knot) for knot in knots.values()])
    return rows, spline.GetPreExtrapolation(), spline.GetPostExtrapolation()


#: seconds a crate file may take to read in the checking process
CRATE_CHECK_SECONDS = 120.0

# The checking server: a Python with pxr imported (and not used, so no worker threads yet) that
# forks a child per crate file; the child reads every value of the layer (crate values unpack
# lazily) and exits, saying nothing; the server answers with the child's wait status.
_CHECK_SERVER = r"""
import json, os, sys
from pxr import Sdf
for line in sys.stdin:
    path = json.loads(line)
    pid = os.fork()
    if pid == 0:
        try:
            quiet = os.open(os.devnull, os.O_WRONLY)
            os.dup2(quiet, 1)
            os.dup2(quiet, 2)
            layer = Sdf.Layer.OpenAsAnonymous(path)
            if layer is not None:
                layer.ExportToString()
        finally:
            os._exit(0)
    _, status = os.waitpid(pid, 0)
    sys.stdout.write(f"{status}\n")
    sys.stdout.flush()
"""


class _CrateChecker:
    """The checking server, started on first use and kept for the run."""

    def __init__(self) -> None:
        self.process: Any = None

    def _start(self) -> Any:
        import subprocess

        if self.process is None or self.process.poll() is not None:
            self.process = subprocess.Popen(
                [sys.executable, "-c", _CHECK_SERVER],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                text=True,
            )
        return self.process

    def status(self, path: str) -> int | None:
        """The wait status of a child that read `path`; None when it took too long."""
        import selectors

        process = self._start()
        process.stdin.write(json.dumps(os.path.abspath(path)) + "\n")
        process.stdin.flush()
        with selectors.DefaultSelector() as selector:
            selector.register(process.stdout, selectors.EVENT_READ)
            if not selector.select(CRATE_CHECK_SECONDS):
                process.kill()  # its child, stuck in the damaged file, goes with it
                process.wait()
                self.process = None
                return None
        answer = process.stdout.readline()
        if not answer:  # the server itself died: start afresh next time, and say so
            self.process = None
            raise OSError("the crate checking process ended unexpectedly")
        return int(answer)


_checker = _CrateChecker()


def crate_crashes(path: str) -> str | None:
    """Why reading the crate file at `path` would crash this process, or None. usd-core's crate
    reader can crash (SIGSEGV) on a damaged file (about 1 in 400 byte-flipped copies of ours),
    which no Python code can catch: so a crate file is first read whole in a forked child of a
    checking server started once per run (a fork per file, not a Python start). Text layers,
    files that are not crates, and systems without fork are not checked."""
    import signal

    try:
        if read_head(path, 8) != b"PXR-USDC":
            return None
    except OSError:
        return None
    if not hasattr(os, "fork"):
        return None
    status = _checker.status(path)
    if status is None:
        return f"usd-core did not finish reading this crate file in {CRATE_CHECK_SECONDS:g} s: it is damaged"
    if os.WIFSIGNALED(status):
        number = os.WTERMSIG(status)
        try:
            reason = signal.Signals(number).name
        except ValueError:
            reason = f"signal {number}"
        return f"usd-core crashes ({reason}) reading this crate file: it is damaged"
    return None


def _rename(diagnostics: list[Diagnostic], path: str, name: str) -> None:
    """Messages name the input as the user gave it, never a temporary copy."""
    if path != name:
        for diagnostic in diagnostics:
            diagnostic.message = diagnostic.message.replace(path, name)


# ---- the converters -------------------------------------------------------------------------


class _UsdConverter(Converter):
    options = OPTIONS
    binary = True

    def read(self, source: Path | bytes, options: Options) -> Table:
        from pxr import Tf, Ts

        name = options.source_name or (str(source) if isinstance(source, Path) else "<input>")

        def report(diagnostic: Diagnostic) -> None:
            if diagnostic.message not in seen:  # USD's own warnings: once each
                seen.add(diagnostic.message)
                options.report(diagnostic)

        seen: set[str] = set()
        with tempfile.TemporaryDirectory(prefix="targetcurves-") as folder:
            path = str(source)
            if isinstance(source, bytes):  # standard input: USD opens files by name
                path = os.path.join(folder, "input" + (".usdc" if source.startswith(b"PXR-USDC") else ".usda"))
                Path(path).write_bytes(source)
            crashed = crate_crashes(path)
            if crashed:
                raise ConversionError([Diagnostic("TC001", f"not a USD file USD can open: {crashed}", path=name)])
            try:
                # reading a crate file authors its splines' knots: keep the handles as they are stored
                with Ts.AntiRegressionAuthoringSelector(Ts.AntiRegressionNone):
                    stage = _open_stage(path, name, report)
                    with _Quiet(name, report):
                        table = read_stage(stage, options)
            except Tf.ErrorException as error:  # a damaged file USD opened but can't read through
                error = ConversionError(
                    [Diagnostic("TC001", f"USD can't read the file: {error_text(error)}", path=name)]
                )
                _rename(error.diagnostics + options.diagnostics, path, name)
                raise error from None
            except ConversionError as error:
                _rename(error.diagnostics + options.diagnostics, path, name)
                raise
            _rename(options.diagnostics, path, name)
            return table

    def write(self, table: Table, target: Path, options: Options) -> None:
        extension = self.default_extension or ".usda"
        with _Quiet(options.source_name or str(target)):
            layer = build_layer(table, options, extension)
            # Sdf writes to a path: export next to nothing, then move the bytes in atomically
            with tempfile.TemporaryDirectory(prefix="targetcurves-") as folder:
                temporary = os.path.join(folder, "out" + extension)
                if not layer.Export(temporary):
                    raise ConversionError([Diagnostic("TC001", f"USD could not write {target}", path=str(target))])
                data = read_bytes(temporary)
        write_atomic(target, data)


class UsdaConverter(_UsdConverter):
    # name, description and suffixes: converters/manifest.json
    default_extension = ".usda"
    binary = False

    def sniff(self, head: bytes) -> bool:
        return head.startswith(b"#usda")

    def dumps(self, table: Table, options: Options) -> str:
        with _Quiet(options.source_name or "<output>"):
            return str(build_layer(table, options, ".usda").ExportToString())


class UsdcConverter(_UsdConverter):
    # name, description and suffixes: converters/manifest.json
    default_extension = ".usdc"

    def sniff(self, head: bytes) -> bool:
        return head.startswith(b"PXR-USDC")
