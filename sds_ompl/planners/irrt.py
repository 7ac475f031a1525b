"""IRRT as an ``ompl.base.Planner``: a thin adapter over :mod:`sds_ompl.core.irrt`.

The rules, their source and the departures from it are described in
:mod:`sds_ompl.core.irrt`.  The defaults are chosen here, not copied (the
source's values are unknown): ``range`` is 5 % of the workspace diagonal
(0.87 in the paper's 10 m cube), ``goal_bias`` 0.05, ``subtarget_bias`` 0.3,
``subtarget_spread`` 0.5, ``screen_radius`` 0.25 ``range``,
``parent_radius`` 2 ``range``.
"""

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob

from ..core.irrt import IRRTSettings, IRRTTree, irrt_search
from .base import PythonPlanner
from .problem import array_to_path, set_state

__all__ = ["IRRT"]


class IRRT(PythonPlanner):
    """Improved RRT for a known 3D environment (see :mod:`sds_ompl.core.irrt` for the rules).

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Over a ``RealVectorStateSpace`` of any dimension (refused otherwise, here).
    range : float or None
        Extension step; ``None`` is 5 % of the workspace diagonal.
    goal_bias, subtarget_bias, subtarget_spread : float
    screen_radius, parent_radius : float or None
        ``None``: 0.25 and 2 ``range``.
    seed : int, sequence of int or None
        Seed of the planner's own random generator (its samples do not come
        from OMPL's), so runs can be repeated; assigning :attr:`seed` later
        restarts the generator from the new seed.
    name : str
    """

    def __init__(
        self,
        si: ob.SpaceInformation,
        *,
        range: float | None = None,
        goal_bias: float = 0.05,
        subtarget_bias: float = 0.3,
        subtarget_spread: float = 0.5,
        screen_radius: float | None = None,
        parent_radius: float | None = None,
        seed: int | Sequence[int] | None = None,
        name: str = "IRRT",
    ) -> None:
        super().__init__(si, name)
        # Validated now (with a placeholder range when it depends on the bounds), not at the first solve.
        placeholder = 1.0 if range is None else range
        IRRTSettings(placeholder, goal_bias, subtarget_bias, subtarget_spread, screen_radius, parent_radius)
        self.range = range
        self.goal_bias, self.subtarget_bias, self.subtarget_spread = goal_bias, subtarget_bias, subtarget_spread
        self.screen_radius, self.parent_radius = screen_radius, parent_radius
        self.seed = seed
        self.tree: IRRTTree | None = None

    @property
    def seed(self) -> int | Sequence[int] | None:
        """int, sequence of int or None: the seed the random generator last started from."""
        return self._seed

    @seed.setter
    def seed(self, value: int | Sequence[int] | None) -> None:
        self._seed = value
        self._rng = np.random.default_rng(value)

    def clear(self) -> None:
        """Drop the tree (OMPL's Benchmark calls this before every run)."""
        super().clear()
        self.tree = None

    @property
    def vertices(self) -> int:
        """int: tree vertices of the last run (the benchmark's ``iterations`` for tree planners)."""
        return 0 if self.tree is None else len(self.tree.positions)

    @property
    def iterations(self) -> int:
        """int: tree vertices of the last run, as for OMPL's tree planners."""
        return self.vertices

    def reseed(self, seed: int) -> None:
        """Restart the random generator from ``seed`` (the benchmark gives each run its own)."""
        self.seed = int(seed)

    def settings(self) -> dict:
        """dict: every setting by name, the values in force for this space's bounds (the wheel does not bind
        OMPL's ``params()``); ``seed`` is ``None`` until one is set."""
        bounds = self.getSpaceInformation().getStateSpace().getBounds()
        rules = self.settings_for(np.array(bounds.low), np.array(bounds.high))
        return {"range": rules.range, "goal_bias": rules.goal_bias, "subtarget_bias": rules.subtarget_bias,
                "subtarget_spread": rules.subtarget_spread, "screen_radius": rules.screen,
                "parent_radius": rules.parent, "seed": self.seed}

    def settings_for(self, low: NDArray[np.float64], high: NDArray[np.float64]) -> IRRTSettings:
        """IRRTSettings: the parameters in force for bounds ``low``, ``high``."""
        step = self.range if self.range is not None else 0.05 * float(np.linalg.norm(high - low))
        return IRRTSettings(step, self.goal_bias, self.subtarget_bias, self.subtarget_spread,
                            self.screen_radius, self.parent_radius)

    def plan(self, ptc: ob.PlannerTerminationCondition) -> ob.PlannerStatus:
        si = self.getSpaceInformation()
        pdef = self.getProblemDefinition()
        query, failure = self.query()
        if failure is not None:
            return failure
        assert query is not None  # query() gives a query whenever it gives no failure
        start, goal_point = query.start, query.goals[0]  # the nearest goal state
        bounds = si.getStateSpace().getBounds()
        low, high = np.array(bounds.low), np.array(bounds.high)
        first, second = si.allocState(), si.allocState()

        def motion_valid(a, b):
            set_state(first, a)
            set_state(second, b)
            return si.isValid(second) and si.checkMotion(first, second)

        self.tree = tree = irrt_search(
            start, goal_point, low, high, self.settings_for(low, high), motion_valid, lambda: bool(ptc()), self._rng
        )
        if tree.goal_parent is not None:
            points = np.vstack([tree.branch(tree.goal_parent), goal_point])
            pdef.addSolutionPath(array_to_path(si, points), False, 0.0, self.getName())
            return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)
        closest = int(np.argmin(np.linalg.norm(tree.positions - goal_point, axis=1)))
        if closest == 0:
            return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)
        difference = float(np.linalg.norm(tree.positions[closest] - goal_point))
        pdef.addSolutionPath(array_to_path(si, tree.branch(closest)), True, difference, self.getName())
        return ob.PlannerStatus(ob.PlannerStatus.APPROXIMATE_SOLUTION)
