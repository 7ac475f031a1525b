"""What the package's Python planners share: no exception escapes into OMPL, and one start/goal query."""

import traceback

import numpy as np
from ompl import base as ob
from ompl import util as ou

__all__ = ["PythonPlanner"]


class PythonPlanner(ob.Planner):
    """Base of the package's Python planners: ``solve`` never lets an exception escape into OMPL.

    An exception that crossed into C++ would end an ``ompl.tools.Benchmark``
    campaign; instead it is logged, kept in :attr:`last_error`, and the run
    returns ``PlannerStatus.CRASH``, which the benchmark records as a failed
    run.  Subclasses implement :meth:`plan`.
    """

    def __init__(self, si: ob.SpaceInformation, name: str):
        super().__init__(si, name)
        self.last_error = None

    def solve(self, ptc: ob.PlannerTerminationCondition) -> ob.PlannerStatus:
        """Run :meth:`plan`; an exception becomes ``PlannerStatus.CRASH``."""
        self.last_error = None
        try:
            return self.plan(ptc)
        except Exception as error:
            self.last_error = f"{type(error).__name__}: {error}"
            ou.OMPL_ERROR(f"{self.getName()} crashed: {self.last_error}\n{traceback.format_exc()}")
            return ob.PlannerStatus(ob.PlannerStatus.CRASH)

    def plan(self, ptc: ob.PlannerTerminationCondition) -> ob.PlannerStatus:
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
