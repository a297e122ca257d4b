"""The numeric curve model and its exact, vectorised evaluator (docs/curves.md).

A :class:`Curve` is judged by the rules once, and set up by `targetcurves.curves.pieces`: its
regressive Bezier handles corrected with the rule OpenUSD's Ts library applies when it evaluates
a spline, and per-segment tables precomputed on the first evaluation, in the manner of
``scipy.interpolate.PPoly``. Here: evaluating them, vectorised numpy.

How evaluation works (see docs/curves.md for the semantics):

* The curve's input range is cut into *cells*: one per step, linear or "hermite-equivalent"
  segment (a Bezier segment whose input handles sit at 1/3 and 2/3, or whose four control points
  are collinear: its value is a cubic, or a straight line, in x), several per other Bezier
  segment, plus one zero-width cell at the last point. A cell is found in O(1) by a uniform
  bucket table with a few exact corrections (equivalent to ``np.searchsorted(..., "right")``).
* In a general Bezier cell, t with X(t) = x is found by a polynomial guess of t(x) fitted at
  construction, then two Newton steps. The guess of every cell is certified: its sampled
  error E must satisfy ``K (K E^2)^2 <= 1e-16`` with ``K = max|X''| / (2 min X')`` (the Newton
  error bound), else the cell is split, and a cell still failing at the depth limit (next to a
  vertical tangent) is marked *hard*: queries landing in it are solved by a bracketed
  Newton-bisection iteration to machine precision instead. The answer is exact to ~1e-15 of t.
* Queries are processed in cache-sized chunks; dimensions share the cell search, and dimensions
  whose input handles agree share the t solve.

numpy only; no scipy, no usd-core.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Final

import numpy as np

from ..facts.constants import BEHAVIOURS, INTERPOLATIONS
from ..facts.curvefacts import CurveError, CurveFacts
from ..facts.methods import point_methods, segment_methods
from ..rules import check_curve, plainly_fine
from .pieces import (
    _MAX,
    _NEWTON_STEPS,
    _X_LIMIT,
    _Y_LIMIT,
    Group,
    HandleCorrection,
    build_tables,
    corrected_handles,
    curve_table,
    scale,
    solve_monotone,
)

__all__ = ["BEHAVIOURS", "INTERPOLATIONS", "Curve", "CurveError", "HandleCorrection", "curve_table"]


_CHUNK = 16384  # queries per block: keeps the temporaries in L1/L2
# ``take`` with ``out=`` in its default mode ("raise") buffers the output to avoid partial writes,
# which nearly doubles its cost here; every index the evaluator gathers with is a valid cell (or
# bucket) by construction, so the hot path gathers in "clip" mode (same result, no buffer).
_CLIP: Final = "clip"


class NotNumbersError(TypeError, ValueError):
    """Numbers were expected and something else came (None, a string): a TypeError, and a
    ValueError as the API's invalid arguments have always been."""


def _inputs(x: Any) -> np.ndarray:
    """The inputs of an evaluation as floats: numbers or arrays of them, nothing else (a string
    or None is a TypeError, not a number parsed or a NaN made up)."""
    if x is None or isinstance(x, (str, bytes)):
        raise NotNumbersError(f"x must be a number or an array of numbers, not {type(x).__name__}")
    probe = np.asarray(x)
    if probe.dtype.kind in "iuf":
        return probe.astype(float, copy=False)
    if probe.dtype.kind == "O":
        odd = [v for v in probe.ravel() if v is None or isinstance(v, (str, bytes, bool))]
        if odd:
            raise NotNumbersError(f"x must be numbers, not {type(odd[0]).__name__}")
        try:
            return np.asarray(x, dtype=float)
        except OverflowError:
            raise ValueError("x must be finite numbers (one is too large for a float)") from None
        except (TypeError, ValueError) as exc:
            raise NotNumbersError(f"x must be numbers ({exc})") from None
    names = {"b": "booleans", "U": "strings", "S": "bytes", "c": "complex numbers"}
    kind = names.get(probe.dtype.kind, str(probe.dtype))
    raise NotNumbersError(f"x must be numbers, not {kind}")


def _readonly(arr: np.ndarray) -> np.ndarray:
    arr = np.array(arr, dtype=float)
    arr.flags.writeable = False
    return arr


class _Work:
    """Preallocated per-call work buffers for one chunk."""

    __slots__ = ("a", "a3", "b", "b1", "b2", "c", "d", "f1", "f2", "f3", "i1", "j", "r", "t", "u")
    a: np.ndarray
    a3: np.ndarray
    b: np.ndarray
    b1: np.ndarray
    b2: np.ndarray
    c: np.ndarray
    d: np.ndarray
    f1: np.ndarray
    f2: np.ndarray
    f3: np.ndarray
    i1: np.ndarray
    j: np.ndarray
    r: np.ndarray
    t: np.ndarray
    u: np.ndarray

    def __init__(self, k: int) -> None:
        self.j = np.empty(k, dtype=np.intp)
        self.i1 = np.empty(k, dtype=np.intp)
        self.b1 = np.empty(k, dtype=bool)
        for name in ("f1", "f2", "f3", "u", "r", "t", "a", "b", "c", "a3", "b2", "d"):
            setattr(self, name, np.empty(k))


class Curve:
    """A Targetware curve: points, interpolation, handles and out-of-range behaviours.

    ``input``: n numbers, strictly increasing (n >= 1). ``output``: shape (n,) for a scalar
    curve or (n, D) for a D-dimensional one. ``in_tangent`` / ``out_tangent``: None or shape
    (n, 2*D): the absolute handle positions, per dimension d the pair (input, output) at columns
    2d, 2d+1. ``interpolation``: "step", "linear", "bezier", or a sequence of n of them (point
    i's method governs segment i). ``pre`` / ``post``: "constant", "gradient", "cycle",
    "oscillate", "cycle_relative".

    ``Curve(...)`` asks the curve rules (docs/rules/) whether the arguments are a valid curve,
    exactly as `targetcurves lint` would for the same table: an error-level finding raises
    ``CurveError`` (a ``ValueError`` carrying the findings). ``Curve.construct_fast(...)``
    builds without asking, for data the rules have already accepted (a usable
    ``CurveRecord``).

    ``curve(x, nu=0)`` evaluates (``nu=1``: the first derivative); see docs/curves.md.
    The class is a thin shell over functions of plain arrays: the set-up is
    `targetcurves.curves.pieces` (`scale`, `corrected_handles` at construction; `build_tables`
    on the first evaluation); `_search`, `_solve_t` and `_core` evaluate in cache-sized chunks.
    """

    # Set by _setup, and by _build on first evaluation.
    _D: int
    _handles: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None
    _corr_arrays: tuple[np.ndarray, ...] | None
    _Yt: list[tuple[np.ndarray, ...]]
    _P: list[tuple[np.ndarray, ...]] | None
    _groups: list[Group]
    _bucket: tuple[float, float, np.ndarray, int] | None

    def __init__(
        self,
        input: Any,
        output: Any,
        in_tangent: Any = None,
        out_tangent: Any = None,
        interpolation: str | Sequence[str] = "linear",
        pre: str = "constant",
        post: str = "constant",
        *,
        name: str | None = None,
    ) -> None:
        table = curve_table(input, output, in_tangent, out_tangent, interpolation, pre, post)
        if not plainly_fine(table):
            errors = [d for d in check_curve(CurveFacts(table, name or "")) if d.severity == "error"]
            if errors:
                raise CurveError(name or "", errors)
        self._setup(input, output, in_tangent, out_tangent, interpolation, pre, post, name)

    @classmethod
    def construct_fast(
        cls,
        input: Any,
        output: Any,
        in_tangent: Any = None,
        out_tangent: Any = None,
        interpolation: str | Sequence[str] = "linear",
        pre: str = "constant",
        post: str = "constant",
        *,
        name: str | None = None,
    ) -> Curve:
        """A curve from arguments the rules have already accepted, without asking them again
        (as scipy's ``PPoly.construct_fast``). Arguments that are not a valid curve give
        undefined results: use ``Curve(...)`` for anything not read by `targetcurves.curves.reader`."""
        curve = cls.__new__(cls)
        curve._setup(input, output, in_tangent, out_tangent, interpolation, pre, post, name)
        return curve

    def _setup(
        self,
        input: Any,
        output: Any,
        in_tangent: Any,
        out_tangent: Any,
        interpolation: str | Sequence[str],
        pre: str,
        post: str,
        name: str | None,
    ) -> None:
        xs = np.array(input, dtype=float)
        n = xs.size
        ys = np.array(output, dtype=float)
        scalar = ys.ndim == 1
        Y = ys[:, None] if scalar else ys
        D = Y.shape[1]
        methods = point_methods(interpolation, n)
        tin = tout = None
        if in_tangent is not None:
            tin = np.array(in_tangent, dtype=float)
            tout = np.array(out_tangent, dtype=float)
        seg_interp = tuple(segment_methods(interpolation, n))

        self._name = name
        self._xs = _readonly(xs)
        self._ys = _readonly(ys)
        self._scalar = scalar
        self._D = D
        self._n = n
        self._methods = tuple(methods)
        self._seg_interp = seg_interp
        self._pre = pre
        self._post = post
        self._tin = None if tin is None else _readonly(tin)
        self._tout = None if tout is None else _readonly(tout)
        self._domain = (float(xs[0]), float(xs[-1]))
        # Near the float limits the curve is evaluated scaled by powers of two, exact but for
        # subnormals (docs/curves.md#near-the-float-limits): from here on every x and y is scaled.
        handle_x = handle_y = None
        if tin is not None and tout is not None:
            handle_x, handle_y = (np.concatenate([tin[:, k::2], tout[:, k::2]]) for k in (0, 1))
        self._sx = scale(_X_LIMIT, xs, handle_x)
        self._sy = scale(_Y_LIMIT, Y, handle_y)
        if self._sx != 1.0 or self._sy != 1.0:
            xs, Y = xs * self._sx, Y * self._sy
            if tin is not None and tout is not None:
                factors = np.tile([self._sx, self._sy], D)
                tin, tout = tin * factors, tout * factors
        self._Xs = xs
        self._Y = np.ascontiguousarray(Y, dtype=float)
        self._Tin, self._Tout = tin, tout
        self._x0 = float(xs[0])
        self._x1 = float(xs[-1])
        self._L = self._x1 - self._x0
        #: the largest value a scaled evaluation inside the range may round to (None: unscaled)
        self._ceiling = _MAX * self._sy if self._sy != 1.0 else None
        with np.errstate(all="ignore"):
            if n > 1:
                self._rise_pre, self._run_pre = Y[1] - Y[0], float(xs[1] - xs[0])
                self._rise_post, self._run_post = Y[-1] - Y[-2], float(xs[-1] - xs[-2])
            else:
                self._rise_pre = self._rise_post = np.zeros(D)
                self._run_pre = self._run_post = 1.0
            self._slope_pre = self._rise_pre / self._run_pre
            self._slope_post = self._rise_post / self._run_post
        self._delta = Y[-1] - Y[0]
        self._corrections: tuple[HandleCorrection, ...] = ()
        self._cin: np.ndarray | None = None
        self._cout: np.ndarray | None = None
        self._corr_arrays = None
        self._bez = np.flatnonzero(np.array(seg_interp, dtype=object) == "bezier") if n > 1 else np.zeros(0, int)
        with np.errstate(all="ignore"):
            self._handles = self._correct_handles() if self._bez.size else None
        # the evaluation tables are built on first evaluation (see _build): a linter that only
        # validates curves, or asks for their corrected handles, does not pay for them
        self._built = n == 1

    # ------------------------------------------------------------------ construction

    def _build(self) -> None:
        with np.errstate(all="ignore"):  # absurdly short segments overflow harmlessly
            tables = build_tables(self._Xs, self._Y, self._seg_interp, self._bez, self._handles)
        self._bp, self._nxt, self._Yt, self._P = tables.bp, tables.nxt, tables.Yt, tables.P
        self._groups, self._bucket, self._poly_only = tables.groups, tables.bucket, tables.poly_only
        self._built = True

    def _correct_handles(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The corrected handles of the Bezier segments (`pieces.corrected_handles`), recorded
        for `corrected_handles()` and `regressive_segments()` (as given: unscaled)."""
        assert self._Tin is not None and self._Tout is not None  # a Bezier segment has both
        handles, self._corr_arrays, cin, cout = corrected_handles(self._Xs, self._Y, self._Tin, self._Tout, self._bez)
        if self._sx != 1.0 or self._sy != 1.0:
            factors = np.tile([self._sx, self._sy], self._D)
            cin, cout = cin / factors, cout / factors
        self._cin, self._cout = _readonly(cin), _readonly(cout)
        return handles

    # ------------------------------------------------------------------ properties

    @property
    def name(self) -> str | None:
        return self._name

    @property
    def input(self) -> np.ndarray:
        """The points' inputs, shape (n,) (read-only)."""
        return self._xs

    @property
    def output(self) -> np.ndarray:
        """The points' outputs, shape (n,) or (n, D) (read-only)."""
        return self._ys

    @property
    def dim(self) -> int:
        """D, the number of output dimensions (1 for a scalar curve)."""
        return self._D

    @property
    def is_scalar(self) -> bool:
        return self._scalar

    @property
    def n_points(self) -> int:
        return self._n

    @property
    def interpolation(self) -> tuple[str, ...]:
        """The per-point methods, n entries (the last one is never used)."""
        return self._methods

    @property
    def segment_interpolation(self) -> tuple[str, ...]:
        """The method of each of the n-1 segments."""
        return self._seg_interp

    @property
    def pre(self) -> str:
        return self._pre

    @property
    def post(self) -> str:
        return self._post

    @property
    def in_tangent(self) -> np.ndarray | None:
        """The in handles as given, shape (n, 2D), or None (read-only)."""
        return self._tin

    @property
    def out_tangent(self) -> np.ndarray | None:
        """The out handles as given, shape (n, 2D), or None (read-only)."""
        return self._tout

    @property
    def domain(self) -> tuple[float, float]:
        """(x_0, x_{n-1})."""
        return self._domain

    def corrected_handles(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(in_tangent, out_tangent) as used for evaluation, shape (n, 2D) each, or None.

        Handles of Bezier segments are corrected (backwards handles collapsed onto their point,
        overreaching ones shortened by Ts's Keep Ratio rule); handles no Bezier segment uses
        are returned as given.
        """
        if self._tin is None or self._tout is None:
            return None
        if self._cin is None or self._cout is None:
            return self._tin, self._tout
        return self._cin, self._cout

    def regressive_segments(self) -> tuple[HandleCorrection, ...]:
        """The Bezier segments (per output dimension) whose handles needed correction."""
        if self._corrections or self._corr_arrays is None:
            return self._corrections
        bi, out_back, in_back, regressive, ohx, ohy, ihx, ihy = self._corr_arrays
        any_ = out_back | in_back | regressive
        sx, sy = self._sx, self._sy
        result = []
        for s, d in zip(*np.nonzero(any_), strict=True):
            result.append(
                HandleCorrection(
                    int(bi[s]),
                    int(d),
                    bool(out_back[s, d]),
                    bool(in_back[s, d]),
                    bool(regressive[s, d]),
                    (float(ohx[s, d]) / sx, float(ohy[s, d]) / sy),
                    (float(ihx[s, d]) / sx, float(ihy[s, d]) / sy),
                )
            )
        self._corrections = tuple(result)
        return self._corrections

    def __repr__(self) -> str:
        interp = self._methods[0] if len(set(self._methods[:-1] or self._methods)) == 1 else "mixed"
        kind = "scalar" if self._scalar else f"dim={self._D}"
        nm = f"name={self._name!r}, " if self._name is not None else ""
        return (
            f"Curve({nm}n_points={self._n}, {kind}, interpolation={interp!r}, "
            f"domain=({self._domain[0]!r}, {self._domain[1]!r}), pre={self._pre!r}, post={self._post!r})"
        )

    # ------------------------------------------------------------------ evaluation

    def __call__(self, x: Any, nu: int = 0) -> Any:
        """Evaluate at x (a number or an array of any shape); ``nu=1``: the first derivative.

        A number gives a float (scalar curve) or a length-D array; an array of shape s gives
        shape s (scalar curve) or s + (D,).
        """
        if nu not in (0, 1) or isinstance(nu, bool):
            raise ValueError(f"nu must be 0 or 1, got {nu!r}")
        xa = _inputs(x)
        flat = np.ascontiguousarray(xa).ravel()
        sx, sy = self._sx, self._sy
        with np.errstate(over="ignore"):  # an overflow is the ValueError below
            res = self._evaluate(flat if sx == 1.0 else flat * sx, nu)
            if sy != 1.0 or (nu and sx != 1.0):
                res *= (1.0 / sy) if nu == 0 else (sx / sy)
        # (a derivative may be infinite: a vertical tangent; a value never, at a finite input)
        if nu == 0 and not np.isfinite(res).all():
            self._refuse_overflow(flat, res)
        if self._scalar:
            res = res[:, 0]
            if xa.ndim == 0:
                return float(res[0])
            return res.reshape(xa.shape)
        if xa.ndim == 0:
            return res[0]
        return res.reshape(xa.shape + (self._D,))

    def _refuse_overflow(self, x: np.ndarray, res: np.ndarray) -> None:
        """Raise the ValueError that says at which input the value leaves the floats, and why
        (only a behaviour can take a curve there: inside its range it stays within its points
        and handles)."""
        bad = np.flatnonzero(~np.isfinite(res).all(axis=1) & np.isfinite(x))
        if not bad.size:
            return
        at = float(x[bad[0]])
        x0, x1 = self._domain
        if at < x0:
            why = f"the pre behaviour `{self._pre}` takes the curve there"
        elif at > x1:
            why = f"the post behaviour `{self._post}` takes the curve there"
        else:  # pragma: no cover - a value inside the range is bounded by the curve's numbers
            why = "inside the curve's range (please report it)"
        raise ValueError(f"the curve's value at x = {at!r} is beyond the largest float: {why}")

    def _evaluate(self, x: np.ndarray, nu: int) -> np.ndarray:
        m, D = x.size, self._D
        out = np.empty((m, D))
        if m == 0:
            return out
        if not self._built:
            self._build()
        if self._n == 1:
            out[:] = 0.0 if nu else self._Y[0]
            out[np.isnan(x)] = np.nan
            return out
        x0, x1 = self._x0, self._x1
        xmin, xmax = x.min(), x.max()
        if xmin >= x0 and (xmax <= x1 if nu == 0 else xmax < x1):
            self._core(x, out, nu, None)
            self._bound(out, nu)
            return out

        nan = np.isnan(x)
        pre = x < x0
        post = (x > x1) if nu == 0 else (x >= x1)
        xe = np.where(nan, x0, x)
        fix: list[tuple[np.ndarray, str, Any]] = []  # (indices, kind, payload)
        left: np.ndarray | None = None
        negate: np.ndarray | None = None
        L = self._L
        for is_pre, mask, behaviour in ((True, pre, self._pre), (False, post, self._post)):
            idx = np.flatnonzero(mask & ~nan)
            if idx.size == 0:
                continue
            xi = x[idx]
            if behaviour in ("constant", "gradient"):
                xe[idx] = x0 if is_pre else x1
                slope = self._slope_pre if is_pre else self._slope_post
                if behaviour == "constant" or not np.any(slope != 0):
                    if nu:
                        fix.append((idx, "set", np.zeros(D)))
                else:
                    if nu:
                        fix.append((idx, "set", slope))
                    else:
                        fix.append((idx, "gradient_pre" if is_pre else "gradient_post", (xi, slope)))
                continue
            # loops, with Ts's arithmetic (pxr/base/ts/eval.cpp, _LoopResolver::_DoExtrap)
            with np.errstate(all="ignore"):
                if is_pre:
                    q = (x0 - xi) / L
                    tr = np.trunc(q)
                    iters = np.where(tr == q, tr, tr + 1.0)
                    hop = iters
                else:
                    q = (xi - x1) / L
                    tr = np.trunc(q)
                    iters = tr + 1.0
                    hop = -iters
                xm = xi + hop * L
                if behaviour == "oscillate":
                    odd = np.fmod(hop, 2.0) != 0
                    xm = np.where(odd, x0 + (L - (xm - x0)), xm)
                    if nu:
                        if left is None or negate is None:
                            left = np.zeros(m, dtype=bool)
                            negate = np.zeros(m, dtype=bool)
                        left[idx[odd]] = True
                        negate[idx[odd]] = True
                elif behaviour == "cycle_relative" and nu == 0:
                    fix.append((idx, "add", -(hop[:, None] * self._delta[None, :])))
            badm = ~np.isfinite(xm)
            if badm.any():
                nan[idx[badm]] = True
                xm[badm] = x0
            xe[idx] = np.clip(xm, x0, x1)
        self._core(xe, out, nu, left)
        self._bound(out, nu)
        for idx, kind, payload in fix:
            if kind == "set":
                out[idx] = payload
            elif kind == "add":
                out[idx] += payload
            else:
                xi, slope = payload
                pre_side = kind == "gradient_pre"
                nz = np.flatnonzero(slope != 0)
                sub = out[np.ix_(idx, nz)]
                # Ts _ExtrapolateLinear: value - slope * (time_knot - time) (before; after, +)
                away = ((x0 - xi) if pre_side else (xi - x1))[:, None]
                step = slope[nz][None, :] * away
                if not np.isfinite(step).all():  # a slope beyond floats: the rise times the runs
                    rise, run = (self._rise_pre, self._run_pre) if pre_side else (self._rise_post, self._run_post)
                    step = np.where(np.isfinite(step), step, rise[nz][None, :] * (away / run))
                out[np.ix_(idx, nz)] = sub - step if pre_side else sub + step
        if negate is not None:
            out[negate] = -out[negate]
        if nan.any():
            out[nan] = np.nan
        return out

    def _bound(self, out: np.ndarray, nu: int) -> None:
        """Values inside the range of a scaled curve kept from rounding past the largest float
        once unscaled (the true values lie within the curve's numbers, all finite)."""
        if nu == 0 and self._ceiling is not None:
            np.clip(out, -self._ceiling, self._ceiling, out=out)

    def _search(self, x: np.ndarray, w: _Work) -> np.ndarray:
        """Cell index of each x in [x_0, x_{n-1}]: the last cell start <= x (into w.j)."""
        k = x.size
        j = w.j[:k]
        bk = self._bucket
        if bk is None:
            j[:] = np.searchsorted(self._bp, x, "right")
            j -= 1
            return j
        lo, inv, table, K = bk
        c = np.subtract(x, lo, out=w.f1[:k])
        c *= inv
        ci = w.i1[:k]
        np.copyto(ci, c, casting="unsafe")  # truncation = floor: c >= 0
        table.take(ci, mode=_CLIP, out=j)
        if K:
            nxt, tmp, ge = self._nxt, w.f1[:k], w.b1[:k]
            for _ in range(K):
                nxt.take(j, mode=_CLIP, out=tmp)
                np.greater_equal(x, tmp, out=ge)
                j += ge
        return j

    def _solve_t(self, grp: Group, j: np.ndarray, u: np.ndarray, w: _Work) -> np.ndarray:
        k = j.size
        t, tmp = w.t[:k], w.f1[:k]
        g = grp.g
        g[-1].take(j, mode=_CLIP, out=t)
        for q in range(len(g) - 2, -1, -1):
            t *= u
            t += g[q].take(j, mode=_CLIP, out=tmp)
        if grp.hard_any:
            hi = np.flatnonzero(grp.hard.take(j, mode=_CLIP))
            start = t.take(hi)  # the guess: exact at a segment's start (t = 0, f = 0)
        # two Newton steps on X(t) - x
        aj, bj, cj = (
            grp.a.take(j, mode=_CLIP, out=w.a[:k]),
            grp.b.take(j, mode=_CLIP, out=w.b[:k]),
            grp.c.take(j, mode=_CLIP, out=w.c[:k]),
        )
        du = grp.d.take(j, mode=_CLIP, out=w.d[:k])
        du -= u
        f, fp = w.f2[:k], w.f3[:k]
        with np.errstate(divide="ignore", invalid="ignore"):
            for _ in range(_NEWTON_STEPS):
                np.multiply(aj, t, out=fp)  # a t
                np.add(fp, bj, out=f)  # a t + b
                fp += f
                fp += f  # 3a t + 2b
                fp *= t
                fp += cj  # X'(t)
                f *= t
                f += cj
                f *= t
                f += du  # X(t) - x
                f /= fp
                t -= f
        np.clip(t, 0.0, 1.0, out=t)
        if grp.hard_any and hi.size:
            jj = j.take(hi)
            t[hi] = solve_monotone(
                grp.a.take(jj), grp.b.take(jj), grp.c.take(jj), grp.d.take(jj) - u.take(hi), start, 0.0, 1.0
            )
        return t

    def _core(self, x: np.ndarray, out: np.ndarray, nu: int, left: np.ndarray | None) -> None:
        """Evaluate at x in [x_0, x_{n-1}] (finite) into out (m, D), in cache-sized chunks."""
        m = x.size
        bp = self._bp
        w = _Work(min(m, _CHUNK))
        for s in range(0, m, _CHUNK):
            e = min(m, s + _CHUNK)
            k = e - s
            xc = x[s:e]
            j = self._search(xc, w)
            if left is not None:
                lc = left[s:e]
                back = lc & (j > 0) & (xc == bp.take(j))
                j -= back
            u = bp.take(j, mode=_CLIP, out=w.u[:k])
            np.subtract(xc, u, out=u)
            tmp = w.f2[:k]
            if self._P is not None:
                for d, P in enumerate(self._P):
                    dest = out[s:e, d]
                    r = w.r[:k]
                    if nu == 0:
                        P[3].take(j, mode=_CLIP, out=r)
                        r *= u
                        r += P[2].take(j, mode=_CLIP, out=tmp)
                        r *= u
                        r += P[1].take(j, mode=_CLIP, out=tmp)
                        r *= u
                        np.add(r, P[0].take(j, mode=_CLIP, out=tmp), out=dest)
                    else:
                        dest[:] = (3.0 * P[3].take(j) * u + 2.0 * P[2].take(j)) * u + P[1].take(j)
                continue
            for grp in self._groups:
                t = self._solve_t(grp, j, u, w)
                if nu:
                    dxdt = (grp.a3.take(j) * t + grp.b2.take(j)) * t + grp.c.take(j)
                for d in grp.dims:
                    Yt = self._Yt[d]
                    dest = out[s:e, d]
                    if nu == 0:
                        r = w.r[:k]
                        Yt[3].take(j, mode=_CLIP, out=r)
                        r *= t
                        r += Yt[2].take(j, mode=_CLIP, out=tmp)
                        r *= t
                        r += Yt[1].take(j, mode=_CLIP, out=tmp)
                        r *= t
                        np.add(r, Yt[0].take(j, mode=_CLIP, out=tmp), out=dest)
                    else:
                        dest[:] = self._deriv(grp, Yt, j, t, dxdt)

    @staticmethod
    def _deriv(grp: Group, Yt: tuple[np.ndarray, ...], j: np.ndarray, t: np.ndarray, dxdt: np.ndarray) -> np.ndarray:
        y3, y2, y1 = Yt[3].take(j), Yt[2].take(j), Yt[1].take(j)
        dydt = (3.0 * y3 * t + 2.0 * y2) * t + y1
        with np.errstate(divide="ignore", invalid="ignore"):
            r: np.ndarray = dydt / dxdt
            bad = np.flatnonzero(np.isnan(r))
            if bad.size:
                # 0/0 where X'(t) = Y'(t) = 0 (a handle on its point): l'Hopital
                jb, tb = j[bad], t[bad]
                a, b = grp.a.take(jb), grp.b.take(jb)
                r2 = (6.0 * y3[bad] * tb + 2.0 * y2[bad]) / (6.0 * a * tb + 2.0 * b)
                r3 = y3[bad] / a
                r[bad] = np.where(np.isnan(r2), r3, r2)
        return r
