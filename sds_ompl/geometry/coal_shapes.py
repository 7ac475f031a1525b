"""Obstacles as ``coal`` geometry, for distances between convex solids (the arm's link pieces and a scene).

``coal`` (the maintained successor of hpp-fcl, a dependency of pinocchio) measures convex-convex distance with
GJK and penetration depth with EPA.  Unlike python-fcl 0.7 (see :mod:`.fcl_check`) its ``Convex`` distance is right
outside slanted faces: a ball of radius 0.1 at (2/3, 2/3, 2/3) from the unit corner tetrahedron is 0.4774 away in
both coal and the closed form (``tests/test_arm_geometry.py``).
"""

from collections.abc import Iterable
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .primitives import Primitive
from .transforms import quaternion_to_matrix

__all__ = ["CoalWorld", "coal_world", "coal_convex", "require_coal"]


def require_coal() -> Any:
    """The ``coal`` module, or an ImportError that says how to install it."""
    try:
        import coal  # noqa: PLC0415 - loaded on first use: only the arm's geometry needs it
    except ImportError as error:  # pragma: no cover - coal is a dependency; this names it if it went missing
        raise ImportError("the arm's link geometry needs coal: pip install coal") from error
    return coal


def coal_convex(points: ArrayLike) -> Any:
    """coal.ConvexBase: the convex hull of ``points`` (k, 3), with its vertex neighbours (fast support queries)."""
    coal = require_coal()
    vertices = coal.StdVec_Vec3s()
    for point in np.asarray(points, dtype=float):
        vertices.append(point)
    return coal.Convex.convexHull(vertices, False, None)


class CoalWorld(NamedTuple):
    """A set of obstacles as coal geometry, with the spheres that bound them.

    Attributes
    ----------
    shapes : tuple of coal.CollisionGeometry
    transforms : tuple of coal.Transform3s
        Each shape's ``shape2world``.
    centers : (n, 3) float
        Centres of spheres that hold each shape.
    radii : (n,) float
    """

    shapes: tuple[Any, ...]
    transforms: tuple[Any, ...]
    centers: NDArray[np.float64]
    radii: NDArray[np.float64]


def coal_world(primitives: Iterable[Primitive], centers: ArrayLike, radii: ArrayLike) -> CoalWorld:
    """CoalWorld: boxes, spheres, cylinders and convex pieces as coal shapes (3-D obstacles only).

    Parameters
    ----------
    primitives : sequence of Primitive
    centers : (n, 3) float
    radii : (n,) float
        Spheres that hold each primitive, in their order (``ClearanceWorld.bounding_centers`` and
        ``bounding_radii``).
    """
    coal = require_coal()
    shapes, transforms = [], []
    for _, shape in primitives:
        if shape.kind == "box":
            geometry = coal.Box(*map(float, shape.size))
            transform = coal.Transform3s(np.asarray(shape.matrix, dtype=float), np.asarray(shape.center, dtype=float))
        elif shape.kind == "sphere":
            geometry = coal.Sphere(float(shape.radius))
            transform = coal.Transform3s(np.eye(3), np.asarray(shape.center, dtype=float))
        elif shape.kind == "cylinder":  # coal's cylinder: axis +z, centred on its origin, as FCL's
            geometry = coal.Cylinder(float(shape.radius), float(shape.height))
            transform = coal.Transform3s(quaternion_to_matrix(shape.rotation), np.asarray(shape.center, dtype=float))
        elif shape.kind == "convex":
            geometry, transform = coal_convex(shape.hull_vertices), coal.Transform3s()
        else:
            raise ValueError(f"coal_world takes 3-D boxes, spheres, cylinders and convex pieces, not {shape.kind!r}")
        shapes.append(geometry)
        transforms.append(transform)
    centers, radii = np.asarray(centers, dtype=float).reshape(-1, 3), np.asarray(radii, dtype=float)
    if len(centers) != len(shapes) or len(radii) != len(shapes):
        raise ValueError(f"{len(shapes)} primitives need as many bounding spheres, got {len(centers)}, {len(radii)}")
    return CoalWorld(tuple(shapes), tuple(transforms), centers, radii)
