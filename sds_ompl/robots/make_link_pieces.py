"""Build the arm's shipped collision model from the maker's link meshes: ``python -m sds_ompl.robots.make_link_pieces``.

Each link mesh (``maker/meshes/*.STL``, metres, in its link's frame) becomes convex pieces that hold all of it:

1. CoACD (the approximate convex decomposition that :mod:`sds_ompl.geometry.meshes` uses for mesh obstacles)
   cuts the mesh into convex pieces at concavity ``THRESHOLD``.  Its pieces approximate the mesh; they do not
   contain it (CoACD remeshes its input first, and a long triangle can span several pieces).
2. The mesh's triangles are subdivided until no edge is longer than ``MAX_EDGE`` mm (each small triangle lies in
   one original triangle), each is given to the piece that needs the least growth to hold its three corners,
   and every piece becomes the convex hull of its own corners and those of its triangles.  A convex piece that
   holds a triangle's corners holds the triangle, so the pieces hold every point of the mesh's surface: the
   model is conservative by construction, and ``tests/test_arm_geometry.py`` checks every vertex of the
   full-resolution meshes against the shipped file.

Writes ``maker/link_pieces.npz`` (millimetres, each link's frame): ``<link>/points`` (every piece's hull
vertices, stacked), ``<link>/offsets`` (where each piece starts in them, and the end), and ``build`` (the
parameters, as text).  It takes a few minutes; the shipped file is what the package reads.
"""

import argparse
import json
import sys
import time
from importlib import resources
from pathlib import Path
from typing import cast

import numpy as np
from numpy.typing import NDArray

__all__ = ["covering_pieces", "build_link_pieces", "MAKER_MESH_LINKS", "THRESHOLD", "MAX_EDGE", "main"]

#: The maker's link meshes, base to flange (file stems of ``maker/meshes``).
MAKER_MESH_LINKS = ("base", "shoulder", "upper_arm", "elbow", "forearm", "wrist", "hand_flange")
#: CoACD's concavity threshold (a fraction of the mesh's size; CoACD's own default is 0.05).
THRESHOLD = 0.02
#: Longest triangle edge (mm) when triangles are shared out among the pieces.
MAX_EDGE = 4.0
_SEED = 0
#: Triangles farther than this (mm) outside a piece's bounding box are not offered to it (unless no piece is near).
_NEAR = 10.0
#: Triangles x hull planes evaluated at once (memory: 24 bytes each).
_CHUNK = 2_000_000


def covering_pieces(
    vertices: NDArray[np.float64], faces: NDArray[np.int64], pieces: list, max_edge: float = MAX_EDGE
) -> list[NDArray[np.float64]]:
    """Grow convex pieces until together they hold every triangle of a mesh.

    Parameters
    ----------
    vertices : (v, 3) float
    faces : (f, 3) int
    pieces : list of (k_i, 3) float
        Points whose convex hulls approximate the mesh (CoACD's pieces).
    max_edge : float
        Triangles are subdivided until no edge is longer, then shared out.

    Returns
    -------
    hulls : list of (h_i, 3) float
        The hull vertices of each grown piece; pieces that hold nothing are dropped.
    """
    import trimesh  # noqa: PLC0415 - only the build needs it
    from scipy.spatial import ConvexHull  # noqa: PLC0415

    small_vertices, small_faces = trimesh.remesh.subdivide_to_size(vertices, faces, max_edge=max_edge)
    corners = small_vertices[small_faces]  # (t, 3, 3)
    # how far outside each piece a triangle's worst corner lies (<= 0: inside); give each to the piece that
    # needs the least growth
    growth = np.full(len(corners), np.inf)
    owner = np.zeros(len(corners), dtype=np.int64)
    low, high = corners.min(axis=1), corners.max(axis=1)
    for reach in (_NEAR, np.inf):  # first only the triangles near a piece's box; then any left without a piece
        unowned = ~np.isfinite(growth)
        if not unowned.any():
            break
        for index, points in enumerate(pieces):
            near = np.flatnonzero(unowned & np.all(low <= points.max(axis=0) + reach, axis=1)
                                  & np.all(high >= points.min(axis=0) - reach, axis=1))
            planes = ConvexHull(points).equations
            for chunk in np.array_split(near, max(1, len(near) * len(planes) // _CHUNK)):
                outside = (corners[chunk] @ planes[:, :3].T + planes[:, 3]).max(axis=(1, 2))
                better = outside < growth[chunk]
                growth[chunk[better]], owner[chunk[better]] = outside[better], index
    hulls = []
    for index, points in enumerate(pieces):
        held = corners[owner == index].reshape(-1, 3)
        if not len(held):
            continue
        everything = np.concatenate([points, held])
        hulls.append(everything[ConvexHull(everything).vertices])
    return hulls


def build_link_pieces(mesh_folder: Path, threshold: float = THRESHOLD, max_edge: float = MAX_EDGE,
                      log=print) -> dict[str, list[NDArray[np.float64]]]:
    """dict: link name -> its covering convex pieces (mm, link frame), for every link of :data:`MAKER_MESH_LINKS`."""
    import coacd  # noqa: PLC0415 - only the build needs it
    import trimesh  # noqa: PLC0415

    coacd.set_log_level("error")
    model = {}
    for link in MAKER_MESH_LINKS:
        started = time.perf_counter()
        mesh = cast("trimesh.Trimesh", trimesh.load(mesh_folder / f"{link}.STL", force="mesh"))  # force: a Trimesh
        vertices, faces = np.asarray(mesh.vertices) * 1000.0, np.asarray(mesh.faces)
        parts = coacd.run_coacd(coacd.Mesh(vertices, faces), threshold=threshold, seed=_SEED)
        model[link] = covering_pieces(vertices, faces, [np.asarray(points) for points, _ in parts], max_edge)
        log(f"{link}: {len(faces)} triangles -> {len(model[link])} pieces, "
            f"{sum(len(piece) for piece in model[link])} hull vertices ({time.perf_counter() - started:.0f} s)")
    return model


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    maker = Path(str(resources.files("sds_ompl.robots").joinpath("maker")))
    parser.add_argument("--meshes", type=Path, default=maker / "meshes")
    parser.add_argument("--out", type=Path, default=maker / "link_pieces.npz")
    parser.add_argument("--threshold", type=float, default=THRESHOLD)
    parser.add_argument("--max-edge", type=float, default=MAX_EDGE)
    options = parser.parse_args(argv)
    model = build_link_pieces(options.meshes, options.threshold, options.max_edge)
    arrays = {"build": np.array(json.dumps({"threshold": options.threshold, "max_edge_mm": options.max_edge,
                                            "coacd_seed": _SEED, "units": "mm"}))}
    for link, pieces in model.items():
        arrays[f"{link}/points"] = np.concatenate(pieces)
        arrays[f"{link}/offsets"] = np.cumsum([0] + [len(piece) for piece in pieces])
    temporary = options.out.with_suffix(".tmp.npz")
    # numpy's stub lets **kwds reach allow_pickle: bool; these keys are link names, never that one
    np.savez_compressed(temporary, **arrays)  # type: ignore[arg-type]
    temporary.replace(options.out)
    print(f"wrote {options.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
