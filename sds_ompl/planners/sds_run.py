"""What one ``SDS.solve()`` did: :class:`SDSRun`, the planner's ``last_run``."""

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..core.search_options import SearchResult

__all__ = ["RETURNED", "TIME_SPLIT", "SDSRun"]

#: The parts of :attr:`SDSRun.time_split`, in seconds: the first search from the straight line, the repairs after
#: it, the motion validator's checks of their paths, and the fallback planner with the refinement of its path
#: (everything of a run that falls back after its own search failed); ``total`` is the whole ``plan``.
TIME_SPLIT = ("search", "repairs", "checks", "fallback", "total")

#: What :attr:`SDSRun.returned` can say: the whole searched path (exact), its valid part from the start
#: (approximate), a seed (or fallback) planner's path with its energy lowered, that path as it came (refining did
#: not give a valid path of no higher energy), the start alone (it satisfies the goal), or nothing.
RETURNED = ("search", "prefix", "refined", "seed", "start", "none")


@dataclass
class SDSRun:
    """One solve of an :class:`~sds_ompl.planners.SDS`.

    Attributes
    ----------
    returned : str
        Which path was returned, one of :data:`RETURNED`.
    path : (m, n) float or None
        The path returned.
    results : list of SearchResult
        Every search of the run, the first (from the straight line, the seed path, or the seed planner's
        path) first; each keeps its full path, collisions and all.
    invalid_segments : list of int
        Segments of the last search's path that the motion validator rejected.
    seed_path : (m, n) float or None
        The seed (or fallback) planner's valid path.
    used_fallback : bool
        The search from the straight line failed and the fallback planner ran, whether or not it found a
        path (it did when :attr:`returned` is ``refined`` or ``seed``; otherwise the search's own answer was
        returned); its time, refinement included, is ``time_split["fallback"]`` either way.
    unsmoothed_path : (m, n) float or None
        With smoothing: the exact path before the smoothing pass.
    time_split : dict of str to float
        Seconds by part (see :data:`TIME_SPLIT`); what ``total`` has beyond the parts is the planner's own
        Python (goals, states, smoothing, solution paths).
    collision_weight : float
        The planner's ``w_c``, with which :attr:`final_energy` scores the last path (a weight repair's
        search minimises a heavier one).
    """

    returned: str = "none"
    path: NDArray[np.float64] | None = None
    results: list[SearchResult] = field(default_factory=list)
    invalid_segments: list[int] = field(default_factory=list)
    seed_path: NDArray[np.float64] | None = None
    used_fallback: bool = False
    unsmoothed_path: NDArray[np.float64] | None = None
    time_split: dict[str, float] = field(default_factory=lambda: dict.fromkeys(TIME_SPLIT, 0.0))
    collision_weight: float = 0.0

    @property
    def result(self) -> SearchResult | None:
        """SearchResult or None: the last search (the last repair's, if any)."""
        return self.results[-1] if self.results else None

    @property
    def iterations(self) -> int | None:
        """int or None: sweeps of every search of the run."""
        return sum(result.iterations for result in self.results) if self.results else None

    @property
    def refinements_used(self) -> int | None:
        """int or None: searches after the first (repairs, and a retry without coarse levels)."""
        return len(self.results) - 1 if self.results else None

    @property
    def initial_energy(self) -> float | None:
        """float or None: total energy of the first search's initial path."""
        return self.results[0].initial_energy if self.results else None

    @property
    def energy_history(self) -> NDArray[np.float64] | None:
        """(k,) float or None: total energy after each sweep, every search of the run appended.

        Each search's rows use its own collision weight (a weight repair's is heavier, a coarse level's
        scaled); a later search's first row (its starting path, the one before's last) is not repeated.  A
        culled search records no ``E`` per sweep: its rows are NaN, and its ``L`` per sweep is in
        ``results[k].path_energy``.
        """
        if not self.results:
            return None
        return np.concatenate([self.results[0].total_energy] + [r.total_energy[1:] for r in self.results[1:]])

    @property
    def final_energy(self) -> float | None:
        """float or None: total energy of the last search's path (valid or not) with the planner's weight."""
        result = self.result
        if result is None:
            return None
        length, collision, _ = result.final_energies
        return float(length + self.collision_weight * collision)

    def graph_size(self) -> tuple[int, int]:
        """(vertices, edges) of the returned path as a chain."""
        vertices = 0 if self.path is None else len(self.path)
        return vertices, max(0, vertices - 1)

    def report(self) -> dict[str, Any]:
        """dict: ``returned``, ``fallback``, and with a search the search's own ``initial_energy`` and
        ``final_energy`` (from the path it started from: the seed planner's for a refiner)."""
        report: dict[str, Any] = {"returned": self.returned, "fallback": bool(self.used_fallback)}
        if self.results:
            report.update(initial_energy=self.initial_energy, final_energy=self.final_energy)
        return report

    def summary(self) -> dict[str, Any]:
        """dict: what ``SDS.run_log`` keeps of the run (its energies are evaluated when asked for), with
        ``returned``, ``used_fallback`` and a copy of ``time_split``."""
        result = self.result
        length, collision, _ = result.final_energies if result is not None else (np.nan, np.nan, np.nan)
        return {
            "returned": self.returned, "used_fallback": self.used_fallback, "time_split": dict(self.time_split),
            "iterations": self.iterations, "refinements": self.refinements_used,
            "nodes": None if result is None else len(result.path),
            "search_status": None if result is None else result.status,
            "invalid_segments": len(self.invalid_segments),
            "initial_energy": self.initial_energy, "total_energy": float(length + self.collision_weight * collision),
            "path_energy": float(length), "collision_energy": float(collision),
        }
