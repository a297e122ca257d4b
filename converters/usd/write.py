"""Writing a layer: one prim per table that holds curves, a spline or samples per curve
component, the stage's metadata and the document JSON (docs/usd.md).
"""

from __future__ import annotations

import fnmatch
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from targetcurves.converter import ConversionError, Options
from targetcurves.core.diagnostics import Diagnostic
from targetcurves.core.gcpause import gc_paused
from targetcurves.curves.reader import CurveRecord
from targetcurves.data.model import Table

from ..curvedata import (
    CANONICAL_KEYS,
    curve_records,
    keys_of,
)
from .layout import DICT_KEY, FORMAT_VERSION, NAMESPACE, VARIANT_SET, KnotRow
from .messages import USD_PATTERN_UNUSED, USD_TOO_MANY_SAMPLES, USD_UNREPRESENTABLE
from .names import SiblingNames, component_names, element_names, identifier, name_parts
from .options import DEFAULT_FPS, MAX_RATE, MAX_SAMPLES, animation_mode, frame_rate
from .spline import SplineMaker, extrapolations, knot_rows, points_of
from .timecodes import time_code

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


def _is_untimed(path: str, patterns: list[str]) -> bool:
    return any(fnmatch.fnmatchcase(path, pattern) for pattern in patterns)


def build_layer(table: Table, options: Options, extension: str) -> Any:
    """An anonymous Sdf layer with the curves of `table` (and the document, unless told not)."""
    # many small objects, no cycles: the collector's passes over a large document's tables
    # would cost more than the authoring
    with gc_paused():
        return _build_layer(table, options, extension)


def _place(records: list[CurveRecord], table: Table, patterns: list[str]) -> list[_Placed]:
    names = SiblingNames()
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
    mode = animation_mode(options)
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
    patterns = list(options.get("untimed") or [])
    placed = _place(records, table, patterns)
    for pattern in patterns:
        if not any(_is_untimed(record.path, [pattern]) for record in records):
            options.report(
                Diagnostic(
                    USD_PATTERN_UNUSED,
                    f"--untimed {pattern!r} matches no curve of this file (a typo?); every curve is converted as timed",
                    severity="warning",
                    path=options.source_name,
                )
            )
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
            xs = points_of(place.record)[0]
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
    make_spline = SplineMaker()
    attribute_spec, double, varying = Sdf.AttributeSpec, Sdf.ValueTypeNames.Double, Sdf.VariabilityVarying
    for place in placed:
        record, info = place.record, dict(place.info)
        prim = prim_spec(place.prim_parts)
        problems: list[str] = []
        for d, name in enumerate(_attribute_names(place)):
            attribute = attribute_spec(prim, name, double, varying, True)
            rows, ends = knot_rows(record, d, fps, problems), extrapolations(record, d, fps)
            beyond = beyond_floats(rows, ends, fps)
            if beyond is not None:
                where = f" (component {d + 1})" if len(_attribute_names(place)) > 1 else ""
                raise ConversionError(
                    [
                        Diagnostic(
                            USD_UNREPRESENTABLE,
                            f"curve `{record.path}`{where}: {beyond} beyond the largest float: USD cannot hold it "
                            "(the curve itself is fine: scale it down, or choose another --fps)",
                            record.table.span,
                            severity="error",
                            path=options.source_name,
                        )
                    ]
                )
            attribute.SetSpline(make_spline(rows, *ends))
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


def beyond_floats(rows: list[KnotRow], ends: tuple[tuple[str, float], tuple[str, float]], fps: float) -> str | None:
    """What of a component's spline overflows in USD's units (time codes at `fps`, tangent
    widths in them, slopes per time code), in words; None when all are numbers. Ts refuses a
    knot or tangent that is not finite (docs/usd.md#messages)."""
    for i, (time, _value, _method, pre_w, pre_s, post_w, post_s) in enumerate(rows, 1):
        if not math.isfinite(time):
            return f"point {i}'s input at {fps:g} fps is a time code"
        for side, width, slope in (("in", pre_w, pre_s), ("out", post_w, post_s)):
            if not math.isfinite(width):
                return f"the {side} handle of point {i} at {fps:g} fps is a tangent width"
            if not math.isfinite(slope):
                return f"the {side} handle of point {i} has a tangent slope (output per time code)"
    for side, (_mode, slope) in zip(("pre", "post"), ends, strict=True):
        if not math.isfinite(slope):
            return f"the {side} behaviour `gradient` has a slope per time code"
    return None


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
            samples = sample_times(list(points_of(record)[0]), fps, rate, window)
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
