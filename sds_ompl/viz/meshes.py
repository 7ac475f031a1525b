"""Obstacles as triangles for drawing: one merged triangle mesh per kind of obstacle, and a cheap decimation.

A browser draws one mesh of 100,000 triangles faster than 1,000 meshes of 100 (each trace is its own draw call
and its own legend entry), so every obstacle of one kind goes into one mesh: the boxes' 12 triangles each, the
spheres as icospheres, the cylinders as prisms with capped ends, the convex shapes' hull triangles and the mesh
obstacles' own triangles.  Spheres and cylinders get fewer triangles when there are many of them
(:data:`SPHERE_SUBDIVISIONS`, :data:`CYLINDER_SEGMENTS`), and a mesh beyond :data:`MAX_MESH_TRIANGLES` is
decimated by vertex clustering (:func:`cluster_decimate`), so a scene's triangle count stays bounded.

Everything is in the scene's own units; these are pictures, not the geometry that planning or clearance use.
"""

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..geometry.shapes import Box, ConvexPolytope, Cylinder, MeshObstacle, Sphere
from ..geometry.transforms import quaternion_to_matrix

__all__ = [
    "TriangleMesh",
    "KINDS",
    "SPHERE_SUBDIVISIONS",
    "CYLINDER_SEGMENTS",
    "MAX_MESH_TRIANGLES",
    "BOX_FACES",
    "box_meshes",
    "sphere_meshes",
    "cylinder_meshes",
    "convex_meshes",
    "surface_meshes",
    "obstacle_meshes",
    "merge_meshes",
    "cluster_decimate",
]

#: The obstacle kinds, in the order their traces are drawn.
KINDS = ("box", "sphere", "cylinder", "convex", "mesh")
#: Icosphere subdivisions by how many spheres a scene has: (most spheres, subdivisions), first match wins.
SPHERE_SUBDIVISIONS = ((50, 3), (300, 2), (None, 1))
#: Segments around a cylinder by how many cylinders a scene has, as for the spheres.
CYLINDER_SEGMENTS = ((50, 48), (300, 24), (None, 16))
#: Mesh obstacles with more triangles than this (all of them together) are decimated for drawing.
MAX_MESH_TRIANGLES = 200_000

#: The 12 outward-wound triangles of a box, indexing :meth:`sds_ompl.geometry.shapes.Box.vertices`
#: (corner ``4 x + 2 y + z`` for signs ``x, y, z`` in {0: -, 1: +}).
BOX_FACES = np.array([
    [0, 1, 3], [0, 3, 2],  # -x
    [4, 6, 7], [4, 7, 5],  # +x
    [0, 4, 5], [0, 5, 1],  # -y
    [2, 3, 7], [2, 7, 6],  # +y
    [0, 2, 6], [0, 6, 4],  # -z
    [1, 5, 7], [1, 7, 3],  # +z
], dtype=np.int32)


@dataclass(frozen=True)
class TriangleMesh:
    """Triangles to draw, with the scene obstacle each vertex belongs to.

    Attributes
    ----------
    vertices : (v, 3) float
    faces : (f, 3) int32
        Indices into ``vertices``, outward wound where the source is.
    owners : (v,) int32
        Scene obstacle index of each vertex.
    """

    vertices: NDArray[np.float64]
    faces: NDArray[np.int32]
    owners: NDArray[np.int32]

    @classmethod
    def empty(cls) -> "TriangleMesh":
        """TriangleMesh: no vertices, no faces."""
        return cls(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int32), np.zeros(0, dtype=np.int32))

    def __len__(self) -> int:
        return len(self.faces)


def _by_count(table, count):
    return next(value for limit, value in table if limit is None or count <= limit)


def _replicated(template_faces, vertex_count, copies):
    """(copies * f, 3) int32: ``template_faces`` repeated, each copy shifted by ``vertex_count``."""
    shifts = (vertex_count * np.arange(copies, dtype=np.int64))[:, None, None]
    return (template_faces[None].astype(np.int64) + shifts).reshape(-1, 3).astype(np.int32)


def _owners(indices, per_shape):
    return np.repeat(np.asarray(indices, dtype=np.int32), per_shape)


def box_meshes(boxes: Sequence[Box], indices: Sequence[int]) -> TriangleMesh:
    """TriangleMesh: 8 corners and 12 triangles per box (scene obstacle ``indices[n]`` for ``boxes[n]``)."""
    if not len(boxes):
        return TriangleMesh.empty()
    vertices = np.concatenate([box.vertices() for box in boxes])
    return TriangleMesh(vertices, _replicated(BOX_FACES, 8, len(boxes)), _owners(indices, 8))


@lru_cache(maxsize=4)
def _unit_icosphere(subdivisions):
    import trimesh  # noqa: PLC0415 - trimesh loads only when a sphere is drawn

    sphere = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
    return np.asarray(sphere.vertices, dtype=float), np.asarray(sphere.faces, dtype=np.int32)


def sphere_meshes(spheres: Sequence[Sphere], indices: Sequence[int], subdivisions: int | None = None) -> TriangleMesh:
    """TriangleMesh: an icosphere per sphere (``20 * 4 ** subdivisions`` triangles; by count by default)."""
    if not len(spheres):
        return TriangleMesh.empty()
    if subdivisions is None:
        subdivisions = _by_count(SPHERE_SUBDIVISIONS, len(spheres))
    unit, faces = _unit_icosphere(subdivisions)
    centers = np.array([sphere.center for sphere in spheres], dtype=float)
    radii = np.array([sphere.radius for sphere in spheres], dtype=float)
    vertices = (centers[:, None, :] + radii[:, None, None] * unit[None]).reshape(-1, 3)
    return TriangleMesh(vertices, _replicated(faces, len(unit), len(spheres)), _owners(indices, len(unit)))


@lru_cache(maxsize=4)
def _unit_cylinder(segments):
    """Vertices (2 n + 2, 3) of a radius-1, height-1 cylinder on the z axis and its (4 n, 3) outward faces."""
    angles = 2 * np.pi * np.arange(segments) / segments
    ring = np.column_stack([np.cos(angles), np.sin(angles)])
    vertices = np.vstack([np.column_stack([ring, np.zeros(segments)]), np.column_stack([ring, np.ones(segments)]),
                          [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]]])
    here, after = np.arange(segments), (np.arange(segments) + 1) % segments
    bottom, top = 2 * segments, 2 * segments + 1
    faces = np.vstack([
        np.column_stack([here, after, after + segments]),  # the side, two triangles a segment
        np.column_stack([here, after + segments, here + segments]),
        np.column_stack([np.full(segments, bottom), after, here]),  # the base disc, facing -z
        np.column_stack([np.full(segments, top), here + segments, after + segments]),  # the top disc, facing +z
    ])
    return vertices, faces.astype(np.int32)


def cylinder_meshes(cylinders: Sequence[Cylinder], indices: Sequence[int], segments: int | None = None
                    ) -> TriangleMesh:
    """TriangleMesh: a capped prism of ``segments`` sides per cylinder (``4 * segments`` triangles)."""
    if not len(cylinders):
        return TriangleMesh.empty()
    if segments is None:
        segments = _by_count(CYLINDER_SEGMENTS, len(cylinders))
    unit, faces = _unit_cylinder(segments)
    scale = np.array([[c.radius, c.radius, c.height] for c in cylinders], dtype=float)  # (n, 3)
    rotations = np.array([quaternion_to_matrix(c.rotation) for c in cylinders])  # (n, 3, 3) cylinder2scene
    bases = np.array([c.base for c in cylinders], dtype=float)
    local = unit[None] * scale[:, None, :]  # (n, v, 3)
    vertices = (np.einsum("nij,nvj->nvi", rotations, local) + bases[:, None, :]).reshape(-1, 3)
    return TriangleMesh(vertices, _replicated(faces, len(unit), len(cylinders)), _owners(indices, len(unit)))


def _stacked(parts: Iterable[tuple[ArrayLike, ArrayLike, int]]) -> TriangleMesh:
    vertices, faces, owners, offset = [], [], [], 0
    for part_vertices, part_faces, owner in parts:
        part_vertices = np.asarray(part_vertices, dtype=float)
        vertices.append(part_vertices)
        faces.append(np.asarray(part_faces, dtype=np.int64) + offset)
        owners.append(np.full(len(part_vertices), owner, dtype=np.int32))
        offset += len(part_vertices)
    if not vertices:
        return TriangleMesh.empty()
    return TriangleMesh(np.concatenate(vertices), np.concatenate(faces).astype(np.int32), np.concatenate(owners))


def convex_meshes(polytopes: Sequence[ConvexPolytope], indices: Sequence[int]) -> TriangleMesh:
    """TriangleMesh: each convex shape's hull triangles (its hull points, interior points unreferenced)."""
    return _stacked((shape.hull_points, shape.hull_triangles, index) for shape, index in zip(polytopes, indices))


def surface_meshes(meshes: Sequence[MeshObstacle], indices: Sequence[int],
                   max_triangles: int = MAX_MESH_TRIANGLES) -> TriangleMesh:
    """TriangleMesh: the mesh obstacles' own triangles, decimated (:func:`cluster_decimate`) past ``max_triangles``.

    Each mesh keeps a share of ``max_triangles`` in proportion to its own triangle count.
    """
    parts = []
    surfaces = [cast(Any, mesh.mesh) for mesh in meshes]  # trimesh.Trimesh, typed as object on the shape
    total = sum(len(surface.faces) for surface in surfaces)
    for surface, index in zip(surfaces, indices):
        vertices = np.asarray(surface.vertices, dtype=float)
        faces = np.asarray(surface.faces, dtype=np.int64)
        if total > max_triangles:
            vertices, faces = cluster_decimate(vertices, faces, max(12, int(len(faces) * max_triangles / total)))
        parts.append((vertices, faces, index))
    return _stacked(parts)


def obstacle_meshes(obstacles: Sequence[Box | Sphere | Cylinder | ConvexPolytope | MeshObstacle]
                    ) -> dict[str, TriangleMesh]:
    """One merged :class:`TriangleMesh` per kind of obstacle present.

    Parameters
    ----------
    obstacles : sequence of sds_ompl.geometry.shapes objects
        A scene's ``obstacles`` (3-D).

    Returns
    -------
    meshes : dict
        Kind (of :data:`KINDS`, in that order) -> its obstacles' triangles; kinds without obstacles are left out.
    """
    grouped: dict[str, tuple[list, list[int]]] = {kind: ([], []) for kind in KINDS}
    for index, obstacle in enumerate(obstacles):
        shapes, indices = grouped[obstacle.kind]
        shapes.append(obstacle)
        indices.append(index)
    builders: dict[str, Callable[..., TriangleMesh]] = {
        "box": box_meshes, "sphere": sphere_meshes, "cylinder": cylinder_meshes, "convex": convex_meshes,
        "mesh": surface_meshes}
    return {kind: builders[kind](*grouped[kind]) for kind in KINDS if grouped[kind][0]}


def merge_meshes(meshes: Iterable[TriangleMesh]) -> TriangleMesh:
    """TriangleMesh: several meshes as one (faces re-indexed)."""
    return _stacked_meshes(list(meshes))


def _stacked_meshes(meshes):
    if not meshes:
        return TriangleMesh.empty()
    offsets = np.cumsum([0] + [len(mesh.vertices) for mesh in meshes[:-1]])
    return TriangleMesh(np.concatenate([mesh.vertices for mesh in meshes]),
                        np.concatenate([mesh.faces.astype(np.int64) + offset
                                        for mesh, offset in zip(meshes, offsets)]).astype(np.int32),
                        np.concatenate([mesh.owners for mesh in meshes]))


def _cluster(vertices, faces, cell):
    keys = np.floor((vertices - vertices.min(axis=0)) / cell).astype(np.int64)
    _, cluster = np.unique(keys, axis=0, return_inverse=True)
    cluster = cluster.ravel()
    counts = np.bincount(cluster)
    centres = np.zeros((len(counts), 3))
    np.add.at(centres, cluster, vertices)
    centres /= counts[:, None]
    merged = cluster[faces]
    keep = (merged[:, 0] != merged[:, 1]) & (merged[:, 1] != merged[:, 2]) & (merged[:, 0] != merged[:, 2])
    merged = merged[keep]
    if len(merged):  # a triangle that collapses onto another one (same three clusters, either winding) goes
        _, first = np.unique(np.sort(merged, axis=1), axis=0, return_index=True)
        merged = merged[np.sort(first)]
    used, reindexed = np.unique(merged, return_inverse=True)
    return centres[used], reindexed.reshape(-1, 3)


def cluster_decimate(vertices: ArrayLike, faces: ArrayLike, target_faces: int, rounds: int = 12
                     ) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Fewer triangles by vertex clustering: vertices in one grid cell merge into their mean.

    Rossignac and Borrel's clustering: triangles whose corners fall into fewer than three cells vanish.  It
    keeps the outline to within a cell and needs nothing beyond numpy (trimesh's quadric decimation needs the
    optional ``fast_simplification``); the cell is found by bisection so that at most ``target_faces`` remain.

    Parameters
    ----------
    vertices : (v, 3) float
    faces : (f, 3) int
    target_faces : int
        Most triangles to keep; a mesh with no more is returned as given.
    rounds : int
        Bisection steps on the cell size.

    Returns
    -------
    vertices : (w, 3) float
    faces : (g, 3) int
        ``g <= target_faces``, winding kept.
    """
    vertices = np.asarray(vertices, dtype=float)
    faces = np.asarray(faces, dtype=np.int64)
    if len(faces) <= target_faces:
        return vertices, faces
    extent = float(np.ptp(vertices, axis=0).max()) or 1.0
    low, high = 0.0, extent  # one cell over everything leaves no triangle
    best = _cluster(vertices, faces, high)
    for _ in range(rounds):
        cell = 0.5 * (low + high)
        candidate = _cluster(vertices, faces, cell)
        if len(candidate[1]) <= target_faces:
            high, best = cell, candidate
        else:
            low = cell
    return best
