"""SDS as an ``ompl.base.Planner``: a thin adapter over the OMPL-free core.

The planner reads the start and goals from the problem definition, runs
:func:`sds_ompl.core.refine.search_with_refinement` with OMPL's termination
condition and the space information's segment checks, and returns only a
path that can be followed: the whole path as an exact solution when every
segment passes the motion validator and its end satisfies the goal, else
the valid part from the start up to the first invalid segment as an
approximate solution (OMPL's meaning: valid, short of the goal), else no
solution.  The full search result stays on the planner for inspection.
"""

import collections
import functools
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from ompl import base as ob
from ompl import geometric as og

from ..core.energy import EnergyParams, ObstacleEnergy, PackedObstacles, sigmoid
from ..core.paths import resample_path, straight_line
from ..core.refine import REPAIRS, search_with_refinement
from ..core.search import SearchOptions, six_direction_search
from ..core.smoothing import SCOPES, shortcut_keeping_clearance
from ..geometry.clearance import point_distances, segment_distances, segments_reach
from ..geometry.primitives import obstacle_dimension
from ..geometry.world import ObstacleGeometry
from .base import PythonPlanner
from .problem import array_to_path, path_to_array, segments_valid_function, set_state
from .validity import space_bounds

__all__ = [
    "SDS", "SDSWarning", "clearance_energy", "CULL_FROM_OBSTACLES", "DEFAULT_FALLBACK", "PAPER_STEP",
    "PAPER_WORKSPACE", "RUN_LOG_KEPT",
    "TIME_SPLIT",
]

#: The fallback planner ``SDS(si)`` builds when none is given: an ``ompl.geometric`` class name.
DEFAULT_FALLBACK = "RRTConnect"
#: The paper's step ``delta`` (Section 3.1), in energy model units: 0.1 in its 10-unit workspace.
PAPER_STEP = 0.1
#: The paper's workspace is 10 model units wide; without a scene, ``length_scale`` maps the largest extent
#: of the space's bounds onto it, so that ``T = 0.2`` and the step 0.1 keep their meaning in any problem.
PAPER_WORKSPACE = 10.0


class SDSWarning(UserWarning):
    """SDS was set up in a way that makes it ineffective (the message says why and how to fix it)."""


def clearance_energy(
    clearance: Callable[[NDArray[np.float64]], ArrayLike], temperature: float, length_scale: float = 1.0
) -> Callable[[NDArray[np.float64]], NDArray[np.float64]]:
    """Collision energy from signed distances, for pipelines without the paper's obstacle network.

    ``q(p) = sigmoid(-(d(p) / length_scale) / T)``: 1/2 on an obstacle surface,
    towards 1 inside (negative distance), towards 0 away from obstacles,
    like one face neuron of eq. (3).

    Parameters
    ----------
    clearance : callable
        ``(k, n) float -> (k,) float``: signed distance to the nearest obstacle, negative inside.
    temperature : float
    length_scale : float

    Returns
    -------
    collision_fn : callable
        ``(k, n) float -> (k,) float``.
    """

    def collision_fn(points):
        distances = np.asarray(clearance(points), dtype=float)
        if distances.shape != (len(points),):
            raise ValueError(
                f"clearance_fn must return one signed distance per point, shape ({len(points)},) for points of "
                f"shape {np.shape(points)}; it returned shape {distances.shape}"
            )
        return sigmoid(-distances / (length_scale * temperature))

    return collision_fn


def _checker_clearance(si):
    """``(k, n) -> (k,)``: the validity checker's ``clearance()`` point by point (slow: a Python call each)."""
    checker = si.getStateValidityChecker()
    state = si.allocState()
    return lambda points: np.array([checker.clearance(set_state(state, point)) for point in points], dtype=float)


def _overrides_clearance(checker) -> bool:
    return type(checker).clearance is not ob.StateValidityChecker.clearance


#: The parts of :attr:`SDS.last_time_split`, in seconds: the first search from the straight line, the repairs
#: after it, the motion validator's checks of their paths, and the fallback planner with the refinement of its
#: path (everything of a run that falls back after its own search failed); ``total`` is the whole ``plan``.
TIME_SPLIT = ("search", "repairs", "checks", "fallback", "total")

#: Runs that ``SDS.run_log`` keeps (the latest), so that a long loop of solves does not grow without bound.
RUN_LOG_KEPT = 10_000


@functools.lru_cache(maxsize=64)
def _with_coarse_nodes(options: SearchOptions, coarse_nodes: tuple[int, ...]) -> SearchOptions:
    return replace(options, coarse_nodes=coarse_nodes)


@functools.lru_cache(maxsize=64)
def _with_cull(options: SearchOptions, cull: bool) -> SearchOptions:
    return replace(options, cull=cull)


#: With ``cull=None`` SDS culls from this many obstacles on.  Measured here on constant-density scenes
#: (``benchmarks/sds_scaling.py``'s, the search alone): at 12 obstacles culling costs 1.3-2.0x the uncut
#: sweep's time, at 48 0.5-0.8x, at 480 0.25-0.35x; on the paper's scenes (1 and 3 obstacles) about 1.4x.
CULL_FROM_OBSTACLES = 16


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
    clearance_fn : callable or None
        Without ``obstacles``: a vectorised ``(k, n) float -> (k,) float``
        signed distance to the nearest obstacle (negative inside), turned into
        a collision energy by :func:`clearance_energy`.  With neither, the
        validity checker's ``clearance()`` is used point by point (slow, and
        useless with OMPL's default ``clearance()``, which returns 0: SDS then
        warns with an :class:`SDSWarning`).
    seed_planner : ompl.base.Planner or None
        SDS as a refiner: this planner runs first (same problem, same
        termination condition); its valid path is resampled to ``nodes`` and
        SDS lowers its energy.  The refined path is returned only if it is
        valid and of no higher energy, else the seed's path: never a worse or
        invalid path than the seed.  Without a seed solution SDS plans from
        the straight line as usual.
    fallback_planner : ompl.base.Planner, str or None
        Used only when the search from the straight line ends without an exact path (the energy's minimum
        lies in collision): this planner then runs on the same problem within what is left of the
        termination condition, and SDS refines its path as with ``seed_planner``.  A string names an
        ``ompl.geometric`` planner class, built here on ``si``; the default, :data:`DEFAULT_FALLBACK`, is
        RRT-Connect, so ``SDS(si)`` is exact wherever RRT-Connect is, as the registry's ``sds`` is.
        ``None``: no fallback, the paper's plain scheme (a search in collision then returns the valid
        prefix as an approximate solution).
    smooth : bool or {"path", "run"}
        Shortcut the exact path before returning it
        (:func:`sds_ompl.core.smoothing.shortcut_keeping_clearance`): ``True``
        or ``"path"`` never below the path's own minimum clearance, ``"run"``
        never nearer to the obstacles than the nodes each shortcut replaces
        (stricter, less smooth).  Fewer nodes, a shorter and smoother path,
        no longer the energy's minimiser; ``last_unsmoothed_path`` keeps
        SDS's own.
        Needs ``obstacles`` in 3-D (their exact segment distances).
    simplify_seed : bool
        Shortcut the seed's path with OMPL's ``PathSimplifier`` (within the
        termination condition) before refining it.  Off by default: a
        shortcut path usually already sits in a local minimum of the energy
        (it hugs the obstacles' edges), so SDS then seldom moves it.
    step : float or None
        ``delta`` of eq. (8), or ``delta_0`` of eq. (9), in state-space units.
        ``None`` is ``model_step`` times the energy's ``length_scale``.
    model_step : float
        The step in energy model units, used when ``step`` is ``None``: the
        paper's 0.1, which is 0.1 on the paper's scenes, 2 mm on the arm
        scene (``length_scale: 20``) and 1 % of the largest extent of the
        bounds without a scene.
    nodes : int or None
        Path nodes (start and goal included).
    temperature, collision_weight : float or None
        ``T`` and ``w_c`` of the energy.
    variable_step : bool
        Eq. (9).
    node_reduction : bool
        Algorithm 1.
    coarse_nodes : sequence of int or None
        Coarse-to-fine levels of a search from the straight line (see
        :class:`~sds_ompl.core.search.SearchOptions`): ``None`` is one level
        at a quarter of ``nodes`` (25 of 100), none below 20 nodes or with
        ``node_reduction``; ``()`` none, the paper's schemes.  The level pays
        with every energy: with the checker's ``clearance()`` in the user
        worlds of ``benchmarks/user_checker_cost.py`` it cut the solve from
        294 to 118 ms (2-D), 772 to 304 ms (3-D) and 2.1 to 1.1 s (7-D); with
        culling, the single level's repairs cost more than the level saves at
        240 and 480 obstacles (``benchmarks/sds_scaling.py --coarse-nodes``).
        On the arm's joint space (``benchmarks/arm_joint_space.py``) it settles
        in another local minimum: a joint path of 4.3 rad against 2.2 without
        it, at 1.17x the time.  Seed paths (``seed_path``, a seed or fallback
        planner's) are refined at the full count.
    max_iterations : int
        Sweep limit.
    tolerance : float
        Converged when a sweep lowers the total energy by no more than this.
    seed_path : (m, n) float or None
        Initial path instead of the straight start-goal line; resampled to
        ``nodes`` and its end points replaced by the problem's start and goal.
    step_floor : float or None
        Smallest variable step (default ``step / 10``).
    refinements : int
        When the converged path fails the motion validator (the energy
        minimum can sit in collision, Section 3.1), repair it: search on
        from it (see ``repair``), up to this many times, while the
        termination condition allows, moving the nodes near the colliding
        segments first.  0 gives the paper's plain scheme.  Without a
        ``fallback_planner``, a coarse-to-fine search that still collides
        is followed by the full-count search and its own repairs.
    repair : {"weight", "step"}
        Each repair multiplies the collision weight by
        :data:`~sds_ompl.core.refine.REPAIR_WEIGHT_FACTOR` (4), or halves the
        step (:func:`~sds_ompl.core.refine.search_with_refinement`).
    sphere_exponent : {2, 3} or None
    length_scale : float or None
        State units per energy model unit (see :class:`~sds_ompl.core.energy.EnergyParams`).
        ``None``: the scene's, else the largest extent of the bounds over
        :data:`PAPER_WORKSPACE` (1 on the paper's 10-unit scenes).
    node_order : {None, "sequential", "red-black"}
        See :class:`~sds_ompl.core.search.SearchOptions`: ``None`` is the
        paper's sequential order with the compiled network (3-D obstacles),
        red-black with any vectorised energy.
    cull : bool or None
        Certified culling with the compiled network and a fixed step
        (:mod:`sds_ompl.core.culled_sweep`): the same moves, each node
        evaluating only the obstacles that can change its move.  The
        searches' histories then hold ``L`` per sweep but not ``C`` or ``E``
        (NaN; :attr:`final_energy` is evaluated when read); ``False`` records
        them, as the paper's schemes in the registry do (Table 1 reads them).
        ``None``: culling from :data:`CULL_FROM_OBSTACLES` obstacles on (below
        it, anchoring each node costs more than evaluating every obstacle).
        Where culling cannot apply (a variable step, red-black order, other
        dimensions, a ``clearance_fn`` or the checker's ``clearance()``)
        ``True`` is ignored; :attr:`cull` says what is in force.
    name : str

    Notes
    -----
    Energy parameters left at ``None`` come from the scene's ``energy:``
    section when ``obstacles`` is a scene, else from
    :class:`~sds_ompl.core.energy.EnergyParams`' defaults (the paper's
    calibration).

    Goals: ``GoalState``; ``GoalStates``, planned to one goal state after
    another, nearest to the start first (by the space's distance), until one
    gives an exact solution or the termination condition fires (the best
    answer is returned); any ``GoalSampleableRegion``, from up to
    :data:`~sds_ompl.planners.base.GOAL_SAMPLE_TRIES` valid samples, the same
    way.  A start that already satisfies the goal is a one-state exact
    solution.

    Attributes
    ----------
    last_result : sds_ompl.core.search.SearchResult or None
        The last search (the last refinement's, if any), including its full
        path even when it collides; reset by ``clear()``.
    last_results : list of SearchResult
        Every search of the last run, the plain scheme first.
    last_invalid_segments : list of int
        Segments of the searched path that the motion validator rejected.
    last_seed_path : (m, n) float or None
        The seed (or fallback) planner's valid path of the last run.
    used_fallback : bool
        The last run's search from the straight line failed and the fallback planner's path was refined.
    last_unsmoothed_path : (m, n) float or None
        With ``smooth``: the exact path before the smoothing pass.
    last_path : (m, n) float or None
        The path the last run returned.
    last_time_split : dict of str to float
        Seconds of the last run by part (see :data:`TIME_SPLIT`); what ``total`` has beyond the parts is
        the planner's own Python (goals, states, smoothing, solution paths).
    last_returned : str or None
        Which path the last run returned: ``"search"`` (the whole searched
        path, exact), ``"prefix"`` (its valid part, approximate), ``"refined"``
        (the seed planner's path with its energy lowered), ``"seed"`` (the
        seed planner's path as it came, when refining did not give a valid
        path of no higher energy), ``"start"`` (start satisfies the goal) or
        ``"none"``.
    run_log : list of dict
        One summary per ``solve()`` (the latest :data:`RUN_LOG_KEPT`), kept
        across ``clear()`` so that the runs of an ``ompl.tools.Benchmark`` can
        be read afterwards.
    """

    def __init__(
        self, si: ob.SpaceInformation, obstacles: Any = None, *, clearance_fn: Callable | None = None,
        seed_planner: ob.Planner | None = None, simplify_seed: bool = False, step: float | None = None,
        fallback_planner: ob.Planner | str | None = DEFAULT_FALLBACK, smooth: bool | str = False,
        model_step: float = PAPER_STEP,
        nodes: int | None = None, temperature: float | None = None, collision_weight: float | None = None,
        variable_step: bool = False, node_reduction: bool = False, max_iterations: int = 10_000,
        tolerance: float = 1e-9, seed_path: ArrayLike | None = None, step_floor: float | None = None,
        refinements: int = 4, repair: str = "weight", sphere_exponent: int | None = None,
        length_scale: float | None = None, node_order: str | None = None, coarse_nodes: Sequence[int] | None = None,
        cull: bool | None = None, name: str = "SDS",
    ) -> None:
        super().__init__(si, name)
        if obstacles is not None and clearance_fn is not None:
            raise ValueError("give SDS either obstacles or a clearance_fn, not both")
        if clearance_fn is not None and not callable(clearance_fn):
            raise TypeError(f"clearance_fn must be callable (k, n) -> (k,), got {type(clearance_fn).__name__}")
        if not model_step > 0:
            raise ValueError(f"model_step must be > 0, got {model_step}")
        section = getattr(obstacles, "energy_overrides", None)
        if length_scale is None and section is None:
            length_scale = self._bounds_scale(si)
        # Validates every value now rather than at the first solve.
        self._params = EnergyParams.from_overrides(
            section, temperature=temperature, collision_weight=collision_weight, nodes=nodes,
            sphere_exponent=sphere_exponent, length_scale=length_scale,
        )
        self._model_step = float(model_step)
        step = self._model_step * self._params.length_scale if step is None else step
        self._options = SearchOptions(
            step=step, variable_step=variable_step, step_floor=step_floor, node_reduction=node_reduction,
            max_iterations=max_iterations, tolerance=tolerance, node_order=node_order,
        )
        if cull is not None and not isinstance(cull, (bool, np.bool_)):
            raise ValueError(f"cull must be None, True or False, got {cull!r}")
        self._cull = cull
        self.coarse_nodes = coarse_nodes
        if not (isinstance(refinements, (int, np.integer)) and refinements >= 0):
            raise ValueError(f"refinements must be an integer >= 0, got {refinements!r}")
        self.refinements = int(refinements)
        if repair not in REPAIRS:
            raise ValueError(f"repair must be one of {REPAIRS}, got {repair!r}")
        self.repair = repair
        self._obstacles = obstacles
        self._clearance_fn = clearance_fn
        self._check_obstacle_dimension()
        self.seed_planner = seed_planner
        self.fallback_planner = self._helper_planner(si, fallback_planner)
        if isinstance(smooth, (bool, np.bool_)):
            smooth = "path" if smooth else False
        elif smooth not in SCOPES:  # 1 or 0 are refused too: True or False say what they mean
            raise ValueError(f"smooth must be False, True or one of {SCOPES}, got {smooth!r}")
        self.smooth = smooth
        if self.smooth and (obstacles is None or isinstance(obstacles, PackedObstacles) or self.dimension != 3):
            raise ValueError("smooth=True needs obstacles in 3-D: the pass keeps their exact segment distances")
        self.simplify_seed = bool(simplify_seed)
        self._ready_helpers = set()  # ids of seed or fallback planners set up already
        self._packed = None
        self._collision_fn = None  # (source key, callable) of a clearance-based energy
        self._kernels_run_on = None  # the energy whose kernels setup() has loaded
        self._geometry = None  # the obstacles' geometry, built at its first use (energy packing, smoothing)
        self._warned = False
        self.seed_path = seed_path
        self._runs = collections.deque(maxlen=RUN_LOG_KEPT)
        self._split = self.last_time_split = dict.fromkeys(TIME_SPLIT, 0.0)
        self._forget()

    @staticmethod
    def _helper_planner(si, planner):
        if planner is None or isinstance(planner, ob.Planner):
            return planner
        if isinstance(planner, str) and isinstance(getattr(og, planner, None), type) and issubclass(
                getattr(og, planner), ob.Planner):
            return getattr(og, planner)(si)
        raise ValueError(f"fallback_planner must be an ompl.base.Planner, the name of an ompl.geometric planner "
                         f"class (such as {DEFAULT_FALLBACK!r}) or None, got {planner!r}")

    @staticmethod
    def _bounds_scale(si):
        low, high = space_bounds(si)
        extent = float(np.max(high - low)) if len(low) else 0.0
        return extent / PAPER_WORKSPACE if np.isfinite(extent) and extent > 0 else 1.0

    def _check_obstacle_dimension(self):
        obstacles = self._obstacles
        if obstacles is None:
            return
        if isinstance(obstacles, PackedObstacles):
            dimension = obstacles.dimension
        else:
            dimension = getattr(getattr(obstacles, "geometry", None), "dimension", None)
            if dimension is None:
                dimension = obstacle_dimension(obstacles, default=self.dimension)
        if dimension != self.dimension:
            raise ValueError(f"the obstacles are {dimension}-D but the state space is {self.dimension}-D")

    def _forget(self):
        self.last_result = None
        self.last_results = []
        self.last_invalid_segments = []
        self.last_returned = None
        self.last_path = None
        self.last_seed_path = None
        self.used_fallback = False
        self.last_unsmoothed_path = None

    # -- parameters, named as OMPL planners name theirs ------------------------------------------------------

    def _replace_params(self, **changes):
        self._params = replace(self._params, **changes)
        self._packed = None
        self._collision_fn = None  # (source key, callable) of a clearance-based energy

    def _replace_options(self, **changes):
        self._options = replace(self._options, **changes)

    step = property(lambda self: self._options.step, lambda self, v: self._replace_options(step=float(v)))
    variable_step = property(
        lambda self: self._options.variable_step, lambda self, v: self._replace_options(variable_step=bool(v))
    )
    node_reduction = property(
        lambda self: self._options.node_reduction, lambda self, v: self._replace_options(node_reduction=bool(v))
    )
    max_iterations = property(
        lambda self: self._options.max_iterations, lambda self, v: self._replace_options(max_iterations=int(v))
    )
    tolerance = property(
        lambda self: self._options.tolerance, lambda self, v: self._replace_options(tolerance=float(v))
    )
    step_floor = property(lambda self: self._options.step_floor, lambda self, v: self._replace_options(step_floor=v))
    nodes = property(lambda self: self._params.nodes, lambda self, v: self._replace_params(nodes=int(v)))
    temperature = property(
        lambda self: self._params.temperature, lambda self, v: self._replace_params(temperature=float(v))
    )
    collision_weight = property(
        lambda self: self._params.collision_weight, lambda self, v: self._replace_params(collision_weight=float(v))
    )

    @property
    def coarse_nodes(self) -> tuple[int, ...]:
        """tuple of int: the coarse-to-fine levels of a search from the straight line, as in force."""
        if self._coarse_nodes is not None:
            return self._coarse_nodes
        nodes = self._params.nodes
        if nodes < 20 or self._options.node_reduction:
            return ()
        return ((nodes + 3) // 4,)

    @coarse_nodes.setter
    def coarse_nodes(self, value: Sequence[int] | None) -> None:
        if value is not None:
            value = replace(self._options, coarse_nodes=tuple(value)).coarse_nodes  # validated there
        self._coarse_nodes = value

    @property
    def energy_params(self) -> EnergyParams:
        """EnergyParams: the energy this planner minimises."""
        return self._params

    @property
    def search_options(self) -> SearchOptions:
        """SearchOptions: how a search from the straight line runs (seed paths are refined without coarse levels)."""
        return _with_coarse_nodes(self.refine_options, self.coarse_nodes)

    @property
    def refine_options(self) -> SearchOptions:
        """SearchOptions: how a seed path (``seed_path``, a seed or fallback planner's) is refined."""
        return _with_cull(self._options, self.cull)

    @property
    def cull(self) -> bool:
        """bool: whether the searches cull (see the ``cull`` parameter), as in force for this planner.

        False wherever culling cannot apply, whatever ``cull`` asked for: it needs the compiled 3-D
        network (``obstacles`` in 3-D, sequential node order) and a fixed step.
        """
        options = self._options
        applicable = (self._obstacles is not None and self.dimension == 3 and not options.variable_step
                      and options.node_order in (None, "sequential"))
        if not applicable or self._cull is False:
            return False
        return self._cull is True or self._energy().obstacle_count >= CULL_FROM_OBSTACLES

    @cull.setter
    def cull(self, value: bool | None) -> None:
        if value is not None and not isinstance(value, (bool, np.bool_)):
            raise ValueError(f"cull must be None, True or False, got {value!r}")
        self._cull = value

    @property
    def energy_source(self) -> str:
        """str: ``"obstacles"`` (the paper's network), ``"clearance_fn"`` or ``"checker"`` (its ``clearance()``)."""
        if self._obstacles is not None:
            return "obstacles"
        return "clearance_fn" if self._clearance_fn is not None else "checker"

    @property
    def uses_scene_energy(self) -> bool:
        """bool: True for the paper's obstacle network."""
        return self._obstacles is not None

    def settings(self) -> dict[str, Any]:
        """dict: every setting that shapes a run, by name (the wheel does not bind OMPL's ``params()``)."""
        params, options = self._params, self._options
        return {
            "step": options.step, "nodes": params.nodes, "temperature": params.temperature,
            "collision_weight": params.collision_weight, "length_scale": params.length_scale,
            "sphere_exponent": params.sphere_exponent, "variable_step": options.variable_step,
            "node_reduction": options.node_reduction, "coarse_nodes": list(self.coarse_nodes),
            "step_floor": options.floor, "max_iterations": options.max_iterations, "tolerance": options.tolerance,
            "refinements": self.refinements, "repair": self.repair,
            "energy": self.energy_source,
            "seed_planner": None if self.seed_planner is None else self.seed_planner.getName(),
            "fallback_planner": None if self.fallback_planner is None else self.fallback_planner.getName(),
            "smooth": self.smooth, "cull": self.cull,
        }

    # -- the planner interface ------------------------------------------------------------------------------

    def setup(self) -> None:
        """Configure: pack the energy network and load the compiled kernels (no search of the problem)."""
        super().setup()
        energy = self._energy()
        if self._kernels_run_on is not energy:
            # numba loads a kernel from its disk cache at its first call, and its first kernel in a process
            # loads numba's typing machinery too (0.3-0.7 s in all): here, not in the first solve's time
            low, high = space_bounds(self.getSpaceInformation())
            line = straight_line(np.where(np.isfinite(low), low, 0.0), np.where(np.isfinite(high), high, 1.0), 8)
            resample_path(line, 3)  # every search resamples
            if isinstance(energy, PackedObstacles) and energy.dimension == 3:
                six_direction_search(line, energy, replace(self._params, nodes=8),
                                     replace(self.search_options, coarse_nodes=(), max_iterations=1))
            self._kernels_run_on = energy

    def _energy(self):
        """The search's energy: packed obstacles, or a vectorised collision-energy callable."""
        params = self._params
        if self._obstacles is not None:
            if self._packed is None:
                obstacles = self._obstacles
                if isinstance(obstacles, PackedObstacles):
                    self._packed = obstacles
                else:
                    self._packed = self._obstacle_geometry().energy_obstacles(params.length_scale)
            return self._packed
        source = self._clearance_fn
        if source is None:
            source = self.getSpaceInformation().getStateValidityChecker()
        key = (id(source), params.temperature, params.length_scale)
        if self._collision_fn is None or self._collision_fn[0] != key:  # one callable: its slice size is kept
            self._collision_fn = (key, self._new_collision_fn())
        return self._collision_fn[1]

    def _new_collision_fn(self):
        params = self._params
        if self._clearance_fn is not None:
            return clearance_energy(self._clearance_fn, params.temperature, params.length_scale)
        si = self.getSpaceInformation()
        if not self._warned and not _overrides_clearance(si.getStateValidityChecker()):
            self._warned = True
            warnings.warn(
                SDSWarning(
                    f"{self.getName()} has no obstacle energy: the validity checker does not override clearance(), "
                    "so the energy is flat and SDS returns the straight line unchanged. Fix it in one of three "
                    "ways: pass the obstacles (SDS(si, obstacles=[Box(...), Sphere(...)])), pass a vectorised "
                    "clearance_fn(points) -> signed distances, or give the checker a clearance(state) method."
                ),
                stacklevel=2,
            )
        return clearance_energy(_checker_clearance(si), params.temperature, params.length_scale)

    def clear(self) -> None:
        """Forget the last run (OMPL's Benchmark calls this before every run)."""
        super().clear()  # without it the planner input states are spent after the first run
        self._forget()
        for helper in (self.seed_planner, self.fallback_planner):
            if helper is not None:
                helper.clear()

    def plan(self, ptc: ob.PlannerTerminationCondition) -> ob.PlannerStatus:
        """Search from the straight line (or the seed path) to each goal until exact or ``ptc`` fires.

        :attr:`last_time_split` says where the time went.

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
        self._split = dict.fromkeys(TIME_SPLIT, 0.0)
        status = self._plan(ptc)
        self._split["total"] = time.perf_counter() - started
        self.last_time_split = self._split
        return status

    def _plan(self, ptc):
        self._forget()
        query, failure = self.query()
        if failure is not None:
            return failure
        if self.goal_satisfied(query.start):
            self.last_returned = "start"
            return self._add(np.array([query.start]), exact=True)
        should_stop = lambda: bool(ptc())  # noqa: E731
        seed = self._seed_path(query, ptc, self.seed_planner) if self.seed_planner is not None else None
        if seed is not None:
            return self._refine_seed(seed, should_stop)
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
            fallback_started = time.perf_counter()
            seed = self._seed_path(query, ptc, self.fallback_planner)
            if seed is not None:
                self.used_fallback = True
                status = self._refine_seed(seed, should_stop)
                self._split["fallback"] = time.perf_counter() - fallback_started
                return status
        self.last_results, self.last_result, self.last_invalid_segments = results, results[-1], invalid
        self._runs.append(self._run_summary())
        if path is None:
            self.last_returned = "none"
            status = ob.PlannerStatus.TIMEOUT if should_stop() else ob.PlannerStatus.ABORT
            return ob.PlannerStatus(status)
        self.last_returned = "search" if exact else "prefix"
        return self._add(path, exact=exact, difference=difference)

    def _search_to(self, start, goal, should_stop):
        """(difference, followable path or None, exact, results, invalid segments) of one search to ``goal``."""
        si = self.getSpaceInformation()
        if self.seed_path is not None:
            initial = np.array(self.seed_path, dtype=float)
            initial[0], initial[-1] = start, goal
            options = self.refine_options
        else:
            initial = straight_line(start, goal, self._params.nodes)
            options = self.search_options
        refined = search_with_refinement(
            initial, self._energy(), self._params, options, segments_valid_function(si, should_stop), self.refinements,
            should_stop=should_stop, bounds=space_bounds(si), retry_without_coarse=self.fallback_planner is None,
            repair=self.repair,
        )
        self._split["search"] += refined.search_seconds[0] if refined.search_seconds else 0.0
        self._split["repairs"] += sum(refined.search_seconds[1:])
        self._split["checks"] += refined.check_seconds
        path, invalid = refined.last.path, refined.invalid_segments
        if not invalid and self.goal_satisfied(path[-1]):
            return 0.0, path, True, refined.results, invalid
        first_invalid = invalid[0] if invalid else len(path) - 1
        if first_invalid == 0:
            return np.inf, None, False, refined.results, invalid
        prefix = path[: first_invalid + 1]
        return self.goal_difference(prefix[-1]), prefix, False, refined.results, invalid

    def _seed_path(self, query, ptc, planner):
        """``planner``'s exact path on the same start and goal, or None."""
        si = self.getSpaceInformation()
        seed_pdef = ob.ProblemDefinition(si)
        seed_pdef.addStartState(query.start_state)
        seed_pdef.setGoal(self.getProblemDefinition().getGoal())
        planner.clear()
        planner.setProblemDefinition(seed_pdef)
        if id(planner) not in self._ready_helpers:  # OMPL warns when a planner is set up twice; clear() keeps it
            planner.setup()
            self._ready_helpers.add(id(planner))
        self._seed_pdef = seed_pdef  # the planner refers to it: keep it alive with the planner
        status = planner.solve(ptc)
        if status.getStatus() != ob.PlannerStatus.EXACT_SOLUTION or not seed_pdef.hasExactSolution():
            return None
        solution = seed_pdef.getSolutionPath()
        if self.simplify_seed:
            solution = og.PathGeometric(solution)
            og.PathSimplifier(si).simplify(solution, ptc)
        path = path_to_array(solution, self.dimension)
        if len(path) < 2:  # an exact solution's motions passed this space information's validator already
            return None
        self.last_seed_path = path
        return path

    def _refine_seed(self, seed, should_stop):
        """Lower the seed path's energy; return the refined path only if valid and no higher in energy."""
        si = self.getSpaceInformation()
        energy, params = self._energy(), self._params
        initial = resample_path(seed, params.nodes)
        refined = search_with_refinement(
            initial, energy, params, self.refine_options, segments_valid_function(si, should_stop), self.refinements,
            should_stop=should_stop, bounds=space_bounds(si), repair=self.repair,
        )
        self.last_results, self.last_result = refined.results, refined.last
        self.last_invalid_segments = refined.invalid_segments
        valid = not refined.invalid_segments and self.goal_satisfied(refined.last.path[-1])
        keep = valid and not np.array_equal(refined.last.path, initial) and self._no_higher_energy(refined, seed)
        self._runs.append(self._run_summary())
        self.last_returned = "refined" if keep else "seed"
        return self._add(refined.last.path if keep else seed, exact=True)

    def _no_higher_energy(self, refined, seed):
        """Whether the refined path's ``E`` (this planner's weight) is at most the seed's, as :meth:`path_energy`
        scores them with the compiled network; with a callable energy, whose evaluation can cost more than the
        termination condition leaves, read from the searches' histories (the first search's start is the
        seed resampled, as :meth:`path_energy` resamples it)."""
        if isinstance(self._energy(), PackedObstacles):
            return self.path_energy(refined.last.path) <= self.path_energy(seed)
        weight = self._params.collision_weight
        first = refined.results[0]
        seed_energy = first.path_energy[0] + weight * first.collision_energy[0]
        for result in reversed(refined.results):  # a search stopped before it moved ends where the one before did
            if not np.isnan(result.collision_energy[-1]):
                return bool(result.path_energy[-1] + weight * result.collision_energy[-1] <= seed_energy)
        return False  # NaN throughout: stopped before any energy was known, so the seed stays

    def path_energy(self, path: ArrayLike) -> float:
        """float: ``E`` of a path resampled to ``nodes``, with the energy this planner minimises."""
        energy, params = self._energy(), self._params
        nodes = resample_path(path, params.nodes)
        if isinstance(energy, PackedObstacles):
            return ObstacleEnergy(energy, params).evaluate(nodes).total_energy
        length = float((np.diff(nodes, axis=0) ** 2).sum()) / params.length_scale**2
        return length + params.collision_weight * float(np.sum(energy(nodes)))

    def planner_data(self, data: ob.PlannerData) -> ob.PlannerData:
        """Fill ``data`` with the returned path as a chain of vertices and edges, start and goal marked.

        OMPL's ``getPlannerData`` is not overridden: in the OMPL 2.0.1 wheel a
        Python override aborts the process when ``ompl.tools.Benchmark`` calls
        it (tested), so C++ callers see OMPL's empty default and Python callers
        call this instead.  Returns ``data``.
        """
        points = self.last_path
        if points is None:
            return data
        si = self.getSpaceInformation()
        states = [set_state(si.allocState(), point) for point in points]
        self._planner_data_states = states  # the vertices refer to these states: keep them alive
        indices = []
        for position, state in enumerate(states):
            vertex = ob.PlannerDataVertex(state)
            if position == 0:
                indices.append(data.addStartVertex(vertex))
            elif position == len(states) - 1 and self.last_returned != "prefix":
                indices.append(data.addGoalVertex(vertex))
            else:
                indices.append(data.addVertex(vertex))
        for first, second in zip(indices[:-1], indices[1:]):
            data.addEdge(first, second)
        return data

    def _add(self, points, exact, difference=0.0):
        points = np.asarray(points, dtype=float)
        if exact and self.smooth:
            self.last_unsmoothed_path = points
            world = self._clearance_world()
            points = shortcut_keeping_clearance(
                points, lambda nodes: point_distances(world, nodes),
                lambda starts, ends, thresholds: segments_reach(world, starts, ends, thresholds),
                segments_valid_function(self.getSpaceInformation()), scope=self.smooth,
                segment_clearance=lambda starts, ends: segment_distances(world, starts, ends),
            )
        self.last_path = points
        path = array_to_path(self.getSpaceInformation(), points)
        self.getProblemDefinition().addSolutionPath(path, not exact, float(difference), self.getName())
        return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION if exact else ob.PlannerStatus.APPROXIMATE_SOLUTION)

    def _obstacle_geometry(self):
        """ObstacleGeometry of the obstacles (a scene's own, or built once from the shapes): energy and distances."""
        if self._geometry is None:
            obstacles = self._obstacles
            self._geometry = getattr(obstacles, "geometry", None) or ObstacleGeometry(obstacles, self.dimension)
        return self._geometry

    def _clearance_world(self):
        return self._obstacle_geometry().clearance

    # -- what the last run did ------------------------------------------------------------------------------

    @property
    def run_log(self) -> list[dict[str, Any]]:
        """list of dict: one summary per ``solve()`` (see the class docstring)."""
        # The energies are evaluated here, when asked for: after a coarse-to-fine search the initial one costs a
        # full evaluation of the straight line, and after a culled search the final one a full evaluation of the
        # path, each as much as a short search.
        return [dict(summary, initial_energy=float(initial_energy_of()), **energies_of())
                for initial_energy_of, energies_of, summary in self._runs]

    def _run_summary(self):
        result = self.last_result
        weight = self._params.collision_weight

        def energies_of():
            length, collision, _ = result.final_energies
            return {"total_energy": length + weight * collision, "path_energy": length, "collision_energy": collision}

        return self.last_results[0].initial_energy_of, energies_of, {
            "iterations": self.iterations,
            "refinements": self.refinements_used,
            "nodes": len(result.path),
            "search_status": result.status,
            "invalid_segments": len(self.last_invalid_segments),
        }

    @property
    def iterations(self) -> int | None:
        """int or None: sweeps of the last run, refinements included."""
        return sum(result.iterations for result in self.last_results) if self.last_results else None

    @property
    def refinements_used(self) -> int | None:
        """int or None: searches of the last run after its first (repairs, and a retry without coarse levels)."""
        return len(self.last_results) - 1 if self.last_results else None

    @property
    def initial_energy(self) -> float | None:
        """float or None: total energy of the last run's initial path."""
        return self.last_results[0].initial_energy if self.last_results else None

    @property
    def energy_history(self) -> NDArray[np.float64] | None:
        """(k,) float or None: total energy after each sweep of the last run (refinements appended).

        Each search's rows use its own collision weight (a weight repair's is heavier, a coarse level's
        scaled); a later search's first row (its starting path, the one before's last) is not repeated.
        A culled search (:attr:`cull`) records no ``E`` per sweep: its rows are NaN, and its ``L`` per sweep
        is in ``last_results[k].path_energy``.  :attr:`final_energy` is the last path's energy with this
        planner's weight, evaluated in full after a culled search.
        """
        if not self.last_results:
            return None
        return np.concatenate([self.last_results[0].total_energy] + [r.total_energy[1:] for r in self.last_results[1:]])

    @property
    def final_energy(self) -> float | None:
        """float or None: total energy of the last run's final path (the searched path, valid or not)."""
        result = self.last_result
        if result is None:
            return None
        # L and C are the last search's own; the weight is this planner's, not a weight repair's heavier one
        length, collision, _ = result.final_energies
        return float(length + self._params.collision_weight * collision)

