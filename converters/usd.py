"""OpenUSD (`.usda`, `.usdc`): curves as Ts spline attributes, both ways (docs/usd.md#the-mapping,
docs/usd.md).

Writing: one `Scope` prim per table that holds curves, one `double` spline attribute per curve
(one per component for a D-dimensional curve: `position:x`, `position:y`, ...), knots authored
with anti-regression off, and in `customData.targetcurves` what the way back needs. The root
prim's `customData.targetcurves.document` keeps the whole document as document JSON, so that
file -> USD -> file loses nothing; an edited spline wins over the stored copy of its curve.

Reading: every spline attribute of the stage. Ours become their curves again; splines authored
by other tools become one scalar curve each, named by their prim path and attribute name.
Whatever Ts can express and Targetware cannot is reported by name (TC802), never dropped.

usd-core is imported only when a USD file is read or written.
"""

from __future__ import annotations

import json
import math
import os
import re
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from targetcurves.converter import ConversionError, Converter, Option, Options
from targetcurves.curvereader import KNOWN_KEYS, CurveRecord, find_curve_tables, parse_path, read_curve
from targetcurves.diagnostics import Diagnostic
from targetcurves.fileio import write_atomic
from targetcurves.gcpause import gc_paused
from targetcurves.model import Table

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

FORMAT_VERSION = 1
DICT_KEY = "targetcurves"
#: component attribute suffixes for D <= 4 (beyond: c0, c1, ...)
XYZW = "xyzw"
_METHOD_OF_INTERP = {"Held": "step", "Linear": "linear", "Curve": "bezier"}
_LOOPS = {"cycle": "LoopReset", "cycle_relative": "LoopRepeat", "oscillate": "LoopOscillate"}
_BEHAVIOUR_OF_LOOP = {mode: behaviour for behaviour, mode in _LOOPS.items()}
# Ts diagnostics that say nothing to our users (we author no inner loops; crate upgrades are
# what a spline needs)
_QUIET = ("inner looping is deprecated", "Upgrading crate file")


def _positive(text: str) -> float:
    value = float(text)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"expected a positive number, got {text}")
    return value


OPTIONS = (
    Option("time_scale", "time codes per unit of curve input (default 1; on reading, the scale the file was written with)", _positive, None, "both", metavar="S"),
    Option("bake", "also write D-dimensional curves as vector attributes sampled RATE times per time code", _positive, None, metavar="RATE"),
    Option("bake_range", "the time code range to bake (default: each curve's own range)", float, None, nargs=2, metavar=("A", "B")),
    Option("root_prim", "name of the root prim (default: the input file's name)", str, None, metavar="NAME"),
    Option("no_document", "writing, don't keep the whole document in the root prim's customData; reading, ignore it (the curves from the splines alone)", direction="both", flag=True),
)


# ---- names ----------------------------------------------------------------------------------

_NOT_IDENTIFIER = re.compile(r"[^A-Za-z0-9_]")


def identifier(key: int | str) -> str:
    """A USD identifier for a key: other characters become `_`, a leading digit gets `_`."""
    if type(key) is int:
        return f"_{key}" if key >= 0 else f"_m{-key}"
    name = _NOT_IDENTIFIER.sub("_", key)
    if not name or name[0].isdigit():
        name = "_" + name
    return name


def name_parts(keys: tuple) -> list[tuple[str, int]]:
    """The names of a key path, each with the number of keys it stands for so far: an array
    position joins the name before it (`parts_3`); one at the top of the document is `item_3`."""
    names: list[tuple[str, int]] = []
    for end, key in enumerate(keys, 1):
        if type(key) is int:
            base = names.pop()[0] if names else "item"
            names.append((base + identifier(key), end))
        else:
            names.append((identifier(key), end))
    return names


def component_names(dim: int) -> list[str]:
    return list(XYZW[:dim]) if dim <= 4 else [f"c{d}" for d in range(dim)]


class _Names:
    """Unique names among siblings, given in document order (`a_b`, `a_b_2`, ...)."""

    def __init__(self):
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


# ---- curves to knots ------------------------------------------------------------------------

#: (time, value, method, pre width, pre slope, post width, post slope), widths in time codes
KnotRow = tuple


def knot_rows(record: CurveRecord, d: int, scale: float, problems: list[str] | None = None) -> list[KnotRow]:
    """The knots of component d by the mapping of docs/usd.md#the-mapping. Only handles a Bezier segment
    uses are written (USD keeps no others: usda drops them). A handle behind its point
    collapses onto it (as evaluation does); a vertical handle (no width, some height) can't
    be a Ts tangent: it is written flat, and said in `problems`."""
    xs, methods = record.input, point_methods(record)
    ys = record.output if record.is_scalar else [row[d] for row in record.output]
    tin, tout = record.in_tangent, record.out_tangent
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
        append((x * scale, float(y), method, pre_w, pre_s, post_w, post_s))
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
    """(mode, slope) before and after the knots: docs/usd.md#the-mapping."""
    xs, ys = record.input, record.output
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

    def __init__(self):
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

    def __call__(self, rows: list[KnotRow], pre: tuple[str, float], post: tuple[str, float]):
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


def build_layer(table: Table, options: Options, extension: str):
    """An anonymous Sdf layer with the curves of `table` (and the document, unless told not)."""
    # many small objects, no cycles: the collector's passes over a large document's tables
    # would cost more than the authoring
    with gc_paused():
        return _build_layer(table, options, extension)


def _build_layer(table: Table, options: Options, extension: str):
    from pxr import Sdf, Ts

    scale = options.get("time_scale", 1.0)
    source = options.source_name
    records = curve_records(table)
    layer = Sdf.Layer.CreateAnonymous(extension)
    root_name = _root_name(options)
    names = _Names()
    prims: dict[tuple, Any] = {}

    def prim_spec(parts: tuple[str, ...]):
        spec = prims.get(parts)
        if spec is None:
            if parts:
                parent = prim_spec(parts[:-1])
                spec = Sdf.PrimSpec(parent, parts[-1], Sdf.SpecifierDef, "Scope")
            else:
                spec = Sdf.PrimSpec(layer, root_name, Sdf.SpecifierDef, "Scope")
            prims[parts] = spec
        return spec

    bake = options.get("bake")
    start = end = None
    make_spline = _SplineMaker()
    attribute_spec, double, varying = Sdf.AttributeSpec, Sdf.ValueTypeNames.Double, Sdf.VariabilityVarying
    with Sdf.ChangeBlock(), Ts.AntiRegressionAuthoringSelector(Ts.AntiRegressionNone):
        for index, record in enumerate(records):
            # prim names: unique per parent, decided by the key path (document order)
            keys = keys_of(record)
            parts = name_parts(keys) or [("curve", 0)]
            prim_parts: tuple[str, ...] = ()
            for part, length in parts[:-1]:
                prim_parts += (names.name(prim_parts, part, keys[:length]),)
            attribute_name = names.name(("attr", prim_parts), parts[-1][0], keys)
            prim = prim_spec(prim_parts)
            problems: list[str] = []
            info = {
                "path": record.path,
                "dimension": record.dimension,
                "scalar": record.is_scalar,
                "index": index,
                "pre": record.pre,
                "post": record.post,
                "tangents": record.in_tangent is not None,
            }
            for side in ("pre", "post"):
                spelling = getattr(record, side + "_key")
                if spelling not in (None, CANONICAL_KEYS[side]):
                    info[side + "Key"] = spelling
            suffixes = [None] if record.is_scalar else component_names(record.dimension)
            for d, suffix in enumerate(suffixes):
                name = attribute_name if suffix is None else f"{attribute_name}:{suffix}"
                attribute = attribute_spec(prim, name, double, varying, True)
                attribute.SetSpline(make_spline(knot_rows(record, d, scale, problems), *extrapolations(record, d, scale)))
                info["component"] = d  # (the dictionary is copied into USD)
                attribute.customData = {DICT_KEY: info}
            for problem in dict.fromkeys(problems):
                options.report(
                    Diagnostic(
                        USD_UNREPRESENTABLE,
                        f"curve `{record.path}`: {problem}; a Ts tangent has a width and a slope, so it is written flat (width 0)",
                        record.table.span,
                        severity="warning",
                        path=source,
                    )
                )
            x0, x1 = record.input[0] * scale, record.input[-1] * scale
            start = x0 if start is None else min(start, x0)
            end = x1 if end is None else max(end, x1)
            if bake and not record.is_scalar and record.dimension > 1:
                _bake(Sdf, prim, attribute_name, record, scale, bake, options.get("bake_range"))
        root = prim_spec(())
        layer.defaultPrim = root_name
        root_info: dict[str, Any] = {"version": FORMAT_VERSION, "timeScale": float(scale)}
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


def _document_json(table: Table, options: Options) -> str | None:
    from targetcurves.diagnostics import ParseError
    from targetcurves.jsonform import to_json_value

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


def bake_times(start: float, end: float, rate: float) -> list[float]:
    """start, start + 1/rate, ... up to end, and end itself (in time codes)."""
    count = int(math.floor((end - start) * rate + 1e-9))
    times = [start + k / rate for k in range(count + 1)]
    if times[-1] < end:
        times.append(end)
    return times


def _bake(Sdf, prim, name: str, record: CurveRecord, scale: float, rate: float, window) -> None:
    import numpy as np
    from pxr import Gf, Vt

    dim = record.dimension
    start, end = (window if window else (record.input[0] * scale, record.input[-1] * scale))
    times = bake_times(min(start, end), max(start, end), rate)
    values = np.asarray(record.to_curve()(np.asarray(times) / scale), dtype=float)
    if dim <= 4:
        type_name = {2: Sdf.ValueTypeNames.Double2, 3: Sdf.ValueTypeNames.Double3, 4: Sdf.ValueTypeNames.Double4}[dim]
        make = {2: Gf.Vec2d, 3: Gf.Vec3d, 4: Gf.Vec4d}[dim]
    else:
        type_name, make = Sdf.ValueTypeNames.DoubleArray, Vt.DoubleArray
    attribute = Sdf.AttributeSpec(prim, name, type_name, Sdf.VariabilityVarying, True)
    attribute.customData = {DICT_KEY: {"path": record.path, "baked": True, "rate": rate}}
    layer = prim.layer
    for time, row in zip(times, values.tolist(), strict=True):
        layer.SetTimeSample(attribute.path, time, make(*row) if dim <= 4 else make(row))


class _Quiet:
    """Trap Tf diagnostics: drop the noise, turn errors into ConversionError."""

    def __init__(self, name: str):
        self.name = name

    def __enter__(self):
        from pxr import Tf

        self._trap = Tf.DiagnosticTrap()
        self.trap = self._trap.__enter__()
        return self

    def __exit__(self, kind, error, traceback):
        trap = self.trap
        trap.EraseMatching(lambda d: any(q in d.commentary for q in _QUIET))
        errors = [e.commentary for e in trap.GetErrors()]
        trap.ClearErrors()
        self._trap.__exit__(None, None, None)
        if errors and kind is None:
            raise ConversionError([Diagnostic("TC001", f"USD: {errors[0]}", path=self.name)])
        return False


# ---- reading --------------------------------------------------------------------------------


@dataclass
class _Component:
    attribute_path: str
    info: dict
    spline: Any


@dataclass
class _DocumentRoot:
    prim_path: str
    info: dict
    curves: dict[str, dict[int, _Component]] = field(default_factory=dict)


def _open_stage(source: Path | bytes, name: str):
    from pxr import Tf, Usd

    folder = None
    if isinstance(source, bytes):
        extension = ".usdc" if source.startswith(b"PXR-USDC") else ".usda"
        folder = tempfile.mkdtemp(prefix="targetcurves-")
        path = os.path.join(folder, "input" + extension)
        with open(path, "wb") as handle:
            handle.write(source)
    else:
        path = str(source)
        if not os.path.isfile(path):
            raise ConversionError([Diagnostic("TC001", "cannot read the file: no such file", path=name)])
    try:
        with _Quiet(name):
            stage = Usd.Stage.Open(path, Usd.Stage.LoadAll)
    except Tf.ErrorException as error:
        raise ConversionError([Diagnostic("TC001", f"not a USD file USD can open: {str(error).strip().splitlines()[-1]}", path=name)]) from None
    finally:
        if folder is not None:
            for entry in os.listdir(folder):
                os.unlink(os.path.join(folder, entry))
            os.rmdir(folder)
    if stage is None:
        raise ConversionError([Diagnostic("TC001", "not a USD file USD can open", path=name)])
    return stage


def read_stage(stage, options: Options) -> Table:
    """The document of a stage's spline attributes (see the module docstring)."""
    from pxr import Usd

    name = options.source_name
    roots: dict[str, _DocumentRoot] = {}
    foreign: list[tuple[_DocumentRoot | None, _Component]] = []
    sampled: list[str] = []

    def report(attribute_path: str, message: str) -> None:
        options.report(Diagnostic(USD_UNSUPPORTED, f"{attribute_path}: {message}", severity="warning", path=name))

    for prim in stage.Traverse(Usd.TraverseInstanceProxies(Usd.PrimAllPrimsPredicate)):
        prim_info = prim.GetCustomDataByKey(DICT_KEY)
        if isinstance(prim_info, dict) and "version" in prim_info:
            roots[str(prim.GetPath())] = _DocumentRoot(str(prim.GetPath()), dict(prim_info))
        for attribute in prim.GetAttributes():
            info = attribute.GetCustomDataByKey(DICT_KEY)
            info = dict(info) if isinstance(info, dict) else None
            if not attribute.HasSpline():
                if info is None and attribute.GetNumTimeSamples() > 0:
                    sampled.append(str(attribute.GetPath()))
                continue
            component = _Component(str(attribute.GetPath()), info or {}, attribute.GetSpline())
            root = _owning_root(roots, prim.GetPath())
            if info is None or "path" not in info or root is None:
                foreign.append((root, component))
                continue
            root.curves.setdefault(info["path"], {})[int(info.get("component", 0))] = component
    if sampled:
        shown = ", ".join(sampled[:3]) + (", ..." if len(sampled) > 3 else "")
        options.report(
            Diagnostic(
                USD_UNSUPPORTED,
                f"{len(sampled)} attribute(s) hold time samples, not splines, and are not converted: {shown}",
                severity="warning",
                path=name,
            )
        )
    given_scale = options.get("time_scale")
    documents = {}
    for path, root in roots.items():
        scale = given_scale or float(root.info.get("timeScale", 1.0))
        documents[path] = _read_document(root, scale, report, use_stored=not options.get("no_document"))
    # one converted file: its document; several (referenced into one stage): a table each
    if len(documents) == 1:
        (only,) = documents
        table = documents[only]
    else:
        table = Table()
        for path, document in documents.items():
            table._set(path.rsplit("/", 1)[-1], document)
    for root, component in foreign:
        # a spline added under a converted file's root goes into that file's document
        keys = _foreign_keys(component.attribute_path, root.prim_path if root is not None and len(documents) == 1 else None)
        scale = given_scale or (float(root.info.get("timeScale", 1.0)) if root is not None else 1.0)
        record = _record_from_splines([component], keys, {}, scale, report)
        if record is not None:
            set_path(table, keys, curve_table(record))
    return table


def _owning_root(roots: dict[str, _DocumentRoot], prim_path) -> _DocumentRoot | None:
    for path in prim_path.GetPrefixes()[::-1]:
        root = roots.get(str(path))
        if root is not None:
            return root
    return None


def _foreign_keys(attribute_path: str, below: str | None = None) -> tuple:
    """The keys of a spline from another tool: its prim path's names and its attribute name,
    from the root prim `below` on when given."""
    prim_path, _, attribute = attribute_path.rpartition(".")
    if below is not None and prim_path.startswith(below):
        prim_path = prim_path[len(below) :]
    return tuple(part for part in prim_path.split("/") if part) + (attribute,)


def _read_document(root: _DocumentRoot, scale: float, report, use_stored: bool = True) -> Table:
    """The document of one converted file: the stored document with each curve whose splines
    were edited rebuilt from them (an unedited curve keeps its exact text: integers,
    spellings, extra keys) and each curve whose splines are gone left out."""
    from targetcurves.jsonform import from_json_value

    stored = None
    if use_stored and "document" in root.info:
        try:
            stored = from_json_value(json.loads(root.info["document"]))
        except ValueError as error:
            report(root.prim_path, f"the stored document can't be read ({error}); only the curves are converted")
    document = stored if stored is not None else Table()
    found: list[tuple[int, CurveRecord]] = []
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
            report(first.attribute_path, f"curve `{first.info.get('path')}` lacks component(s) {missing}; not converted")
            continue
        record = _record_from_splines([components[d] for d in range(dim)], keys, first.info, scale, report)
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


def _unchanged(stored: Table, keys: tuple, record: CurveRecord, scale: float, components) -> bool:
    """Whether the splines are exactly what writing the stored curve gives."""
    old = get_path(stored, keys)
    if type(old) is not Table:
        return False
    old_record = read_curve(old, record.path)
    if not old_record.usable or old_record.dimension != record.dimension or old_record.is_scalar != record.is_scalar:
        return False
    for d, component in components.items():
        spline = component.spline
        if knot_rows(old_record, d, scale) != used_tangents_only(_spline_rows(spline)):
            return False
        if extrapolations(old_record, d, scale) != (_extrapolation(spline.GetPreExtrapolation()), _extrapolation(spline.GetPostExtrapolation())):
            return False
        if component.info.get("pre", old_record.pre) != old_record.pre or component.info.get("post", old_record.post) != old_record.post:
            return False
    return True


def _knot_row(knot) -> KnotRow:
    return (
        knot.GetTime(),
        float(knot.GetValue()),
        _METHOD_OF_INTERP.get(knot.GetNextInterpolation().name[6:], "step"),
        knot.GetPreTanWidth(),
        float(knot.GetPreTanSlope()),
        knot.GetPostTanWidth(),
        float(knot.GetPostTanSlope()),
    )


def _spline_rows(spline) -> list[KnotRow]:
    return [_knot_row(knot) for knot in spline.GetKnots().values()]


def _extrapolation(extrapolation) -> tuple[str, float]:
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


def _behaviour(side: str, extrapolation, rows: list[KnotRow], stored: str | None, where: str, report) -> str:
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


def _record_from_splines(components: list[_Component], keys: tuple, info: dict, scale: float, report) -> CurveRecord | None:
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
        report(where, "the components' knots are at different times; one Targetware curve can't hold them; not converted")
        return None
    methods = [row[2] for row in per_component[0][0]]
    if any([row[2] for row in rows] != methods for rows, _, _ in per_component):
        report(where, "the components' knots have different interpolations; the first component's are used")
    rows0, pre0, post0 = per_component[0]
    pre = _behaviour("pre", pre0, rows0, info.get("pre"), where, report)
    post = _behaviour("post", post0, rows0, info.get("post"), where, report)
    xs = [time / scale for time in times]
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


def _knots_of(component: _Component, report):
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
            report(where, f"the knot at time {knot.GetTime()!r} is dual-valued (a jump); its value after the jump is used")
        if knot.GetNextInterpolation() == Ts.InterpValueBlock:
            report(where, f"the segment after time {knot.GetTime()!r} is a value block (no value); read as `step`")
    rows = used_tangents_only([_knot_row(knot) for knot in knots.values()])
    return rows, spline.GetPreExtrapolation(), spline.GetPostExtrapolation()


# ---- the converters -------------------------------------------------------------------------


class _UsdConverter(Converter):
    options = OPTIONS
    binary = True

    def read(self, source: Path | bytes, options: Options) -> Table:
        from pxr import Ts

        name = options.source_name or (str(source) if isinstance(source, Path) else "<input>")
        # reading a crate file authors its splines' knots: keep the handles as they are stored
        with Ts.AntiRegressionAuthoringSelector(Ts.AntiRegressionNone):
            stage = _open_stage(source, name)
            with _Quiet(name):
                return read_stage(stage, options)

    def write(self, table: Table, target: Path, options: Options) -> None:
        extension = self.default_extension
        with _Quiet(options.source_name or str(target)):
            layer = build_layer(table, options, extension)
            # Sdf writes to a path: export next to nothing, then move the bytes in atomically
            with tempfile.TemporaryDirectory(prefix="targetcurves-") as folder:
                temporary = os.path.join(folder, "out" + extension)
                if not layer.Export(temporary):
                    raise ConversionError([Diagnostic("TC001", f"USD could not write {target}", path=str(target))])
                data = Path(temporary).read_bytes()
        write_atomic(target, data)


class UsdaConverter(_UsdConverter):
    name = "usda"
    description = "OpenUSD text: curves as Ts spline attributes"
    extensions = (".usda",)
    default_extension = ".usda"
    binary = False

    def sniff(self, head: bytes) -> bool:
        return head.startswith(b"#usda")

    def dumps(self, table: Table, options: Options) -> str:
        with _Quiet(options.source_name or "<output>"):
            return build_layer(table, options, ".usda").ExportToString()


class UsdcConverter(_UsdConverter):
    name = "usdc"
    description = "OpenUSD binary (crate): curves as Ts spline attributes"
    extensions = (".usdc", ".usd")
    default_extension = ".usdc"

    def sniff(self, head: bytes) -> bool:
        return head.startswith(b"PXR-USDC")
