"""Exact clearance of a polyline path: over whole segments, not only waypoints.

For each segment and obstacle the signed distance ``SDF(p(t))`` along the
segment is minimised.  The signed distance of a convex body is a convex
function of the point, and the segment is affine in ``t``, so the minimum over
``t`` in ``[0, 1]`` is found to machine precision by golden-section search;
each ``SDF`` is closed form:

* box: ``|max(q, 0)| + min(max_i q_i, 0)`` with ``q = |R^T (p - c)| - h``;
* sphere: ``|p - c| - r`` (the segment minimum is itself closed form);
* cylinder: radial ``rho - r`` and axial excess combined the same way;
* convex polytope (shapes, mesh pieces): inside, the largest outward face
  distance; outside, the distance to the nearest hull triangle.

A negative minimum is the deepest penetration of that segment.  FCL answers
the same question independently (:func:`sds_ompl.geometry.fcl_check.fcl_path_clearance`);
the tests compare the two within ``TOL.analytic_distance`` where FCL is
exact (boxes, spheres, convex pieces as FCL triangle meshes) and
``TOL.fcl_distance`` on cylinders (FCL's GJK).
"""

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core.paths import check_points
from ..core.tolerances import TOL
from .point_distances import _BOX, _CYLINDER, _POLYTOPE, _SPHERE, _points_sdf
from .primitives import Primitive, flatten_obstacles
from .segment_distances import _path_sdf, _segments_reach, _segments_sdf
from .shapes import Box, ConvexPolytope, Cylinder, MeshObstacle, Sphere

__all__ = [
    "PathClearance",
    "ClearanceWorld",
    "path_clearance",
    "clearance_from_distances",
    "segment_distances",
    "segments_reach",
    "point_distances",
]



@dataclass
class PathClearance:
    """Clearance of a path.

    Attributes
    ----------
    min_clearance : float
        Smallest signed distance between the path and any obstacle: negative
        when the path penetrates (then ``-max_penetration``).
    segment : int
        Segment (from waypoint ``segment`` to ``segment + 1``) where it occurs.
    nearest_points : (2, 3) float
        The point on the path, then the nearest point on the obstacle's surface.
    obstacle : int
        Index of the scene obstacle.
    collision_free : bool
        Every segment keeps more than ``TOL.contact`` from every obstacle
        (touching is contact, as for the validity checker and FCL).
    max_penetration : float
        Deepest penetration over all segments, 0 when collision free.
    segment_clearance : (m - 1,) float
        Signed minimum distance of each segment.
    """

    min_clearance: float
    segment: int
    nearest_points: np.ndarray
    obstacle: int
    collision_free: bool
    max_penetration: float
    segment_clearance: np.ndarray

    def as_dict(self) -> dict[str, Any]:
        """dict: the JSON fields of ``sds-ompl clearance``."""
        return {
            "min_clearance": float(self.min_clearance),
            "segment": int(self.segment),
            "nearest_points": np.asarray(self.nearest_points).tolist(),
            "obstacle": int(self.obstacle),
            "collision_free": bool(self.collision_free),
            "max_penetration": float(self.max_penetration),
        }


class ClearanceWorld:
    """Convex primitives packed for the compiled signed-distance kernels.

    Parameters
    ----------
    primitives : sequence of sds_ompl.geometry.primitives.Primitive

    Attributes
    ----------
    kinds, parameters : arrays
        One row per primitive: its kind code and 16 parameters.
    owners : (k,) int
        Scene obstacle index of each primitive (a mesh owns its pieces).
    planes, plane_offsets, triangles, triangle_offsets : arrays
        Faces and hull triangles of the polytopes.
    """

    def __init__(self, primitives: Iterable[Primitive]) -> None:
        kinds, parameters, owners = [], [], []
        planes, plane_offsets, triangles, triangle_offsets = [], [0], [], [0]
        for owner, shape in primitives:
            row = np.zeros(16)
            if shape.kind == "box":
                row[:3], row[3:12], row[12:15] = shape.center, shape.matrix.ravel(), 0.5 * shape.size
                kinds.append(_BOX)
            elif shape.kind == "sphere":
                row[:3], row[3] = shape.center, shape.radius
                kinds.append(_SPHERE)
            elif shape.kind == "cylinder":
                row[:3], row[3:6], row[6], row[7] = shape.base, shape.axis, shape.radius, shape.height
                kinds.append(_CYLINDER)
            else:
                row[0] = len(plane_offsets) - 1  # polytope number
                kinds.append(_POLYTOPE)
                faces = shape.half_spaces()
                planes.append(-faces)  # outward: n . p + d <= 0 inside
                plane_offsets.append(plane_offsets[-1] + len(faces))
                corners = shape.hull_corners
                triangles.append(corners.reshape(-1, 9))
                triangle_offsets.append(triangle_offsets[-1] + len(corners))
            parameters.append(row)
            owners.append(owner)
        self.kinds = np.array(kinds, dtype=np.int64)
        self.parameters = np.array(parameters, dtype=float).reshape(-1, 16)
        self.owners = np.array(owners, dtype=np.int64)
        self.planes = np.concatenate(planes) if planes else np.zeros((0, 4))
        self.plane_offsets = np.array(plane_offsets, dtype=np.int64)
        self.triangles = np.concatenate(triangles) if triangles else np.zeros((0, 9))
        self.triangle_offsets = np.array(triangle_offsets, dtype=np.int64)
        self.bounding_centers, self.bounding_radii = self._bounding_spheres()

    def _bounding_spheres(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(k, 3) centres and (k,) radii of spheres that hold each primitive (for culling, not exact)."""
        centers, radii = np.zeros((len(self.kinds), 3)), np.zeros(len(self.kinds))
        for j, (kind, row) in enumerate(zip(self.kinds, self.parameters)):
            if kind == _BOX:
                centers[j], radii[j] = row[:3], np.linalg.norm(row[12:15])
            elif kind == _SPHERE:
                centers[j], radii[j] = row[:3], row[3]
            elif kind == _CYLINDER:
                half = 0.5 * row[7] * row[3:6] / np.linalg.norm(row[3:6])
                centers[j], radii[j] = row[:3] + half, math.hypot(row[6], np.linalg.norm(half))
            else:
                number = int(row[0])
                corners = self.triangles[self.triangle_offsets[number]:self.triangle_offsets[number + 1]].reshape(-1, 3)
                centers[j] = corners.mean(axis=0)
                radii[j] = np.linalg.norm(corners - centers[j], axis=1).max()
        return centers, radii * (1.0 + 1e-12) + 1e-12  # rounding must not make a sphere too small

    @classmethod
    def from_obstacles(
        cls, obstacles: Iterable[Box | Sphere | Cylinder | ConvexPolytope | MeshObstacle]
    ) -> "ClearanceWorld":
        """Build from scene obstacles (meshes become their pieces)."""
        return cls(flatten_obstacles(obstacles))

    @property
    def polytope_mask(self) -> NDArray[np.bool_]:
        """(k,) bool: the primitives that are convex polytopes (boxes excluded: they are closed form)."""
        mask: NDArray[np.bool_] = self.kinds == _POLYTOPE
        return mask

    @property
    def arrays(
        self,
    ) -> tuple[
        NDArray[np.int64], NDArray[np.float64], NDArray[np.float64],
        NDArray[np.int64], NDArray[np.float64], NDArray[np.int64],
    ]:
        """The arrays the compiled kernels take, in their order."""
        return self.kinds, self.parameters, self.planes, self.plane_offsets, self.triangles, self.triangle_offsets

    def signed_distance(self, points: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Signed distance of each point to each primitive.

        Parameters
        ----------
        points : (n, 3) float

        Returns
        -------
        distances : (n, k) float
            Negative inside.
        nearest : (n, k, 3) float
            Nearest point on each primitive's surface.
        """
        points = np.ascontiguousarray(check_points(points))
        distances = np.empty((len(points), len(self.kinds)))
        nearest = np.empty((len(points), len(self.kinds), 3))
        _points_sdf(points, *self.arrays, distances, nearest)
        return distances, nearest


def clearance_from_distances(
    path: NDArray[np.float64],
    distances: NDArray[np.float64],
    parameters_t: NDArray[np.float64] | None,
    nearest: NDArray[np.float64] | None,
    owners: NDArray[np.int64],
) -> PathClearance:
    """The :class:`PathClearance` of per-segment, per-primitive distances.

    Parameters
    ----------
    path : (m, 3) float
    distances : (m - 1, k) float
        Signed minimum distance of each segment to each primitive.
    parameters_t : (m - 1, k) float
        Where along each segment (0 to 1) that minimum lies.
    nearest : (m - 1, k, 3) float
        The nearest point on each primitive.
    owners : (k,) int
        Scene obstacle of each primitive.
    """
    if distances.shape[1] == 0 or len(path) < 2:
        nothing = np.full(max(len(path) - 1, 0), np.inf)
        return PathClearance(np.inf, -1, np.full((2, 3), np.nan), -1, True, 0.0, nothing)
    if parameters_t is None or nearest is None:  # only an empty world comes without them (handled above)
        raise ValueError("clearance_from_distances needs parameters_t and nearest for a world with primitives")
    per_segment = distances.min(axis=1)
    segment = int(np.argmin(per_segment))
    primitive = int(np.argmin(distances[segment]))
    t = parameters_t[segment, primitive]
    on_path = path[segment] + t * (path[segment + 1] - path[segment])
    minimum = float(distances[segment, primitive])
    collision_free = bool(minimum > TOL.contact)
    return PathClearance(
        min_clearance=minimum,
        segment=segment,
        nearest_points=np.array([on_path, nearest[segment, primitive]]),
        obstacle=int(owners[primitive]),
        collision_free=collision_free,
        max_penetration=max(-minimum, 0.0),
        segment_clearance=per_segment,
    )


def path_clearance(scene_or_world: Any, path: ArrayLike) -> PathClearance:
    """Exact clearance of a polyline against a scene's obstacles.

    Parameters
    ----------
    scene_or_world : Scene, ObstacleGeometry or ClearanceWorld
        Anything with a ``geometry`` (a scene) or a ``clearance`` world, or the world itself.
    path : (m, 3) float
        At least two waypoints; a single point is treated as a zero-length segment.

    Returns
    -------
    clearance : PathClearance
    """
    world = scene_or_world
    if hasattr(world, "geometry"):
        world = world.geometry
    if not isinstance(world, ClearanceWorld):
        world = world.clearance
    path = np.ascontiguousarray(check_points(path))
    if len(path) == 1:
        path = np.repeat(path, 2, axis=0)
    segments, primitives = len(path) - 1, len(world.kinds)
    distances = np.empty((segments, primitives))
    parameters_t = np.empty((segments, primitives))
    nearest = np.empty((segments, primitives, 3))
    _path_sdf(path, world.bounding_centers, world.bounding_radii, *world.arrays,  # type: ignore[call-arg]
              distances, parameters_t, nearest)  # numba's Dispatcher stub cannot see the kernel's arity
    return clearance_from_distances(path, distances, parameters_t, nearest, world.owners)


def segment_distances(world: ClearanceWorld, starts: ArrayLike, ends: ArrayLike) -> NDArray[np.float64]:
    """Exact minimum signed distance from each of many separate segments to the nearest obstacle.

    Parameters
    ----------
    world : ClearanceWorld
    starts, ends : (k, 3) float
        The segments' end points.

    Returns
    -------
    distances : (k,) float
        Negative where a segment penetrates (the deepest penetration); ``inf`` without obstacles.
    """
    starts = np.ascontiguousarray(check_points(starts))
    ends = np.ascontiguousarray(check_points(ends))
    out = np.empty(len(starts))
    _segments_sdf(starts, ends, world.bounding_centers, world.bounding_radii, *world.arrays, out)
    return out


def segments_reach(
    world: ClearanceWorld, starts: ArrayLike, ends: ArrayLike, thresholds: ArrayLike
) -> NDArray[np.bool_]:
    """Whether each segment's minimum distance to the obstacles is at least its threshold.

    The same answer as ``segment_distances(world, starts, ends) >= thresholds``, found with far less work
    where most obstacles are clearly far or an end point is already too near.

    Parameters
    ----------
    world : ClearanceWorld
    starts, ends : (k, 3) float
    thresholds : (k,) float

    Returns
    -------
    reaches : (k,) bool
    """
    starts = np.ascontiguousarray(check_points(starts))
    ends = np.ascontiguousarray(check_points(ends))
    thresholds = np.ascontiguousarray(np.broadcast_to(np.asarray(thresholds, dtype=float), (len(starts),)))
    out = np.empty(len(starts), dtype=np.bool_)
    _segments_reach(starts, ends, thresholds, world.bounding_centers, world.bounding_radii, *world.arrays, out)
    return out


def point_distances(world: ClearanceWorld, points: ArrayLike) -> NDArray[np.float64]:
    """(n,) float: each point's signed distance to the nearest obstacle (negative inside; ``inf`` without any)."""
    distances, _ = world.signed_distance(points)
    nearest: NDArray[np.float64] = distances.min(axis=1, initial=np.inf)
    return nearest
