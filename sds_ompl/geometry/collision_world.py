"""A collision world: bounds and obstacles for the compiled exact point and segment tests, free of OMPL.

The yes/no questions that planners ask thousands of times (is this point free, is this segment free) go to the
compiled closed-form tests of :mod:`sds_ompl.geometry.intersection`, distances to the closed forms of
:mod:`sds_ompl.geometry.clearance`; OMPL's checker and motion validator
(:mod:`sds_ompl.planners.validity`) are thin wrappers over it.
"""

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core.paths import check_points
from .intersection import (
    CONTACT_DEPTH,
    point_free,
    point_inside_nd,
    segment_free,
    segment_hits_nd,
    segments_free_within,
    segments_hit_nd,
    segments_hit_world,
    segments_hit_world_near,
)
from .obstacle_geometry import ObstacleGeometry

__all__ = ["CollisionWorld"]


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

    def __init__(self, scene: Any, margin: float = 0.0) -> None:  # a sds_ompl.scene.Scene (a layer above)
        self._build(scene.geometry, scene.low, scene.high, margin)
        self.scene: Any = scene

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

    def _build(self, geometry: ObstacleGeometry, low: ArrayLike, high: ArrayLike, margin: float) -> None:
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

    def _in_bounds(self, point: NDArray[np.float64]) -> bool:
        return bool(np.all(point >= self.low) and np.all(point <= self.high))

    def point_valid(self, point: Iterable[float]) -> bool:
        """bool: inside the bounds and not within the margin of any obstacle."""
        if self.dimension == 3:
            x, y, z = point
            free: bool = point_free(self.world, self.bounds, x, y, z, CONTACT_DEPTH)  # a compiled kernel's bool
            return free
        coordinates = np.asarray(point, dtype=float)
        return self._in_bounds(coordinates) and not point_inside_nd(*self.world_nd, coordinates, CONTACT_DEPTH)

    def segment_valid(self, start: Iterable[float], end: Iterable[float]) -> bool:
        """bool: both ends in bounds (so the whole segment is) and no point of it within the margin."""
        if self.dimension == 3:
            (x0, y0, z0), (x1, y1, z1) = start, end
            free: bool = segment_free(self.world, self.bounds, x0, y0, z0, x1, y1, z1, CONTACT_DEPTH)
            return free
        first, last = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
        if not (self._in_bounds(first) and self._in_bounds(last)):
            return False
        return not segment_hits_nd(*self.world_nd, first, last, CONTACT_DEPTH)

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
        valid = np.empty_like(hits)
        segments_free_within(hits, path, self.low, self.high, valid)
        return valid

    def point_clearance(self, point: ArrayLike) -> float:
        """float: exact signed distance to the nearest obstacle surface, negative inside (penetration depth).

        Closed form (:meth:`sds_ompl.geometry.obstacle_geometry.ObstacleGeometry.signed_distances`), not FCL's
        ``distance``: FCL's ``Convex`` distance is wrong outside slanted faces and its cylinder distance is
        off by up to 7e-4; the tests hold the closed form against FCL where FCL is right.
        """
        distances = self.geometry.signed_distances(np.asarray(point, dtype=float)[None, :])
        return float(distances.min()) if distances.size else float("inf")

    def clearances(self, points: ArrayLike) -> NDArray[np.float64]:
        """(m,) float: :meth:`point_clearance` of many points at once (``inf`` without obstacles)."""
        distances = self.geometry.signed_distances(check_points(points, self.dimension))
        return distances.min(axis=1) if distances.shape[1] else np.full(len(distances), np.inf)
