"""SDS as an ``ompl.base.Planner``: a thin adapter over the OMPL-free core.

The planner reads the start and goal from the problem definition, runs
:func:`sds_ompl.core.refine.search_with_refinement` with OMPL's termination
condition and the space information's segment checks, and reports an exact
solution only when every segment of the result passes the motion validator.
"""

from collections.abc import Callable
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob

from ..core.energy import EnergyParams, PackedObstacles, sigmoid
from ..core.paths import straight_line
from ..core.refine import search_with_refinement
from ..core.search import SearchOptions
from ..geometry.world import ObstacleGeometry
from .base import PythonPlanner
from .problem import array_to_path, segments_valid_function, set_state

__all__ = ["SDS", "clearance_energy", "PAPER_STEP"]

#: The paper's step ``delta`` (Section 3.1), in energy model units: 0.1 in its 10-unit workspace.
PAPER_STEP = 0.1


def clearance_energy(si: ob.SpaceInformation, temperature: float) -> Callable[[NDArray[np.float64]], NDArray]:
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
        distances = np.array([checker.clearance(set_state(state, point)) for point in points], dtype=float)
        return sigmoid(-distances / temperature)

    return collision_fn


class SDS(PythonPlanner):
    """Six-Direction Search (Li et al., Sensors 2024) as an OMPL geometric planner.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Over a 3D ``RealVectorStateSpace``.
    obstacles : sds_ompl.scene.Scene, sequence of shapes, PackedObstacles or None
        The obstacles of the paper's energy network.  A scene also supplies
        its ``energy:`` section, so SDS minimises the energy the benchmark
        scores.  ``PackedObstacles`` must be in model units already.
        ``None`` builds the energy from the validity checker's
        ``clearance()`` (see :func:`clearance_energy`), which is slower and
        only as good as that clearance.
    step : float or None
        ``delta`` of eq. (8), or ``delta_0`` of eq. (9), in state-space units.
        ``None`` is ``model_step`` times the energy's ``length_scale``.
    model_step : float
        The step in energy model units, used when ``step`` is ``None``: the
        paper's 0.1 by default, which is 0.1 on the paper's scenes and 2 mm
        on the arm scene (``length_scale: 20``).
    nodes : int or None
        Path nodes (start and goal included).
    temperature, collision_weight : float or None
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
    sphere_exponent : {2, 3} or None
    length_scale : float or None
        See :class:`sds_ompl.core.energy.EnergyParams`.
    name : str

    Energy parameters left at ``None`` come from the scene's ``energy:``
    section when ``obstacles`` is a scene, else from
    :class:`~sds_ompl.core.energy.EnergyParams`' defaults (the paper's
    calibration).

    Attributes
    ----------
    last_result : sds_ompl.core.search.SearchResult or None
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
        self, si, obstacles=None, *, step=None, model_step=PAPER_STEP, nodes=None, temperature=None,
        collision_weight=None, variable_step=False, node_reduction=False, max_iterations=10_000, tolerance=1e-9,
        seed_path=None, step_floor=None, refinements=4, sphere_exponent=None, length_scale=None, name="SDS",
    ):
        super().__init__(si, name)
        section = getattr(obstacles, "energy_overrides", None)
        # Validates every value now rather than at the first solve.
        self._params = EnergyParams.from_overrides(
            section, temperature=temperature, collision_weight=collision_weight, nodes=nodes,
            sphere_exponent=sphere_exponent, length_scale=length_scale,
        )
        if step is None:
            if not model_step > 0:
                raise ValueError(f"model_step must be > 0, got {model_step}")
            step = model_step * self._params.length_scale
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
    def energy_params(self) -> EnergyParams:
        """EnergyParams: the energy this planner minimises."""
        return self._params

    @property
    def search_options(self) -> SearchOptions:
        """SearchOptions: how the search runs."""
        return self._options

    @property
    def uses_scene_energy(self) -> bool:
        """bool: True for the paper's obstacle network, False for the clearance fallback."""
        return self._obstacles is not None

    # -- the planner interface ------------------------------------------------------------------------------

    def setup(self) -> None:
        """Configure: pack the energy network (no search happens here)."""
        super().setup()
        self._pack()

    def _pack(self):
        if self._obstacles is None or self._packed is not None:
            return
        obstacles = self._obstacles
        if isinstance(obstacles, PackedObstacles):
            self._packed = obstacles
            return
        geometry = getattr(obstacles, "geometry", None) or ObstacleGeometry(obstacles)
        self._packed = geometry.energy_obstacles(self._params.length_scale)

    def clear(self) -> None:
        """Forget the last run (OMPL's Benchmark calls this before every run)."""
        super().clear()  # without it the planner input states are spent after the first run
        self.last_result = None
        self.last_results = []
        self.last_invalid_segments = []

    def plan(self, ptc: ob.PlannerTerminationCondition) -> ob.PlannerStatus:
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
        refined = search_with_refinement(
            initial, energy, self._params, self._options, segments_valid_function(si), self.refinements,
            should_stop=lambda: bool(ptc()),
        )
        result, invalid = refined.last, refined.invalid_segments
        self.last_result = result
        self.last_results = refined.results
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
    def iterations(self) -> int | None:
        """int or None: sweeps of the last run, refinements included."""
        return sum(result.iterations for result in self.last_results) if self.last_results else None

    @property
    def refinements_used(self) -> int | None:
        """int or None: how many times the last run halved its step."""
        return len(self.last_results) - 1 if self.last_results else None

    @property
    def initial_energy(self) -> float | None:
        """float or None: total energy of the last run's initial path."""
        return self.last_results[0].initial_energy if self.last_results else None

    @property
    def energy_history(self) -> NDArray[np.float64] | None:
        """(k,) float or None: total energy after each sweep of the last run (refinements appended)."""
        if not self.last_results:
            return None
        return np.concatenate([self.last_results[0].total_energy] + [r.total_energy[1:] for r in self.last_results[1:]])

    @property
    def final_energy(self) -> float | None:
        """float or None: total energy of the last run's final path."""
        return None if self.last_result is None else self.last_result.final_energy
