"""Regenerate the shipped mesh obstacles and their cached convex pieces.

Run ``pip install -e .[meshgen]`` then ``python scenes/meshes/make_meshes.py``.
The meshes are made with trimesh's boolean operations (manifold3d engine) and
saved as files, so the scenes load them the way a user's CAD export would be.
"""

from pathlib import Path

import trimesh

HERE = Path(__file__).resolve().parent


def box(low, high):
    """trimesh.Trimesh: axis-aligned box from corner ``low`` to corner ``high``."""
    low, high = trimesh.util.np.asarray(low, float), trimesh.util.np.asarray(high, float)
    mesh = trimesh.creation.box(extents=high - low)
    mesh.apply_translation((low + high) / 2)
    return mesh


def arch():
    """A gate whose beam crosses the straight line of the paper's [0, 10]^3 scenes."""
    return box([2, 4, 0], [8, 6, 7.5]).difference(box([3.5, 3.9, -0.1], [6.5, 6.1, 4]))


def corner_trap():
    """Three walls meeting in a corner that faces the start: a local-minimum trap.

    Built around the origin; the scene places it with its translation field.
    """
    return box([-2, -2, -2], [2, 2, 2]).difference(box([-3, -3, -3], [1, 1, 1]))


if __name__ == "__main__":
    from sds_ompl.geometry.meshes import write_cache_beside
    from sds_ompl.scene import load_scene

    arch().export(HERE / "arch.stl")
    corner_trap().export(HERE / "corner_trap.obj")
    for mesh_file in ("arch.stl", "corner_trap.obj"):
        print("wrote", write_cache_beside(HERE / mesh_file))
    for scene_file in ("mesh_arch.yaml", "mesh_corner_trap.yaml"):
        print(load_scene(HERE.parent / scene_file).summary())
