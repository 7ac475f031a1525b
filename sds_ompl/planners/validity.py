"""Collision world of a scene, and the OMPL validity checker and motion validator every planner shares.

Geometry, not the energy model, judges collision for every planner.  Each
obstacle becomes one FCL object (a mesh becomes its convex pieces, because an
FCL triangle mesh is a hollow shell and a point inside it would count as
free), all in one broad-phase manager built once per scene.  The yes/no
questions that planners ask thousands of times (is this point free, is this
segment free) go to the exact closed-form tests of :mod:`sds_ompl.geometry`,
and distances to the closed forms of :mod:`sds_ompl.clearance`; the tests
hold both against FCL's own queries.  The motion validator is exact over the
whole segment rather than sampled at a resolution.  A state is a point robot.
"""

import fcl
import numpy as np
from ompl import base as ob

from .clearance import ClearanceWorld, fcl_objects
from .geometry import CONTACT_DEPTH, pack_world, point_free, segment_free, segments_hit_world
from .shapes import check_points

__all__ = ["CollisionWorld", "SceneValidityChecker", "SceneMotionValidator"]


class CollisionWorld:
    """All obstacles of a scene, for FCL queries and compiled exact tests.

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
    margin : float
        Safety margin: a point closer than this to an obstacle collides.
    """

    def __init__(self, scene, margin=0.0):
        if not margin >= 0:
            raise ValueError(f"margin must be >= 0, got {margin}")
        self.scene = scene
        self.margin = float(margin)
        self.low, self.high = np.asarray(scene.low, dtype=float), np.asarray(scene.high, dtype=float)
        self.world = pack_world(scene.obstacles, self.margin)
        self.bounds = np.concatenate([self.low, self.high])
        self.objects, self.owners = fcl_objects(scene.obstacles)
        self.manager = fcl.DynamicAABBTreeCollisionManager()
        if self.objects:
            self.manager.registerObjects(self.objects)
        self.manager.setup()
        self._point = fcl.CollisionObject(fcl.Sphere(0.0), fcl.Transform())  # FCL's point
        self._clearance = ClearanceWorld(scene.obstacles)

    def point_valid(self, point):
        """bool: inside the bounds and not within the margin of any obstacle."""
        x, y, z = point
        return point_free(self.world, self.bounds, x, y, z, CONTACT_DEPTH)

    def segment_valid(self, start, end):
        """bool: both ends in bounds (so the whole segment is) and no point of it within the margin."""
        (x0, y0, z0), (x1, y1, z1) = start, end
        return segment_free(self.world, self.bounds, x0, y0, z0, x1, y1, z1, CONTACT_DEPTH)

    def segments_valid(self, path):
        """(m - 1,) bool: :meth:`segment_valid` of each segment of a polyline ``path`` (m, 3)."""
        path = np.ascontiguousarray(check_points(path))
        hits = np.empty(max(len(path) - 1, 0), dtype=np.bool_)
        segments_hit_world(self.world, path, CONTACT_DEPTH, hits)
        inside = np.all((path >= self.low) & (path <= self.high), axis=1)
        return ~hits & inside[:-1] & inside[1:]

    def point_clearance(self, point):
        """float: exact signed distance to the nearest obstacle surface, negative inside (penetration depth).

        Closed form (:class:`sds_ompl.clearance.ClearanceWorld`), not FCL's ``distance``: FCL's ``Convex``
        distance is wrong outside slanted faces and its cylinder distance is off by up to 1e-3; the tests
        hold the closed form against FCL where FCL is right.
        """
        if not len(self._clearance.kinds):
            return float("inf")
        distances, _ = self._clearance.signed_distance(np.asarray(point, dtype=float)[None, :])
        return float(distances.min())

    def point_collides_fcl(self, point):
        """bool: FCL's own collision answer for a point (no margin), for cross-checks."""
        if not self.objects:
            return False
        self._point.setTranslation(np.asarray(point, dtype=float))
        data = fcl.CollisionData(request=fcl.CollisionRequest())
        self.manager.collide(self._point, data, fcl.defaultCollisionCallback)
        return bool(data.result.is_collision)


class SceneValidityChecker(ob.StateValidityChecker):
    """OMPL validity checker of a scene, shared by every planner in the harness.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Over a 3D ``RealVectorStateSpace``.
    world : CollisionWorld
    """

    def __init__(self, si, world):
        super().__init__(si)
        self.world = world
        self._arrays = (world.world, world.bounds)

    def isValid(self, state):
        # Called thousands of times per plan: one compiled call, no intermediate objects.
        world, bounds = self._arrays
        return point_free(world, bounds, state[0], state[1], state[2], CONTACT_DEPTH)

    def clearance(self, state):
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

    def __init__(self, si, world):
        super().__init__(si)
        self.world = world
        self._arrays = (world.world, world.bounds)

    def segments_valid(self, path):
        """(m - 1,) bool: every segment of a polyline ``path`` (m, 3) at once, as :meth:`checkMotion` would."""
        return self.world.segments_valid(path)

    def checkMotion(self, first, second, *last_valid):
        # The (s1, s2, lastValid) overload is not reachable from Python in this binding; the planners
        # shipped with the harness call the two-state form.
        world, bounds = self._arrays
        return segment_free(
            world, bounds, first[0], first[1], first[2], second[0], second[1], second[2], CONTACT_DEPTH
        )
