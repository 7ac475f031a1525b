"""Everything derived from a set of obstacles, built once and handed to every consumer.

A planning query needs the same obstacles in several layouts: the energy
network's packed arrays, the exact validity tests' world array, the
clearance kernels' world, coal shapes (the arm's link distances) and (for
cross-checks) FCL objects.  Each is built
here on first use from the one flattening
(:func:`~sds_ompl.geometry.primitives.flatten_obstacles`) and kept, so a
query builds each layout once however many planners and measurements use it.
"""

from collections.abc import Iterable
from functools import cached_property
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core.energy import PackedObstacles
from .clearance import ClearanceWorld
from .intersection import WorldND, pack_world, pack_world_nd
from .primitives import flatten_obstacles, obstacle_dimension, pack_energy_obstacles
from .shapes import Box, ConvexPolytope, Cylinder, MeshObstacle, Sphere

if TYPE_CHECKING:
    import fcl

    from .coal_shapes import CoalWorld

__all__ = ["ObstacleGeometry"]


class ObstacleGeometry:
    """The layouts of one set of obstacles.

    Parameters
    ----------
    obstacles : sequence of sds_ompl.geometry.shapes objects
        In scene units.

    dimension : int or None
        The obstacles' dimension; ``None`` reads it from the obstacles (3 when there are none).

    Attributes
    ----------
    obstacles : tuple
    primitives : tuple of Primitive
        The convex pieces, each with the index of its obstacle.
    dimension : int
    """

    def __init__(
        self, obstacles: Iterable[Box | Sphere | Cylinder | ConvexPolytope | MeshObstacle], dimension: int | None = None
    ) -> None:
        self.obstacles = tuple(obstacles)
        self.primitives = flatten_obstacles(self.obstacles)
        found = obstacle_dimension(self.obstacles, default=dimension or 3)
        if dimension is not None and found != dimension:
            raise ValueError(f"the obstacles are {found}-D, not {dimension}-D")
        self.dimension = found
        self._energy: dict[float, PackedObstacles] = {}
        # One cache for the packed worlds, the value's type by the key's: ("nd", margin) a WorldND, a margin the
        # collision world's array, "spheres" the bounding spheres' arrays.
        self._worlds: dict[float | str | tuple[str, float], Any] = {}
        self._fcl: dict[str, tuple[list[fcl.CollisionObject], list[int]]] = {}

    def energy_obstacles(self, length_scale: float = 1.0) -> PackedObstacles:
        """PackedObstacles: the energy network's arrays in model units ``p / length_scale``."""
        key = float(length_scale)
        if key not in self._energy:
            self._energy[key] = pack_energy_obstacles(self.primitives, key, self.dimension)
        return self._energy[key]

    def world_nd(self, margin: float = 0.0) -> WorldND:
        """WorldND: boxes and spheres (of any dimension) for the ``n``-D exact tests, inflated by ``margin``."""
        key = ("nd", float(margin))
        if key not in self._worlds:
            self._worlds[key] = pack_world_nd(self.primitives, self.dimension, float(margin))
        world: WorldND = self._worlds[key]
        return world

    def signed_distances(self, points: ArrayLike) -> NDArray[np.float64]:
        """(m, k) float: exact signed distance of each point to each primitive, negative inside.

        In 3-D every shape (:attr:`clearance`'s closed forms); in other
        dimensions boxes (axis-aligned) and spheres.
        """
        if self.dimension == 3:
            return self.clearance.signed_distance(points)[0]
        points = np.atleast_2d(np.asarray(points, dtype=float))
        columns = []
        for _, shape in self.primitives:
            if shape.kind == "sphere":
                columns.append(np.linalg.norm(points - shape.center, axis=1) - shape.radius)
            else:  # an axis-aligned box: |max(q, 0)| outside, max_i q_i inside
                shape = cast(Box, shape)  # outside 3-D there are only boxes and spheres (the others are 3-D)
                excess = np.abs(points - shape.center) - 0.5 * shape.size
                outside = np.linalg.norm(np.maximum(excess, 0.0), axis=1)
                columns.append(outside + np.minimum(excess.max(axis=1), 0.0))
        return np.column_stack(columns) if columns else np.zeros((len(points), 0))

    def collision_world(self, margin: float = 0.0) -> NDArray[np.float64]:
        """(w,) float: the exact validity tests' world array, obstacles inflated by ``margin``."""
        key = float(margin)
        if key not in self._worlds:
            self._worlds[key] = pack_world(self.primitives, key)
        world: NDArray[np.float64] = self._worlds[key]
        return world

    def collision_spheres(
        self,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64], NDArray[np.float64]]:
        """Spheres that hold each obstacle of ``collision_world(0)``, in its order (convex polytopes, then
        spheres, then cylinders; 3-D): (k, 3) centres, (k,) radii, the (k,) order of the centres' x and those
        x, sorted (:func:`~sds_ompl.geometry.intersection.segments_hit_world_near`)."""
        key = "spheres"
        if key not in self._worlds:
            kinds = [shape.kind for _, shape in self.primitives]
            order = ([j for j, kind in enumerate(kinds) if kind not in ("sphere", "cylinder")]
                     + [j for j, kind in enumerate(kinds) if kind == "sphere"]
                     + [j for j, kind in enumerate(kinds) if kind == "cylinder"])
            clearance = self.clearance
            centers = np.ascontiguousarray(clearance.bounding_centers[order].reshape(-1, 3))
            by_x = np.argsort(centers[:, 0], kind="stable").astype(np.int64)
            radii = np.ascontiguousarray(clearance.bounding_radii[order])
            self._worlds[key] = (centers, radii, by_x, np.ascontiguousarray(centers[by_x, 0]))
        spheres: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64], NDArray[np.float64]] = (
            self._worlds[key])
        return spheres

    @cached_property
    def coal(self) -> "CoalWorld":
        """CoalWorld: the primitives as coal geometry (3-D), for convex-convex distances (the arm's links)."""
        from .coal_shapes import coal_world  # noqa: PLC0415 - coal loads only for the arm's geometry

        clearance = self.clearance  # its bounding spheres serve both
        return coal_world(self.primitives, clearance.bounding_centers, clearance.bounding_radii)

    @cached_property
    def clearance(self) -> ClearanceWorld:
        """ClearanceWorld: the signed-distance kernels' world."""
        return ClearanceWorld(self.primitives)

    def fcl_objects(self, pieces_as: str = "convex") -> "tuple[list[fcl.CollisionObject], list[int]]":
        """FCL collision objects and their owners (see :func:`sds_ompl.geometry.fcl_check.fcl_objects`).

        FCL is imported here, on first use, so the rest of the geometry loads without it.
        """
        if pieces_as not in self._fcl:
            from .fcl_check import fcl_objects  # noqa: PLC0415 - FCL loads only for cross-checks

            self._fcl[pieces_as] = fcl_objects(self.primitives, pieces_as)
        return self._fcl[pieces_as]
