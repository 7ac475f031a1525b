"""Obstacle primitives of a scene, in the scene's own length units.

Every convex obstacle can describe itself as half-spaces in the paper's form
(eq. 1-2): rows ``[w_x, w_y, w_z, sigma]`` with unit inward normals, so that
``w . p + sigma >= 0`` holds inside and ``w . p + sigma`` is the signed
distance to that face's plane.  Spheres and cylinders keep their own
parameters because the energy model (eq. 4) and FCL treat them natively.
A mesh is the one non-convex shape: it carries its convex pieces, and
:func:`sds_ompl.geometry.primitives.flatten_obstacles` is the one place that
turns obstacles into convex primitives.
"""

import itertools
from dataclasses import dataclass, field
from typing import ClassVar, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import ConvexHull, HalfspaceIntersection, QhullError

from ..core.paths import check_points
from ..core.tolerances import TOL
from ..wording import vector_text
from .transforms import quaternion_to_matrix

__all__ = [
    "Box",
    "Sphere",
    "Cylinder",
    "ConvexPolytope",
    "MeshObstacle",
]


def _inside_half_spaces(half_spaces, points, margin):
    signed = points @ half_spaces[:, :-1].T + half_spaces[:, -1]
    return np.all(signed > margin + TOL.containment, axis=1)


def _merged_planes(planes: NDArray[np.float64]) -> NDArray[np.float64]:
    """(k, 4) float: the rows of ``planes`` (m, 4) with each group of rows closer than ``TOL.coplanar`` in every
    component (chained) kept once, as its first row, in their first order."""
    from scipy.sparse import coo_matrix  # noqa: PLC0415
    from scipy.sparse.csgraph import connected_components  # noqa: PLC0415
    from scipy.spatial import cKDTree  # noqa: PLC0415

    pairs = cKDTree(planes).query_pairs(TOL.coplanar, p=np.inf, output_type="ndarray")
    if not len(pairs):
        return planes.copy()
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(planes), len(planes)))
    _, group = connected_components(graph, directed=False)
    _, first = np.unique(group, return_index=True)
    return planes[np.sort(first)]


_IDENTITY_QUATERNION = (1.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Box:
    """An oriented cuboid in 3-D, or an axis-aligned box in any dimension.

    Attributes
    ----------
    center : (n,) float
    size : (n,) float
        Full side lengths along the box's own axes.
    rotation : (4,) float
        ``box2scene`` quaternion ``(w, x, y, z)``; 3-D only (other dimensions
        take the identity, the default).
    """

    center: np.ndarray
    size: np.ndarray
    rotation: np.ndarray = field(default_factory=lambda: np.array(_IDENTITY_QUATERNION))
    kind: ClassVar[Literal["box"]] = "box"

    def __post_init__(self):
        center, size = np.asarray(self.center, dtype=float), np.asarray(self.size, dtype=float)
        if center.ndim != 1 or center.shape != size.shape or len(center) < 1:
            raise ValueError(f"a box needs a center and a size of one length n >= 1, got {center.shape}, {size.shape}")
        if not np.all(size > 0):
            raise ValueError(f"a box's size must be > 0 on every axis, got {vector_text(size)}")
        if len(center) != 3 and not np.allclose(self.rotation, _IDENTITY_QUATERNION):
            raise ValueError(f"a {len(center)}-D box is axis-aligned: rotations are for 3-D boxes only")
        object.__setattr__(self, "center", center)
        object.__setattr__(self, "size", size)

    @property
    def dimension(self) -> int:
        """int: the dimension ``n`` of the box."""
        return len(self.center)

    @property
    def matrix(self) -> NDArray[np.float64]:
        """(n, n) float: ``box2scene`` rotation matrix (the identity outside 3-D)."""
        return quaternion_to_matrix(self.rotation) if self.dimension == 3 else np.eye(self.dimension)

    def half_spaces(self) -> NDArray[np.float64]:
        """Faces as inward half-spaces, eq. (2).

        Returns
        -------
        half_spaces : (2 n, n + 1) float
            Rows ``[w_x, w_y, w_z, sigma]`` ordered ``-x, +x, -y, +y, -z, +z``
            faces, so an axis-aligned box reproduces the paper's Figure 2
            coefficients row by row.
        """
        rows = []
        half_size = 0.5 * np.asarray(self.size, dtype=float)
        for axis, half in zip(self.matrix.T, half_size):
            offset = axis @ self.center
            rows.append([*axis, half - offset])
            rows.append([*(-axis), half + offset])
        return np.array(rows)

    def vertices(self) -> NDArray[np.float64]:
        """(2 ** n, n) float: corners in scene coordinates."""
        signs = np.array(list(itertools.product((-1, 1), repeat=self.dimension)), dtype=float)
        return self.center + (signs * 0.5 * self.size) @ self.matrix.T

    def contains(self, points: ArrayLike, margin: float = 0.0) -> NDArray[np.bool_]:
        """(m,) bool: points deeper than ``margin`` inside the box."""
        return _inside_half_spaces(self.half_spaces(), check_points(points, self.dimension), margin)


@dataclass(frozen=True)
class Sphere:
    """A ball, in any dimension.

    Attributes
    ----------
    center : (n,) float
    radius : float
    """

    center: np.ndarray
    radius: float
    kind: ClassVar[Literal["sphere"]] = "sphere"

    def __post_init__(self):
        center = np.asarray(self.center, dtype=float)
        if center.ndim != 1 or len(center) < 1:
            raise ValueError(f"a sphere's center must be a point (n,), got shape {center.shape}")
        if not self.radius > 0:
            raise ValueError(f"a sphere's radius must be > 0, got {self.radius}")
        object.__setattr__(self, "center", center)

    @property
    def dimension(self) -> int:
        """int: the dimension ``n`` of the ball."""
        return len(self.center)

    def contains(self, points: ArrayLike, margin: float = 0.0) -> NDArray[np.bool_]:
        """(m,) bool: points deeper than ``margin`` inside the ball."""
        distance = np.linalg.norm(check_points(points, self.dimension) - self.center, axis=1)
        return distance < self.radius - margin - TOL.containment


@dataclass(frozen=True)
class Cylinder:
    """A solid circular cylinder standing on its base disc.

    Attributes
    ----------
    base : (3,) float
        Centre of the base disc.
    radius : float
    height : float
    rotation : (4,) float
        ``cylinder2scene`` quaternion; the identity keeps the axis along +z.
    """

    base: np.ndarray
    radius: float
    height: float
    rotation: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    kind: ClassVar[Literal["cylinder"]] = "cylinder"
    dimension = 3

    @property
    def axis(self) -> NDArray[np.float64]:
        """(3,) float: unit axis from the base disc to the top disc."""
        return quaternion_to_matrix(self.rotation)[:, 2]

    @property
    def center(self) -> NDArray[np.float64]:
        """(3,) float: midpoint of the axis (FCL's cylinder origin)."""
        return self.base + 0.5 * self.height * self.axis

    def axial_radial(self, points: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Axial height above the base and distance from the axis.

        Returns
        -------
        axial : (n,) float
        radial : (n,) float
        """
        offset = check_points(points) - self.base
        axial = offset @ self.axis
        radial = np.linalg.norm(offset - axial[:, None] * self.axis, axis=1)
        return axial, radial

    def contains(self, points: ArrayLike, margin: float = 0.0) -> NDArray[np.bool_]:
        """(n,) bool: points deeper than ``margin`` inside the cylinder."""
        axial, radial = self.axial_radial(points)
        depth = np.minimum(np.minimum(axial, self.height - axial), self.radius - radial)
        return depth > margin + TOL.containment


@dataclass(frozen=True)
class ConvexPolytope:
    """The convex hull of a point set.

    Attributes
    ----------
    vertices : (m, 3) float
        Points whose hull is the obstacle (interior points are allowed).
    """

    vertices: np.ndarray
    kind: ClassVar[Literal["convex"]] = "convex"
    dimension = 3

    def __post_init__(self) -> None:
        try:
            hull = ConvexHull(np.asarray(self.vertices, dtype=float))
        except (QhullError, ValueError) as error:
            raise ValueError("vertices do not span a 3D volume") from error
        self._hull: ConvexHull  # declared for the type checker only: set once, here, past the frozen guard
        object.__setattr__(self, "_hull", hull)

    @property
    def hull_points(self) -> NDArray[np.float64]:
        """(m, 3) float: :attr:`vertices` as the hull indexes them (:attr:`hull_triangles` index this)."""
        return self._hull.points

    @property
    def hull_vertices(self) -> NDArray[np.float64]:
        """(h, 3) float: the vertices on the hull."""
        return self._hull.points[self._hull.vertices]

    @property
    def hull_triangles(self) -> NDArray[np.intc]:
        """(t, 3) int: outward-wound triangles indexing :attr:`hull_points`."""
        return self._hull.simplices

    @property
    def hull_corners(self) -> NDArray[np.float64]:
        """(t, 3, 3) float: the corners of each hull triangle."""
        return self._hull.points[self._hull.simplices]

    def half_spaces(self) -> NDArray[np.float64]:
        """Hull facets as inward half-spaces, eq. (2).

        Coplanar triangles of the hull are merged so that each face of the
        polytope is one neuron: a duplicated plane would change ``k`` in
        eq. (5) and so the energy near that face.  Computed once (read-only).

        Returns
        -------
        half_spaces : (k, 4) float
        """
        cached = self.__dict__.get("_half_spaces")
        if cached is None:
            cached = _merged_planes(-self._hull.equations)  # qhull's are outward: n . p + d <= 0 inside
            cached.setflags(write=False)
            object.__setattr__(self, "_half_spaces", cached)
        return cached

    def contains(self, points: ArrayLike, margin: float = 0.0) -> NDArray[np.bool_]:
        """(n,) bool: points deeper than ``margin`` inside the hull."""
        return _inside_half_spaces(self.half_spaces(), check_points(points), margin)

    def grown(self, distance: float) -> "ConvexPolytope":
        """ConvexPolytope: this polytope with every face pushed out by ``distance`` (its corners sharpen)."""
        outward = self._hull.equations.copy()  # n . p + d <= 0 inside, |n| = 1
        outward[:, 3] -= float(distance)
        interior = self.hull_vertices.mean(axis=0)
        return ConvexPolytope(HalfspaceIntersection(outward, interior).intersections)


@dataclass(frozen=True)
class MeshObstacle:
    """A triangle mesh, with its convex pieces.

    Attributes
    ----------
    file : str
        The mesh file as written in the scene (relative to the scene file).
    mesh : trimesh.Trimesh
        The mesh in scene coordinates (scale, rotation, translation applied).
    pieces : tuple of ConvexPolytope
        Convex pieces: of each closed body, pieces whose union holds its solid; of each open surface, a thin
        slab per planar patch (:mod:`sds_ompl.geometry.meshes`).  The energy model and the exact checks treat
        each piece as one convex obstacle.
    solid_bodies, surface_bodies : int
        How many of the mesh's connected bodies are closed, and how many open.
    scale : float
    translation : (3,) float
    rotation : (4,) float
        The placement the scene gave the file: ``mesh2scene`` scales by ``scale``, turns by the unit
        quaternion ``rotation`` (w, x, y, z) and moves by ``translation``.
    """

    file: str
    mesh: object
    pieces: tuple[ConvexPolytope, ...]
    solid_bodies: int = 1
    surface_bodies: int = 0
    scale: float = 1.0
    translation: np.ndarray = field(default_factory=lambda: np.zeros(3))
    rotation: np.ndarray = field(default_factory=lambda: np.array(_IDENTITY_QUATERNION))
    kind: ClassVar[Literal["mesh"]] = "mesh"
    dimension = 3

    def contains(self, points: ArrayLike, margin: float = 0.0) -> NDArray[np.bool_]:
        """(n,) bool: points deeper than ``margin`` inside any convex piece."""
        points = check_points(points)
        inside = np.zeros(len(points), dtype=bool)
        for piece in self.pieces:
            inside |= piece.contains(points, margin)
        return inside
