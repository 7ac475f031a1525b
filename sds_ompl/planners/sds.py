"""OMPL adapters: SDS as an ``ompl.base.Planner``, and problem setup from a scene.

The planner is a thin layer over :mod:`sds_ompl.search`: it reads the start
and goal from the problem definition, runs the search with OMPL's termination
condition, checks every segment of the result with the space information's
motion validator and reports an exact solution only when all of them pass.
"""

from dataclasses import replace

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from .collision import CollisionWorld, SceneMotionValidator, SceneValidityChecker
from .energy import EnergyParams, PackedObstacles, pack_obstacles, sigmoid
from .paths import straight_line
from .search import SearchOptions, six_direction_search

__all__ = ["PythonPlanner", "SDS", "invalid_segments", "clearance_energy", "scene_space", "scene_setup", "path_to_array", "array_to_path"]


def scene_space(scene):
    """ompl.base.RealVectorStateSpace: the scene's bounded 3D workspace."""
    space = ob.RealVectorStateSpace(3)
    bounds = ob.RealVectorBounds(3)
    for axis in range(3):
        bounds.setLow(axis, float(scene.low[axis]))
        bounds.setHigh(axis, float(scene.high[axis]))
    space.setBounds(bounds)
    return space


def _set_state(state, point):
    for axis in range(3):
        state[axis] = float(point[axis])
    return state


def scene_setup(scene, margin=0.0):
    """A ``SimpleSetup`` for a scene, with its FCL validity checker, start and goal.

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
    margin : float
        Safety margin of the validity checker.

    Returns
    -------
    setup : ompl.geometric.SimpleSetup
    checker : SceneValidityChecker
        Its ``motion_validator`` attribute holds the :class:`SceneMotionValidator`.
        Keep a reference to it: the Python objects must outlive the setup.
    """
    space = scene_space(scene)
    setup = og.SimpleSetup(space)
    si = setup.getSpaceInformation()
    world = CollisionWorld(scene, margin)
    checker = SceneValidityChecker(si, world)
    checker.motion_validator = SceneMotionValidator(si, world)
    setup.setStateValidityChecker(checker)
    si.setMotionValidator(checker.motion_validator)
    start, goal = space.allocState(), space.allocState()
    setup.setStartAndGoalStates(_set_state(start, scene.start), _set_state(goal, scene.goal))
    return setup, checker


def path_to_array(path):
    """(m, 3) float: the states of an ``og.PathGeometric``."""
    return np.array([[state[0], state[1], state[2]] for state in path.getStates()], dtype=float)


def array_to_path(si, points):
    """og.PathGeometric through ``points`` (m, 3)."""
    path = og.PathGeometric(si)
    state = si.allocState()  # append() copies the state, so one scratch state serves every waypoint
    for x, y, z in np.asarray(points, dtype=float).tolist():
        state[0], state[1], state[2] = x, y, z
        path.append(state)
    return path


def invalid_segments(si, points):
    """Indices of the segments of a polyline that the space information's motion validator rejects.

    A segment counts as valid when its first state is valid and the motion
    validator accepts the motion (so an invalid start or goal fails too).  An
    exact :class:`SceneMotionValidator` is asked for all segments in one
    compiled call; any other validator is asked segment by segment.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    points : (m, 3) float

    Returns
    -------
    invalid : list of int
    """
    validator = si.getMotionValidator()
    if isinstance(validator, SceneMotionValidator):
        return [int(i) for i in np.flatnonzero(~validator.segments_valid(points))]
    first, second = si.allocState(), si.allocState()
    invalid = []
    for i in range(len(points) - 1):
        _set_state(first, points[i])
        _set_state(second, points[i + 1])
        if not (si.isValid(first) and si.isValid(second) and si.checkMotion(first, second)):
            invalid.append(i)
    return invalid


def clearance_energy(si, temperature):
    """Collision energy from a validity checker's ``clearance()``, for pipelines without a scene.

    ``q(p) = sigmoid(-clearance(p) / T)``: 1/2 on an obstacle surface, towards 1
    inside (negative clearance), towards 0 away from obstacles, like one
    face neuron of eq. (3).  With OMPL's default ``clearance()``, which
    returns 0 everywhere, the energy is flat and SDS keeps its initial path.

    Returns
    -------
    collision_fn : callable
        ``(k, 3) float -> (k,) float``.
    """
    checker = si.getStateValidityChecker()
    state = si.allocState()

    def collision_fn(points):
        distances = np.array([checker.clearance(_set_state(state, point)) for point in points], dtype=float)
        return sigmoid(-distances / temperature)

    return collision_fn


class PythonPlanner(ob.Planner):
    """Base of the package's Python planners: ``solve`` never lets an exception escape into OMPL.

    An exception that crossed into C++ would end an ``ompl.tools.Benchmark``
    campaign; instead it is logged, kept in :attr:`last_error`, and the run
    returns ``PlannerStatus.CRASH``, which the benchmark records as a failed
    run.  Subclasses implement :meth:`plan`.
    """

    def __init__(self, si, name):
        super().__init__(si, name)
        self.last_error = None

    def solve(self, ptc):
        """Run :meth:`plan`; an exception becomes ``PlannerStatus.CRASH``."""
        self.last_error = None
        try:
            return self.plan(ptc)
        except Exception as error:  # noqa: BLE001 - any failure is one failed run, not a lost campaign
            import traceback

            from ompl import util as ou

            self.last_error = f"{type(error).__name__}: {error}"
            ou.OMPL_ERROR(f"{self.getName()} crashed: {self.last_error}\n{traceback.format_exc()}")
            return ob.PlannerStatus(ob.PlannerStatus.CRASH)

    def plan(self, ptc):
        """The planner's own solve; returns an ``ompl.base.PlannerStatus``."""
        raise NotImplementedError

    def query(self):
        """The start and goal points of the problem definition.

        Goals with ``getState()`` give their state; sampleable goal regions
        give one sample.

        Returns
        -------
        start, goal : (3,) float or None
        failure : ompl.base.PlannerStatus or None
            ``INVALID_START`` or ``UNRECOGNIZED_GOAL_TYPE`` when there is no query.
        """
        si = self.getSpaceInformation()
        start_state = self.getPlannerInputStates().nextStart()
        if start_state is None:
            return None, None, ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
        goal = self.getProblemDefinition().getGoal()
        if hasattr(goal, "getState"):
            goal_state = goal.getState()
        elif hasattr(goal, "sampleGoal") and goal.maxSampleCount() > 0:
            goal_state = si.allocState()
            goal.sampleGoal(goal_state)
        else:
            return None, None, ob.PlannerStatus(ob.PlannerStatus.UNRECOGNIZED_GOAL_TYPE)
        start = np.array([start_state[0], start_state[1], start_state[2]])
        return start, np.array([goal_state[0], goal_state[1], goal_state[2]]), None


class SDS(PythonPlanner):
    """Six-Direction Search (Li et al., Sensors 2024) as an OMPL geometric planner.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Over a 3D ``RealVectorStateSpace``.
    obstacles : sds_ompl.scene.Scene, sequence of shapes, PackedObstacles or None
        The obstacles of the paper's energy network.  ``None`` builds the
        energy from the validity checker's ``clearance()`` (see
        :func:`clearance_energy`), which is slower and only as good as that
        clearance.
    step : float
        ``delta`` of eq. (8), or ``delta_0`` of eq. (9), in state-space units.
    nodes : int
        Path nodes (start and goal included).
    temperature, collision_weight : float
        ``T`` and ``w_c`` of the energy.
    variable_step : bool
        Eq. (9).
    node_reduction : bool
        Algorithm 1.
    max_iterations : int
        Sweep limit.
    tolerance : float
        Converged when a sweep lowers the total energy by no more than this.
    seed_path : (m, 3) float or None
        Initial path instead of the straight start-goal line; resampled to
        ``nodes`` and its end points replaced by the problem's start and goal.
    step_floor : float or None
        Smallest variable step (default ``step / 10``).
    refinements : int
        When the converged path fails the motion validator (the energy
        minimum of a coarse step can sit in collision, Section 3.1), search
        on from it with half the step, up to this many times, while the
        termination condition allows.  0 gives the paper's plain scheme.
    sphere_exponent : {2, 3}
    length_scale : float
        See :class:`sds_ompl.energy.EnergyParams`; a scene's own value is
        used when ``obstacles`` is a scene and this is left at ``None``.
    name : str

    Attributes
    ----------
    last_result : sds_ompl.search.SearchResult or None
        The last search (the last refinement's, if any); reset by ``clear()``.
    last_results : list of SearchResult
        Every search of the last run, the plain scheme first.
    last_invalid_segments : list of int
        Segments of the last path that the motion validator rejected.
    run_log : list of dict
        One summary per ``solve()``, kept across ``clear()`` so that the runs
        of an ``ompl.tools.Benchmark`` can be read afterwards.
    """

    def __init__(
        self, si, obstacles=None, *, step=0.1, nodes=100, temperature=0.2, collision_weight=0.25,
        variable_step=False, node_reduction=False, max_iterations=10_000, tolerance=1e-9, seed_path=None,
        step_floor=None, refinements=4, sphere_exponent=2, length_scale=None, name="SDS",
    ):
        super().__init__(si, name)
        if length_scale is None:
            length_scale = getattr(obstacles, "energy_overrides", {}).get("length_scale", 1.0)
        # Validates every value now rather than at the first solve.
        self._params = EnergyParams(temperature, collision_weight, nodes, sphere_exponent, length_scale)
        self._options = SearchOptions(step, variable_step, step_floor, node_reduction, max_iterations, tolerance)
        if not (isinstance(refinements, (int, np.integer)) and refinements >= 0):
            raise ValueError(f"refinements must be an integer >= 0, got {refinements!r}")
        self.refinements = int(refinements)
        self._obstacles = obstacles
        self._packed = None
        self.seed_path = seed_path
        self.last_result = None
        self.last_results = []
        self.last_invalid_segments = []
        self.run_log = []

    # -- parameters, named as OMPL planners name theirs ------------------------------------------------------

    def _replace_params(self, **changes):
        self._params = replace(self._params, **changes)
        self._packed = None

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
    tolerance = property(lambda self: self._options.tolerance, lambda self, v: self._replace_options(tolerance=float(v)))
    step_floor = property(lambda self: self._options.step_floor, lambda self, v: self._replace_options(step_floor=v))
    nodes = property(lambda self: self._params.nodes, lambda self, v: self._replace_params(nodes=int(v)))
    temperature = property(
        lambda self: self._params.temperature, lambda self, v: self._replace_params(temperature=float(v))
    )
    collision_weight = property(
        lambda self: self._params.collision_weight, lambda self, v: self._replace_params(collision_weight=float(v))
    )

    @property
    def energy_params(self):
        """EnergyParams: the energy this planner minimises."""
        return self._params

    @property
    def search_options(self):
        """SearchOptions: how the search runs."""
        return self._options

    @property
    def uses_scene_energy(self):
        """bool: True for the paper's obstacle network, False for the clearance fallback."""
        return self._obstacles is not None

    # -- the planner interface ------------------------------------------------------------------------------

    def setup(self):
        """Configure: pack the energy network (no search happens here)."""
        super().setup()
        self._pack()

    def _pack(self):
        if self._obstacles is not None and self._packed is None:
            obstacles = self._obstacles
            if not isinstance(obstacles, PackedObstacles):
                obstacles = pack_obstacles(getattr(obstacles, "obstacles", obstacles), self._params.length_scale)
            self._packed = obstacles

    def clear(self):
        """Forget the last run (OMPL's Benchmark calls this before every run)."""
        super().clear()  # without it the planner input states are spent after the first run
        self.last_result = None
        self.last_results = []
        self.last_invalid_segments = []

    def plan(self, ptc):
        """Search from the straight line (or the seed path) until converged or ``ptc`` fires.

        Returns
        -------
        status : ompl.base.PlannerStatus
            ``EXACT_SOLUTION`` when every segment passes the motion validator,
            ``APPROXIMATE_SOLUTION`` (with the path) when some do not,
            ``INVALID_START``, ``INVALID_GOAL`` or ``UNRECOGNIZED_GOAL_TYPE`` otherwise.
        """
        self._pack()
        si = self.getSpaceInformation()
        pdef = self.getProblemDefinition()
        start, target, failure = self.query()
        if failure is not None:
            return failure
        if self.seed_path is not None:
            initial = np.array(self.seed_path, dtype=float)
            initial[0], initial[-1] = start, target
        else:
            initial = straight_line(start, target, self._params.nodes)
        energy = self._packed if self._packed is not None else clearance_energy(si, self._params.temperature)
        should_stop = lambda: bool(ptc())  # noqa: E731
        options = self._options
        result = six_direction_search(initial, energy, self._params, options, should_stop=should_stop)
        results = [result]
        invalid = invalid_segments(si, result.path)
        for _ in range(self.refinements):
            if not invalid or result.status == "terminated" or should_stop():
                break
            budget = self._options.max_iterations - sum(r.iterations for r in results)
            if budget < 1:
                break
            options = replace(options, step=options.step / 2, node_reduction=False, max_iterations=budget)
            result = six_direction_search(result.path, energy, self._params, options, should_stop=should_stop)
            results.append(result)
            invalid = invalid_segments(si, result.path)
        self.last_result = result
        self.last_results = results
        self.last_invalid_segments = invalid
        self.run_log.append(self._run_summary())
        path = array_to_path(si, result.path)
        if invalid:
            pdef.addSolutionPath(path, True, float(len(invalid)), self.getName())
            return ob.PlannerStatus(ob.PlannerStatus.APPROXIMATE_SOLUTION)
        pdef.addSolutionPath(path, False, 0.0, self.getName())
        return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)

    # -- what the last run did ------------------------------------------------------------------------------

    def _run_summary(self):
        result = self.last_result
        return {
            "iterations": self.iterations,
            "refinements": self.refinements_used,
            "initial_energy": self.initial_energy,
            "total_energy": result.final_energy,
            "path_energy": float(result.path_energy[-1]),
            "collision_energy": float(result.collision_energy[-1]),
            "nodes": len(result.path),
            "search_status": result.status,
            "invalid_segments": len(self.last_invalid_segments),
        }

    @property
    def iterations(self):
        """int or None: sweeps of the last run, refinements included."""
        return sum(result.iterations for result in self.last_results) if self.last_results else None

    @property
    def refinements_used(self):
        """int or None: how many times the last run halved its step."""
        return len(self.last_results) - 1 if self.last_results else None

    @property
    def initial_energy(self):
        """float or None: total energy of the last run's initial path."""
        return self.last_results[0].initial_energy if self.last_results else None

    @property
    def energy_history(self):
        """(k,) float or None: total energy after each sweep of the last run (refinements appended)."""
        if not self.last_results:
            return None
        return np.concatenate([self.last_results[0].total_energy] + [r.total_energy[1:] for r in self.last_results[1:]])

    @property
    def final_energy(self):
        """float or None: total energy of the last run's final path."""
        return None if self.last_result is None else self.last_result.final_energy
