"""The repair policy: search on from a converged path that collides, until it does not.

The energy minimum that a search converges to can sit in collision
(Section 3.1's fixed step 0.1 ends with a node inside the cuboid): the
network's energy is a smooth stand-in for the obstacles, not their surface.
Each repair searches on from that minimum either with a heavier collision
weight (``repair="weight"``: ``w_c`` times :data:`REPAIR_WEIGHT_FACTOR`,
the default) or with half the step (``repair="step"``).  Only the nodes
near the colliding segments start moving (the rest of the path has
converged, and a node joins in as soon as a neighbour moves).  Validity
is judged by an injected ``segments_valid`` callable, so this module knows
nothing of OMPL or of any collision library.
"""

import functools
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .energy import EnergyParams, PackedObstacles
from .search import SearchOptions, SearchResult, six_direction_search

__all__ = ["REPAIR_RADIUS", "REPAIR_WEIGHT_FACTOR", "REPAIRS", "RepairedSearch", "search_with_repairs",
           "warm_check_kernels"]

#: The ways to repair a colliding minimum, see the module text.
REPAIRS = ("weight", "step")
#: Collision weight factor of each ``"weight"`` repair.  ``benchmarks/sds_search_schemes.py`` (22 scenes,
#: search and repairs alone): with 25 then 100 nodes, halving the step took 0.42 ms median, 0.53 ms mean,
#: 1.99 ms at most and left a median clearance of 0.135; four times the weight 0.32/0.40/0.88 ms and 0.168;
#: both solved all 22.
REPAIR_WEIGHT_FACTOR = 4.0

#: Nodes on either side of a colliding segment that a repair starts moving.  Tried on the 22 scenes of
#: ``benchmarks/sds_vs_peers.py`` with step halving: 2 gave the lowest median solve time; 5, or every node,
#: cost 1.3-1.4x as much and solved the same scenes.
REPAIR_RADIUS = 2


@dataclass
class RepairedSearch:
    """Every search of one repaired run.

    Attributes
    ----------
    results : list of SearchResult
        The first search, then one per repair; after a retry without
        coarse levels, that search and its repairs.
    invalid_segments : list of int
        Segments of the last path that ``segments_valid`` rejected.
    search_seconds : list of float
        Wall time of each search in ``results``.
    check_seconds : float
        Wall time of every ``segments_valid`` call together.
    """

    results: list[SearchResult]
    invalid_segments: list[int]
    search_seconds: list[float] = field(default_factory=list)
    check_seconds: float = 0.0

    @property
    def last(self) -> SearchResult:
        """SearchResult: the search whose path is the run's answer."""
        return self.results[-1]

    @property
    def iterations(self) -> int:
        """int: sweeps of every search together."""
        return sum(result.iterations for result in self.results)


def _near(segments, nodes):
    """(nodes,) bool: the nodes within :data:`REPAIR_RADIUS` of any of ``segments`` (segment i joins nodes i, i + 1)."""
    near = np.zeros(nodes, dtype=bool)
    for segment in segments:
        near[max(segment - REPAIR_RADIUS, 0):segment + REPAIR_RADIUS + 2] = True
    return near


class _SegmentChecks:
    """``segments_valid`` asked only for the segments a path changed since the last check of the run.

    A repair moves the nodes near the collisions and leaves the rest bit for bit as they were, so the
    segments between unmoved nodes keep their verdicts; with a Python checker, checking them again cost
    more than the repair's search (a 7-D box, 58 of 140 ms).  A segment is checked again when either of its
    nodes changed; consecutive ones go to ``segments_valid`` as one polyline.
    """

    def __init__(self, segments_valid):
        self.segments_valid, self.path, self.valid = segments_valid, None, None

    def invalid(self, path):
        path = np.ascontiguousarray(path, dtype=float)
        if self.path is None or self.path.shape != path.shape:
            valid = np.asarray(self.segments_valid(path), dtype=bool).copy()
        else:
            valid = self.valid.copy()
            runs = np.empty((len(path), 2), dtype=np.int64)
            for first, end in runs[:_stale_runs(path, self.path, runs)].tolist():
                valid[first:end] = np.asarray(self.segments_valid(path[first:end + 1]), dtype=bool)
        self.path, self.valid = path.copy(), valid
        return np.flatnonzero(~valid).tolist()


def warm_check_kernels(path: ArrayLike) -> None:
    """Load the compiled helper of a repair's re-check (numba reads its disk cache at its first call, which
    would otherwise fall inside the first solve that repairs); ``path`` (m, n) is any polyline."""
    path = np.ascontiguousarray(path, dtype=float)
    _stale_runs(path, path, np.empty((len(path), 2), dtype=np.int64))


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _stale_runs(path, previous, runs):
    """Write the runs ``[first, end)`` of consecutive segments with a moved end (path against ``previous``,
    both (m, n)) into ``runs``; returns their count.  Compiled: numpy's six calls cost as much as a repair's
    check of the few segments it changed."""
    count, open_run = 0, False
    moved_before = False
    for i in range(path.shape[0]):
        moved = False
        for axis in range(path.shape[1]):
            if path[i, axis] != previous[i, axis]:
                moved = True
                break
        if i > 0:
            stale = moved or moved_before
            if stale and not open_run:
                runs[count, 0], open_run = i - 1, True
            elif not stale and open_run:
                runs[count, 1], open_run = i - 1, False
                count += 1
        moved_before = moved
    if open_run:
        runs[count, 1] = path.shape[0] - 1
        count += 1
    return count


@functools.lru_cache(maxsize=256)
def _replaced(value, **changes):
    """``dataclasses.replace`` of frozen options or parameters, kept: each replace validates them again, and a
    repaired solve asks for the same few, solve after solve."""
    return replace(value, **changes)


class _Clock:
    """Wall time of the searches and of the validity checks of one repaired run."""

    def __init__(self):
        self.search_seconds, self.check_seconds = [], 0.0

    def search(self, *args, **kwargs):
        started = time.perf_counter()
        result = six_direction_search(*args, **kwargs)
        self.search_seconds.append(time.perf_counter() - started)
        return result

    def invalid(self, checks, path):
        started = time.perf_counter()
        invalid = checks.invalid(path)
        self.check_seconds += time.perf_counter() - started
        return invalid


def search_with_repairs(
    initial_path: ArrayLike,
    energy: PackedObstacles | Callable[[NDArray[np.float64]], ArrayLike],
    params: EnergyParams,
    options: SearchOptions,
    segments_valid: Callable[[NDArray[np.float64]], ArrayLike],
    refinements: int,
    should_stop: Callable[[], bool] | None = None,
    bounds: tuple[ArrayLike, ArrayLike] | None = None,
    retry_without_coarse: bool = False,
    repair: str = "weight",
) -> RepairedSearch:
    """Six-direction search, then up to ``refinements`` repairs while the path collides.

    With ``retry_without_coarse``, a coarse-to-fine search whose path still
    collides after its repairs is followed by the full-count search from
    the same initial path, with its own refinements: coarse levels can settle
    at a saddle of the energy that the full count passes (a straight line
    through the middle of a symmetric obstacle).

    Parameters
    ----------
    initial_path : (m, n) float
    energy : PackedObstacles or callable
        As for :func:`~sds_ompl.core.search.six_direction_search`.
    params : EnergyParams
    options : SearchOptions
        The first search's options; each repair drops node reduction and
        coarse levels (the path already has its full node count) and gets
        what is left of ``max_iterations``.
    segments_valid : callable
        ``(m, n) float -> (m - 1,) bool``: which segments of a path are free.
    refinements : int
        0 gives the plain scheme.
    should_stop : callable or None
        Checked between sweeps and before each refinement.
    bounds : (low, high) or None
        The search's bounds (see :func:`~sds_ompl.core.search.six_direction_search`).
    retry_without_coarse : bool
        See above; without coarse levels in ``options`` it changes nothing.
    repair : {"weight", "step"}
        Each repair multiplies the collision weight by :data:`REPAIR_WEIGHT_FACTOR` (the step stays), or
        halves the step (the weight stays).  Either way the energy is the paper's network; a weight repair
        returns a minimum of it with the heavier weight, reached from the nodes near the collisions.

    Returns
    -------
    refined : RepairedSearch
    """
    if repair not in REPAIRS:
        raise ValueError(f"repair must be one of {REPAIRS}, got {repair!r}")
    attempts = [options]
    if retry_without_coarse and options.coarse_nodes:
        attempts.append(_replaced(options, coarse_nodes=()))
    results: list[SearchResult] = []
    clock = _Clock()
    for attempt in attempts:
        if results and (results[-1].status == "terminated" or (should_stop is not None and should_stop())):
            break
        budget = options.max_iterations - sum(r.iterations for r in results)
        if budget < 1:
            break
        if budget != attempt.max_iterations:
            attempt = _replaced(attempt, max_iterations=budget)
        result = clock.search(initial_path, energy, params, attempt, should_stop=should_stop, bounds=bounds)
        results.append(result)
        checks = _SegmentChecks(segments_valid)
        invalid = clock.invalid(checks, result.path)
        step_options, repair_params = None, params
        for _ in range(refinements):
            if not invalid or result.status == "terminated" or (should_stop is not None and should_stop()):
                break
            if step_options is None:
                step_options = _replaced(attempt, node_reduction=False, coarse_nodes=())
            budget = options.max_iterations - sum(r.iterations for r in results)
            if budget < 1:
                break
            if repair == "step":
                step_options = _replaced(step_options, step=step_options.step / 2, max_iterations=budget)
            else:
                step_options = _replaced(step_options, max_iterations=budget)
                repair_params = _replaced(
                    repair_params, collision_weight=repair_params.collision_weight * REPAIR_WEIGHT_FACTOR
                )
            result = clock.search(result.path, energy, repair_params, step_options, should_stop=should_stop,
                                  bounds=bounds, moving_nodes=_near(invalid, len(result.path)), warm_start=result)
            results.append(result)
            invalid = clock.invalid(checks, result.path)
        if not invalid:
            break
    return RepairedSearch(results, invalid, clock.search_seconds, clock.check_seconds)
