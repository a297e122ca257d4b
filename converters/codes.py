"""The codes the built-in converters report (TC8xx), declared as `targetcurves.core.codes.Code`.

Imports nothing heavy: the catalogue (`targetcurves rule`, docs/rules/) reads these classes
without loading a converter.
"""

from __future__ import annotations

from targetcurves.core.codes import Code

_REPORTER = "the converters (`targetcurves convert`)"


class InvalidJsonStructure(Code):
    """Valid JSON that is not a document or curves file.

    The message names the JSON path of the offending value (`$.curves[0].input[1]`) and the
    finding has its line and column. See [docs/json.md](../json.md#errors).
    """

    code = "TC801"
    name = "invalid-json-structure"
    reporter = _REPORTER


class UsdUnsupported(Code):
    """A USD feature with no Targetware equivalent, converted as the message says.

    Whatever OpenUSD Ts can express and Targetware cannot (a loop, a Hermite or tangent
    algorithm, a `sloped` extrapolation whose slope differs from the end points' gradient, time
    samples instead of a spline, ...) is reported by attribute path, never dropped silently.
    See [docs/usd.md](../usd.md#messages).
    """

    code = "TC802"
    name = "usd-unsupported"
    severity = "warning"
    reporter = _REPORTER


class Unrepresentable(Code):
    """A Targetware feature (or value) that the target format cannot hold.

    Writing USD: a vertical handle (no width/slope form; written flat) or a non-finite number in
    the stored document (warnings); a knot time, tangent width or slope that is beyond the
    largest float in USD's time codes (an error: the conversion stops, exit 1). Writing Targetware: a value the text form cannot hold (the message
    names its key path). See [docs/usd.md](../usd.md#messages).
    """

    code = "TC803"
    name = "unrepresentable"
    severity = "warning"
    reporter = _REPORTER


class TooManySamples(Code):
    """A curve would need more time samples than the converter writes.

    Baking a curve to time samples (`convert --animation samples|both`, `--bake RATE`) writes at
    most 10⁶ samples per curve; a rate and range that need more are refused with the count.
    See [docs/usd.md](../usd.md).
    """

    code = "TC804"
    name = "too-many-samples"
    reporter = _REPORTER


class InvalidCustomData(Code):
    """A targetcurves customData value in a USD layer that is of the wrong type or out of range.

    Every value of the `targetcurves` customData dictionary is checked (its type, and ranges
    such as a dimension of 1 to 1024); a bad one is reported naming the attribute and the key,
    and ignored. See [docs/usd.md](../usd.md).
    """

    code = "TC805"
    name = "invalid-custom-data"
    severity = "warning"
    reporter = _REPORTER


class NothingToConvert(Code):
    """A USD layer with no animation that can become a curve.

    Neither splines nor time samples of numbers were found: nothing is written, exit status 1.
    See [docs/usd.md](../usd.md).
    """

    code = "TC806"
    name = "nothing-to-convert"
    reporter = _REPORTER


class UsdLayerRefused(Code):
    """A layer of a USD stage that the composition policy does not open.

    A sublayer, reference, payload or value clip of a layer given to `convert` is opened only
    inside that layer's own folder and the include roots, as an `include` is: one whose real
    path (links and `..` resolved) lies elsewhere is refused, naming the arc and the layer that
    holds it, and nothing is converted. See [docs/usd.md](../usd.md#composition).
    """

    code = "TC807"
    name = "usd-layer-refused"
    reporter = _REPORTER


class UsdDuplicate(Code):
    """Two prims of a USD stage claim one place; each is read apart.

    A prim duplicated in a USD program carries the curve path of the original: the copy is read
    as a curve of its own, named by its prim and attribute. Two converted files whose root prims
    share a name (`/Shot/A/Plane`, `/Shot/B/Plane`) become the documents `A_Plane` and `B_Plane`.
    The message names both. See [docs/usd.md](../usd.md#the-way-back).
    """

    code = "TC808"
    name = "usd-duplicate"
    severity = "warning"
    reporter = _REPORTER


class PatternUnused(Code):
    """A converter option's pattern that matches no curve of the file.

    `convert --untimed PATTERN` names curves by a pattern over curve paths; one that matches no
    curve of the file converted is most likely a typo, and is said. See
    [docs/usd.md](../usd.md#time).
    """

    code = "TC809"
    name = "pattern-unused"
    severity = "warning"
    reporter = _REPORTER


class WriteFailed(Code):
    """The output could not be written by the library that writes the format.

    usd-core's Sdf refused to export the layer (or reported an error while it was built): the
    message gives its words and the file. Nothing is written; the exit status is 1. See
    [docs/usd.md](../usd.md#messages).
    """

    code = "TC810"
    name = "write-failed"
    reporter = _REPORTER


__all__ = [
    "InvalidCustomData",
    "InvalidJsonStructure",
    "NothingToConvert",
    "PatternUnused",
    "TooManySamples",
    "Unrepresentable",
    "UsdDuplicate",
    "UsdLayerRefused",
    "UsdUnsupported",
    "WriteFailed",
]
