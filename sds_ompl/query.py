"""One planning query on a scene and its measurement: the single definition the CLI, the harness and the
benchmark scripts share."""

import time
from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from .core.energy import EnergyParams
from .core.paths import path_length, resample_path, straight_line
from .core.search import SearchOptions, six_direction_search
from .geometry.clearance import path_clearance, point_distances, segments_reach
from .planners.base import PythonPlanner
from .planners.problem import array_to_path, path_to_array, scene_setup
from .planners.registry import make_planner
from .planners.validity import SceneValidityChecker
from .robots.check import check_scene_path

if TYPE_CHECKING:
    from .scene.loader import Scene

__all__ = [
    "STATUS_NAMES",
    "STATUS_CODES",
    "status_name",
    "quiet_ompl",
    "seed_ompl",
    "planner_iterations",
    "warm_up",
    "prepared_setup",
    "scoring_params",
    "timed_solves",
    "measure_run",
    "measure_path",
    "plan",
]

_PROCESS_SEED = None

#: The one status vocabulary: OMPL's ``PlannerStatus`` codes by name.
STATUS_NAMES: dict[int, str] = {
    0: "unknown", 1: "invalid_start", 2: "invalid_goal", 3: "unrecognized_goal_type", 4: "timeout",
    5: "approximate", 6: "exact", 7: "crash", 8: "abort", 9: "infeasible",
}
#: The same vocabulary the other way: codes by name.
STATUS_CODES: dict[str, int] = {name: code for code, name in STATUS_NAMES.items()}


def status_name(status: ob.PlannerStatus | int) -> str:
    """str: the name of an ``ompl.base.PlannerStatus`` (or of its integer code) in :data:`STATUS_NAMES`."""
    if isinstance(status, ob.PlannerStatus):
        status = status.getStatus()
    code = getattr(status, "value", status)  # the binding's PlannerStatusType enum carries its code as value
    return STATUS_NAMES.get(int(code), "unknown")


def quiet_ompl() -> None:
    """Keep OMPL's informational log off stdout (machine-readable output goes there)."""
    ou.setLogLevel(ou.LOG_WARN)


def seed_ompl(seed: int) -> int:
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
    elif seed != _PROCESS_SEED:
        raise ValueError(f"OMPL was seeded with {_PROCESS_SEED} in this process; it cannot be reseeded with {seed}")
    return _PROCESS_SEED


def planner_iterations(planner: ob.Planner, si: ob.SpaceInformation) -> int | None:
    """int or None: a Python planner's own count (SDS: sweeps; IRRT: tree vertices); tree (or roadmap)
    vertices of any other planner's last run."""
    if isinstance(planner, PythonPlanner):
        return planner.iterations
    data = ob.PlannerData(si)
    planner.getPlannerData(data)
    return data.numVertices()


def warm_up(scene: "Scene", checker: SceneValidityChecker) -> None:
    """Load the compiled kernels (from numba's disk cache, or compile them) before anything is timed."""
    params = scene.energy_params(nodes=5)
    line = straight_line(scene.start, scene.goal, 5)
    packed = scene.geometry.energy_obstacles(params.length_scale)
    six_direction_search(line, packed, params, SearchOptions(max_iterations=2, coarse_nodes=(3,)))  # + resampling
    six_direction_search(line, packed, params, SearchOptions(max_iterations=2, cull=True))  # the culled sweep
    checker.world.point_valid(scene.start)
    checker.world.segment_valid(scene.start, scene.goal)
    checker.world.segments_valid(line)
    path_clearance(scene, line[:2])
    point_distances(scene.geometry.clearance, line)  # the smoothing pass's kernels
    segments_reach(scene.geometry.clearance, line[:1], line[1:2], [0.0])


def prepared_setup(
    scene: "Scene",
    planner: str | Callable[[ob.SpaceInformation], ob.Planner],
    **sds_options: Any,
) -> tuple[og.SimpleSetup, SceneValidityChecker, ob.Planner]:
    """The scene's setup with a planner set up in it and the compiled kernels loaded: ready to be timed.

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
    planner : str or callable
        A registry name (built with ``sds_options``) or ``build(si) -> ompl.base.Planner``.

    Returns
    -------
    setup : ompl.geometric.SimpleSetup
    checker : SceneValidityChecker
        Keep a reference to it (see :func:`~sds_ompl.planners.problem.scene_setup`).
    planner : ompl.base.Planner
    """
    setup, checker = scene_setup(scene)
    si = setup.getSpaceInformation()
    built = make_planner(planner, si, scene, **sds_options) if isinstance(planner, str) else planner(si)
    setup.setPlanner(built)
    setup.setup()
    warm_up(scene, checker)
    return setup, checker, built


def timed_solves(
    setup: og.SimpleSetup,
    repeats: int,
    time_limit: float = 10.0,
    before_each: Callable[[int], Any] | None = None,
    after_each: Callable[[int, ob.PlannerStatus], Any] | None = None,
) -> list[float]:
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


def measure_run(
    scene: "Scene",
    setup: og.SimpleSetup,
    planner: ob.Planner,
    params: EnergyParams | None = None,
    simplify: bool = False,
) -> dict[str, Any]:
    """What is measured after one run of a planner on a scene: the one definition for plan, bench and tables.

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
    setup : ompl.geometric.SimpleSetup
        After its ``solve``.
    planner : ompl.base.Planner
    params : EnergyParams or None
        The energy that scores the path; default SDS's own, else the scene's.
    simplify : bool
        Also measure the path after OMPL's ``PathSimplifier`` (1 s).

    Returns
    -------
    measured : dict
        ``iterations`` always, ``status`` only when it overrides OMPL's (``crash`` when a Python planner
        raised), and :func:`measure_path`'s fields.
    """
    si = setup.getSpaceInformation()
    measured: dict[str, Any] = {"iterations": planner_iterations(planner, si)}
    if getattr(planner, "last_error", None):
        measured["status"] = "crash"
    if params is None:
        params = scoring_params(planner, scene)
    path = path_to_array(setup.getSolutionPath(), si.getStateDimension()) if setup.haveSolutionPath() else None
    measured.update(measure_path(scene, path, params, si if simplify else None))
    return measured


def measure_path(
    scene: "Scene",
    path: NDArray[np.float64] | None,
    params: EnergyParams,
    simplify_in: ob.SpaceInformation | None = None,
) -> dict[str, Any]:
    """What is measured of a returned path (the part of :func:`measure_run` that needs no planner).

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
    path : (m, 3) float or None
        The returned path; ``None`` when there is none.
    params : EnergyParams
        The energy that scores the path.
    simplify_in : ompl.base.SpaceInformation or None
        Also measure the path after OMPL's ``PathSimplifier`` (1 s) in this space.

    Returns
    -------
    measured : dict
        ``initial_energy`` (the straight line's) always; with a path: ``path``, ``path_length``, ``nodes``,
        ``min_clearance`` and ``collision_free`` (exact, over whole segments), ``total_energy``,
        ``collision_energy`` and ``path_energy`` (of the path resampled to the energy's node count, so
        that every planner's path is scored alike), with ``simplify_in`` ``simplified_length`` and
        ``simplified_min_clearance``; for a scene with a robot block, ``arm_feasible`` and
        ``arm_min_clearance`` (:func:`sds_ompl.robots.check_scene_path`).
    """
    model = scene.energy(params)
    initial = model.evaluate(straight_line(scene.start, scene.goal, params.nodes))
    measured: dict[str, Any] = {"initial_energy": initial.total_energy}
    if path is None:
        return measured
    path = np.asarray(path, dtype=float)
    clearance = path_clearance(scene, path)
    # a one-state path (start in the goal) scores as the path that stays there
    scored = path if len(path) > 1 else np.repeat(path, 2, axis=0)
    energy = model.evaluate(scored if len(scored) == params.nodes else resample_path(scored, params.nodes))
    measured.update(
        path=path, path_length=path_length(path), nodes=len(path),
        min_clearance=float(clearance.min_clearance), collision_free=bool(clearance.collision_free),
        total_energy=energy.total_energy, collision_energy=energy.collision_energy, path_energy=energy.path_energy,
    )
    if scene.robot is not None:
        arm = check_scene_path(scene, path)
        measured.update(arm_feasible=bool(arm.feasible), arm_min_clearance=float(arm.min_link_clearance))
    if simplify_in is not None:
        simplified = array_to_path(simplify_in, path)
        og.PathSimplifier(simplify_in).simplify(simplified, 1.0)
        points = path_to_array(simplified, simplify_in.getStateDimension())
        measured["simplified_length"] = path_length(points)
        measured["simplified_min_clearance"] = float(path_clearance(scene, points).min_clearance)
    return measured


def plan(
    scene: "Scene",
    planner_name: str = "sds",
    time_limit: float = 5.0,
    seed: int | None = None,
    **sds_options: Any,
) -> dict[str, Any]:
    """Plan once on a scene.

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
    planner_name : str
        A name of :data:`sds_ompl.planners.registry.PLANNERS`.
    time_limit : float
        Seconds for ``SimpleSetup.solve``.
    seed : int or None
        OMPL's random seed (see :func:`seed_ompl`: once per process).
    **sds_options
        :class:`sds_ompl.planners.SDS` keywords overriding the planner's own; ``nodes`` is also, for every
        planner, the straight line's node count in ``straight_line_energy`` (the other planners ignore the
        rest).

    Returns
    -------
    report : dict
        ``status`` (a name of :data:`STATUS_NAMES`; ``crash`` where the planner raised, the reason in
        ``error``, else ``None``), ``planner``, ``scene``, ``units``, ``time_s``, the
        fields of :func:`measure_run` (the path as a list); the two energies of one energy model (the
        planner's scoring energy: SDS's own, otherwise the scene's, with ``nodes`` if given):
        ``straight_line_energy``, the straight start-goal line's ``E`` on ``straight_line_nodes`` nodes (what
        ``sds-ompl energy`` gives), and ``returned_path_energy``, the returned path's ``E`` on its own nodes
        (``path``, not resampled; ``None`` without a path); ``returned``, which path that is (SDS: ``search``,
        ``prefix``, ``refined``, ``seed``, ``start`` or ``none``, see :attr:`sds_ompl.planners.SDSRun.returned`;
        otherwise ``path`` or ``none``); ``fallback`` (SDS's own search failed and its fallback planner ran:
        its path was returned when ``returned`` is ``refined`` or ``seed``); ``search_initial_energy`` and
        ``search_final_energy`` (SDS: its search's first and last energy, from the straight line or the seed
        planner's path, whichever path it returned; ``None`` for the other planners); ``checker`` and
        ``motion_validator``.
    """
    if seed is not None:
        seed_ompl(seed)
    setup, checker, planner = prepared_setup(scene, planner_name, **sds_options)  # only SDS reads them
    si = setup.getSpaceInformation()
    started = time.perf_counter()
    status, planner_error = _solve_reporting_errors(setup, time_limit)
    elapsed = time.perf_counter() - started
    planner_error = planner_error or getattr(planner, "last_error", None)
    params = scoring_params(planner, scene)
    if sds_options.get("nodes") is not None:  # SDS's own params have it already; the others take it here
        params = replace(params, nodes=int(sds_options["nodes"]))
    measured = measure_run(scene, setup, planner, params)
    path = measured.get("path", np.zeros((0, 3)))
    # The returned path is scored on its own nodes, with the model that scores the straight line: resampling it
    # to the line's node count would score a path that was not returned.
    returned_energy = scene.energy(params).evaluate(path).total_energy if len(path) else None
    # a Python planner's own account (SDS: which path it returned, whether its fallback ran, its search's
    # energies) replaces the defaults
    report: dict[str, Any] = {"returned": "path" if len(path) else "none", "fallback": False}
    if isinstance(planner, PythonPlanner):
        report.update(planner.run_report())
    return {
        "status": "crash" if planner_error else (measured.get("status") or status_name(status)),
        "error": planner_error,
        "planner": planner_name,
        "scene": scene.name,
        "units": scene.units,
        "time_s": elapsed,
        "iterations": None if measured["iterations"] is None else int(measured["iterations"]),
        "straight_line_energy": float(measured["initial_energy"]),
        "straight_line_nodes": int(params.nodes),
        "returned_path_energy": None if returned_energy is None else float(returned_energy),
        "returned": report["returned"],
        "fallback": bool(report["fallback"]),
        "search_initial_energy": _optional_float(report.get("initial_energy")),
        "search_final_energy": _optional_float(report.get("final_energy")),
        "path_length": measured.get("path_length", 0.0),
        "nodes": int(len(path)),
        "min_clearance": measured.get("min_clearance"),
        "collision_free": measured.get("collision_free"),
        "checker": type(si.getStateValidityChecker()).__name__,
        "motion_validator": type(si.getMotionValidator()).__name__,
        "path": path.tolist(),
    }


def scoring_params(planner: ob.Planner, scene: "Scene") -> EnergyParams:
    """EnergyParams: the energy that scores a planner's paths, SDS's own (its scheme's), else the scene's."""
    return planner.scoring_params(scene) if isinstance(planner, PythonPlanner) else scene.energy_params()


def _solve_reporting_errors(setup: og.SimpleSetup, time_limit: float) -> tuple[ob.PlannerStatus, str | None]:
    """``setup.solve`` for ``time_limit`` seconds: its status, and why it raised (``None`` if it did not)."""
    try:
        return setup.solve(ob.timedPlannerTerminationCondition(float(time_limit))), None
    except RuntimeError as error:  # a C++ planner's ompl::Exception (InformedRRT* on a start in its goal, say)
        return ob.PlannerStatus(ob.PlannerStatus.CRASH), f"{type(error).__name__}: {error}"


def _optional_float(value: Any) -> float | None:
    return None if value is None else float(value)
