"""The arm's joint space as an OMPL problem: the six joint ranges as bounds, the maker's links against the scene.

A configuration is valid when every joint is inside its range and every link (the convex pieces that hold the
maker's meshes, as in :mod:`sds_ompl.robots.check`) keeps a positive distance from every obstacle.  Motions are checked
by OMPL's sampling validator at :data:`JOINT_RESOLUTION` rad.  SDS gets the links' clearance as its
``clearance_fn``, converted from mm to joint units by :data:`MM_PER_RADIAN` (about the arm's reach: a
radian at J1 moves the wrist about half a metre).
"""

from collections.abc import Callable, Iterable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from ompl import base as ob
from ompl import geometric as og

from ..planners.problem import bounded_space, set_state
from .check import _obstacle_geometry, nearest_link_clearance
from .rv2f import RV2F

__all__ = [
    "ArmValidityChecker", "joint_space_setup", "arm_clearance_fn", "joint_path_length", "JOINT_RESOLUTION",
    "MM_PER_RADIAN",
]

#: Joint-space step (rad) at which OMPL's motion validator samples a motion.
JOINT_RESOLUTION = 0.01
#: Millimetres of link clearance that count as one joint-space unit (rad) in SDS's energy.
MM_PER_RADIAN = 500.0


def arm_clearance_fn(robot: RV2F, world) -> Callable[[ArrayLike], NDArray[np.float64]]:
    """``(k, 6) rad -> (k,)``: the smallest link clearance of each configuration, in joint units (see the module)."""

    def clearance(q):
        return nearest_link_clearance(robot, world, np.asarray(q, dtype=float)) / MM_PER_RADIAN

    return clearance


class ArmValidityChecker(ob.StateValidityChecker):
    """Valid when inside the joint ranges and every link clears every obstacle; ``clearance`` in mm.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    robot : RV2F
    world : sds_ompl.geometry.obstacle_geometry.ObstacleGeometry
    """

    def __init__(self, si: ob.SpaceInformation, robot: RV2F, world) -> None:
        super().__init__(si)
        self.robot, self.world = robot, world

    def _q(self, state):
        return np.array([state[joint] for joint in range(6)])

    def isValid(self, state: "ob.State") -> bool:
        q = self._q(state)
        return bool(self.robot.within_limits(q)) and bool(nearest_link_clearance(self.robot, self.world, q) > 0.0)

    def clearance(self, state: "ob.State") -> float:
        """float: the smallest link clearance (mm), negative when a link penetrates."""
        return float(nearest_link_clearance(self.robot, self.world, self._q(state)))


def joint_space_setup(
    robot: RV2F, scene_or_obstacles, start_q: Iterable[float], goal_q: Iterable[float]
) -> tuple[og.SimpleSetup, ArmValidityChecker]:
    """A ``SimpleSetup`` over the arm's joint space, from ``start_q`` to ``goal_q`` (rad).

    Returns
    -------
    setup : ompl.geometric.SimpleSetup
    checker : ArmValidityChecker
        Keep a reference: the Python checker must outlive the setup.
    """
    space = bounded_space(robot.lower, robot.upper)
    setup = og.SimpleSetup(space)
    si = setup.getSpaceInformation()
    checker = ArmValidityChecker(si, robot, _obstacle_geometry(scene_or_obstacles))
    setup.setStateValidityChecker(checker)
    si.setStateValidityCheckingResolution(JOINT_RESOLUTION / space.getMaximumExtent())
    start, goal = space.allocState(), space.allocState()
    setup.setStartAndGoalStates(set_state(start, start_q), set_state(goal, goal_q))
    return setup, checker


def joint_path_length(path: ArrayLike) -> float:
    """float: Euclidean length of a joint-space path (rad)."""
    path = np.asarray(path, dtype=float)
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
