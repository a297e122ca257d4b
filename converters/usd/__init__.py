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

The package, by job: `options` (the command-line options), `layout` (the names a layer of ours
uses), `names` (USD identifiers for key paths), `spline` (the spline mapping, both ways), `write` (a layer from a document), `read` (a
document from a stage), `fit` (sparse curves from time samples), `crate` (the crash guard for
damaged crate files), `messages` (USD's messages and our codes), `converter` (the two
converters of converters/manifest.json). Seconds and time codes are
`targetcurves.facts.timecodes`, shared with the Blender add-on.
"""

from __future__ import annotations

from .converter import UsdaConverter, UsdcConverter
from .options import OPTIONS
from .read import read_stage
from .write import build_layer

__all__ = ["OPTIONS", "UsdaConverter", "UsdcConverter", "build_layer", "read_stage"]
