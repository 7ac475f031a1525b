"""One planning query on a scene, as the CLI and the benchmark run it."""

import time

import numpy as np
from ompl import base as ob
from ompl import util as ou

from .clearance import path_clearance
from .energy import EnergyParams, ObstacleEnergy
from .paths import path_length, resample_path, straight_line
from .planners import SDS, path_to_array, scene_setup
from .registry import make_planner

__all__ = ["quiet_ompl", "seed_ompl", "tree_vertices", "warm_up", "timed_solves", "plan"]

_PROCESS_SEED = None

_STATUS_NAMES = {
    ob.PlannerStatus.EXACT_SOLUTION: "exact",
    ob.PlannerStatus.APPROXIMATE_SOLUTION: "approximate",
}


def quiet_ompl():
    """Keep OMPL's informational log off stdout (machine-readable output goes there)."""
    ou.setLogLevel(ou.LOG_WARN)


def seed_ompl(seed):
    """Seed OMPL's random numbers, once per process.

    OMPL takes a global seed only before its first random number; later
    calls would not make sampling deterministic, so a second, different seed
    is refused.

    Returns
    -------
    seed : int
        The seed in force.

    Raises
    ------
    ValueError
        When a different seed was set earlier in this process.
    """
    global _PROCESS_SEED
    seed = int(seed)
    if _PROCESS_SEED is None:
        ou.RNG.setSeed(seed)
        _PROCESS_SEED = seed
    elif _PROCESS_SEED != seed:
        raise ValueError(f"OMPL was seeded with {_PROCESS_SEED} in this process; it cannot be reseeded with {seed}")
    return _PROCESS_SEED


def tree_vertices(planner, si):
    """int: vertices of a tree or roadmap planner's graph after a run (IRRT keeps its own tree)."""
    from .irrt import IRRT

    if isinstance(planner, IRRT):
        return planner.vertices
    data = ob.PlannerData(si)
    planner.getPlannerData(data)
    return data.numVertices()


def warm_up(scene, checker):
    """Load the compiled kernels (from numba's disk cache, or compile them) before anything is timed."""
    from .energy import pack_obstacles
    from .search import SearchOptions, six_direction_search

    params = EnergyParams.for_scene(scene, nodes=5)
    line = straight_line(scene.start, scene.goal, 5)
    six_direction_search(line, pack_obstacles(scene.obstacles, params.length_scale), params, SearchOptions(max_iterations=2))
    checker.world.point_valid(scene.start)
    checker.world.segment_valid(scene.start, scene.goal)
    checker.world.segments_valid(line)


def timed_solves(setup, repeats, time_limit=10.0, before_each=None, after_each=None):
    """Seconds of ``repeats`` calls of ``SimpleSetup.solve`` after one warm-up call that is not counted.

    Each call is preceded by ``setup.clear()`` and uses the thread-free
    ``timedPlannerTerminationCondition`` (``solve(seconds)`` would add the up
    to 1 ms shutdown of its checker thread).

    Parameters
    ----------
    setup : ompl.geometric.SimpleSetup
        With its planner set.
    repeats : int
    time_limit : float
    before_each, after_each : callable or None
        Called with the run number (0 is the warm-up) before the clock starts
        and after it stops; ``after_each`` also gets the ``PlannerStatus``.

    Returns
    -------
    seconds : list of float
    """
    times = []
    for run in range(repeats + 1):
        setup.clear()
        if before_each is not None:
            before_each(run)
        started = time.perf_counter()
        status = setup.solve(ob.timedPlannerTerminationCondition(float(time_limit)))
        elapsed = time.perf_counter() - started
        if after_each is not None:
            after_each(run, status)
        if run:
            times.append(elapsed)
    return times


def plan(scene, planner_name="sds", time_limit=5.0, seed=None, **sds_options):
    """Plan once on a scene.

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
    planner_name : str
        A name of :data:`sds_ompl.registry.PLANNERS`.
    time_limit : float
        Seconds for ``SimpleSetup.solve``.
    seed : int or None
        OMPL's random seed (see :func:`seed_ompl`: once per process).
    **sds_options
        :class:`sds_ompl.planners.SDS` keywords overriding the planner's own.

    Returns
    -------
    report : dict
        ``status`` (exact, approximate or failed), ``planner``, ``time_s``,
        ``iterations`` (sweeps for SDS, tree or graph vertices otherwise),
        ``initial_energy`` (the straight line's), ``final_energy`` (the path
        resampled to the energy's node count), ``path_length``, ``nodes``,
        ``min_clearance`` and ``collision_free`` (exact, over whole segments,
        :func:`sds_ompl.clearance.path_clearance`), ``path``.
    """
    if seed is not None:
        seed_ompl(seed)
    setup, checker = scene_setup(scene)
    si = setup.getSpaceInformation()
    planner = make_planner(planner_name, si, scene, **sds_options)
    setup.setPlanner(planner)
    setup.setup()
    warm_up(scene, checker)
    started = time.perf_counter()
    status = setup.solve(ob.timedPlannerTerminationCondition(float(time_limit)))
    elapsed = time.perf_counter() - started
    have_path = setup.haveSolutionPath()
    path = path_to_array(setup.getSolutionPath()) if have_path else np.zeros((0, 3))
    params = planner.energy_params if isinstance(planner, SDS) else EnergyParams.for_scene(scene)
    model = ObstacleEnergy.from_scene(scene, params)
    if isinstance(planner, SDS):
        iterations = planner.iterations
        initial_energy, final_energy = planner.initial_energy, planner.final_energy
    else:
        iterations = tree_vertices(planner, si)
        initial_energy = model.evaluate(straight_line(scene.start, scene.goal, params.nodes)).total_energy
        final_energy = model.evaluate(resample_path(path, params.nodes)).total_energy if have_path else None
    clearance = path_clearance(scene, path) if len(path) else None
    return {
        "status": _STATUS_NAMES.get(status.getStatus(), "failed") if have_path else "failed",
        "planner": planner_name,
        "scene": scene.name,
        "units": scene.units,
        "time_s": elapsed,
        "iterations": int(iterations) if iterations is not None else None,
        "initial_energy": None if initial_energy is None else float(initial_energy),
        "final_energy": None if final_energy is None else float(final_energy),
        "path_length": path_length(path) if len(path) > 1 else 0.0,
        "nodes": int(len(path)),
        "min_clearance": None if clearance is None else float(clearance.min_clearance),
        "collision_free": None if clearance is None else bool(clearance.collision_free),
        "checker": type(si.getStateValidityChecker()).__name__,
        "motion_validator": type(si.getMotionValidator()).__name__,
        "path": path.tolist(),
    }
