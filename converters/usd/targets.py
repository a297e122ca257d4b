"""What a declared curve drives in USD (docs/usd.md#declared-attributes): the attribute of a
`usd` declaration in the project configuration (`usd = { attribute = "xformOp:rotateZ" }`),
on the prim of the table that holds the curve, of the type it needs.

A target says, per curve component, which scalar attribute holds its spline or samples (and of
which value type: the schema's, so that `inputs:intensity` of a SphereLight is a `float`), the
vector attribute that gets time samples beside them where a spline can't hold the value (a
`color3f`: Ts splines hold one number), the prim type, the ops to add to `xformOpOrder`, and
the factor from the curve's outputs to the attribute's units (`usd.scale`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

#: scalar xformOps (a 1-D curve drives one)
_SCALAR_OPS = ("rotateX", "rotateY", "rotateZ", "translateX", "translateY", "translateZ", "scaleX", "scaleY", "scaleZ")
#: 3-D xformOps a 3-D curve drives through three scalar ops (they commute), as Maya-USD splits them
_SPLIT_OPS = {"translate": "translate", "scale": "scale"}
#: the other 3-D xformOps: time samples of the vector (a rotation order is not three splines)
_VECTOR_OPS = ("rotateXYZ", "rotateXZY", "rotateYXZ", "rotateYZX", "rotateZXY", "rotateZYX")
#: the value types a spline holds (and that samples hold, one number each)
_SCALAR_TYPES = ("double", "float", "half")
#: order in xformOpOrder: translations, then rotations, then scales (as UsdGeom's common API)
_OP_RANK = {"translate": 0, "rotate": 1, "scale": 2}


class Declared(Protocol):
    """What this module needs of settings.curves.UsdTarget."""

    attribute: str
    prim_type: str | None
    scale: float


@dataclass(frozen=True)
class Target:
    attribute: str
    prim_type: str | None
    scale: float
    #: (attribute name, value type) of each component; the spline or the samples go there
    components: tuple[tuple[str, str], ...]
    #: (attribute name, value type) of the vector that gets time samples beside the components
    vector: tuple[str, str] | None = None
    #: xformOps to list in xformOpOrder
    ops: tuple[str, ...] = ()

    @property
    def exact(self) -> bool:
        """Whether the components hold the curve itself (else the curve's own attributes do)."""
        return self.vector is None


class TargetError(ValueError):
    """A declaration a curve can't drive as written (the message says why)."""


def op_rank(name: str) -> int:
    kind = name.split(":")[1] if name.count(":") else name
    return next((rank for prefix, rank in _OP_RANK.items() if kind.startswith(prefix)), 3)


def target_for(declared: Declared, dimension: int, scalar_names: list[str]) -> Target:
    """The target of a curve of `dimension` components (`scalar_names`: the curve's own
    attribute names, used for a vector target's components). TargetError when the attribute
    can't hold the curve."""
    attribute, scale = declared.attribute, float(declared.scale)
    if not (math.isfinite(scale) and scale != 0):
        raise TargetError(f"usd.scale must be a finite number other than 0, not {scale!r}")
    if attribute.startswith("xformOp:"):
        return _xform_target(declared, attribute, dimension, scale, scalar_names)
    type_name = _schema_type(declared.prim_type, attribute)
    if type_name is None:  # an attribute no schema defines: a double of our own making
        type_name = "double" if dimension == 1 else None
        if type_name is None:
            raise TargetError(
                f"{attribute} is no attribute of {declared.prim_type or 'a typed prim'}, and a spline holds one number; "
                "declare a prim-type whose schema has it, or a 1-dimensional curve"
            )
    if type_name in _SCALAR_TYPES:
        if dimension != 1:
            raise TargetError(f"{attribute} holds one number ({type_name}), the curve has {dimension}")
        return Target(attribute, declared.prim_type, scale, ((attribute, type_name),))
    width = _vector_width(type_name)
    if width is None:
        raise TargetError(f"{attribute} is a {type_name}, not a number a curve can drive")
    if width != dimension:
        raise TargetError(f"{attribute} holds {width} numbers ({type_name}), the curve has {dimension}")
    return Target(attribute, declared.prim_type, scale, _own(scalar_names), (attribute, type_name))


def _own(names: list[str]) -> tuple[tuple[str, str], ...]:
    return tuple((name, "double") for name in names)


def _xform_target(declared: Declared, attribute: str, dimension: int, scale: float, scalar_names: list[str]) -> Target:
    _, kind, *suffix = attribute.split(":")
    tail = "".join(f":{s}" for s in suffix)
    prim_type = declared.prim_type or "Xform"
    if kind in _SCALAR_OPS:
        if dimension != 1:
            raise TargetError(f"{attribute} is one number, the curve has {dimension}")
        return Target(attribute, prim_type, scale, ((attribute, "double"),), ops=(attribute,))
    if kind in _SPLIT_OPS:
        if dimension != 3:
            raise TargetError(f"{attribute} is three numbers, the curve has {dimension}")
        names = tuple(f"xformOp:{kind}{axis}{tail}" for axis in "XYZ")
        return Target(attribute, prim_type, scale, tuple((n, "double") for n in names), ops=names)
    if kind in _VECTOR_OPS:
        if dimension != 3:
            raise TargetError(f"{attribute} is three numbers, the curve has {dimension}")
        return Target(attribute, prim_type, scale, _own(scalar_names), (attribute, "double3"), ops=(attribute,))
    raise TargetError(
        f"{attribute} is no xformOp a curve can drive (rotateX/Y/Z, translate[X/Y/Z], scale[X/Y/Z], rotateXYZ, ...)"
    )


def _schema_type(prim_type: str | None, attribute: str) -> str | None:
    """The value type the prim type's schema gives `attribute`, or None."""
    if prim_type is None:
        return None
    from pxr import Usd

    definition = Usd.SchemaRegistry().FindConcretePrimDefinition(prim_type)
    found = definition.GetAttributeDefinition(attribute) if definition is not None else None
    return str(found.GetTypeName()) if found else None


def _vector_width(type_name: str) -> int | None:
    """The number of floating-point numbers in a vector value type (`color3f` 3), or None."""
    from pxr import Sdf

    value_type = Sdf.ValueTypeNames.Find(type_name)
    if not value_type or value_type.isArray:
        return None
    name = str(value_type.scalarType)
    for width in (2, 3, 4):
        if name.endswith((f"{width}d", f"{width}f", f"{width}h")) and not name.startswith(("matrix", "quat")):
            return width
    return None
