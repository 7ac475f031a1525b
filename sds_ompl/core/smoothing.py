"""A final smoothing pass for a valid path: shortcuts that keep the path's clearance.

SDS moves nodes along the coordinate axes, so its paths are staircases: OMPL's smoothness measure is
large, and the path is longer than it need be.  :func:`shortcut_keeping_clearance` replaces runs of
nodes by straight segments, greedily from the start, taking the farthest node that a straight segment
reaches (1) with every segment valid and (2) with a clearance no smaller than the smallest clearance of
the segments it replaces.  So the smoothed path is never closer to the obstacles than the path was
where it was replaced, and never invalid; it is no longer the energy's minimiser, only near it.
"""

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .paths import check_points

__all__ = ["CHUNK", "shortcut_keeping_clearance"]

#: Shortcut ends tried per batch of segment distances, from the farthest node back.
CHUNK = 8


def shortcut_keeping_clearance(
    path: ArrayLike,
    segment_clearance: Callable[[NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64]],
    segments_valid: Callable[[NDArray[np.float64]], NDArray[np.bool_]],
) -> NDArray[np.float64]:
    """Shortcut a valid path without lowering its clearance where it is shortcut.

    Parameters
    ----------
    path : (m, n) float
        A valid path (every segment accepted by ``segments_valid``).
    segment_clearance : callable
        ``(starts (k, n), ends (k, n)) -> (k,)``: each segment's minimum distance to the obstacles.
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
    own = segment_clearance(path[:-1], path[1:])
    valid = np.asarray(segments_valid(path), dtype=bool)
    if not valid.all():
        return path.copy()
    kept, i, last = [0], 0, len(path) - 1
    while i < last:
        # a shortcut i -> end replaces segments i .. end-1: it must keep their smallest clearance
        budget = np.minimum.accumulate(own[i:last])  # budget[k]: for the shortcut to node i + 1 + k
        j = i + 1
        ends = np.arange(last, i + 1, -1)  # the farthest first, in chunks: long shortcuts are found at once
        for chunk in np.array_split(ends, max(1, len(ends) // CHUNK)):
            reach = segment_clearance(np.repeat(path[i][None], len(chunk), axis=0), path[chunk])
            passing = chunk[reach >= budget[chunk - i - 1]]
            found = next((int(end) for end in passing if segments_valid(path[[i, end]])[0]), None)
            if found is not None:  # the motion validator has the last word
                j = found
                break
        kept.append(j)
        i = j
    return path[kept]
