"""The distance between two line segments in closed form, vectorised (capsule to capsule: minus both radii)."""

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core.tolerances import TOL

__all__ = ["segment_segment_distances"]


def segment_segment_distances(
    p0: ArrayLike, p1: ArrayLike, q0: ArrayLike, q1: ArrayLike
) -> NDArray[np.float64]:
    """(...,) float: the least distance between segments ``p0 p1`` and ``q0 q1``, each end point (..., 3).

    The closest points ``p0 + s d1`` and ``q0 + t d2`` minimise ``|r + s d1 - t d2|`` over the unit
    square: ``s`` from the unconstrained minimum (``(b f - c e) / (a e - b^2)``, or 0 for parallel
    segments) clamped to [0, 1], then ``t`` best for that ``s`` clamped, then ``s`` again best for that
    ``t`` clamped (Ericson, *Real-Time Collision Detection*, 5.1.9: when ``t`` needs no clamping, the
    second ``s`` is the first).  Segments of no length (points) work.
    """
    p0, p1, q0, q1 = (np.asarray(value, dtype=float) for value in (p0, p1, q0, q1))
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e = np.einsum("...i,...i", d1, d1), np.einsum("...i,...i", d2, d2)
    b, c, f = np.einsum("...i,...i", d1, d2), np.einsum("...i,...i", d1, r), np.einsum("...i,...i", d2, r)
    point_p, point_q = a <= TOL.parallel, e <= TOL.parallel  # a segment of (nearly) no length is a point
    with np.errstate(divide="ignore", invalid="ignore"):
        denominator = a * e - b * b  # zero for parallel segments: any s is as good, take 0
        s = np.where(denominator > TOL.parallel * a * e, np.clip((b * f - c * e) / denominator, 0.0, 1.0), 0.0)
        s = np.where(point_p, 0.0, s)
        t = np.where(point_q, 0.0, np.clip((b * s + f) / np.where(point_q, 1.0, e), 0.0, 1.0))
        s = np.where(point_p, 0.0, np.clip((b * t - c) / np.where(point_p, 1.0, a), 0.0, 1.0))
    gap = r + s[..., None] * d1 - t[..., None] * d2
    return np.sqrt(np.einsum("...i,...i", gap, gap))
