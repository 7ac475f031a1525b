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

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from ompl import base as ob

from ..core.paths import check_points
from ..geometry.intersection import (
    CONTACT_DEPTH,
    point_free,
    point_inside_nd,
    segment_free,
    segment_hits_nd,
    segments_hit_nd,
    segments_hit_world,
    segments_hit_world_near,
)
from ..geometry.world import ObstacleGeometry

if TYPE_CHECKING:
    from ..scene.loader import Scene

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


class CollisionWorld:
    """Bounds and obstacles for the compiled exact tests, in 3-D (every shape) or ``n``-D (boxes, spheres).

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
        Its :attr:`~sds_ompl.scene.Scene.geometry` provides the packed obstacles, its bounds the box.
    margin : float
        Safety margin: a point closer than this to an obstacle collides.

    Notes
    -----
    See :meth:`from_obstacles` for obstacles without a scene.
    """

    def __init__(self, scene: "Scene", margin: float = 0.0) -> None:
        self._build(scene.geometry, scene.low, scene.high, margin)
        self.scene: "Scene | None" = scene

    @classmethod
    def from_obstacles(
        cls, obstacles: Sequence[Any] | ObstacleGeometry, low: ArrayLike, high: ArrayLike, margin: float = 0.0
    ) -> "CollisionWorld":
        """A world of the given obstacles inside the box ``low``, ``high`` (each (n,) float)."""
        world = cls.__new__(cls)
        low = np.asarray(low, dtype=float)
        geometry = obstacles if isinstance(obstacles, ObstacleGeometry) else ObstacleGeometry(obstacles, len(low))
        world._build(geometry, low, high, margin)
        world.scene = None
        return world

    def _build(self, geometry: ObstacleGeometry, low, high, margin):
        if not margin >= 0:
            raise ValueError(f"margin must be >= 0, got {margin}")
        self.geometry = geometry
        self.margin = float(margin)
        self.low, self.high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
        if self.low.shape != self.high.shape or self.low.ndim != 1:
            raise ValueError(f"bounds must be two (n,) arrays, got {self.low.shape} and {self.high.shape}")
        if geometry.obstacles and geometry.dimension != len(self.low):
            raise ValueError(f"the obstacles are {geometry.dimension}-D but the bounds are {len(self.low)}-D")
        self.dimension = len(self.low)
        self.bounds = np.concatenate([self.low, self.high])
        if self.dimension == 3:
            self.world = geometry.collision_world(self.margin)
        else:
            self.world_nd = geometry.world_nd(self.margin)

    def _in_bounds(self, point):
        return bool(np.all(point >= self.low) and np.all(point <= self.high))

    def point_valid(self, point: Iterable[float]) -> bool:
        """bool: inside the bounds and not within the margin of any obstacle."""
        if self.dimension == 3:
            x, y, z = point
            return point_free(self.world, self.bounds, x, y, z, CONTACT_DEPTH)
        point = np.asarray(point, dtype=float)
        return self._in_bounds(point) and not point_inside_nd(*self.world_nd, point, CONTACT_DEPTH)

    def segment_valid(self, start: Iterable[float], end: Iterable[float]) -> bool:
        """bool: both ends in bounds (so the whole segment is) and no point of it within the margin."""
        if self.dimension == 3:
            (x0, y0, z0), (x1, y1, z1) = start, end
            return segment_free(self.world, self.bounds, x0, y0, z0, x1, y1, z1, CONTACT_DEPTH)
        start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
        if not (self._in_bounds(start) and self._in_bounds(end)):
            return False
        return not segment_hits_nd(*self.world_nd, start, end, CONTACT_DEPTH)

    def segments_valid(self, path: ArrayLike) -> NDArray[np.bool_]:
        """(m - 1,) bool: :meth:`segment_valid` of each segment of a polyline ``path`` (m, n)."""
        path = np.ascontiguousarray(check_points(path, self.dimension))
        hits = np.empty(max(len(path) - 1, 0), dtype=np.bool_)
        if self.dimension == 3 and self.margin == 0.0:
            # a face offset by a margin can move a polytope's corner by more than the margin: cull only without
            segments_hit_world_near(self.world, *self.geometry.collision_spheres(), path, CONTACT_DEPTH, hits)
        elif self.dimension == 3:
            segments_hit_world(self.world, path, CONTACT_DEPTH, hits)
        else:
            segments_hit_nd(*self.world_nd, path, CONTACT_DEPTH, hits)
        inside = np.all((path >= self.low) & (path <= self.high), axis=1)
        return ~hits & inside[:-1] & inside[1:]

    def point_clearance(self, point: ArrayLike) -> float:
        """float: exact signed distance to the nearest obstacle surface, negative inside (penetration depth).

        Closed form (:meth:`sds_ompl.geometry.world.ObstacleGeometry.signed_distances`), not FCL's
        ``distance``: FCL's ``Convex`` distance is wrong outside slanted faces and its cylinder distance is
        off by up to 7e-4; the tests hold the closed form against FCL where FCL is right.
        """
        distances = self.geometry.signed_distances(np.asarray(point, dtype=float)[None, :])
        return float(distances.min()) if distances.size else float("inf")

    def clearances(self, points: ArrayLike) -> NDArray[np.float64]:
        """(m,) float: :meth:`point_clearance` of many points at once (``inf`` without obstacles)."""
        distances = self.geometry.signed_distances(check_points(points, self.dimension))
        return distances.min(axis=1) if distances.shape[1] else np.full(len(distances), np.inf)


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
