"""Reading a stage: every animated attribute becomes a curve again; ours from their customData
and the stored document, others' by their prim path (docs/usd.md#the-way-back).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from targetcurves.converter import ConversionError, Options
from targetcurves.core.diagnostics import Diagnostic
from targetcurves.curves.reader import CurveRecord, read_curve
from targetcurves.data.model import Table
from targetcurves.facts.constants import BEHAVIOURS, KNOWN_KEYS
from targetcurves.facts.paths import find_curve_tables, parse_path
from targetcurves.facts.timecodes import seconds, time_code

from ..curvedata import (
    curve_table,
    get_path,
    keys_of,
    make_record,
    set_path,
)
from .composition import Policy, check_clips, open_layers
from .fit import fit_bezier, fit_held
from .layout import DICT_KEY, FORMAT_VERSION, Keys, KnotRow, Report
from .messages import (
    USD_BAD_METADATA,
    USD_DUPLICATE,
    USD_NO_CURVES,
    USD_NOT_OPENED,
    USD_UNSUPPORTED,
    Quiet,
    clean_text,
    error_text,
)
from .options import ANIMATION_MODES, DEFAULT_FPS, MAX_RATE, frame_rate
from .spline import (
    BEHAVIOUR_OF_LOOP,
    extrapolation_of,
    extrapolations,
    knot_row,
    knot_rows,
    scaled_extrapolations,
    scaled_rows,
    spline_rows,
    stored_row,
    used_tangents_only,
)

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
    #: whether USD holds its samples (ints and bools: USD interpolates only floating types)
    held: bool = False
    #: the attribute's value type (`float` for a UsdLux input: its values are rounded to it)
    value_type: str = "double"

    @property
    def factor(self) -> float:
        """The attribute's units per curve unit (a declaration's `usd.scale`)."""
        return float(self.info.get("scale", 1.0))


@dataclass
class _DocumentRoot:
    prim_path: str
    info: dict[str, Any]
    curves: dict[str, dict[int, _Component]] = field(default_factory=dict)


def open_stage(
    path: str, name: str, report: Callable[[Diagnostic], None] | None = None, policy: Policy | None = None
) -> Any:
    """The stage of the layer at `path`, every layer of it checked first by the composition
    policy (composition.py; by default: the layer's own folder)."""
    from pxr import Tf, Usd

    layers = open_layers(path, name, policy or Policy(path), report)
    try:
        with Quiet(name, report):
            stage = Usd.Stage.Open(layers[0], Usd.Stage.LoadAll)
    except Tf.ErrorException as error:
        raise ConversionError(
            [Diagnostic(USD_NOT_OPENED, f"not a USD file USD can open: {error_text(error)}", path=name)]
        ) from None
    if stage is None:
        raise ConversionError([Diagnostic(USD_NOT_OPENED, "not a USD file USD can open", path=name)])
    return stage


def _is_int(value: Any) -> bool:
    return type(value) is int


_ATTRIBUTE_KEYS: dict[str, tuple[Any, str]] = {
    "path": (lambda v: type(v) is str and 0 < len(v) <= 100_000, "a curve path (a string)"),
    "dimension": (lambda v: _is_int(v) and 1 <= v <= MAX_DIMENSION, f"an integer from 1 to {MAX_DIMENSION}"),
    "component": (lambda v: _is_int(v) and -1 <= v < MAX_DIMENSION, "a component number"),
    "index": (lambda v: _is_int(v) and 0 <= v <= 2**53, "a position (an integer from 0)"),
    "scalar": (lambda v: type(v) is bool, "true or false"),
    "scale": (
        lambda v: type(v) in (int, float) and math.isfinite(v) and v != 0 and 1e-300 < abs(v) < 1e300,
        "a finite factor other than 0",
    ),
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


def _is_number(value: Any) -> bool:
    return type(value) in (float, int, bool)


def _sample_rows(attribute: Any, report: Report) -> tuple[list[float], list[list[float]], bool] | None:
    """The time samples of an attribute as (time codes, rows of numbers, whether USD holds
    them); None (reported) for values that are not numbers or vectors of numbers of one
    length (a string `"12"` is not the vector (1, 2)), or not finite. USD interpolates only
    floating-point values: samples of ints and bools are held (docs/usd.md#the-way-back)."""
    where = str(attribute.GetPath())
    codes = [float(t) for t in attribute.GetTimeSamples()]
    get = attribute.Get
    values = [get(code) for code in codes]
    kind = f"time samples of type {attribute.GetTypeName()}"
    if all(map(_is_number, values)):
        numbers = [[v] for v in values]
    else:
        numbers = []
        for value in values:
            try:  # a Gf vector or a Vt array (sequences by __getitem__); never a string's characters
                row = None if isinstance(value, (str, bytes)) else list(value)
            except TypeError:
                row = None
            if row is None or not all(map(_is_number, row)):
                report(where, f"{kind} are not numbers or vectors of numbers; not converted")
                return None
            numbers.append(row)
        width = len(numbers[0]) if numbers else 0
        if not 0 < width <= MAX_DIMENSION or any(len(row) != width for row in numbers):
            report(where, f"{kind} vary in length or are empty or too long; not converted")
            return None
    held = bool(numbers) and not any(type(c) is float for row in numbers for c in row)
    rows = [[float(c) for c in row] for row in numbers]
    finite = [all(map(math.isfinite, row)) for row in rows]
    if not all(finite):
        report(where, f"the sample at time {codes[finite.index(False)]!r} is not finite; not converted")
        return None
    return codes, rows, held


def read_stage(stage: Any, options: Options, policy: Policy | None = None) -> Table:
    """The document of a stage's animated attributes (see the module docstring). With a
    composition `policy`, the value clips of every prim are checked before its values are read."""
    from pxr import Usd

    name = options.source_name
    roots: dict[str, _DocumentRoot] = {}
    foreign: list[tuple[_DocumentRoot | None, _Component]] = []
    animated = 0

    def report(attribute_path: str, message: str) -> None:
        options.report(Diagnostic(USD_UNSUPPORTED, f"{attribute_path}: {message}", severity="warning", path=name))

    def report_bad(attribute_path: str, message: str) -> None:
        options.report(Diagnostic(USD_BAD_METADATA, f"{attribute_path}: {message}", severity="warning", path=name))

    def report_twice(where: str, message: str) -> None:
        options.report(Diagnostic(USD_DUPLICATE, f"{where}: {message}", severity="warning", path=name))

    held = stage.GetInterpolationType() == Usd.InterpolationTypeHeld
    for prim in stage.Traverse(Usd.TraverseInstanceProxies(Usd.PrimAllPrimsPredicate)):
        if policy is not None and prim.HasMetadata("clips"):
            check_clips(prim, name or "<input>", policy)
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
            value_type = str(attribute.GetTypeName())
            if has_spline:
                component = _Component(where, info or {}, spline=attribute.GetSpline(), value_type=value_type)
            else:
                sampled = _sample_rows(attribute, report)
                if sampled is None:
                    continue
                codes, rows, held_type = sampled
                component = _Component(where, info or {}, samples=(codes, rows), held=held_type, value_type=value_type)
            root = _owning_root(roots, prim.GetPath())
            if not info or "path" not in info or root is None:
                foreign.append((root, component))
                continue
            slot = root.curves.setdefault(info["path"], {})
            number = int(info.get("component", 0))
            first = slot.get(number)
            if first is not None:
                # a prim duplicated in a USD program: both keep their curve, the copy by its place
                report_twice(
                    where,
                    f"carries the curve path `{clean_text(info['path'], 200)}` (component {number}) of "
                    f"{first.attribute_path} too; read as a curve of its own, named by its prim and attribute",
                )
                foreign.append(
                    (root, _Component(where, {}, component.spline, component.samples, component.held, value_type))
                )
                continue
            slot[number] = component
    rate = _stage_rate(stage, roots, options, report)
    reading = _Reading(rate, "step" if held else "linear", options.get("fit_tolerance"), report)
    documents = {}
    for path, root in roots.items():
        documents[path] = _read_document(root, reading, use_stored=not options.get("no_document"))
    # one converted file: its document; several (referenced into one stage): a table each
    if len(documents) == 1:
        (only,) = documents
        table = documents[only]
        # the file it was converted from, by name: the way back names its output so
        recorded = roots[only].info.get("source")
        options.recorded_name = recorded if isinstance(recorded, str) else None
    else:
        table = Table()
        for key, path in document_keys(list(documents), report_twice).items():
            table._set(key, documents[path])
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
        raise ConversionError([*options.diagnostics, Diagnostic(USD_NO_CURVES, message, path=name)])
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
        # in the curve's units (a declaration's usd.scale undone)
        rows = [
            [v / c.factor for c, s in zip(components, samples, strict=True) for v in s[1][i]] for i in range(len(codes))
        ]
        xs = [seconds(code, self.rate) for code in codes]
        if _collapsed(xs, codes, self.rate, where, "samples", self.report):
            return None
        dim = len(rows[0])
        scalar = bool(info.get("scalar", dim == 1)) and dim == 1
        method, tin, tout = self.interpolation, None, None
        if any(c.held for c in components):
            method = "step"  # USD holds ints and bools, whatever the stage's interpolation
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


def _collapsed(xs: list[float], codes: list[float], rate: float, where: str, what: str, report: Report) -> bool:
    """Whether two time codes became one input in seconds (0 and 5e-324 at 24 per second):
    reported, naming both, as a Targetware curve's inputs must increase."""
    for i in range(1, len(xs)):
        if xs[i] <= xs[i - 1]:
            report(
                where,
                f"the {what} at time codes {codes[i - 1]!r} and {codes[i]!r} are the same input "
                f"({xs[i]!r} s at {rate:g} per second): closer than a Targetware input can tell apart; not converted",
            )
            return True
    return False


def document_keys(paths: list[str], report: Report) -> dict[str, str]:
    """The key of each converted file's document (by its root prim path) in the table of a stage
    that holds several: the root prim's name, or where two share it (/Shot/A/Plane and
    /Shot/B/Plane), the names from where their paths differ on, joined by `_` (`A_Plane`,
    `B_Plane`), reported; any key still taken gets `_2`, `_3`, ..."""
    parts = {path: [p for p in path.split("/") if p] for path in paths}
    length = dict.fromkeys(paths, 1)
    while True:
        by_key: dict[tuple[str, ...], list[str]] = {}
        for path in paths:
            by_key.setdefault(tuple(parts[path][-length[path] :]), []).append(path)
        clashes = [group for group in by_key.values() if len(group) > 1]
        grown = False
        for group in clashes:
            for path in group:
                if length[path] < len(parts[path]):
                    length[path] += 1
                    grown = True
        if not grown:
            break
    keys: dict[str, str] = {}
    for path in paths:
        wanted = key = "_".join(parts[path][-length[path] :])
        suffix = 2
        while key in keys:
            key, suffix = f"{wanted}_{suffix}", suffix + 1
        keys[key] = path
        if length[path] > 1 or key != wanted:
            report(
                path,
                f"another converted file's root prim has the name `{parts[path][-1]}` too; "
                f"this one is read as the document `{key}`",
            )
    return keys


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

    from ..jsoninput import parse_json_text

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
        spline, factor, kind = component.spline, component.factor, component.value_type
        written = [stored_row(row, kind) for row in scaled_rows(knot_rows(old_record, d, scale), factor)]
        if written != used_tangents_only(spline_rows(spline)):
            return False
        if scaled_extrapolations(extrapolations(old_record, d, scale), factor) != (
            extrapolation_of(spline.GetPreExtrapolation()),
            extrapolation_of(spline.GetPostExtrapolation()),
        ):
            return False
        if (
            component.info.get("pre", old_record.pre) != old_record.pre
            or component.info.get("post", old_record.post) != old_record.post
        ):
            return False
    return True


def _same_samples(record: CurveRecord, scale: float, components: dict[int, _Component]) -> bool:
    """Whether the samples are what sampling the stored curve gives (to rounding)."""
    import numpy as np

    for d, component in components.items():
        if component.samples is None:
            return False
        codes, rows = component.samples
        # the inputs the writer sampled at: a knot's own where the time code is a knot's (a
        # step there is on one side of it, and 1.2 / 24 is 0.049999999999999996, not 0.05)
        knots = {time_code(x, scale): x for x in record.input or ()}
        inputs = np.asarray([knots.get(code, seconds(code, scale)) for code in codes], dtype=float)
        values = np.asarray(record.to_curve()(inputs), dtype=float).reshape(len(codes), -1)
        if values.shape[1] <= d:
            return False
        got = np.asarray([row[0] for row in rows], dtype=float) / component.factor
        single = component.value_type in ("float", "half")  # a UsdLux input: rounded to a float
        if not np.allclose(values[:, d], got, rtol=1e-6 if single else 1e-9, atol=1e-30 if single else 1e-12):
            return False
    return True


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
    side: str, extrapolation: tuple[str, float], rows: list[KnotRow], stored: str | None, where: str, report: Report
) -> str:
    mode, slope = extrapolation
    loop = BEHAVIOUR_OF_LOOP.get(mode)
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
    if _collapsed(xs, times, scale, where, "knots", report):
        return None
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


def _knots_of(
    component: _Component, report: Report
) -> tuple[list[KnotRow], tuple[str, float], tuple[str, float]] | None:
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
    with Quiet(where):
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
    rows = used_tangents_only([knot_row(knot) for knot in knots.values()])
    unit = 1 / component.factor  # in the curve's units (a declaration's usd.scale undone)
    pre, post = scaled_extrapolations(
        (extrapolation_of(spline.GetPreExtrapolation()), extrapolation_of(spline.GetPostExtrapolation())), unit
    )
    return scaled_rows(rows, unit), pre, post
