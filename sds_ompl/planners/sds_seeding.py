"""SDS with another planner's path: the seed planner's (SDS as a refiner) or the fallback planner's (when SDS's
own search ends in collision).  The other planner solves the same start and goal within the same termination
condition; SDS lowers the energy of its path and returns the refined path only if it is valid and of no higher
energy, else the other planner's path as it came: never a worse or invalid path than the other planner's."""

from typing import Any

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from ..core.energy import PackedObstacles
from ..core.paths import resample_path
from ..core.repair import search_with_repairs
from .problem import path_to_array, segments_valid_function
from .validity import space_bounds

__all__ = ["DEFAULT_FALLBACK", "helper_path", "helper_planner", "refine_seed"]

# ``sds`` below is an sds_ompl.planners.SDS (typed Any: this module sits below it, and importing it back would
# be a cycle).

#: The fallback planner ``SDS(si)`` builds when none is given: an ``ompl.geometric`` class name.
DEFAULT_FALLBACK = "RRTConnect"


def helper_planner(si: ob.SpaceInformation, planner: ob.Planner | str | None) -> ob.Planner | None:
    """The seed or fallback planner: ``planner`` itself, an ``ompl.geometric`` class built on ``si`` by name, or None.

    Raises
    ------
    ValueError
        ``planner`` is neither a planner, the name of an ``ompl.geometric`` planner class, nor None.
    """
    if planner is None or isinstance(planner, ob.Planner):
        return planner
    if isinstance(planner, str) and isinstance(getattr(og, planner, None), type) and issubclass(
            getattr(og, planner), ob.Planner):
        return getattr(og, planner)(si)
    raise ValueError(f"fallback_planner must be an ompl.base.Planner, the name of an ompl.geometric planner "
                     f"class (such as {DEFAULT_FALLBACK!r}) or None, got {planner!r}")


def helper_path(sds: Any, query, ptc: ob.PlannerTerminationCondition, planner: ob.Planner):
    """(m, n) float or None: ``planner``'s exact path on ``sds``'s start and goal."""
    si = sds.getSpaceInformation()
    seed_pdef = ob.ProblemDefinition(si)
    seed_pdef.addStartState(query.start_state)
    seed_pdef.setGoal(sds.getProblemDefinition().getGoal())
    planner.clear()
    planner.setProblemDefinition(seed_pdef)
    if id(planner) not in sds._ready_helpers:  # OMPL warns when a planner is set up twice; clear() keeps it
        planner.setup()
        sds._ready_helpers.add(id(planner))
    sds._seed_pdef = seed_pdef  # the planner refers to it: keep it alive with the planner
    status = planner.solve(ptc)
    if status.getStatus() != ob.PlannerStatus.EXACT_SOLUTION or not seed_pdef.hasExactSolution():
        return None
    solution = seed_pdef.getSolutionPath()
    if sds.smoothing.simplify_seed:
        solution = og.PathGeometric(solution)
        og.PathSimplifier(si).simplify(solution, ptc)
    path = path_to_array(solution, sds.dimension)
    if len(path) < 2:  # an exact solution's motions passed this space information's validator already
        return None
    sds.last_run.seed_path = path
    return path


def refine_seed(sds: Any, seed, should_stop) -> ob.PlannerStatus:
    """Lower the seed path's energy; return the refined path only if valid and no higher in energy."""
    si = sds.getSpaceInformation()
    energy, params, run = sds._energy(), sds.energy_params, sds.last_run
    initial = resample_path(seed, params.nodes)
    refined = search_with_repairs(
        initial, energy, params, sds.refine_options, segments_valid_function(si, should_stop),
        sds.repair.refinements, should_stop=should_stop, bounds=space_bounds(si), repair=sds.repair.mode,
    )
    run.results, run.invalid_segments = refined.results, refined.invalid_segments
    valid = not refined.invalid_segments and sds.goal_satisfied(refined.last.path[-1])
    keep = valid and not np.array_equal(refined.last.path, initial) and _no_higher_energy(sds, refined, seed)
    run.returned = "refined" if keep else "seed"
    return sds._add(refined.last.path if keep else seed, exact=True)


def _no_higher_energy(sds, refined, seed):
    """Whether the refined path's ``E`` (the planner's weight) is at most the seed's, as ``SDS.total_energy``
    scores them with the compiled network; with a callable energy, whose evaluation can cost more than the
    termination condition leaves, read from the searches' histories (the first search's start is the seed
    resampled, as ``total_energy`` resamples it)."""
    if isinstance(sds._energy(), PackedObstacles):
        return sds.total_energy(refined.last.path) <= sds.total_energy(seed)
    weight = sds.energy_params.collision_weight
    first = refined.results[0]
    seed_energy = first.path_energy[0] + weight * first.collision_energy[0]
    for result in reversed(refined.results):  # a search stopped before it moved ends where the one before did
        if not np.isnan(result.collision_energy[-1]):
            return bool(result.path_energy[-1] + weight * result.collision_energy[-1] <= seed_energy)
    return False  # NaN throughout: stopped before any energy was known, so the seed stays
