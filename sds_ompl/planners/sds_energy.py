"""Where an SDS's energy comes from: the paper's network over its obstacles, a user's ``clearance_fn``, or the
validity checker's ``clearance()`` (slow: one Python call a point), each made once and kept."""

import warnings
from dataclasses import replace
from typing import Any

import numpy as np
from ompl import base as ob

from ..core.clearance_energy import clearance_energy
from ..core.energy import PackedObstacles
from ..core.paths import resample_path, straight_line
from ..core.repair import warm_check_kernels
from ..core.search import six_direction_search
from ..geometry.clearance import point_distances, segment_distances, segments_reach
from ..geometry.primitives import obstacle_dimension
from .problem import segments_valid_function, set_state
from .validity import ExactMotionValidator, ExactValidityChecker, space_bounds

__all__ = ["SDSWarning", "bounds_scale", "check_obstacle_dimension", "search_energy", "warm_kernels"]

# ``sds`` below is an sds_ompl.planners.SDS (typed Any: this module sits below it).


class SDSWarning(UserWarning):
    """SDS was set up in a way that makes it ineffective (the message says why and how to fix it)."""


def _checker_clearance(si):
    """``(k, n) -> (k,)``: the validity checker's ``clearance()`` point by point (slow: a Python call each)."""
    checker = si.getStateValidityChecker()
    state = si.allocState()
    return lambda points: np.array([checker.clearance(set_state(state, point)) for point in points], dtype=float)


def _overrides_clearance(checker) -> bool:
    return type(checker).clearance is not ob.StateValidityChecker.clearance


def search_energy(sds: Any):
    """The search's energy for ``sds``: its packed obstacles, or a vectorised collision-energy callable."""
    params = sds.energy_params
    if sds._obstacles is not None:
        if sds._packed is None:
            obstacles = sds._obstacles
            if isinstance(obstacles, PackedObstacles):
                sds._packed = obstacles
            else:
                sds._packed = sds._obstacle_geometry().energy_obstacles(params.length_scale)
        return sds._packed
    source = sds._clearance_fn
    if source is None:
        source = sds.getSpaceInformation().getStateValidityChecker()
    key = (id(source), params.temperature, params.length_scale)
    if sds._collision_fn is None or sds._collision_fn[0] != key:  # one callable: its slice size is kept
        sds._collision_fn = (key, _new_collision_fn(sds))
    return sds._collision_fn[1]


def _new_collision_fn(sds):
    params = sds.energy_params
    if sds._clearance_fn is not None:
        return clearance_energy(sds._clearance_fn, params.temperature, params.length_scale)
    si = sds.getSpaceInformation()
    if not sds._warned and not _overrides_clearance(si.getStateValidityChecker()):
        sds._warned = True
        # The search then minimises path length alone, which keeps the straight line as it is: say what a solve
        # returns, which depends on the seed and fallback planners in force.
        seed, fallback = sds.seed_planner, sds.fallback_planner
        seeded = "" if seed is None else (f"its seed planner's ({seed.getName()}) path, when it finds one, is "
                                          "shortened (or returned as it came); otherwise ")
        collides = (f"SDS falls back on {fallback.getName()} and returns its path shortened (or as it came)"
                    if fallback is not None else "SDS, without a fallback planner, returns only the line's "
                    "collision-free part from the start as an approximate solution")
        warnings.warn(
            SDSWarning(
                f"{sds.getName()} has no obstacle energy: the validity checker does not override clearance(), "
                f"so the energy is flat and SDS minimises path length alone: {seeded}the search leaves the "
                f"straight line unchanged and returns it only where it is collision-free; where it collides, "
                f"{collides}. Fix it in one of three ways: pass the obstacles (SDS(si, obstacles=[Box(...), "
                "Sphere(...)])), pass a vectorised clearance_fn(points) -> signed distances, or give the checker "
                "a clearance(state) method."
            ),
            stacklevel=4,
        )
    return clearance_energy(_checker_clearance(si), params.temperature, params.length_scale)


def bounds_scale(si: ob.SpaceInformation, workspace: float) -> float:
    """float: the largest extent of the space's bounds over ``workspace`` (1 for unbounded or empty bounds)."""
    low, high = space_bounds(si)
    extent = float(np.max(high - low)) if len(low) else 0.0
    return extent / workspace if np.isfinite(extent) and extent > 0 else 1.0


def check_obstacle_dimension(obstacles: Any, dimension: int) -> None:
    """Refuse obstacles of another dimension than the state space's (``ValueError`` naming both)."""
    if obstacles is None:
        return
    found: int | None = obstacles.dimension if isinstance(obstacles, PackedObstacles) else getattr(
        getattr(obstacles, "geometry", None), "dimension", None)
    if found is None:
        found = obstacle_dimension(obstacles, default=dimension)
    if found != dimension:
        raise ValueError(f"the obstacles are {found}-D but the state space is {dimension}-D")


def warm_kernels(sds: Any, energy) -> None:
    """Load (or, the first time after an install, compile) every compiled kernel a solve of ``sds`` calls:
    numba loads a kernel from its disk cache at its first call, and its first kernel in a process loads numba's
    typing machinery too, so without this the first solve would spend that inside its termination condition.

    The search's (uncut, or culled where culling is in force) on a short line between the bounds' corners, the
    motion validator's batch segment check and the repairs' re-check, the exact validity checker's point test
    (asked of the start and goals), and with smoothing the clearance kernels; nothing of the problem is
    searched.
    """
    si = sds.getSpaceInformation()
    low, high = space_bounds(si)
    corners = np.where(np.isfinite(low), low, 0.0), np.where(np.isfinite(high), high, 1.0)
    line = straight_line(*corners, 8)
    resample_path(line, 3)  # every search resamples
    if isinstance(energy, PackedObstacles) and energy.dimension == 3:
        # One sweep of each level at the real node counts and steps: the culled sweep keeps its arrays per
        # network, step and node count, and allocating them at a thousand obstacles costs milliseconds.
        six_direction_search(straight_line(*corners, sds.energy_params.nodes), energy, sds.energy_params,
                             replace(sds.search_options, max_iterations=1))
    if isinstance(si.getMotionValidator(), ExactMotionValidator):  # a user's Python validator has no kernels
        segments_valid_function(si)(line)
    warm_check_kernels(line)  # a repair re-checks its changed segments with any validator
    checker = si.getStateValidityChecker()
    if isinstance(checker, ExactValidityChecker):  # the start and goal are checked at the start of every solve
        checker.isValid(set_state(si.allocState(), line[0]))
    if sds.smoothing.scope:
        world = sds._obstacle_geometry().clearance
        point_distances(world, line)
        segment_distances(world, line[:-1], line[1:])
        segments_reach(world, line[:-1], line[1:], np.zeros(len(line) - 1))
