"""The interpolation method of each point and of each segment of a curve: the one place that
reads a curve's `interpolation` (a curve-wide name, a table of one per point, or none) into
them. Point i's method governs segment i, from point i to i + 1; the last point's is never used
(docs/curves.md#curves-in-files). Names are as written: judging them is the rules' job.
"""

from __future__ import annotations

from collections.abc import Sequence

from .constants import DEFAULT_INTERPOLATION


def point_methods(interpolation: str | Sequence[str] | None, n: int) -> list[str]:
    """The method of each of the n points: a curve-wide name at every point, a table as
    written (n entries in a valid curve), the default where the curve gives none."""
    if interpolation is None:
        return [DEFAULT_INTERPOLATION] * n
    if isinstance(interpolation, str):
        return [interpolation] * n
    return list(interpolation)


def segment_methods(interpolation: str | Sequence[str] | None, n: int) -> list[str]:
    """The method of each of the n - 1 segments of a curve of n points (none for one point)."""
    return point_methods(interpolation, n)[: max(n - 1, 0)]


__all__ = ["point_methods", "segment_methods"]
