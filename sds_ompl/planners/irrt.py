"""IRRT: the improved RRT the paper compares SDS with (its reference [11]).

The reference is not available; the most likely source (REFERENCE.md) is
J. Li, C. Li, T. Chen, Y. Zhang, "Improved RRT Algorithm for AUV Target
Search in Unknown 3D Environment", J. Mar. Sci. Eng. 10(6):826, 2022.  Its
three rules for growing the tree are implemented here, for a known
environment:

1. **Goal-directed sub-target sampling.**  With probability ``goal_bias``
   the sample is the goal.  Otherwise, with probability ``subtarget_bias``,
   it is a *sub-target*: the point one ``range`` from the tree node nearest the
   goal, towards the goal, displaced by Gaussian noise of standard deviation
   ``subtarget_spread * range`` per axis; otherwise a uniform sample.
2. **Node screening.**  A new node is kept only if the motion to it is valid
   and no tree node lies within ``screen_radius`` of it: near-duplicates add
   vertices without exploring.
3. **Secondary parent selection.**  Among tree nodes within ``parent_radius``
   of the new node whose straight motion to it is valid, the one with the
   smallest cost-to-come plus distance becomes its parent (RRT*'s choose-parent
   step; there is no rewiring).

The search ends when a new node sees the goal within ``range`` by a valid
motion (exact solution), or when the termination condition fires (then the
path to the node nearest the goal is an approximate solution).

Departures from the source: the source's rolling windows, which bound the
search to the part of an *unknown* environment its sensors see, are left
out, because the paper's scenes are known; its parameter values are not
known, so the defaults here are chosen, not copied: ``range`` is 5 % of the
workspace diagonal (0.87 in the paper's 10 m cube), ``goal_bias`` 0.05,
``subtarget_bias`` 0.3, ``subtarget_spread`` 0.5, ``screen_radius`` 0.25
``range``, ``parent_radius`` 2 ``range``.
"""

import numpy as np
from ompl import base as ob

from .planners import PythonPlanner, array_to_path

__all__ = ["IRRT"]


class IRRT(PythonPlanner):
    """Improved RRT for a known 3D environment (see the module text for the rules).

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Over a 3D ``RealVectorStateSpace``.
    range : float or None
        Extension step; ``None`` is 5 % of the workspace diagonal.
    goal_bias, subtarget_bias, subtarget_spread : float
    screen_radius, parent_radius : float or None
        In units of ``range`` when ``None``: 0.25 and 2.
    seed : int or None
        Seed of the planner's own random generator (its samples do not come
        from OMPL's), so runs can be repeated.
    name : str
    """

    def __init__(self, si, *, range=None, goal_bias=0.05, subtarget_bias=0.3, subtarget_spread=0.5,
                 screen_radius=None, parent_radius=None, seed=None, name="IRRT"):
        super().__init__(si, name)
        for label, value in (("goal_bias", goal_bias), ("subtarget_bias", subtarget_bias)):
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{label} must be in [0, 1], got {value}")
        if goal_bias + subtarget_bias > 1.0:
            raise ValueError(f"goal_bias + subtarget_bias must be <= 1, got {goal_bias + subtarget_bias}")
        for label, value in (("range", range), ("screen_radius", screen_radius), ("parent_radius", parent_radius)):
            if value is not None and not value > 0:
                raise ValueError(f"{label} must be > 0, got {value}")
        self.range = range
        self.goal_bias, self.subtarget_bias, self.subtarget_spread = goal_bias, subtarget_bias, subtarget_spread
        self.screen_radius, self.parent_radius = screen_radius, parent_radius
        self.seed = seed
        self._rng = np.random.default_rng(seed)
        self._reset_tree()

    def _reset_tree(self):
        self.positions = np.zeros((0, 3))
        self.parents = np.zeros(0, dtype=int)
        self.costs = np.zeros(0)
        self.screened = 0
        self.reparented = 0

    def clear(self):
        """Drop the tree (OMPL's Benchmark calls this before every run)."""
        super().clear()
        self._reset_tree()

    @property
    def vertices(self):
        """int: tree vertices of the last run (the benchmark's ``iterations`` for tree planners)."""
        return len(self.positions)

    def _settings(self, low, high):
        step = self.range if self.range is not None else 0.05 * float(np.linalg.norm(high - low))
        screen = self.screen_radius if self.screen_radius is not None else 0.25 * step
        parent = self.parent_radius if self.parent_radius is not None else 2.0 * step
        return step, screen, parent

    def plan(self, ptc):
        si = self.getSpaceInformation()
        pdef = self.getProblemDefinition()
        start, goal_point, failure = self.query()
        if failure is not None:
            return failure
        bounds = si.getStateSpace().getBounds()
        low, high = np.array(bounds.low), np.array(bounds.high)
        step, screen, parent_radius = self._settings(low, high)
        first, second = si.allocState(), si.allocState()

        def motion_valid(a, b):
            for axis in range(3):
                first[axis], second[axis] = float(a[axis]), float(b[axis])
            return si.isValid(second) and si.checkMotion(first, second)

        self.positions, self.parents, self.costs = start[None, :].copy(), np.array([-1]), np.array([0.0])
        capacity = 1
        goal_parent = None
        while not ptc():
            sample = self._sample(low, high, goal_point, step)
            distances = np.linalg.norm(self.positions[:capacity] - sample, axis=1)
            nearest = int(np.argmin(distances))
            direction = sample - self.positions[nearest]
            length = float(np.linalg.norm(direction))
            if length == 0.0:
                continue
            new = self.positions[nearest] + direction * min(1.0, step / length)
            new = np.clip(new, low, high)
            # rule 2: node screening
            if np.min(np.linalg.norm(self.positions[:capacity] - new, axis=1)) < screen or not motion_valid(
                self.positions[nearest], new
            ):
                self.screened += 1
                continue
            # rule 3: secondary parent selection
            near = np.flatnonzero(np.linalg.norm(self.positions[:capacity] - new, axis=1) <= parent_radius)
            candidates = self.costs[near] + np.linalg.norm(self.positions[near] - new, axis=1)
            parent, cost = nearest, self.costs[nearest] + float(np.linalg.norm(new - self.positions[nearest]))
            for index in np.argsort(candidates):
                candidate = int(near[index])
                if candidates[index] >= cost:
                    break
                if motion_valid(self.positions[candidate], new):
                    parent, cost = candidate, float(candidates[index])
                    self.reparented += 1
                    break
            self.positions = np.vstack([self.positions, new])
            self.parents = np.append(self.parents, parent)
            self.costs = np.append(self.costs, cost)
            capacity += 1
            if np.linalg.norm(goal_point - new) <= step and motion_valid(new, goal_point):
                goal_parent = capacity - 1
                break
        if goal_parent is not None:
            points = self._branch(goal_parent) + [goal_point]
            pdef.addSolutionPath(array_to_path(si, points), False, 0.0, self.getName())
            return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)
        closest = int(np.argmin(np.linalg.norm(self.positions - goal_point, axis=1)))
        if closest == 0:
            return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)
        difference = float(np.linalg.norm(self.positions[closest] - goal_point))
        pdef.addSolutionPath(array_to_path(si, self._branch(closest)), True, difference, self.getName())
        return ob.PlannerStatus(ob.PlannerStatus.APPROXIMATE_SOLUTION)

    def _sample(self, low, high, goal_point, step):
        draw = self._rng.random()
        if draw < self.goal_bias:
            return goal_point.copy()
        if draw < self.goal_bias + self.subtarget_bias:
            # rule 1: a sub-target one step from the node nearest the goal, towards the goal
            closest = self.positions[int(np.argmin(np.linalg.norm(self.positions - goal_point, axis=1)))]
            towards = goal_point - closest
            distance = float(np.linalg.norm(towards))
            target = closest + (towards / distance * min(step, distance) if distance > 0 else 0.0)
            return np.clip(target + self._rng.normal(0.0, self.subtarget_spread * step, 3), low, high)
        return self._rng.uniform(low, high)

    def _branch(self, node):
        points = []
        while node >= 0:
            points.append(self.positions[node])
            node = int(self.parents[node])
        return points[::-1]
