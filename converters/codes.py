"""The codes the built-in converters report (TC8xx), declared as `targetcurves.codes.Code`.

Imports nothing heavy: the catalogue (`targetcurves rule`, docs/rules/) reads these classes
without loading a converter.
"""

from __future__ import annotations

from targetcurves.codes import Code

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
    the stored document. Writing Targetware: a value the text form cannot hold (the message
    names its key path). See [docs/usd.md](../usd.md#messages).
    """

    code = "TC803"
    name = "unrepresentable"
    severity = "warning"
    reporter = _REPORTER


class UsdTooManySamples(Code):
    """Samples mode would write more than 10⁶ time samples for one curve.

    `--animation samples` (or `both`, or `--bake RATE`) samples every curve at every frame over
    its range or `--bake-range`: a rate or a range that large is refused, naming the curve,
    rather than writing a layer no pipeline can open. See [docs/usd.md](../usd.md#messages).
    """

    code = "TC804"
    name = "usd-too-many-samples"
    reporter = _REPORTER


class UsdBadMetadata(Code):
    """customData of ours in a USD layer that is out of range or of the wrong type.

    Every value read from `customData.targetcurves` (dimension, component, fps, behaviours,
    path, the stored document) is checked before use; a value that fails is named with its
    attribute and key, and ignored: the conversion goes on with what is sound. See
    [docs/usd.md](../usd.md#hostile-and-damaged-files).
    """

    code = "TC805"
    name = "usd-bad-metadata"
    severity = "warning"
    reporter = _REPORTER


class UsdNoCurves(Code):
    """A USD layer that has animation gave no curve at all.

    An error (exit status 1) rather than a silent empty document: the warnings before it say
    why each animated attribute could not be converted. See [docs/usd.md](../usd.md#the-way-back).
    """

    code = "TC806"
    name = "usd-no-curves"
    reporter = _REPORTER


__all__ = [
    "InvalidJsonStructure",
    "Unrepresentable",
    "UsdBadMetadata",
    "UsdNoCurves",
    "UsdTooManySamples",
    "UsdUnsupported",
]
