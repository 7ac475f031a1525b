"""A final smoothing pass for a valid path: shortcuts that keep the path's clearance.

SDS moves nodes along the coordinate axes, so its paths are staircases: OMPL's smoothness measure is
large, and the path is longer than it need be.  :func:`shortcut_keeping_clearance` replaces runs of
nodes by straight segments, greedily from the start, taking the farthest of a geometric ladder of nodes
ahead (the next, then ever farther by :data:`LADDER_GROWTH`, and the goal) that a straight segment
reaches (1) valid and (2) with a clearance no smaller than the smallest clearance of the segments it
replaces.  One batch of exact segment distances per shortcut, so a 100-node path costs about as many
batches as it keeps nodes.  So the smoothed path is never closer to the obstacles than the path was
where it was replaced, and never invalid; it is no longer the energy's minimiser, only near it.
"""

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .paths import check_points

__all__ = ["LADDER_GROWTH", "shortcut_keeping_clearance"]

#: Ratio between successive shortcut ends tried from a node (in nodes ahead): 1, 2, 3, 4, 5, 6, 8, 10, 12, ...
#: Measured on the 22 scenes of ``benchmarks/sds_vs_peers.py`` against trying every end: the same median
#: smoothness ratio class, a fifth of the distance batches.
LADDER_GROWTH = 1.25


def _ladder(ahead):
    """Node offsets 1 .. ahead tried as shortcut ends: a geometric ladder, ``ahead`` itself last."""
    steps = np.unique(np.round(LADDER_GROWTH ** np.arange(int(np.log(ahead) / np.log(LADDER_GROWTH)) + 2)))
    return np.append(steps[steps < ahead], ahead).astype(np.int64)


def shortcut_keeping_clearance(
    path: ArrayLike,
    node_clearance: Callable[[NDArray[np.float64]], NDArray[np.float64]],
    segments_reach: Callable[[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]], NDArray[np.bool_]],
    segments_valid: Callable[[NDArray[np.float64]], NDArray[np.bool_]],
) -> NDArray[np.float64]:
    """Shortcut a valid path without lowering its clearance where it is shortcut.

    A shortcut from node ``i`` to node ``j`` must stay at least as far from the obstacles as the nearest of
    the nodes ``i .. j``: never nearer than the segments it replaces, whose distance is at most their end
    nodes'.

    Parameters
    ----------
    path : (m, n) float
        A valid path (every segment accepted by ``segments_valid``).
    node_clearance : callable
        ``(m, n) -> (m,)``: each point's distance to the obstacles.
    segments_reach : callable
        ``(starts (k, n), ends (k, n), thresholds (k,)) -> (k,) bool``: whether each segment's minimum
        distance to the obstacles is at least its threshold.
    segments_valid : callable
        ``(m, n) -> (m - 1,) bool``: which segments of a polyline are valid (the motion validator).

    Returns
    -------
    smoothed : (p, n) float
        A subsequence of ``path`` with the same end points; ``path`` itself when it is invalid.
    """
    path = check_points(path, dimension=None)
    if len(path) < 3:
        return path.copy()
    valid = np.asarray(segments_valid(path), dtype=bool)
    if not valid.all():
        return path.copy()
    nodes = np.asarray(node_clearance(path), dtype=float)
    kept, i, last = [0], 0, len(path) - 1
    while i < last:
        ends = i + _ladder(last - i)
        budget = np.minimum.accumulate(nodes[i:])[ends - i]  # the nearest node of each run i .. end
        reaching = ends[np.asarray(segments_reach(np.repeat(path[i][None], len(ends), axis=0), path[ends], budget))]
        # the motion validator has the last word; the next node is always a valid end
        j = next((int(end) for end in reaching[::-1] if end == i + 1 or segments_valid(path[[i, end]])[0]), i + 1)
        kept.append(j)
        i = j
    return path[kept]
