"""The step-halving policy: search on with half the step while the converged path collides.

The energy minimum that a coarse step converges to can sit in collision
(Section 3.1's fixed step 0.1 ends with a node inside the cuboid): the
network's energy is a smooth stand-in for the obstacles, not their surface.
Halving the step lets the search move on from that minimum.  Validity is
judged by an injected ``segments_valid`` callable, so this module knows
nothing of OMPL or of any collision library.
"""

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .energy import EnergyParams, PackedObstacles
from .search import SearchOptions, SearchResult, six_direction_search

__all__ = ["RefinedSearch", "search_with_refinement"]


@dataclass
class RefinedSearch:
    """Every search of one refined run.

    Attributes
    ----------
    results : list of SearchResult
        The plain scheme's search first, then one per halving of the step.
    invalid_segments : list of int
        Segments of the last path that ``segments_valid`` rejected.
    """

    results: list[SearchResult]
    invalid_segments: list[int]

    @property
    def last(self) -> SearchResult:
        """SearchResult: the search whose path is the run's answer."""
        return self.results[-1]

    @property
    def iterations(self) -> int:
        """int: sweeps of every search together."""
        return sum(result.iterations for result in self.results)


def _invalid(segments_valid, path):
    return [int(i) for i in np.flatnonzero(~np.asarray(segments_valid(path), dtype=bool))]


def search_with_refinement(
    initial_path: ArrayLike,
    energy: PackedObstacles | Callable[[NDArray[np.float64]], ArrayLike],
    params: EnergyParams,
    options: SearchOptions,
    segments_valid: Callable[[NDArray[np.float64]], ArrayLike],
    refinements: int,
    should_stop: Callable[[], bool] | None = None,
    bounds: tuple[ArrayLike, ArrayLike] | None = None,
) -> RefinedSearch:
    """Six-direction search, then up to ``refinements`` searches with half the step while the path collides.

    Parameters
    ----------
    initial_path : (m, n) float
    energy : PackedObstacles or callable
        As for :func:`~sds_ompl.core.search.six_direction_search`.
    params : EnergyParams
    options : SearchOptions
        The first search's options; each refinement halves ``step``, drops
        node reduction (the path already has its full node count) and gets
        what is left of ``max_iterations``.
    segments_valid : callable
        ``(m, n) float -> (m - 1,) bool``: which segments of a path are free.
    refinements : int
        0 gives the plain scheme.
    should_stop : callable or None
        Checked between sweeps and before each refinement.
    bounds : (low, high) or None
        The search's bounds (see :func:`~sds_ompl.core.search.six_direction_search`).

    Returns
    -------
    refined : RefinedSearch
    """
    result = six_direction_search(initial_path, energy, params, options, should_stop=should_stop, bounds=bounds)
    results = [result]
    invalid = _invalid(segments_valid, result.path)
    for _ in range(refinements):
        if not invalid or result.status == "terminated" or (should_stop is not None and should_stop()):
            break
        budget = options.max_iterations - sum(r.iterations for r in results)
        if budget < 1:
            break
        options = replace(options, step=options.step / 2, node_reduction=False, max_iterations=budget)
        result = six_direction_search(result.path, energy, params, options, should_stop=should_stop, bounds=bounds)
        results.append(result)
        invalid = _invalid(segments_valid, result.path)
    return RefinedSearch(results, invalid)
