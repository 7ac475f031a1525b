"""Polylines as arrays: the input check, the paper's straight line, resampling and length."""

import functools
import math

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["check_points", "straight_line", "resample_path", "path_length"]


def check_points(points: ArrayLike, dimension: int | None = 3) -> NDArray[np.float64]:
    """Return ``points`` as a float array of shape ``(n, dimension)``.

    Parameters
    ----------
    points : (n, d) or (d,) float
    dimension : int or None
        Expected number of coordinates ``d``; ``None`` accepts any ``d >= 1``.

    Returns
    -------
    points : (n, d) float

    Raises
    ------
    ValueError
        When the array cannot be read as points of that dimension.
    """
    points = np.asarray(points, dtype=float)
    if points.ndim == 1:
        points = points[None, :]
    expected = points.shape[-1] if dimension is None else dimension
    if points.ndim != 2 or points.shape[1] != expected or expected < 1:
        raise ValueError(f"points must have shape (n, {'d' if dimension is None else dimension}), got {points.shape}")
    return points


def straight_line(start: ArrayLike, goal: ArrayLike, nodes: int) -> NDArray[np.float64]:
    """The paper's initial path: ``nodes`` evenly spaced points (Section 2.2).

    Parameters
    ----------
    start, goal : (d,) float
    nodes : int
        Number of nodes ``s + 1`` (at least 2).

    Returns
    -------
    path : (nodes, d) float
    """
    if nodes < 2:
        raise ValueError(f"nodes must be >= 2, got {nodes}")
    fractions, complements = _fractions(int(nodes))
    line: NDArray[np.float64] = complements * np.asarray(start, dtype=float) + fractions * np.asarray(goal, dtype=float)
    return line


@functools.lru_cache(maxsize=16)
def _fractions(nodes: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """((nodes, 1), (nodes, 1)) read-only: ``t`` of ``np.linspace(0, 1, nodes)`` and ``1 - t``, kept (a planner
    asks for the same count every solve, and linspace costs as much as the rest of the line)."""
    fractions = np.linspace(0.0, 1.0, nodes)[:, None]
    complements = 1.0 - fractions
    fractions.flags.writeable = complements.flags.writeable = False
    return fractions, complements


def resample_path(path: ArrayLike, nodes: int) -> NDArray[np.float64]:
    """Resample a polyline to ``nodes`` points evenly spaced along its length.

    Parameters
    ----------
    path : (m, d) float
        At least two waypoints.
    nodes : int

    Returns
    -------
    resampled : (nodes, d) float
        Same first and last point; every resampled point lies on ``path``.
    """
    path = np.ascontiguousarray(path, dtype=float)
    if path.ndim != 2 or len(path) < 2:
        raise ValueError("a path needs at least 2 waypoints")
    if nodes < 2:
        raise ValueError(f"nodes must be >= 2, got {nodes}")
    resampled: NDArray[np.float64] = _resample(path, int(nodes))
    return resampled


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _resample(path: NDArray[np.float64], nodes: int) -> NDArray[np.float64]:
    # Compiled because the search resamples between its coarse-to-fine levels, where numpy's ten calls cost
    # as much as a sweep.  It rounds as np.linspace and np.interp do (the same targets, the same slope
    # formula), so it returns their values to the bit: the paper's schemes are chaotic enough near ties that
    # a last-bit difference in a resampled path changes their sweep counts.
    count, dimension = path.shape
    arc = np.zeros(count)
    for i in range(1, count):
        squared = 0.0
        for axis in range(dimension):
            d = path[i, axis] - path[i - 1, axis]
            squared += d * d
        arc[i] = arc[i - 1] + math.sqrt(squared)
    resampled = np.empty((nodes, dimension))
    total = arc[count - 1]
    spacing = total / (nodes - 1)
    segment = 0
    for k in range(nodes):
        target = k * spacing if k < nodes - 1 else total
        while segment < count - 2 and arc[segment + 1] <= target:
            segment += 1
        if target >= total or total == 0.0:
            resampled[k] = path[count - 1] if total > 0.0 else path[0]
            continue
        run = arc[segment + 1] - arc[segment]
        for axis in range(dimension):
            slope = (path[segment + 1, axis] - path[segment, axis]) / run
            resampled[k, axis] = slope * (target - arc[segment]) + path[segment, axis]
    resampled[0] = path[0]
    return resampled


def path_length(path: ArrayLike) -> float:
    """float: Euclidean length of a polyline ``(m, d)``."""
    path = np.atleast_2d(np.asarray(path, dtype=float))
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
