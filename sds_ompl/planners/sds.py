"""SDS as an ``ompl.base.Planner``: a thin adapter over the OMPL-free core.

It reads the start and goals from the problem definition, runs :func:`sds_ompl.core.repair.search_with_repairs`
with OMPL's termination condition and the space information's segment checks, and returns only a path that can
be followed: the whole path as an exact solution when every segment passes the motion validator and its end
satisfies the goal, else the valid part from the start up to the first invalid segment as an approximate
solution (OMPL's meaning: valid, short of the goal), else none.  What a solve did is :attr:`SDS.last_run`.
Its settings (:mod:`~sds_ompl.planners.sds_options`), run record (:mod:`~sds_ompl.planners.sds_run`), energy
sources (:mod:`~sds_ompl.planners.sds_energy`) and seed and fallback planners
(:mod:`~sds_ompl.planners.sds_seeding`) have their own modules.
"""

import collections
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from ompl import base as ob

from ..core.clearance_energy import clearance_energy
from ..core.energy import EnergyParams, ObstacleEnergy, PackedObstacles, path_energy
from ..core.paths import resample_path, straight_line
from ..core.repair import search_with_repairs
from ..core.search import SearchOptions
from ..core.smoothing import shortcut_keeping_clearance
from ..geometry.clearance import point_distances, segment_distances, segments_reach
from ..geometry.obstacle_geometry import ObstacleGeometry
from .base import PythonPlanner
from .problem import array_to_path, path_planner_data, segments_valid_function
from .sds_energy import SDSWarning, bounds_scale, check_obstacle_dimension, search_energy, warm_kernels
from .sds_options import (
    PAPER_STEP,
    SDSEnergy,
    SDSRepair,
    SDSSearch,
    SDSSmoothing,
    add_moved_settings,
    check_group,
    core_options,
    misplaced_settings,
)
from .sds_run import TIME_SPLIT, SDSRun
from .sds_seeding import DEFAULT_FALLBACK, helper_path, helper_planner, refine_seed
from .validity import space_bounds

__all__ = [
    "SDS", "SDSWarning", "clearance_energy", "CULL_FROM_OBSTACLES", "DEFAULT_FALLBACK", "PAPER_STEP",
    "PAPER_WORKSPACE", "RUN_LOG_KEPT", "TIME_SPLIT",
]

#: The paper's workspace is 10 model units wide; without a scene, ``length_scale`` maps the largest extent
#: of the space's bounds onto it, so that ``T = 0.2`` and the step 0.1 keep their meaning in any problem.
PAPER_WORKSPACE = 10.0

#: Runs that ``SDS.run_log`` keeps (the latest), so that a long loop of solves does not grow without bound.
RUN_LOG_KEPT = 10_000

#: With ``cull=None`` SDS culls from this many obstacles on.  Measured here on constant-density scenes
#: (``benchmarks/sds_scaling.py``'s, whole solves of the default ``sds``, 5 scenes each, culled against uncut in
#: turns): median 1.11x at 8 obstacles, 1.01x at 10, 0.99x (0.92-0.99) at 12, 0.87x at 16; fewer obstacles,
#: such as the paper's scenes (1 and 3), search uncut.
CULL_FROM_OBSTACLES = 12


@add_moved_settings
class SDS(PythonPlanner):
    """Six-Direction Search (Li et al., Sensors 2024) as an OMPL geometric planner.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Over an ``n``-D ``RealVectorStateSpace`` (any ``n >= 1``; the paper's
        case is 3): the six moves of eq. (8) become the ``2 n`` coordinate
        moves.  Any other space is refused here with a ``ValueError``.
    obstacles : sds_ompl.scene.Scene, sequence of shapes, PackedObstacles or None
        The obstacles of the paper's energy network.  A scene also supplies
        its ``energy:`` section, so SDS minimises the energy the benchmark
        scores.  Shapes: any of this package's in 3-D, axis-aligned boxes and
        spheres in other dimensions.  ``PackedObstacles`` must be in model
        units already.
    energy : SDSEnergy or None
        ``T``, ``w_c``, nodes, sphere exponent, length scale; left at ``None``
        they come from the scene's ``energy:`` section, then the paper's
        calibration.
    search : SDSSearch or None
        Step, variable step, node reduction, coarse-to-fine levels, limits,
        node order, culling.
    repair : SDSRepair or None
        Repairs of a converged path that collides.
    smoothing : SDSSmoothing or None
        Shortcuts of the returned path and of a seed planner's path.
    clearance_fn : callable or None
        Without ``obstacles``: a vectorised ``(k, n) float -> (k,) float``
        signed distance to the nearest obstacle (negative inside), turned into
        a collision energy by :func:`clearance_energy`.  With neither, the
        validity checker's ``clearance()`` is used point by point (slow, and
        useless with OMPL's default ``clearance()``, which returns 0: SDS then
        warns with an :class:`SDSWarning`).
    seed_planner : ompl.base.Planner or None
        SDS as a refiner: this planner runs first (same problem, same
        termination condition); its valid path is resampled to the energy's
        nodes and SDS lowers its energy, returning the refined path only if it
        is valid and of no higher energy, else the seed's path.  Without a
        seed solution SDS plans from the straight line as usual.
    fallback_planner : ompl.base.Planner, str or None
        Used only when the search from the straight line ends without an exact
        path: this planner then runs on the same problem within what is left of
        the termination condition, and SDS refines its path as with
        ``seed_planner``.  A string names an ``ompl.geometric`` planner class,
        built here on ``si``; the default, :data:`DEFAULT_FALLBACK`, is
        RRT-Connect, so ``SDS(si)`` is exact wherever RRT-Connect is.
        ``None``: the paper's plain scheme (a search in collision returns the
        valid prefix as an approximate solution).
    initial_path : (m, n) float or None
        Initial path instead of the straight start-goal line; resampled to the
        energy's nodes and its end points replaced by the problem's start and
        goal.
    name : str

    Notes
    -----
    Goals: ``GoalState``; ``GoalStates``, planned to one goal state after
    another, nearest to the start first (by the space's distance), until one
    gives an exact solution or the termination condition fires (the best
    answer is returned); any ``GoalSampleableRegion``, from up to
    :data:`~sds_ompl.planners.base.GOAL_SAMPLE_TRIES` valid samples, the same
    way.  A start that already satisfies the goal is a one-state exact
    solution.  The option groups can be replaced between solves
    (``planner.search = replace(planner.search, step=0.05)``).

    Attributes
    ----------
    last_run : SDSRun or None
        What the last solve did (which path it returned, every search, the
        time split); reset by ``clear()``.
    run_log : list of dict
        One summary per ``solve()`` (the latest :data:`RUN_LOG_KEPT`), kept
        across ``clear()`` so that the runs of an ``ompl.tools.Benchmark`` can
        be read afterwards.
    """

    def __init__(
        self, si: ob.SpaceInformation, obstacles: Any = None, *, energy: SDSEnergy | None = None,
        search: SDSSearch | None = None, repair: SDSRepair | None = None, smoothing: SDSSmoothing | None = None,
        clearance_fn: Callable | None = None, seed_planner: ob.Planner | None = None,
        fallback_planner: ob.Planner | str | None = DEFAULT_FALLBACK, initial_path: ArrayLike | None = None,
        name: str = "SDS", **misplaced: Any,
    ) -> None:
        if misplaced:  # the flat settings of earlier versions: say which group each is in now
            raise misplaced_settings(misplaced)
        super().__init__(si, name)
        if obstacles is not None and clearance_fn is not None:
            raise ValueError("give SDS either obstacles or a clearance_fn, not both")
        if clearance_fn is not None and not callable(clearance_fn):
            raise TypeError(f"clearance_fn must be callable (k, n) -> (k,), got {type(clearance_fn).__name__}")
        self._obstacles, self._clearance_fn = obstacles, clearance_fn
        check_obstacle_dimension(obstacles, self.dimension)
        self._packed = None
        self._collision_fn = None  # (source key, callable) of a clearance-based energy
        self._kernels_run_on = None  # the energy whose kernels setup() has loaded
        self._geometry = None  # the obstacles' geometry, built at its first use (energy packing, smoothing)
        self.energy = energy or SDSEnergy()
        self.search = search or SDSSearch()
        self.repair = repair or SDSRepair()
        self.smoothing = smoothing or SDSSmoothing()
        self.seed_planner = seed_planner
        self.fallback_planner = fallback_planner
        self.initial_path = initial_path
        self._ready_helpers: set[int] = set()  # ids of seed or fallback planners set up already
        self._warned = False
        self._runs: collections.deque[SDSRun] = collections.deque(maxlen=RUN_LOG_KEPT)
        self.last_run: SDSRun | None = None

    # -- settings --------------------------------------------------------------------------------------------

    @property
    def energy(self) -> SDSEnergy:
        """SDSEnergy: the energy settings as given (:attr:`energy_params` holds the values in force)."""
        return self._energy_options

    @energy.setter
    def energy(self, value: SDSEnergy) -> None:
        check_group(value, SDSEnergy, "energy")
        section = getattr(self._obstacles, "energy_overrides", None)
        overrides = value.overrides()
        if "length_scale" not in overrides and section is None:
            overrides["length_scale"] = bounds_scale(self.getSpaceInformation(), PAPER_WORKSPACE)
        self._params = EnergyParams.from_overrides(section, **overrides)
        self._energy_options = value
        self._packed, self._collision_fn = None, None

    @property
    def search(self) -> SDSSearch:
        """SDSSearch: the search settings as given."""
        return self._search

    @search.setter
    def search(self, value: SDSSearch) -> None:
        check_group(value, SDSSearch, "search")
        self._search = value

    @property
    def repair(self) -> SDSRepair:
        """SDSRepair: the repair settings."""
        return self._repair

    @repair.setter
    def repair(self, value: SDSRepair) -> None:
        check_group(value, SDSRepair, "repair")
        self._repair = value

    @property
    def seed_planner(self) -> ob.Planner | None:
        """ompl.base.Planner or None: the planner whose path SDS refines (SDS as a refiner)."""
        return self._seed_planner

    @seed_planner.setter
    def seed_planner(self, value: ob.Planner | None) -> None:
        if value is not None and not isinstance(value, ob.Planner):
            raise TypeError(f"seed_planner must be an ompl.base.Planner or None, got {type(value).__name__}")
        self._seed_planner = value

    @property
    def fallback_planner(self) -> ob.Planner | None:
        """ompl.base.Planner or None: the planner whose path SDS refines when its own search fails; assigning a
        string builds that ``ompl.geometric`` class, as the constructor does."""
        return self._fallback_planner

    @fallback_planner.setter
    def fallback_planner(self, value: ob.Planner | str | None) -> None:
        self._fallback_planner = helper_planner(self.getSpaceInformation(), value)

    @property
    def smoothing(self) -> SDSSmoothing:
        """SDSSmoothing: the smoothing settings."""
        return self._smoothing

    @smoothing.setter
    def smoothing(self, value: SDSSmoothing) -> None:
        check_group(value, SDSSmoothing, "smoothing")
        if value.scope and (self._obstacles is None or isinstance(self._obstacles, PackedObstacles)
                            or self.dimension != 3):
            raise ValueError("smoothing needs obstacles in 3-D: the pass keeps their exact segment distances")
        self._smoothing = value

    @property
    def energy_params(self) -> EnergyParams:
        """EnergyParams: the energy this planner minimises (and scores its paths with)."""
        return self._params

    @property
    def step(self) -> float:
        """float: the step in state units, as in force (``search.step``, else ``model_step`` times the length scale)."""
        search = self._search
        return float(search.step) if search.step is not None else search.model_step * self._params.length_scale

    @property
    def coarse_nodes(self) -> tuple[int, ...]:
        """tuple of int: the coarse-to-fine levels of a search from the straight line, as in force."""
        if self._search.coarse_nodes is not None:
            return tuple(self._search.coarse_nodes)
        nodes = self._params.nodes
        if nodes < 20 or self._search.node_reduction:
            return ()
        return ((nodes + 3) // 4,)

    @property
    def search_options(self) -> SearchOptions:
        """SearchOptions: how a search from the straight line runs (seed paths are refined without coarse levels)."""
        return core_options(self._search, self.step, self.coarse_nodes, self.cull)

    @property
    def refine_options(self) -> SearchOptions:
        """SearchOptions: how a given path (``initial_path``, a seed or fallback planner's) is refined."""
        return core_options(self._search, self.step, (), self.cull)

    @property
    def cull(self) -> bool:
        """bool: whether the searches cull, as in force for this planner.

        False wherever culling cannot apply, whatever ``search.cull`` asked for: it needs the compiled 3-D
        network (``obstacles`` in 3-D, sequential node order) and a fixed step.
        """
        search = self._search
        applicable = (self._obstacles is not None and self.dimension == 3 and not search.variable_step
                      and search.node_order in (None, "sequential"))
        if not applicable or search.cull is False:
            return False
        return search.cull is True or self._energy().obstacle_count >= CULL_FROM_OBSTACLES

    @property
    def energy_source(self) -> str:
        """str: ``"obstacles"`` (the paper's network), ``"clearance_fn"`` or ``"checker"`` (its ``clearance()``)."""
        if self._obstacles is not None:
            return "obstacles"
        return "clearance_fn" if self._clearance_fn is not None else "checker"

    def settings(self) -> dict[str, Any]:
        """dict: every setting that shapes a run, by name, as in force (the wheel does not bind OMPL's ``params()``)."""
        params, options = self._params, self.search_options
        return {
            "step": options.step, "nodes": params.nodes, "temperature": params.temperature,
            "collision_weight": params.collision_weight, "length_scale": params.length_scale,
            "sphere_exponent": params.sphere_exponent, "variable_step": options.variable_step,
            "node_reduction": options.node_reduction, "coarse_nodes": list(self.coarse_nodes),
            "step_floor": options.floor, "max_iterations": options.max_iterations, "tolerance": options.tolerance,
            "refinements": self._repair.refinements, "repair": self._repair.mode,
            "energy": self.energy_source,
            "seed_planner": None if self.seed_planner is None else self.seed_planner.getName(),
            "fallback_planner": None if self.fallback_planner is None else self.fallback_planner.getName(),
            "smooth": self._smoothing.scope, "cull": self.cull,
        }

    # -- the planner interface ------------------------------------------------------------------------------

    def setup(self) -> None:
        """Configure: pack the energy network and load the compiled kernels (no search of the problem)."""
        super().setup()
        energy = self._energy()
        if self._kernels_run_on is not energy:
            warm_kernels(self, energy)
            self._kernels_run_on = energy

    def _energy(self):
        """The search's energy: packed obstacles, or a vectorised collision-energy callable."""
        return search_energy(self)

    def clear(self) -> None:
        """Forget the last run (OMPL's Benchmark calls this before every run)."""
        super().clear()  # without it the planner input states are spent after the first run
        self.last_run = None
        for helper in (self.seed_planner, self.fallback_planner):
            if helper is not None:
                helper.clear()

    def plan(self, ptc: ob.PlannerTerminationCondition) -> ob.PlannerStatus:
        """Search from the straight line (or the seed path) to each goal until exact or ``ptc`` fires.

        :attr:`last_run` says what the solve did and where the time went.

        Returns
        -------
        status : ompl.base.PlannerStatus
            ``EXACT_SOLUTION`` when every segment passes the motion validator
            and the path ends in the goal; ``APPROXIMATE_SOLUTION`` with the
            valid prefix of the path; ``TIMEOUT`` (the termination condition
            fired) or ``ABORT`` (the search converged) without any valid
            prefix; ``INVALID_START``, ``INVALID_GOAL`` or
            ``UNRECOGNIZED_GOAL_TYPE`` without a query.
        """
        started = time.perf_counter()
        run = self.last_run = SDSRun(collision_weight=self._params.collision_weight)
        try:
            return self._plan(ptc)
        finally:
            run.time_split["total"] = time.perf_counter() - started
            self._runs.append(run)  # here, once: every way a solve ends (a raise too) leaves its one entry

    def _plan(self, ptc):
        run = self.last_run
        query, failure = self.query()
        if failure is not None:
            return failure
        if self.goal_satisfied(query.start):
            run.returned = "start"
            return self._add(np.array([query.start]), exact=True)
        should_stop = lambda: bool(ptc())  # noqa: E731
        seed = helper_path(self, query, ptc, self.seed_planner) if self.seed_planner is not None else None
        if seed is not None:
            return refine_seed(self, seed, should_stop)
        best = None
        for goal in query.goals:
            if best is not None and should_stop():
                break
            answer = self._search_to(query.start, goal, should_stop)
            if best is None or answer[0] < best[0]:
                best = answer
            if answer[0] == 0.0:  # exact
                break
        difference, path, exact, results, invalid = best
        if not exact and self.fallback_planner is not None and not should_stop():
            run.used_fallback = True
            fallback_started = time.perf_counter()
            try:
                seed = helper_path(self, query, ptc, self.fallback_planner)
                if seed is not None:
                    return refine_seed(self, seed, should_stop)
            finally:  # a fallback that finds nothing has spent its time too
                run.time_split["fallback"] = time.perf_counter() - fallback_started
        run.results, run.invalid_segments = results, invalid
        if path is None:
            run.returned = "none"
            status = ob.PlannerStatus.TIMEOUT if should_stop() else ob.PlannerStatus.ABORT
            return ob.PlannerStatus(status)
        run.returned = "search" if exact else "prefix"
        return self._add(path, exact=exact, difference=difference)

    def _search_to(self, start, goal, should_stop):
        """(difference, followable path or None, exact, results, invalid segments) of one search to ``goal``."""
        si, split = self.getSpaceInformation(), self.last_run.time_split
        if self.initial_path is not None:
            initial = np.array(self.initial_path, dtype=float)
            initial[0], initial[-1] = start, goal
            options = self.refine_options
        else:
            initial = straight_line(start, goal, self._params.nodes)
            options = self.search_options
        refined = search_with_repairs(
            initial, self._energy(), self._params, options, segments_valid_function(si, should_stop),
            self._repair.refinements, should_stop=should_stop, bounds=space_bounds(si),
            retry_without_coarse=self.fallback_planner is None, repair=self._repair.mode,
        )
        split["search"] += refined.search_seconds[0] if refined.search_seconds else 0.0
        split["repairs"] += sum(refined.search_seconds[1:])
        split["checks"] += refined.check_seconds
        path, invalid = refined.last.path, refined.invalid_segments
        if not invalid and self.goal_satisfied(path[-1]):
            return 0.0, path, True, refined.results, invalid
        first_invalid = invalid[0] if invalid else len(path) - 1
        if first_invalid == 0:
            return np.inf, None, False, refined.results, invalid
        prefix = path[: first_invalid + 1]
        return self.goal_difference(prefix[-1]), prefix, False, refined.results, invalid

    def total_energy(self, path: ArrayLike) -> float:
        """float: ``E = L + w_c C`` of a path resampled to the energy's nodes, with the energy this planner
        minimises (``L`` is :func:`sds_ompl.core.energy.path_energy`, eq. 7)."""
        energy, params = self._energy(), self._params
        nodes = resample_path(path, params.nodes)
        if isinstance(energy, PackedObstacles):
            return ObstacleEnergy(energy, params).evaluate(nodes).total_energy
        length = path_energy(nodes) / params.length_scale**2
        return length + params.collision_weight * float(np.sum(energy(nodes)))

    def planner_data(self, data: ob.PlannerData) -> ob.PlannerData:
        """Fill ``data`` with the returned path as a chain of vertices and edges, start and goal marked.

        OMPL's ``getPlannerData`` is not overridden: in the OMPL 2.0.1 wheel a
        Python override aborts the process when ``ompl.tools.Benchmark`` calls
        it (tested), so C++ callers see OMPL's empty default and Python callers
        call this instead.  Returns ``data``.
        """
        run = self.last_run
        if run is not None and run.path is not None:
            self._planner_data_states = path_planner_data(  # the vertices refer to these states: keep them alive
                self.getSpaceInformation(), run.path, data, reaches_goal=run.returned != "prefix")
        return data

    def _add(self, points, exact, difference=0.0):
        points = np.asarray(points, dtype=float)
        if exact and self._smoothing.scope:
            self.last_run.unsmoothed_path = points
            world = self._obstacle_geometry().clearance
            points = shortcut_keeping_clearance(
                points, lambda nodes: point_distances(world, nodes),
                lambda starts, ends, thresholds: segments_reach(world, starts, ends, thresholds),
                segments_valid_function(self.getSpaceInformation()), scope=self._smoothing.scope,
                segment_clearance=lambda starts, ends: segment_distances(world, starts, ends),
            )
        self.last_run.path = points
        path = array_to_path(self.getSpaceInformation(), points)
        self.getProblemDefinition().addSolutionPath(path, not exact, float(difference), self.getName())
        return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION if exact else ob.PlannerStatus.APPROXIMATE_SOLUTION)

    def _obstacle_geometry(self):
        """ObstacleGeometry of the obstacles (a scene's own, or built once from the shapes): energy and distances."""
        if self._geometry is None:
            obstacles = self._obstacles
            self._geometry = getattr(obstacles, "geometry", None) or ObstacleGeometry(obstacles, self.dimension)
        return self._geometry

    # -- what the runs did (the PythonPlanner questions a benchmark asks) ---------------------------------------

    @property
    def run_log(self) -> list[dict[str, Any]]:
        """list of dict: one summary per ``solve()`` (see the class docstring)."""
        # The energies are evaluated here, when asked for: after a coarse-to-fine search the initial one costs a
        # full evaluation of the straight line, and after a culled search the final one a full evaluation of the
        # path, each as much as a short search.
        return [run.summary() for run in self._runs]

    @property
    def iterations(self) -> int | None:
        """int or None: sweeps of the last run, repairs included."""
        return None if self.last_run is None else self.last_run.iterations

    def scoring_params(self, scene: Any) -> EnergyParams:
        """EnergyParams: SDS's own energy scores its paths."""
        return self._params

    def graph_size(self) -> tuple[int, int]:
        """(vertices, edges) of the returned path as a chain (see :meth:`planner_data`)."""
        return (0, 0) if self.last_run is None else self.last_run.graph_size()

    def run_report(self) -> dict[str, Any]:
        """dict: ``returned``, ``fallback``, and the search's own ``initial_energy`` and ``final_energy``."""
        return {} if self.last_run is None else self.last_run.report()
