"""A final smoothing pass for a valid path: shortcuts that keep the path's clearance.

SDS moves nodes along the coordinate axes, so its paths are staircases: OMPL's smoothness measure is
large, and the path is longer than it need be.  :func:`shortcut_keeping_clearance` replaces runs of
nodes by straight segments, greedily from the start, taking the farthest of a geometric ladder of nodes
ahead (the next, then ever farther by :data:`LADDER_GROWTH`, and the goal) that a straight segment
reaches (1) valid and (2) no nearer to the obstacles than the nearest node of the run it replaces (so no
nearer than the run's segments, each of which ends at one of those nodes); then again over the kept
nodes, up to :data:`PASSES` times.  One batch of exact segment distances per shortcut, so a 100-node path
costs about as many batches as it keeps nodes.  The smoothed path is never invalid and never closer to
the obstacles than the path was where it was replaced; it is no longer the energy's minimiser, only near
it.
"""

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .paths import check_points

__all__ = ["LADDER_GROWTH", "PASSES", "SCOPES", "shortcut_keeping_clearance"]

#: What a shortcut must keep: the clearance of the run it replaces, or the whole path's minimum.
SCOPES = ("run", "path")

#: Ratio between successive shortcut ends tried from a node (in nodes ahead): 1, 2, 3, 4, 5, 6, 7, 9, 12, ...
#: On the `sds` paths of the 22 scenes of ``benchmarks/sds_vs_peers.py`` (one pass), 1.1 gave a median
#: smoothness of 0.0066 against 0.0051 for 1.25, in the same time (0.86 ms a path).
LADDER_GROWTH = 1.25
#: Passes over the path (each over the previous pass's nodes): on the 22 scenes of ``sds_vs_peers.py`` a second
#: pass lowered the median smoothness from 0.0051 to 0.0037 for 0.15 ms; a third rarely removes a node.
PASSES = 3


def _ladder(longest: int) -> NDArray[np.float64]:
    """(k,) int: node offsets tried as shortcut ends, a geometric ladder 1, 2, 3, ... up to ``longest``."""
    ladder: NDArray[np.float64] = np.unique(
        np.round(LADDER_GROWTH ** np.arange(int(np.log(longest) / np.log(LADDER_GROWTH)) + 2)))
    return ladder


def shortcut_keeping_clearance(
    path: ArrayLike,
    node_clearance: Callable[[NDArray[np.float64]], NDArray[np.float64]],
    segments_reach: Callable[[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]], NDArray[np.bool_]],
    segments_valid: Callable[[NDArray[np.float64]], NDArray[np.bool_]],
    *,
    scope: str,
    segment_clearance: Callable[[NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64]] | None = None,
) -> NDArray[np.float64]:
    """Shortcut a valid path without lowering its clearance where it is shortcut, or anywhere below its own.

    ``scope="run"``: a shortcut from node ``i`` to node ``j`` must stay at least as far from the obstacles
    as the nearest of the nodes ``i .. j``: never nearer than the segments it replaces, whose distance is
    at most their end nodes'.  ``scope="path"``: every shortcut must stay at least as far as the path's
    own minimum clearance over its segments, so the smoothed path's minimum clearance is never below the
    path's; shortcuts may then pass nearer to an obstacle than the part they replace did, down to that
    minimum, which leaves fewer and longer segments (on the 22 scenes of ``sds_vs_peers.py``, median
    smoothness 0.0019 against 0.0037 for ``"run"``).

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
    scope : {"run", "path"}
        Required: the two rules differ (``SDSSmoothing(scope=True)`` means ``"path"``).
    segment_clearance : callable or None
        ``(starts (k, n), ends (k, n)) -> (k,)``: each segment's minimum distance to the obstacles; needed
        for ``scope="path"`` (asked only for the segments that the node distances cannot rule out).

    Returns
    -------
    smoothed : (p, n) float
        A subsequence of ``path`` with the same end points; ``path`` itself when it is invalid.
    """
    if scope not in SCOPES:
        raise ValueError(f"scope must be one of {SCOPES}, got {scope!r}")
    if scope == "path" and segment_clearance is None:
        raise ValueError('scope="path" needs segment_clearance, the segments\' exact distances')
    path = check_points(path, dimension=None)
    if len(path) < 3:
        return path.copy()
    valid = np.asarray(segments_valid(path), dtype=bool)
    if not valid.all():
        return path.copy()
    nodes = np.asarray(node_clearance(path), dtype=float)
    if scope == "path":
        assert segment_clearance is not None  # refused above without one
        nodes = np.full(len(path), _path_minimum(path, nodes, segment_clearance))
    for _ in range(PASSES):
        kept = _shortcut_ends(path, nodes, segments_reach, None)
        if not np.asarray(segments_valid(path[kept]), dtype=bool).all():
            # the motion validator has the last word: where it refuses a shortcut, ask it at every choice
            kept = _shortcut_ends(path, nodes, segments_reach, segments_valid)
        if len(kept) == len(path) or len(kept) < 3:
            return path[kept]
        # The kept nodes are nodes of the path, so a later pass's budgets are nodes' distances again (or the
        # first path's minimum): it never comes nearer than the first path's segments there (or anywhere).
        path, nodes = path[kept], nodes[kept]
    return path


def _path_minimum(path: NDArray[np.float64], nodes: NDArray[np.float64],
                  segment_clearance: Callable[[NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64]]
                  ) -> float:
    """float: the path's minimum distance over its segments, asking only for segments that could be below it.

    The distance is 1-Lipschitz, so a segment of length ``l`` between nodes at distances ``a`` and ``b``
    stays at least ``(a + b - l) / 2`` away; the nearest node is an upper bound of the minimum.
    """
    lengths = np.linalg.norm(np.diff(path, axis=0), axis=1)
    lower = 0.5 * (nodes[:-1] + nodes[1:] - lengths)
    nearest_node = float(nodes.min())
    candidates = np.flatnonzero(lower < nearest_node)
    if not len(candidates):
        return nearest_node
    exact = np.asarray(segment_clearance(path[candidates], path[candidates + 1]), dtype=float)
    return min(nearest_node, float(exact.min()))


def _shortcut_ends(
    path: NDArray[np.float64],
    nodes: NDArray[np.float64],
    segments_reach: Callable[[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]], NDArray[np.bool_]],
    segments_valid: Callable[[NDArray[np.float64]], NDArray[np.bool_]] | None,
) -> list[int]:
    """list of int: the kept nodes, each the farthest ladder end from the last whose shortcut keeps its budget."""
    last = len(path) - 1
    ladder = _ladder(last)
    kept, i = [0], 0
    while i < last:
        ahead = last - i
        ends = i + np.append(ladder[ladder < ahead], ahead).astype(np.int64)
        budget = np.minimum.accumulate(nodes[i:])[ends - i]  # the nearest node of each run i .. end
        starts = np.broadcast_to(path[i], (len(ends), path.shape[1]))
        reaching = ends[np.asarray(segments_reach(starts, path[ends], budget), dtype=bool)][::-1]  # farthest first
        # the next node is always a valid end: its segment is the path's own
        j = next((int(end) for end in reaching
                  if end == i + 1 or segments_valid is None or segments_valid(path[[i, end]])[0]), i + 1)
        kept.append(j)
        i = j
    return kept
