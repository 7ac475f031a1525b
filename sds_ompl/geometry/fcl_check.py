"""The clearance question asked of FCL, to cross-check the closed forms of :mod:`.clearance`.

What the tests found about python-fcl 0.7, and why the package's own checks
are closed form: its ``Convex`` distance is wrong outside slanted faces (a
point at (1, 1, 1) from the unit corner tetrahedron: FCL 1.414, a vertex
distance; true 1.1547), while a ``BVHModel`` of the same triangles is right
outside but hollow; its cylinder distances are off by up to 7e-4; a capsule
shorter than about 1e-6 gives wrong distances; and its penetration depth of
a capsule is the translation that separates all of it, not the deepest point
of the segment.
"""

from collections.abc import Iterable
from typing import Any

import fcl
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core.paths import check_points
from ..core.tolerances import TOL
from .clearance import PathClearance, clearance_from_distances
from .primitives import Primitive
from .shapes import ConvexPolytope
from .transforms import quaternion_to_matrix

__all__ = ["fcl_objects", "fcl_path_clearance", "fcl_points_collide", "segment_capsule"]

def segment_capsule(start: ArrayLike, end: ArrayLike) -> fcl.CollisionObject:
    """fcl.CollisionObject: a zero-radius capsule along a segment (FCL's capsules run along +z)."""
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    direction = end - start
    length = float(np.linalg.norm(direction))
    if length < TOL.shortest_capsule:  # FCL's GJK misjudges near-degenerate capsules; a point query is exact
        return fcl.CollisionObject(fcl.Sphere(0.0), fcl.Transform(0.5 * (start + end)))
    z = direction / length
    v = np.cross([0.0, 0.0, 1.0], z)
    c = float(z[2])
    if np.linalg.norm(v) < TOL.parallel:
        rotation = np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    else:
        skew = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
        rotation = np.eye(3) + skew + skew @ skew / (1.0 + c)
    return fcl.CollisionObject(fcl.Capsule(0.0, length), fcl.Transform(rotation, 0.5 * (start + end)))


def _fcl_piece(piece: ConvexPolytope, pieces_as: str) -> Any:
    points = np.asarray(piece.hull_points, dtype=float)
    triangles = np.asarray(piece.hull_triangles, dtype=np.int64)
    if pieces_as == "mesh":
        model = fcl.BVHModel()
        model.beginModel(len(points), len(triangles))
        model.addSubModel(points, triangles)
        model.endModel()
        return model
    faces = np.concatenate([np.full((len(triangles), 1), 3), triangles], axis=1).ravel()
    return fcl.Convex(points, len(triangles), faces)


def fcl_objects(
    primitives: Iterable[Primitive], pieces_as: str = "convex"
) -> tuple[list[fcl.CollisionObject], list[int]]:
    """FCL collision objects of convex primitives.

    Parameters
    ----------
    primitives : sequence of sds_ompl.geometry.primitives.Primitive
    pieces_as : {"convex", "mesh"}
        How convex shapes and mesh pieces become FCL geometry: ``fcl.Convex``
        (solid: right for collision queries, wrong for some distances) or a
        ``BVHModel`` of the hull triangles (hollow: right for outside distances).

    Returns
    -------
    objects : list of fcl.CollisionObject
    owners : list of int
        Index of the scene obstacle each object belongs to.
    """
    if pieces_as not in ("convex", "mesh"):
        raise ValueError(f"pieces_as must be 'convex' or 'mesh', got {pieces_as!r}")
    objects, owners = [], []
    for owner, shape in primitives:
        if shape.kind == "box":
            geometry, transform = fcl.Box(*shape.size), fcl.Transform(shape.matrix, shape.center)
        elif shape.kind == "sphere":
            geometry, transform = fcl.Sphere(shape.radius), fcl.Transform(np.asarray(shape.center))
        elif shape.kind == "cylinder":  # FCL's cylinder: axis +z, centred on its origin
            matrix = quaternion_to_matrix(shape.rotation)
            geometry, transform = fcl.Cylinder(shape.radius, shape.height), fcl.Transform(matrix, shape.center)
        else:
            geometry, transform = _fcl_piece(shape, pieces_as), fcl.Transform()
        objects.append(fcl.CollisionObject(geometry, transform))
        owners.append(owner)
    return objects, owners


def fcl_path_clearance(scene: Any, path: ArrayLike) -> PathClearance:
    """Clearance of a path by FCL alone: each segment as a zero-radius capsule.

    Outside distances come straight from FCL (boxes and spheres as FCL
    primitives, cylinders as FCL cylinders, convex shapes and mesh pieces as
    FCL triangle meshes).  A segment that FCL reports in collision gets the
    depth 0 here with ``collision_free`` False: FCL's penetration depth is the
    translation that separates the whole capsule, a different quantity from
    the deepest point of the segment, and a triangle mesh has no inside.

    Returns
    -------
    clearance : PathClearance
    """
    path = check_points(path)
    geometry = scene.geometry
    objects, owners = fcl_objects(geometry.primitives, pieces_as="mesh")
    if not objects or len(path) < 2:
        return clearance_from_distances(path, np.zeros((max(len(path) - 1, 0), 0)), None, None, np.array(owners))
    world = geometry.clearance
    request = fcl.DistanceRequest(enable_signed_distance=False)
    distances = np.empty((len(path) - 1, len(objects)))
    parameters_t = np.zeros_like(distances)
    nearest = np.zeros((len(path) - 1, len(objects), 3))
    for s in range(len(path) - 1):
        capsule = segment_capsule(path[s], path[s + 1])
        for j, obstacle in enumerate(objects):
            result = fcl.DistanceResult()  # a reused result keeps the old minimum
            distance = fcl.distance(obstacle, capsule, request, result)
            if distance <= 0.0:
                distances[s, j] = -0.0
                nearest[s, j] = np.nan
                continue
            distances[s, j] = distance
            on_obstacle, on_segment = result.nearest_points
            nearest[s, j] = on_obstacle
            length2 = float(np.sum((path[s + 1] - path[s]) ** 2))
            parameters_t[s, j] = 0.0 if length2 == 0 else float(
                np.clip(np.dot(on_segment - path[s], path[s + 1] - path[s]) / length2, 0.0, 1.0)
            )
    clearance = clearance_from_distances(path, distances, parameters_t, nearest, np.array(owners))
    # FCL's triangle meshes are hollow: a segment wholly inside a convex piece has a positive distance, so the
    # segments' midpoints are tested against the pieces' solid insides.
    midpoint_distances, _ = world.signed_distance(0.5 * (path[:-1] + path[1:]))
    inside_piece = np.any(midpoint_distances[:, world.polytope_mask] < 0.0)
    clearance.collision_free = bool(np.all(distances > TOL.contact) and not inside_piece)
    return clearance


def fcl_points_collide(geometry: Any, points: ArrayLike) -> NDArray[np.bool_]:
    """FCL's own collision answer for each point (no margin), for cross-checks of the exact tests.

    Parameters
    ----------
    geometry : sds_ompl.geometry.obstacle_geometry.ObstacleGeometry
        Convex pieces go to FCL as solid ``fcl.Convex`` (right for collision queries).
    points : (n, 3) float

    Returns
    -------
    collides : (n,) bool
    """
    points = check_points(points)
    objects, _ = geometry.fcl_objects("convex")
    if not objects:
        return np.zeros(len(points), dtype=bool)
    manager = fcl.DynamicAABBTreeCollisionManager()
    manager.registerObjects(objects)
    manager.setup()
    probe = fcl.CollisionObject(fcl.Sphere(0.0), fcl.Transform())  # FCL's point
    collides = np.empty(len(points), dtype=bool)
    for index, point in enumerate(points):
        probe.setTranslation(point)
        data = fcl.CollisionData(request=fcl.CollisionRequest())
        manager.collide(probe, data, fcl.defaultCollisionCallback)
        collides[index] = data.result.is_collision
    return collides
