"""What the package's Python planners share: OMPL's planner contract, kept once.

* ``solve`` never lets an exception escape into OMPL (it becomes ``CRASH``
  with the reason in OMPL's log and in :attr:`PythonPlanner.last_error`);
* the space must be a ``RealVectorStateSpace`` (refused at construction);
* the query is read from the problem definition on every ``solve``, so a
  planner can solve again without ``clear()`` and follows a new problem
  definition, as OMPL's C++ planners do;
* goals: ``GoalState``, ``GoalStates`` and any ``GoalSampleableRegion``; any
  other goal is ``UNRECOGNIZED_GOAL_TYPE`` with an OMPL error saying why;
* a validity checker whose ``isValid`` returns something other than a
  Python ``bool`` (``numpy.bool_``, say) is named as the cause, instead of
  the binding's bare ``std::bad_cast``;
* what a benchmark reads of a run: :attr:`PythonPlanner.iterations`,
  :meth:`PythonPlanner.scoring_params`, :meth:`PythonPlanner.reseed`,
  :meth:`PythonPlanner.graph_size` and :meth:`PythonPlanner.run_report`, so
  the harness asks every Python planner the same questions.
"""

import gc
import traceback
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob
from ompl import util as ou

from ..core.energy import EnergyParams
from .problem import set_state

__all__ = ["PythonPlanner", "Query", "GOAL_SAMPLE_TRIES", "check_real_vector_space"]

#: How many states a ``GoalSampleableRegion`` is asked for (at most its ``maxSampleCount()``); the valid ones
#: become goal states.
GOAL_SAMPLE_TRIES = 10


class Query(NamedTuple):
    """One start and the goal states to plan to, nearest first.

    Attributes
    ----------
    start : (n,) float
    goals : list of (n,) float
        By the space's distance from ``start``, nearest first.
    start_state : ompl.base.State
    """

    start: NDArray[np.float64]
    goals: list
    start_state: object


def check_real_vector_space(si: ob.SpaceInformation, planner: str) -> int:
    """The dimension of ``si``'s state space, or a ``ValueError`` naming the space when it is not a real vector space.

    Raises
    ------
    ValueError
        For SE2, SE3, compound, discrete or any other space.
    """
    space = si.getStateSpace()
    if not isinstance(space, ob.RealVectorStateSpace):
        raise ValueError(
            f"{planner} plans in an ompl.base.RealVectorStateSpace of any dimension (each state a point); "
            f"this space is {space.getName()!r} ({type(space).__name__}). For SE2, SE3, compound or discrete "
            "spaces use one of OMPL's planners (for example og.RRTConnect)."
        )
    return int(space.getDimension())


class _InvalidCheckerResult(TypeError):
    pass


class PythonPlanner(ob.Planner):
    """Base of the package's Python planners (see the module text).  Subclasses implement :meth:`plan`."""

    def __init__(self, si: ob.SpaceInformation, name: str):
        super().__init__(si, name)
        self.dimension = check_real_vector_space(si, type(self).__name__)
        self.last_error: str | None = None

    def solve(self, ptc: ob.PlannerTerminationCondition) -> ob.PlannerStatus:
        """Run :meth:`plan`; an exception becomes ``PlannerStatus.CRASH``.

        Python's cyclic garbage collector is paused while it runs (and resumed, if it was on): a full
        collection of a process that has loaded numba and OMPL took 100-130 ms, mid-solve, past a 20 ms
        termination condition (``benchmarks/time_limits.py``); paused, it runs after the solve instead.
        """
        self.last_error = None
        collecting = gc.isenabled()
        gc.disable()
        try:
            return self.plan(ptc)
        except Exception as error:
            if isinstance(error, RuntimeError) and "bad_cast" in str(error):
                error = _InvalidCheckerResult(
                    f"{error}: a validity checker's isValid must return a Python bool; OMPL cannot convert "
                    "numpy.bool_ or other types (return bool(...))"
                )
            self.last_error = f"{type(error).__name__}: {error}"
            ou.OMPL_ERROR(f"{self.getName()} crashed: {self.last_error}\n{traceback.format_exc()}")
            return ob.PlannerStatus(ob.PlannerStatus.CRASH)
        finally:
            if collecting:
                gc.enable()

    def plan(self, ptc: ob.PlannerTerminationCondition) -> ob.PlannerStatus:
        """The planner's own solve; returns an ``ompl.base.PlannerStatus``."""
        raise NotImplementedError

    # -- what a benchmark reads of the last run (OMPL's C++ planners answer through PlannerData instead) ---------

    @property
    def iterations(self) -> int | None:
        """int or None: the last run's iterations in the planner's own unit (None: unknown)."""
        return None

    def scoring_params(self, scene: Any) -> EnergyParams:
        """EnergyParams: the energy that scores this planner's paths on ``scene`` (default the scene's)."""
        return scene.energy_params()

    def reseed(self, seed: int) -> None:
        """Seed the planner's own random generator for the next run (default: it has none beyond OMPL's)."""

    def graph_size(self) -> tuple[int, int] | None:
        """(vertices, edges) of the last run's planner data, or None to read them from ``getPlannerData``."""
        return None

    def run_report(self) -> dict[str, Any]:
        """dict: what the last run says of itself beyond its path (default nothing), for ``sds-ompl plan``."""
        return {}

    def point(self, state) -> NDArray[np.float64]:
        """(n,) float: the coordinates of a state."""
        return np.array([state[axis] for axis in range(self.dimension)], dtype=float)

    def _is_valid(self, state) -> bool:
        checker = self.getSpaceInformation().getStateValidityChecker()
        verdict = checker.isValid(state)
        if not isinstance(verdict, bool):
            raise _InvalidCheckerResult(
                f"the validity checker's isValid returned {type(verdict).__module__}.{type(verdict).__name__} "
                f"({verdict!r}), not a Python bool: OMPL's C++ planners fail on it with std::bad_cast; "
                "return bool(...) from isValid"
            )
        return verdict and self.getSpaceInformation().satisfiesBounds(state)

    def query(self) -> tuple[Query | None, ob.PlannerStatus | None]:
        """The start and the goal states of the problem definition.

        The first valid start state is used.  ``GoalState`` and ``GoalStates``
        give their states; a ``GoalSampleableRegion`` gives up to
        :data:`GOAL_SAMPLE_TRIES` samples, of which the valid ones are kept.
        Goals are ordered by the space's distance from the start.

        Returns
        -------
        query : Query or None
        failure : ompl.base.PlannerStatus or None
            ``INVALID_START``, ``INVALID_GOAL`` or ``UNRECOGNIZED_GOAL_TYPE`` when there is no query.
        """
        si = self.getSpaceInformation()
        pdef = self.getProblemDefinition()
        # The planner input states hand each start out once; restarting them lets solve() run again without
        # clear(), as OMPL's C++ planners can.  (Reading pdef.getStartState() instead crashes the process inside
        # ompl.tools.Benchmark in the OMPL 2.0.1 wheel.)
        inputs = self.getPlannerInputStates()
        inputs.restart()
        # the first start within the bounds that isValid accepts, as OMPL's planners take it (nextStart checks
        # both, so the checker is not asked twice: a slow one costs its call time again)
        start_state = inputs.nextStart()
        if start_state is None:
            ou.OMPL_ERROR(f"{self.getName()}: no valid start state")
            return None, ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
        goal = pdef.getGoal()
        if goal is None:
            ou.OMPL_ERROR(f"{self.getName()}: the problem definition has no goal")
            return None, ob.PlannerStatus(ob.PlannerStatus.INVALID_GOAL)
        if goal.hasType(ob.GoalType.GOAL_STATES):
            states = [goal.getState(i) for i in range(goal.getStateCount())]
        elif goal.hasType(ob.GoalType.GOAL_STATE):
            states = [goal.getState()]
        elif goal.hasType(ob.GoalType.GOAL_SAMPLEABLE_REGION):
            states = []
            for _ in range(min(GOAL_SAMPLE_TRIES, goal.maxSampleCount())):
                state = si.allocState()
                goal.sampleGoal(state)
                states.append(state)
        else:
            ou.OMPL_ERROR(
                f"{self.getName()}: the goal is a {type(goal).__name__}, which gives no goal states; "
                f"{self.getName()} needs an ompl.base.GoalState, GoalStates or GoalSampleableRegion"
            )
            return None, ob.PlannerStatus(ob.PlannerStatus.UNRECOGNIZED_GOAL_TYPE)
        states = [state for state in states if self._is_valid(state)]
        if not states:
            ou.OMPL_ERROR(f"{self.getName()}: no valid goal state")
            return None, ob.PlannerStatus(ob.PlannerStatus.INVALID_GOAL)
        states.sort(key=lambda state: si.distance(start_state, state))
        return Query(self.point(start_state), [self.point(state) for state in states], start_state), None

    def goal_difference(self, point) -> float:
        """float: how far ``point`` is from the goal, by the goal's own ``distanceGoal`` (OMPL's difference)."""
        state = set_state(self.getSpaceInformation().allocState(), point)
        return float(self.getProblemDefinition().getGoal().distanceGoal(state))

    def goal_satisfied(self, point) -> bool:
        """bool: the goal accepts ``point`` (checked independently of how the path was found)."""
        state = set_state(self.getSpaceInformation().allocState(), point)
        return bool(self.getProblemDefinition().getGoal().isSatisfied(state))
