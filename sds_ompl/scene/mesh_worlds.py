"""Generated mesh worlds, so that mesh planning can be benchmarked without downloading anything.

Each world is one mesh file (a triangle soup of many bodies) and a scene that names it, drawn from a seed:

- ``maze``: a perfect maze of 8 x 8 cells (depth-first, the seed's), every wall a vertical rectangle of two
  triangles (open surfaces), floor to ceiling;
- ``office``: a floor of 4 x 4 rooms whose inner walls (two triangles each) have door gaps, one per wall;
- ``forest``: 120 closed non-convex bodies (tori and thick rings, five shapes placed by translation only, so
  the decomposition of a shape is reused) in a field;
- ``apartment``: about 40,000 triangles: the office's walls with furniture (closed convex boxes and
  icospheres, and closed non-convex rings) in every room.

Start and goal sit in opposite corners; the bounds stop at the walls' height, so a path cannot go over them.
"""

from pathlib import Path
from typing import cast

import numpy as np
import yaml

from ..files import write_bytes_atomic, write_text_atomic

__all__ = ["MESH_WORLDS", "mesh_world"]

MESH_WORLDS = ("maze", "office", "forest", "apartment")


def _wall(start, end, low, high):
    """Vertices (4, 3) and triangles (2, 3) of a vertical rectangle over the floor segment start-end."""
    (x0, y0), (x1, y1) = start, end
    vertices = np.array([[x0, y0, low], [x1, y1, low], [x1, y1, high], [x0, y0, high]], dtype=float)
    return vertices, np.array([[0, 1, 2], [0, 2, 3]])


def _soup(parts):
    """One (vertices, faces) of many (vertices, faces) parts."""
    vertices, faces, offset = [], [], 0
    for part_vertices, part_faces in parts:
        vertices.append(np.asarray(part_vertices, dtype=float))
        faces.append(np.asarray(part_faces) + offset)
        offset += len(part_vertices)
    return np.concatenate(vertices), np.concatenate(faces)


def _maze_walls(rng, cells, size, height):
    """Walls of a depth-first perfect maze on ``cells`` x ``cells`` cells of ``size``."""
    right = np.ones((cells, cells), dtype=bool)  # wall on the +x side of cell (i, j)
    up = np.ones((cells, cells), dtype=bool)  # wall on the +y side
    seen = np.zeros((cells, cells), dtype=bool)
    stack, seen[0, 0] = [(0, 0)], True
    while stack:
        i, j = stack[-1]
        options = [(i + di, j + dj) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
                   if 0 <= i + di < cells and 0 <= j + dj < cells and not seen[i + di, j + dj]]
        if not options:
            stack.pop()
            continue
        ni, nj = options[int(rng.integers(len(options)))]
        if ni != i:
            right[min(i, ni), j] = False
        else:
            up[i, min(j, nj)] = False
        seen[ni, nj] = True
        stack.append((ni, nj))
    walls = []
    for i in range(cells):
        for j in range(cells):
            if right[i, j] and i < cells - 1:
                walls.append(_wall(((i + 1) * size, j * size), ((i + 1) * size, (j + 1) * size), 0.0, height))
            if up[i, j] and j < cells - 1:
                walls.append(_wall((i * size, (j + 1) * size), ((i + 1) * size, (j + 1) * size), 0.0, height))
    return walls


def _office_walls(rng, rooms, size, height, door):
    """Inner walls of a ``rooms`` x ``rooms`` floor, each between two rooms with one door gap of ``door``."""
    walls = []
    for line in range(1, rooms):
        for span in range(rooms):
            gap = span * size + rng.uniform(0.2 * size, 0.8 * size - door)
            for start, end in ((span * size, gap), (gap + door, (span + 1) * size)):
                walls.append(_wall((line * size, start), (line * size, end), 0.0, height))
                walls.append(_wall((start, line * size), (end, line * size), 0.0, height))
    return walls


def _templates():
    """Five closed non-convex shapes (trimesh's creation functions), centred on the origin, resting on z = 0."""
    import trimesh  # noqa: PLC0415 - only the generator needs it

    shapes = [
        trimesh.creation.torus(major_radius=0.6, minor_radius=0.2, major_sections=12, minor_sections=6),
        trimesh.creation.torus(major_radius=0.4, minor_radius=0.15, major_sections=10, minor_sections=6),
        trimesh.creation.annulus(r_min=0.3, r_max=0.6, height=1.5, sections=12),
        trimesh.creation.annulus(r_min=0.2, r_max=0.5, height=2.0, sections=10),
        trimesh.creation.annulus(r_min=0.4, r_max=0.7, height=1.0, sections=14),
    ]
    for shape in shapes:
        shape.apply_translation([0.0, 0.0, -shape.bounds[0, 2]])
    return shapes


def _placed(rng, count, low, high, templates):
    parts = []
    for _ in range(count):
        shape = templates[int(rng.integers(len(templates)))]
        offset = np.append(rng.uniform(low, high, 2), 0.0)
        parts.append((shape.vertices + offset, shape.faces))
    return parts


def _furniture(rng, rooms, size, height, target_triangles, already):
    """Closed convex boxes and icospheres and closed non-convex rings, in every room, until the soup holds
    about ``target_triangles``."""
    import trimesh  # noqa: PLC0415

    ball = trimesh.creation.icosphere(subdivisions=3, radius=0.35)  # 1,280 triangles
    templates = _templates()
    parts, triangles = [], already
    while triangles < target_triangles:
        room = rng.integers(rooms, size=2)
        centre = (room + rng.uniform(0.25, 0.75, 2)) * size
        kind = rng.integers(3)
        if kind == 0:
            box = trimesh.creation.box(extents=[*rng.uniform(0.4, 1.2, 2), rng.uniform(0.4, 0.9 * height)])
            vertices = box.vertices + np.append(centre, box.extents[2] / 2)
            parts.append((vertices, box.faces))
        elif kind == 1:
            parts.append((ball.vertices + np.append(centre, rng.uniform(0.4, height - 0.4)), ball.faces))
        else:
            shape = templates[int(rng.integers(len(templates)))]
            parts.append((shape.vertices + np.append(centre, 0.0), shape.faces))
        triangles += len(parts[-1][1])
    return parts


def mesh_world(kind: str, seed: int, folder: str | Path) -> Path:
    """Write one generated mesh world (an STL soup and its scene) into ``folder``.

    Parameters
    ----------
    kind : {"maze", "office", "forest", "apartment"}
    seed : int
    folder : str or Path

    Returns
    -------
    scene : Path
        ``folder/<kind>_<seed>.yaml``, its mesh ``<kind>_<seed>.stl`` beside it.
    """
    import trimesh  # noqa: PLC0415

    if kind not in MESH_WORLDS:
        raise ValueError(f"kind must be one of {', '.join(MESH_WORLDS)}, got {kind!r}")
    rng = np.random.default_rng(seed)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    if kind == "maze":
        cells, size, height = 8, 2.0, 2.0
        parts, side = _maze_walls(rng, cells, size, height), cells * size
    elif kind == "office":
        rooms, size, height = 4, 5.0, 3.0
        parts, side = _office_walls(rng, rooms, size, height, door=1.2), rooms * size
    elif kind == "forest":
        side, height = 30.0, 2.5
        parts = _placed(rng, 120, 1.5, side - 1.5, _templates())
    else:
        rooms, size, height = 4, 5.0, 3.0
        walls = _office_walls(rng, rooms, size, height, door=1.2)
        parts = walls + _furniture(rng, rooms, size, height, 40_000, sum(len(faces) for _, faces in walls))
        side = rooms * size
    vertices, faces = _soup(parts)
    name = f"{kind}_{seed}"
    stl = cast(bytes, trimesh.Trimesh(vertices, faces, process=False).export(file_type="stl"))  # binary STL: bytes
    write_bytes_atomic(folder / f"{name}.stl", stl)
    margin = 0.5
    document = {
        "name": name,
        "description": f"generated by sds_ompl.scene.mesh_world({kind!r}, {seed}): {len(faces)} triangles",
        "units": "m",
        "bounds": {"low": [0.0, 0.0, 0.0], "high": [side, side, height]},
        "start": [margin, margin, 0.5 * height],
        "goal": [side - margin, side - margin, 0.5 * height],
        "obstacles": [{"type": "mesh", "file": f"{name}.stl"}],
    }
    scene_path = folder / f"{name}.yaml"
    write_text_atomic(scene_path, yaml.safe_dump(document, sort_keys=False))
    return scene_path
