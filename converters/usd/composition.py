"""The composition policy: which layers a stage given to `convert` may open
(docs/usd.md#composition).

A stage is composed of its root layer and every layer it names — sublayers, references and
payloads, in variants too, and the layers those name — and of value clips. Before usd-core
opens any of them, each is checked here as `include` is (targetcurves/data/loader.py): its
real path (links and `..` resolved) lies inside the root layer's own folder or an include root;
it is a regular file no larger than every other input (core/reading.py: a FIFO or a link to
`/dev/zero` is refused unread, so nothing hangs); and a crate file is first read in another
process (crate.py), so that a damaged one crashes that process, not ours. A checked layer is
opened here (into usd-core's layer registry, where the stage's composition finds it) and its own
arcs are checked in turn: usd-core never opens a layer that was not checked. An asset path that
resolves to no file is left to usd-core, which reports it (TC802) and composes without it.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from targetcurves.converter import ConversionError
from targetcurves.core.diagnostics import Diagnostic
from targetcurves.core.reading import check_file, io_error

from .crate import crate_crashes
from .messages import USD_LAYER_REFUSED, USD_NOT_OPENED, Quiet, error_text

#: the most layers one stage may be composed of (a layer naming thousands is refused)
MAX_LAYERS = 10_000


class Policy:
    """The folders a stage's layers may come from: the root layer's folder and the include
    roots, as real paths."""

    def __init__(self, root_layer: str, include_roots: Iterable[str | os.PathLike[str]] = ()):
        folders = [os.path.dirname(os.path.abspath(root_layer)), *(os.fspath(root) for root in include_roots)]
        self.folders = [Path(os.path.realpath(folder)) for folder in folders]

    def allows(self, real: str) -> bool:
        path = Path(real)
        return any(path.is_relative_to(folder) for folder in self.folders)

    def shown(self) -> str:
        first, *roots = self.folders
        return f"the layer's folder {first}" + (f" and the include roots {', '.join(map(str, roots))}" if roots else "")


def _refused(name: str, what: str, reason: str) -> ConversionError:
    return ConversionError([Diagnostic(USD_LAYER_REFUSED, f"{what}: {reason}; not opened", path=name)])


def check_layer_file(resolved: str, what: str, name: str, policy: Policy) -> None:
    """ConversionError unless the layer file at `resolved` may be opened (see the module
    docstring); `what` names it in the message ("the sublayer `x.usda` of top.usda")."""
    from pxr import Ar

    outer = Ar.SplitPackageRelativePathOuter(resolved)[0] if "[" in resolved else resolved
    real = os.path.realpath(outer)
    if not policy.allows(real):
        shown = f" (it is {real})" if real != os.path.abspath(outer) else ""
        raise _refused(name, what, f"resolves outside the allowed folders, {policy.shown()}{shown}")
    try:
        check_file(real)
    except (OSError, ValueError) as error:
        finding = io_error(name, error, f"{what} ({real})")
        raise ConversionError([finding]) from None
    crashed = crate_crashes(real)
    if crashed:
        raise ConversionError(
            [Diagnostic(USD_NOT_OPENED, f"{what} is not a USD file USD can open: {crashed}", path=name)]
        )


def _arcs(layer: Any) -> list[tuple[str, str]]:
    """(asset path, kind) of every layer `layer` names."""
    sublayers = set(layer.subLayerPaths)
    return [
        (asset, "sublayer" if asset in sublayers else "reference or payload")
        for asset in layer.GetCompositionAssetDependencies()
    ]


def open_layers(path: str, name: str, policy: Policy, report: Callable[[Diagnostic], None] | None) -> list[Any]:
    """The root layer at `path` and every layer it composes, each checked before it is opened
    (ConversionError for the first that may not be); usd-core keeps them in its registry for
    the stage made next, as long as the list is held."""
    from pxr import Ar, Sdf, Tf

    resolver = Ar.GetResolver()
    try:  # the file the user named: anywhere, but readable as every input is
        check_file(path)
    except (OSError, ValueError) as error:
        raise ConversionError([io_error(name, error)]) from None
    crashed = crate_crashes(path)
    if crashed:
        raise ConversionError([Diagnostic(USD_NOT_OPENED, f"not a USD file USD can open: {crashed}", path=name)])
    try:
        with Quiet(name, report):
            root = Sdf.Layer.FindOrOpen(path)
    except Tf.ErrorException as error:
        raise ConversionError(
            [Diagnostic(USD_NOT_OPENED, f"not a USD file USD can open: {error_text(error)}", path=name)]
        ) from None
    if root is None:
        raise ConversionError([Diagnostic(USD_NOT_OPENED, "not a USD file USD can open", path=name)])
    layers, queue, seen = [root], [root], {root.identifier}
    while queue:
        layer = queue.pop()
        anchor = Ar.ResolvedPath(layer.resolvedPath.GetPathString() if layer.resolvedPath else layer.realPath)
        for asset, kind in _arcs(layer):
            identifier = resolver.CreateIdentifier(asset, anchor)
            if identifier in seen:
                continue
            seen.add(identifier)
            file_path = Sdf.Layer.SplitIdentifier(identifier)[0]
            resolved = resolver.Resolve(file_path).GetPathString()
            if not resolved:
                continue  # no such file: usd-core says so (TC802) and composes without it
            what = f"the {kind} `{asset}` of {_shown(layer, path, name)}"
            check_layer_file(resolved, what, name, policy)
            if len(layers) >= MAX_LAYERS:
                raise _refused(name, what, f"the stage would be composed of more than {MAX_LAYERS} layers")
            try:
                with Quiet(name, report):
                    opened = Sdf.Layer.FindOrOpen(identifier)
            except Tf.ErrorException as error:
                raise ConversionError(
                    [
                        Diagnostic(
                            USD_NOT_OPENED, f"{what} is not a USD file USD can open: {error_text(error)}", path=name
                        )
                    ]
                ) from None
            if opened is not None:
                layers.append(opened)
                queue.append(opened)
    return layers


def _shown(layer: Any, path: str, name: str) -> str:
    """A layer as the messages name it: the input by the name the user gave, others by path."""
    real = layer.realPath
    return name if real and os.path.realpath(real) == os.path.realpath(path) else str(real or layer.identifier)


def check_clips(prim: Any, name: str, policy: Policy) -> None:
    """ConversionError unless every value clip (and manifest) of `prim` may be opened: usd-core
    opens them when the prim's values are read."""
    from pxr import Usd

    clips = prim.GetMetadata("clips") or {}
    api = Usd.ClipsAPI(prim)
    for clip_set, info in clips.items():
        assets = list(api.ComputeClipAssetPaths(clip_set))
        manifest = info.get("manifestAssetPath") if isinstance(info, dict) else None
        if manifest is not None:
            assets.append(manifest)
        for asset in assets:
            resolved = asset.resolvedPath
            if resolved:
                what = f"the value clip `{asset.path}` of {prim.GetPath()} (clip set `{clip_set}`)"
                check_layer_file(resolved, what, name, policy)
