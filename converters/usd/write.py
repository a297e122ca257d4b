"""Writing a layer: one prim per table that holds curves, a spline or samples per curve
component, the stage's metadata and the document JSON (docs/usd.md).
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from targetcurves.converter import ConversionError, Options
from targetcurves.core.diagnostics import Diagnostic
from targetcurves.core.gcpause import gc_paused
from targetcurves.curves.reader import CurveRecord
from targetcurves.data.model import Table
from targetcurves.facts.timecodes import time_code

from ..curvedata import (
    CANONICAL_KEYS,
    curve_records,
    keys_of,
)
from .layout import DICT_KEY, FORMAT_VERSION, NAMESPACE, VARIANT_SET, KnotRow
from .messages import USD_PATTERN_UNUSED, USD_TOO_MANY_SAMPLES, USD_UNREPRESENTABLE
from .names import SiblingNames, component_names, element_names, identifier, name_parts
from .options import DEFAULT_FPS, MAX_RATE, MAX_SAMPLES, animation_mode, frame_rate
from .spline import SplineMaker, extrapolations, knot_rows, loop_end, points_of, scaled_extrapolations, scaled_rows
from .targets import Target, TargetError, op_rank, target_for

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
    #: what the curve drives, by its declaration (targets.py); None: its own attributes
    target: Target | None = None


def _is_untimed(path: str, patterns: list[str]) -> bool:
    from targetcurves.settings.globs import curve_glob

    return any(curve_glob(pattern).matches(path) for pattern in patterns)


def build_layer(table: Table, options: Options, extension: str) -> Any:
    """An anonymous Sdf layer with the curves of `table` (and the document, unless told not)."""
    # many small objects, no cycles: the collector's passes over a large document's tables
    # would cost more than the authoring
    with gc_paused():
        return _build_layer(table, options, extension)


def _place(records: list[CurveRecord], table: Table, patterns: list[str], options: Options) -> list[_Placed]:
    declarations = options.get("curve_declarations")
    driven: dict[tuple[tuple[str, ...], str], str] = {}  # (prim, attribute) -> the curve driving it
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
        declared = declarations.for_path(record.path) if declarations else None
        # `input = "untimed"` in the declaration, or --untimed (an override: it only adds)
        timed = not _is_untimed(record.path, patterns) and not (declared is not None and declared.untimed)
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
        place = _Placed(record, prim_parts, attribute_name, info, timed)
        if declared is not None and declared.usd is not None:
            place.target = _target(place, declared, options, driven)
            if place.target is not None and place.target.exact and place.target.scale != 1:
                info["scale"] = place.target.scale  # (a vector's samples beside: not read back)
        placed.append(place)
    return placed


def _target(
    place: _Placed, declared: Any, options: Options, driven: dict[tuple[tuple[str, ...], str], str]
) -> Target | None:
    """The target of a declared curve, or None (reported) when it can't drive the attribute:
    the attribute can't hold the curve, or another curve drives it on the same prim."""
    try:
        target = target_for(declared.usd, len(place.record.outputs[0]), _attribute_names(place))
        names = [name for name, _ in target.components if not _is_own(name)] + (
            [target.vector[0]] if target.vector else []
        )
        for name in names:
            other = driven.get((place.prim_parts, name))
            if other is not None:
                raise TargetError(f"curve `{other}` drives it on the same prim")
        for name in names:
            driven[(place.prim_parts, name)] = place.record.path
        return target
    except TargetError as error:
        options.report(
            Diagnostic(
                USD_UNREPRESENTABLE,
                f"curve `{place.record.path}`: the declaration at {declared.where} drives {declared.usd.attribute}: "
                f"{error}; the curve is written as its own attribute",
                place.record.table.span,
                severity="warning",
                path=options.source_name,
            )
        )
        return None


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
    placed = _place(records, table, patterns, options)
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
            prim_spec = _PrimSpecs(Sdf, container, options, root)
            if kind == "splines":
                _write_splines(Sdf, placed, prim_spec, fps, options)
                # a vector a spline can't hold (a colour): its samples beside the exact splines
                vectors = [place for place in placed if place.target is not None and not place.target.exact]
                _write_samples(Sdf, vectors, prim_spec, fps, fps, None, options, vectors_only=True)
            else:
                # only samples: say what they lose (with both, the selected splines keep it)
                _write_samples(Sdf, placed, prim_spec, fps, rate, window, options, warn_lost=mode == "samples")
            prim_spec.finish()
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
    """The prim spec of a tuple of names below `container`, made on first use: a Scope, or the
    type a declared curve on it needs (the first one asked for), with its xformOps."""

    def __init__(self, Sdf: Any, container: Any, options: Options, root: Any) -> None:
        self.Sdf = Sdf
        self.options = options
        #: the root prim (outside the variants of `both`: its own type beats theirs)
        self.root = root
        self.specs: dict[tuple[str, ...], Any] = {(): container}
        self.types: dict[tuple[str, ...], tuple[str, str]] = {}  # parts -> (type, the curve that set it)
        self.ops: dict[tuple[str, ...], list[str]] = {}

    def __call__(self, parts: tuple[str, ...]) -> Any:
        spec = self.specs.get(parts)
        if spec is None:
            Sdf = self.Sdf
            spec = self.specs[parts] = Sdf.PrimSpec(self(parts[:-1]), parts[-1], Sdf.SpecifierDef, "Scope")
        return spec

    def driving(self, place: _Placed, target: Target) -> Any:
        """The prim of a declared curve, of the type its target needs. A type asked for after
        another on the same prim is reported, and the first kept."""
        spec = self(place.prim_parts)
        if target.prim_type is not None:
            given = self.types.get(place.prim_parts)
            if given is None:
                self.types[place.prim_parts] = (target.prim_type, place.record.path)
                (spec if place.prim_parts else self.root).typeName = target.prim_type
            elif given[0] != target.prim_type:
                self.options.report(
                    Diagnostic(
                        USD_UNREPRESENTABLE,
                        f"curve `{place.record.path}` needs a {target.prim_type} prim, and curve `{given[1]}` on the "
                        f"same prim a {given[0]}; the prim is a {given[0]}",
                        place.record.table.span,
                        severity="warning",
                        path=self.options.source_name,
                    )
                )
        ops = self.ops.setdefault(place.prim_parts, [])
        ops.extend(op for op in target.ops if op not in ops)
        return spec

    def finish(self) -> None:
        """xformOpOrder on every prim with xformOps: translations, rotations, scales."""
        Sdf = self.Sdf
        for parts, ops in self.ops.items():
            if ops:
                order = Sdf.AttributeSpec(
                    self(parts), "xformOpOrder", Sdf.ValueTypeNames.TokenArray, Sdf.VariabilityUniform
                )
                order.default = sorted(ops, key=op_rank)


def _attribute_names(place: _Placed) -> list[str]:
    """The attribute of each component: `targetcurves:size`, `targetcurves:drift:x`, ..."""
    base = f"{NAMESPACE}:{place.name}"
    if place.record.is_scalar:
        return [base]
    return [f"{base}:{suffix}" for suffix in component_names(len(place.record.outputs[0]))]


def _components(place: _Placed, prim_spec: _PrimSpecs) -> tuple[Any, list[tuple[str, str]], float]:
    """The prim, (attribute name, value type) of each component, and the scale of a curve."""
    target = place.target
    if target is None:
        return prim_spec(place.prim_parts), [(name, "double") for name in _attribute_names(place)], 1.0
    prim = prim_spec.driving(place, target)
    return prim, list(target.components), target.scale if target.exact else 1.0


def _is_own(name: str) -> bool:
    """Whether an attribute is one of ours (custom), not one a schema defines."""
    return name.startswith(NAMESPACE + ":")


def _write_splines(Sdf: Any, placed: list[_Placed], prim_spec: _PrimSpecs, fps: float, options: Options) -> None:
    makers: dict[str, SplineMaker] = {}
    attribute_spec, varying = Sdf.AttributeSpec, Sdf.VariabilityVarying
    for place in placed:
        record, info = place.record, dict(place.info)
        prim, components, scale = _components(place, prim_spec)
        problems: list[str] = []
        for d, (name, type_name) in enumerate(components):
            make_spline = makers.get(type_name) or makers.setdefault(type_name, SplineMaker(type_name))
            attribute = attribute_spec(prim, name, Sdf.ValueTypeNames.Find(type_name), varying, _is_own(name))
            rows = scaled_rows(knot_rows(record, d, fps, problems), scale)
            ends = scaled_extrapolations(extrapolations(record, d, fps), scale)
            beyond = beyond_floats(rows, ends, fps, type_name)
            if beyond is not None:
                where = f" (component {d + 1})" if len(components) > 1 else ""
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
        loop = loop_end(record, fps)
        why = "; a Ts tangent has a width and a slope, so it is written flat (width 0)"
        for problem in [*(p + why for p in dict.fromkeys(problems)), *([loop] if loop else [])]:
            options.report(
                Diagnostic(
                    USD_UNREPRESENTABLE,
                    f"curve `{record.path}`: {problem}",
                    record.table.span,
                    severity="warning",
                    path=options.source_name,
                )
            )


#: the largest finite value of each value type a spline or sample holds
LARGEST = {"double": sys.float_info.max, "float": 3.4028234663852886e38, "half": 65504.0}


def beyond_floats(
    rows: list[KnotRow], ends: tuple[tuple[str, float], tuple[str, float]], fps: float, value_type: str = "double"
) -> str | None:
    """What of a component's spline overflows in USD's units (time codes at `fps`, tangent
    widths in them, values and slopes per time code in the attribute's type: a declared
    `float` holds less than a double), in words; None when all are numbers. Ts refuses a knot
    or tangent that is not finite (docs/usd.md#messages)."""
    largest = LARGEST.get(value_type, sys.float_info.max)
    for i, (time, value, _method, pre_w, pre_s, post_w, post_s) in enumerate(rows, 1):
        if not math.isfinite(time):
            return f"point {i}'s input at {fps:g} fps is a time code"
        if not abs(value) <= largest:
            return f"point {i}'s output in the attribute's units is a {value_type}"
        for side, width, slope in (("in", pre_w, pre_s), ("out", post_w, post_s)):
            if not math.isfinite(width):
                return f"the {side} handle of point {i} at {fps:g} fps is a tangent width"
            if not abs(slope) <= largest:
                return f"the {side} handle of point {i} has a tangent slope (output per time code)"
    for side, (_mode, slope) in zip(("pre", "post"), ends, strict=True):
        if not abs(slope) <= largest:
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


#: the numbers of a vector value type, by its last letter (`color3f`)
_SCALAR_OF = {"f": "float", "h": "half", "d": "double"}


def _check_fits(record: CurveRecord, name: str, type_name: str, largest: float, options: Options) -> None:
    """ConversionError (TC803) when samples as large as `largest` overflow an attribute of
    `type_name` (a declared `float` holds less than a double)."""
    if not largest <= LARGEST.get(type_name, sys.float_info.max):
        raise ConversionError(
            [
                Diagnostic(
                    USD_UNREPRESENTABLE,
                    f"curve `{record.path}`: its samples in the units of {name} ({largest:g}) are beyond "
                    f"the largest {type_name}: USD cannot hold them (scale the curve or usd.scale down)",
                    record.table.span,
                    severity="error",
                    path=options.source_name,
                )
            ]
        )


def _behaviours_lost(record: CurveRecord, window: tuple[float, float] | None) -> list[str]:
    """What time samples lose of a curve's behaviours: outside the samples USD holds the end
    values, so a behaviour other than `constant` on a side the samples do not reach past the
    knots is gone there (docs/usd.md#samples). One point is constant whatever its behaviours."""
    xs = points_of(record)[0]
    if len(xs) < 2:
        return []
    lo, hi = (min(window), max(window)) if window is not None else (xs[0], xs[-1])
    lost = []
    for side, behaviour, reached in (("pre", record.pre, lo < xs[0]), ("post", record.post, hi > xs[-1])):
        if behaviour != "constant" and not reached:
            edge = "before" if side == "pre" else "after"
            at = lo if side == "pre" else hi
            lost.append(
                f"its {side} behaviour `{behaviour}` is lost {edge} {at:g} s, where the samples end "
                "(USD holds the end value there); give --bake-range covering the shot"
            )
    return lost


def _write_samples(
    Sdf: Any,
    placed: list[_Placed],
    prim_spec: _PrimSpecs,
    fps: float,
    rate: float,
    window: tuple[float, float] | None,
    options: Options,
    vectors_only: bool = False,
    warn_lost: bool = False,
) -> None:
    """Time samples of each curve: of each component, and of the vector (D > 1) as one
    attribute too, as a DCC wants a position or a colour (the declared attribute, where one is).
    `vectors_only`: only the vectors of declared curves (beside their splines)."""
    import numpy as np
    from pxr import Gf, Vt

    vector_types = {
        2: (Sdf.ValueTypeNames.Double2, Gf.Vec2d),
        3: (Sdf.ValueTypeNames.Double3, Gf.Vec3d),
        4: (Sdf.ValueTypeNames.Double4, Gf.Vec4d),
    }
    attribute_spec, varying = Sdf.AttributeSpec, Sdf.VariabilityVarying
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
        if warn_lost:
            for lost in _behaviours_lost(record, window):
                options.report(
                    Diagnostic(
                        USD_UNREPRESENTABLE,
                        f"curve `{record.path}`: {lost}",
                        record.table.span,
                        severity="warning",
                        path=options.source_name,
                    )
                )
        codes = [code for code, _ in samples]
        values = np.asarray(record.to_curve()(np.asarray([x for _, x in samples], dtype=float)), dtype=float).reshape(
            len(samples), -1
        )
        rows = values.tolist()
        prim, components, scale = _components(place, prim_spec)
        layer = prim.layer
        set_sample = layer.SetTimeSample
        peak = max((abs(v) for row in rows for v in row), default=0.0)
        for d, (name, type_name) in enumerate([] if vectors_only else components):
            _check_fits(record, name, type_name, peak * abs(scale), options)
            attribute = attribute_spec(prim, name, Sdf.ValueTypeNames.Find(type_name), varying, _is_own(name))
            info["component"] = d
            attribute.customData = {DICT_KEY: info}
            path = attribute.path
            for code, row in zip(codes, rows, strict=True):
                set_sample(path, code, row[d] * scale)
        dim = len(rows[0])
        target = place.target
        if target is not None and target.vector is not None:
            name, vector_type = target.vector
            # color3f holds floats, double3 doubles, ...
            _check_fits(record, name, _SCALAR_OF.get(vector_type[-1], "double"), peak * abs(target.scale), options)
            attribute = attribute_spec(prim, name, Sdf.ValueTypeNames.Find(vector_type), varying, False)
            info["component"] = -1
            attribute.customData = {DICT_KEY: info}
            path, factor = attribute.path, target.scale
            make = vector_types[dim][1]
            for code, row in zip(codes, rows, strict=True):
                set_sample(path, code, make(*(c * factor for c in row)))
        elif not record.is_scalar and dim > 1 and not target:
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
