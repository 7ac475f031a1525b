"""Small worlds as a user builds them: their own Python validity checker, OMPL's default motion validator.

What the package's scenes do not test: SDS under a checker written in Python
(``isValid`` and ``clearance`` in NumPy, one call per state, optionally slowed
to a given cost per call), with OMPL's own discrete motion validator, and each
of SDS's energy sources: the paper's network over the same shapes
(``obstacles=``), a vectorised ``clearance_fn`` and the checker's
``clearance()``.  :mod:`benchmarks.time_limits` and the tests of the
termination contract use them.

The worlds (:data:`USER_WORLDS`) are the ones users reported:

* ``"2d"``: two discs and a box in a 10 x 10 square, start and goal at opposite
  corners;
* ``"3d"``: three balls and three boxes in a 10 m cube;
* ``"7d"``: a joint-space box of side 1.2 centred on the straight line through
  ``[-pi, pi]^7``, which a local descent from the line cannot leave on its own;
* ``"7d-offset"``: the same box moved off the line (0.5 along three axes), which the line still cuts;
* ``"wall"``: a wall across the cube with one hole, far from the straight line.
"""

import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from ompl import base as ob
from ompl import geometric as og

from ..geometry.shapes import Box, Sphere
from ..planners.problem import bounded_space, set_state

__all__ = [
    "UserWorld", "USER_WORLDS", "ENERGY_SOURCES", "user_world", "signed_distances", "energy_options", "PythonChecker",
    "user_setup", "busy_wait",
]

#: SDS's energy sources as :func:`energy_options` names them.
ENERGY_SOURCES = ("shapes", "clearance_fn", "checker")


@dataclass(frozen=True)
class UserWorld:
    """Axis-aligned boxes and balls in an ``n``-D box of bounds, with a start and a goal.

    Attributes
    ----------
    name : str
    low, high : (n,) float
        The bounds.
    start, goal : (n,) float
    boxes : tuple of Box
    spheres : tuple of Sphere
    """

    name: str
    low: np.ndarray
    high: np.ndarray
    start: np.ndarray
    goal: np.ndarray
    boxes: tuple = field(default_factory=tuple)
    spheres: tuple = field(default_factory=tuple)

    @property
    def dimension(self) -> int:
        """int: ``n``."""
        return len(self.low)

    @property
    def shapes(self) -> list:
        """list of Box and Sphere: every obstacle, for ``SDS(obstacles=...)`` and the exact validators."""
        return [*self.boxes, *self.spheres]


def _world_2d():
    return UserWorld(
        "2d", np.zeros(2), np.full(2, 10.0), np.array([0.5, 0.5]), np.array([9.5, 9.5]),
        boxes=(Box(center=np.array([6.5, 4.0]), size=np.array([1.5, 3.0])),),
        spheres=(Sphere(np.array([3.0, 3.5]), 1.2), Sphere(np.array([5.5, 7.5]), 1.0)),
    )


def _world_3d():
    return UserWorld(
        "3d", np.zeros(3), np.full(3, 10.0), np.full(3, 0.5), np.full(3, 9.5),
        boxes=(
            Box(center=np.array([3.0, 7.0, 3.0]), size=np.array([2.0, 2.0, 6.0])),
            Box(center=np.array([7.0, 3.0, 6.0]), size=np.array([2.0, 2.0, 4.0])),
            Box(center=np.array([6.0, 7.5, 8.0]), size=np.array([3.0, 1.0, 1.0])),
        ),
        spheres=(
            Sphere(np.array([4.0, 4.5, 4.0]), 1.0),
            Sphere(np.array([6.5, 6.0, 5.5]), 0.8),
            Sphere(np.array([2.0, 2.5, 7.0]), 1.2),
        ),
    )


def _world_7d():
    low, high = np.full(7, -np.pi), np.full(7, np.pi)
    start = np.array([-2.0, -1.5, 1.0, -1.0, 0.5, -0.5, 0.0])
    goal = np.array([2.0, 1.8, -1.2, 1.0, -0.5, 0.5, 1.0])
    return UserWorld("7d", low, high, start, goal, boxes=(Box(center=(start + goal) / 2, size=np.full(7, 1.2)),))


def _world_7d_offset():
    world = _world_7d()
    centre = (world.start + world.goal) / 2 + np.array([0.5, -0.5, 0.5, 0.0, 0.0, 0.0, 0.0])
    return UserWorld("7d-offset", world.low, world.high, world.start, world.goal,
                     boxes=(Box(center=centre, size=np.full(7, 1.2)),))


def _world_wall():
    # A wall at x = 5 across the whole cube, of three slabs round a hole at y in [1, 3], z from 7 up to the top.
    return UserWorld(
        "wall", np.zeros(3), np.full(3, 10.0), np.array([1.0, 5.0, 5.0]), np.array([9.0, 5.0, 5.0]),
        boxes=(
            Box(center=np.array([5.0, 5.0, 3.5]), size=np.array([0.6, 10.0, 7.0])),  # below the hole
            Box(center=np.array([5.0, 6.5, 8.5]), size=np.array([0.6, 7.0, 3.0])),  # beside it, above z = 7
            Box(center=np.array([5.0, 0.5, 8.5]), size=np.array([0.6, 1.0, 3.0])),  # on its other side
        ),
    )


#: The worlds by name (see the module text).
USER_WORLDS = {"2d": _world_2d, "3d": _world_3d, "7d": _world_7d, "7d-offset": _world_7d_offset, "wall": _world_wall}


def user_world(name: str) -> UserWorld:
    """The :class:`UserWorld` called ``name`` (a key of :data:`USER_WORLDS`)."""
    try:
        return USER_WORLDS[name]()
    except KeyError:
        raise ValueError(f"unknown user world {name!r}; expected one of {', '.join(USER_WORLDS)}") from None


def signed_distances(world: UserWorld, points: ArrayLike) -> NDArray[np.float64]:
    """(k,) float: each point's signed distance to the nearest obstacle (negative inside), in NumPy.

    Parameters
    ----------
    world : UserWorld
    points : (k, n) float
    """
    points = np.atleast_2d(np.asarray(points, dtype=float))
    nearest = np.full(len(points), np.inf)
    for box in world.boxes:
        # the box's signed distance: outside, the length of the excess over the half sizes; inside, minus the depth
        excess = np.abs(points - box.center) - 0.5 * box.size
        outside = np.linalg.norm(np.maximum(excess, 0.0), axis=1)
        inside = np.minimum(excess.max(axis=1), 0.0)
        nearest = np.minimum(nearest, outside + inside)
    for sphere in world.spheres:
        nearest = np.minimum(nearest, np.linalg.norm(points - sphere.center, axis=1) - sphere.radius)
    return nearest


def energy_options(world: UserWorld, source: str) -> dict:
    """``SDS`` keywords of one energy source (:data:`ENERGY_SOURCES`): ``"shapes"`` the world's shapes
    (``obstacles=``), ``"clearance_fn"`` :func:`signed_distances` as a vectorised ``clearance_fn``,
    ``"checker"`` none, so that SDS asks the validity checker's ``clearance()``."""
    if source == "shapes":
        return {"obstacles": world.shapes}
    if source == "clearance_fn":
        return {"clearance_fn": lambda points: signed_distances(world, points)}
    if source == "checker":
        return {}
    raise ValueError(f"unknown energy source {source!r}; expected one of {', '.join(ENERGY_SOURCES)}")


def busy_wait(seconds: float) -> None:
    """Spend ``seconds`` of wall time in a loop (``time.sleep`` overshoots sub-millisecond waits)."""
    until = time.perf_counter() + seconds
    while time.perf_counter() < until:
        pass


class PythonChecker(ob.StateValidityChecker):
    """A user's validity checker: ``isValid`` and ``clearance`` from :func:`signed_distances`, state by state.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    world : UserWorld
    call_seconds : float
        Extra wall time each call spends (a busy wait), to stand for a slower checker.

    Attributes
    ----------
    calls : int
        ``isValid`` and ``clearance`` calls so far.
    """

    def __init__(self, si: ob.SpaceInformation, world: UserWorld, call_seconds: float = 0.0):
        super().__init__(si)
        self.world, self.call_seconds, self.calls = world, float(call_seconds), 0
        self._axes = range(world.dimension)

    def _distance(self, state) -> float:
        self.calls += 1
        if self.call_seconds:
            busy_wait(self.call_seconds)
        return float(signed_distances(self.world, [[state[axis] for axis in self._axes]])[0])

    def isValid(self, state) -> bool:
        return self._distance(state) > 0.0

    def clearance(self, state) -> float:
        return self._distance(state)


def user_setup(world: UserWorld, call_seconds: float = 0.0) -> tuple[og.SimpleSetup, PythonChecker]:
    """A ``SimpleSetup`` over the world's bounds with a :class:`PythonChecker`, its start and goal.

    The motion validator stays OMPL's default (discrete, at the space's
    resolution: 1 % of the largest extent).  Keep the checker referenced: the
    Python object must outlive the setup.
    """
    space = bounded_space(world.low, world.high)
    setup = og.SimpleSetup(space)
    checker = PythonChecker(setup.getSpaceInformation(), world, call_seconds)
    setup.setStateValidityChecker(checker)
    start, goal = space.allocState(), space.allocState()
    setup.setStartAndGoalStates(set_state(start, world.start), set_state(goal, world.goal))
    setup.setup()
    return setup, checker
