"""The one flattening of obstacles into convex primitives, and its packings for each consumer.

Every consumer of a scene's geometry (the energy network, the exact
validity tests, the clearance kernels, FCL, the plots) wants convex pieces;
a mesh obstacle is the one shape that is not convex, so it stands for its
pieces.  :func:`flatten_obstacles` is the only place that knows this.
"""

from collections.abc import Iterable
from typing import Any, NamedTuple

import numpy as np

from ..core.energy import PackedObstacles, pack_obstacles
from .shapes import Box, ConvexPolytope, Cylinder, MeshObstacle, Sphere

__all__ = ["Primitive", "flatten_obstacles", "obstacle_dimension", "pack_energy_obstacles"]


class Primitive(NamedTuple):
    """One convex piece of a scene obstacle.

    Attributes
    ----------
    owner : int
        Index of the scene obstacle it belongs to (a mesh owns all its pieces).
    shape : Box, Sphere, Cylinder or ConvexPolytope
    """

    owner: int
    shape: Box | Sphere | Cylinder | ConvexPolytope


def flatten_obstacles(
    obstacles: Iterable[Box | Sphere | Cylinder | ConvexPolytope | MeshObstacle],
) -> tuple[Primitive, ...]:
    """Scene obstacles as convex primitives, in scene order; a mesh contributes its convex pieces.

    Parameters
    ----------
    obstacles : sequence of sds_ompl.geometry.shapes objects

    Returns
    -------
    primitives : tuple of Primitive
    """
    primitives: list[Primitive] = []
    for owner, obstacle in enumerate(obstacles):
        pieces = obstacle.pieces if obstacle.kind == "mesh" else (obstacle,)
        primitives.extend(Primitive(owner, piece) for piece in pieces)
    return tuple(primitives)


def obstacle_dimension(obstacles: Iterable[Any], default: int = 3) -> int:
    """int: the one dimension of a set of obstacles (``default`` for none).

    Raises
    ------
    ValueError
        When the obstacles mix dimensions.
    """
    dimensions = {int(obstacle.dimension) for obstacle in obstacles}
    if len(dimensions) > 1:
        raise ValueError(f"the obstacles mix dimensions {sorted(dimensions)}")
    return dimensions.pop() if dimensions else default


def pack_energy_obstacles(
    primitives: Iterable[Primitive], length_scale: float = 1.0, dimension: int | None = None
) -> PackedObstacles:
    """The energy network's :class:`~sds_ompl.core.energy.PackedObstacles` of primitives (model units).

    Boxes and convex pieces are polytopes of their faces (eq. 2); spheres and
    cylinders keep their own neurons (eq. 4 and the cylinder reading).

    Parameters
    ----------
    primitives : sequence of Primitive
    length_scale : float
        Scene units per model unit.
    dimension : int or None
        The points' dimension when there are no primitives to read it from (default 3).
    """
    polytopes: list[np.ndarray] = []
    spheres: list[list[float]] = []
    cylinders: list[list[float]] = []
    for _, shape in primitives:
        if shape.kind == "sphere":
            spheres.append([*shape.center, shape.radius])
        elif shape.kind == "cylinder":
            cylinders.append([*shape.base, *shape.axis, shape.radius, shape.height])
        else:
            polytopes.append(shape.half_spaces())
    dimension = obstacle_dimension([shape for _, shape in primitives], default=dimension or 3)
    sphere_rows = np.array(spheres).reshape(-1, dimension + 1)
    return pack_obstacles(polytopes, sphere_rows, np.array(cylinders).reshape(-1, 8), length_scale, dimension)
