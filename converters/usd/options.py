"""The command-line options of the USD converters and their parsers (docs/usd.md#options)."""

from __future__ import annotations

import math
from collections.abc import Callable

from targetcurves.converter import Option, Options

#: the largest frame rate (and sampling rate) accepted: knot times stay far inside a double's
#: exact range, and --time-scale 1e308 is refused rather than written as infinity
MAX_RATE = 1e6
#: the most time samples one curve may get (samples mode): beyond, a message instead of a file
#: of gigabytes (`--bake 1e9`)
MAX_SAMPLES = 1_000_000
DEFAULT_FPS = 24.0
ANIMATION_MODES = ("splines", "samples", "both")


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
    if text.upper() not in AXES:
        raise ValueError(f"expected Y or Z, got {text!r}")
    return text.upper()


#: the model kinds a root prim may be given
KINDS = ("component", "assembly", "group", "subcomponent")
#: the layer's up axes
AXES = ("Y", "Z")


def _kind(text: str) -> str:
    if text not in KINDS:
        raise ValueError(f"expected one of {', '.join(KINDS)}, got {text!r}")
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
        choices=ANIMATION_MODES,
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
    Option("up_axis", "the layer's upAxis, Y or Z (default Y)", _axis, None, metavar="AXIS", choices=AXES),
    Option(
        "kind",
        "a model kind for the root prim (default: none, so that the layer can be referenced under any model)",
        _kind,
        None,
        metavar="KIND",
        choices=KINDS,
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


def animation_mode(options: Options) -> str:
    mode = options.get("animation")
    if mode is None:
        # a sampling option alone: the splines and samples beside them, as --bake always wrote
        sampling = options.get("bake") or options.get("frame_stride") or options.get("frame_range")
        mode = "both" if sampling else "splines"
    return str(mode)
