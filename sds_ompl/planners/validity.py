"""The OMPL validity checker and exact motion validator that every planner on a scene shares.

Geometry, not the energy model, judges collision for every planner.  The
yes/no questions that planners ask thousands of times (is this point free,
is this segment free) go to the compiled closed-form tests of
:mod:`sds_ompl.geometry.intersection`, and distances to the closed forms of
:mod:`sds_ompl.geometry.clearance`; the tests hold both against FCL's own
queries.  The motion validator is exact over the whole segment rather than
sampled at a resolution.  A state is a point robot.
"""

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from ompl import base as ob

from ..core.paths import check_points
from ..geometry.intersection import CONTACT_DEPTH, point_free, segment_free, segments_hit_world

if TYPE_CHECKING:
    from ..scene.loader import Scene

__all__ = ["CollisionWorld", "SceneValidityChecker", "SceneMotionValidator"]


class CollisionWorld:
    """A scene's bounds and obstacles for the compiled exact tests.

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
        Its :attr:`~sds_ompl.scene.Scene.geometry` provides the packed obstacles.
    margin : float
        Safety margin: a point closer than this to an obstacle collides.
    """

    def __init__(self, scene: "Scene", margin: float = 0.0) -> None:
        if not margin >= 0:
            raise ValueError(f"margin must be >= 0, got {margin}")
        self.scene = scene
        self.margin = float(margin)
        self.low, self.high = np.asarray(scene.low, dtype=float), np.asarray(scene.high, dtype=float)
        self.world = scene.geometry.collision_world(self.margin)
        self.bounds = np.concatenate([self.low, self.high])

    def point_valid(self, point: Iterable[float]) -> bool:
        """bool: inside the bounds and not within the margin of any obstacle."""
        x, y, z = point
        return point_free(self.world, self.bounds, x, y, z, CONTACT_DEPTH)

    def segment_valid(self, start: Iterable[float], end: Iterable[float]) -> bool:
        """bool: both ends in bounds (so the whole segment is) and no point of it within the margin."""
        (x0, y0, z0), (x1, y1, z1) = start, end
        return segment_free(self.world, self.bounds, x0, y0, z0, x1, y1, z1, CONTACT_DEPTH)

    def segments_valid(self, path: ArrayLike) -> NDArray[np.bool_]:
        """(m - 1,) bool: :meth:`segment_valid` of each segment of a polyline ``path`` (m, 3)."""
        path = np.ascontiguousarray(check_points(path))
        hits = np.empty(max(len(path) - 1, 0), dtype=np.bool_)
        segments_hit_world(self.world, path, CONTACT_DEPTH, hits)
        inside = np.all((path >= self.low) & (path <= self.high), axis=1)
        return ~hits & inside[:-1] & inside[1:]

    def point_clearance(self, point: ArrayLike) -> float:
        """float: exact signed distance to the nearest obstacle surface, negative inside (penetration depth).

        Closed form (:class:`sds_ompl.geometry.clearance.ClearanceWorld`), not FCL's ``distance``: FCL's
        ``Convex`` distance is wrong outside slanted faces and its cylinder distance is off by up to 7e-4;
        the tests hold the closed form against FCL where FCL is right.
        """
        world = self.scene.geometry.clearance
        if not len(world.kinds):
            return float("inf")
        distances, _ = world.signed_distance(np.asarray(point, dtype=float)[None, :])
        return float(distances.min())


class SceneValidityChecker(ob.StateValidityChecker):
    """OMPL validity checker of a scene, shared by every planner in the harness.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Over a 3D ``RealVectorStateSpace``.
    world : CollisionWorld
    """

    def __init__(self, si: ob.SpaceInformation, world: CollisionWorld) -> None:
        super().__init__(si)
        self.world = world
        self._arrays = (world.world, world.bounds)

    def isValid(self, state: "ob.State") -> bool:
        # Called thousands of times per plan: one compiled call, no intermediate objects.
        world, bounds = self._arrays
        return point_free(world, bounds, state[0], state[1], state[2], CONTACT_DEPTH)

    def clearance(self, state: "ob.State") -> float:
        """Exact signed distance to the nearest obstacle (negative inside), less the margin."""
        return self.world.point_clearance((state[0], state[1], state[2])) - self.world.margin


class SceneMotionValidator(ob.MotionValidator):
    """Exact motion validator: a straight motion is valid when no point of it collides.

    OMPL's default validator samples the motion at a resolution and can step
    over a thin obstacle or a corner; this one tests the whole segment in
    closed form, and is faster than the samples it replaces.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    world : CollisionWorld
    """

    def __init__(self, si: ob.SpaceInformation, world: CollisionWorld) -> None:
        super().__init__(si)
        self.world = world
        self._arrays = (world.world, world.bounds)

    def segments_valid(self, path: ArrayLike) -> NDArray[np.bool_]:
        """(m - 1,) bool: every segment of a polyline ``path`` (m, 3) at once, as :meth:`checkMotion` would."""
        return self.world.segments_valid(path)

    def checkMotion(self, first: "ob.State", second: "ob.State", *last_valid: Any) -> bool:
        # The (s1, s2, lastValid) overload is not reachable from Python in this binding; the planners
        # shipped with the harness call the two-state form.
        world, bounds = self._arrays
        return segment_free(
            world, bounds, first[0], first[1], first[2], second[0], second[1], second[2], CONTACT_DEPTH
        )
