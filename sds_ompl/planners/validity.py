"""The OMPL validity checker and exact motion validator that every planner on a scene shares.

Geometry, not the energy model, judges collision for every planner.  The
yes/no questions that planners ask thousands of times (is this point free,
is this segment free) go to the compiled closed-form tests of
:mod:`sds_ompl.geometry.intersection`, and distances to the closed forms of
:mod:`sds_ompl.geometry.clearance`; the tests hold both against FCL's own
queries.  The motion validator is exact over the whole segment rather than
sampled at a resolution.  A state is a point robot.

A user's own problem gets the same exactness without a scene file:
:class:`ExactValidityChecker` and :class:`ExactMotionValidator` take the
user's obstacles (this package's shapes: any shape in 3-D, boxes and spheres
in any dimension) and the space's bounds.
"""

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from ompl import base as ob

from ..geometry.collision_world import CollisionWorld
from ..geometry.intersection import (
    CONTACT_DEPTH,
    point_free,
    segment_free,
)

if TYPE_CHECKING:
    pass

__all__ = [
    "CollisionWorld",
    "ExactValidityChecker",
    "ExactMotionValidator",
    "SceneValidityChecker",
    "SceneMotionValidator",
    "space_bounds",
]


def space_bounds(si: ob.SpaceInformation) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(low, high): the bounds of a space information's ``RealVectorStateSpace``, each (n,) float."""
    bounds = si.getStateSpace().getBounds()
    return np.array(bounds.low, dtype=float), np.array(bounds.high, dtype=float)


def _world_of(si, obstacles, margin):
    low, high = space_bounds(si)
    return CollisionWorld.from_obstacles(obstacles, low, high, margin)


class ExactValidityChecker(ob.StateValidityChecker):
    """Validity checker for a point robot among obstacles: exact, compiled, in any dimension.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Over a ``RealVectorStateSpace`` with its bounds set.
    obstacles : sequence of sds_ompl.geometry shapes
        In 3-D any shape (boxes, spheres, cylinders, convex hulls, meshes); in
        other dimensions axis-aligned boxes and spheres.
    margin : float
        Safety margin (obstacles are inflated by it).
    world : CollisionWorld or None
        A world built already (then ``obstacles`` and ``margin`` are not used).

    Notes
    -----
    ``clearance(state)`` is the exact signed distance less the margin, so
    SDS's clearance fallback and OMPL's clearance-based objectives see the
    true geometry.
    """

    def __init__(
        self, si: ob.SpaceInformation, obstacles: Sequence[Any] = (), margin: float = 0.0,
        world: CollisionWorld | None = None,
    ) -> None:
        super().__init__(si)
        self.world = world or _world_of(si, obstacles, margin)
        self._dimension = self.world.dimension

    def isValid(self, state: "ob.State") -> bool:
        return self.world.point_valid([state[axis] for axis in range(self._dimension)])

    def clearance(self, state: "ob.State") -> float:
        """Exact signed distance to the nearest obstacle (negative inside), less the margin."""
        return self.world.point_clearance([state[axis] for axis in range(self._dimension)]) - self.world.margin


class ExactMotionValidator(ob.MotionValidator):
    """Exact motion validator: a straight motion is valid when no point of it collides.

    OMPL's default validator samples the motion at a resolution and can step
    over a thin obstacle or a corner; this one tests the whole segment in
    closed form, and is faster than the samples it replaces.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    obstacles, margin, world
        As for :class:`ExactValidityChecker`.
    """

    def __init__(
        self, si: ob.SpaceInformation, obstacles: Sequence[Any] = (), margin: float = 0.0,
        world: CollisionWorld | None = None,
    ) -> None:
        super().__init__(si)
        self.world = world or _world_of(si, obstacles, margin)
        self._dimension = self.world.dimension

    def segments_valid(self, path: ArrayLike) -> NDArray[np.bool_]:
        """(m - 1,) bool: every segment of a polyline ``path`` (m, n) at once, as :meth:`checkMotion` would."""
        return self.world.segments_valid(path)

    def checkMotion(self, first: "ob.State", second: "ob.State", *last_valid: Any) -> bool:
        # The (s1, s2, lastValid) overload is not reachable from Python in this binding; the planners
        # shipped with the harness call the two-state form.
        axes = range(self._dimension)
        return self.world.segment_valid([first[axis] for axis in axes], [second[axis] for axis in axes])


class SceneValidityChecker(ExactValidityChecker):
    """The validity checker of a 3-D scene, shared by every planner in the harness.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Over a 3D ``RealVectorStateSpace``.
    world : CollisionWorld
    """

    def __init__(self, si: ob.SpaceInformation, world: CollisionWorld) -> None:
        super().__init__(si, world=world)
        self._arrays = (world.world, world.bounds)

    def isValid(self, state: "ob.State") -> bool:
        # Called thousands of times per plan: one compiled call, no intermediate objects.
        world, bounds = self._arrays
        return point_free(world, bounds, state[0], state[1], state[2], CONTACT_DEPTH)


class SceneMotionValidator(ExactMotionValidator):
    """The exact motion validator of a 3-D scene.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    world : CollisionWorld
    """

    def __init__(self, si: ob.SpaceInformation, world: CollisionWorld) -> None:
        super().__init__(si, world=world)
        self._arrays = (world.world, world.bounds)

    def checkMotion(self, first: "ob.State", second: "ob.State", *last_valid: Any) -> bool:
        world, bounds = self._arrays
        return segment_free(
            world, bounds, first[0], first[1], first[2], second[0], second[1], second[2], CONTACT_DEPTH
        )
