"""Polyline helpers shared by the energy model, the search and the planners."""

import numpy as np

from .shapes import check_points

__all__ = ["straight_line", "resample_path", "path_length"]


def straight_line(start, goal, nodes):
    """The paper's initial path: ``nodes`` evenly spaced points (Section 2.2).

    Parameters
    ----------
    start, goal : (3,) float
    nodes : int
        Number of nodes ``s + 1`` (at least 2).

    Returns
    -------
    path : (nodes, 3) float
    """
    if nodes < 2:
        raise ValueError(f"nodes must be >= 2, got {nodes}")
    fractions = np.linspace(0.0, 1.0, nodes)[:, None]
    return (1.0 - fractions) * np.asarray(start, dtype=float) + fractions * np.asarray(goal, dtype=float)


def resample_path(path, nodes):
    """Resample a polyline to ``nodes`` points evenly spaced along its length.

    Parameters
    ----------
    path : (m, 3) float
        At least two waypoints.
    nodes : int

    Returns
    -------
    resampled : (nodes, 3) float
        Same first and last point; every resampled point lies on ``path``.
    """
    path = check_points(path)
    if len(path) < 2:
        raise ValueError("a path needs at least 2 waypoints")
    if nodes < 2:
        raise ValueError(f"nodes must be >= 2, got {nodes}")
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    if arc[-1] == 0.0:
        return np.repeat(path[:1], nodes, axis=0)
    targets = np.linspace(0.0, arc[-1], nodes)
    return np.column_stack([np.interp(targets, arc, path[:, axis]) for axis in range(3)])


def path_length(path):
    """float: Euclidean length of a polyline ``(m, 3)``."""
    path = check_points(path)
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
