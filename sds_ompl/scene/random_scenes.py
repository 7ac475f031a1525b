"""Seeded cluttered scenes beyond the paper: boxes, spheres and cylinders in the paper's [0, 10]^3 workspace."""

import os
from typing import Any

import numpy as np
import yaml

from ..files import write_text_atomic
from .loader import scene_from_dict

__all__ = ["random_scene_document", "write_random_scene", "constant_density_side", "constant_density_scene_document"]

#: The paper-scale world that :func:`constant_density_scene_document` grows from: 12 obstacles in a 10-unit cube.
DENSITY_OBSTACLES, DENSITY_SIDE = 12, 10.0


def random_scene_document(
    seed: int, obstacles: int = 12, name: str | None = None, size: float = 10.0, max_tries: int = 1000
) -> dict[str, Any]:
    """A valid scene document (dict) with ``obstacles`` random obstacles.

    Start and goal are opposite corners, 0.5 inside the bounds; obstacles are
    drawn uniformly (a third each of boxes, spheres and vertical cylinders,
    sized 0.6 to 2.4) and redrawn while they would contain the start or the goal.

    Parameters
    ----------
    seed : int
    obstacles : int
    name : str or None
        Default ``random_{obstacles}_{seed}``.
    size : float
        Edge of the cubic workspace.

    Returns
    -------
    document : dict
        Ready for :func:`sds_ompl.scene.scene_from_dict` or YAML.
    """
    if obstacles < 0:
        raise ValueError(f"obstacles must be >= 0, got {obstacles}")
    rng = np.random.default_rng(seed)
    start, goal = [0.5, 0.5, 0.5], [size - 0.5, size - 0.5, size - 0.5]
    document: dict[str, Any] = {
        "name": name or f"random_{obstacles}_{seed}",
        "description": f"{obstacles} random obstacles, seed {seed} (sds_ompl.scene.random_scenes)",
        "units": "m",
        "bounds": {"low": [0.0, 0.0, 0.0], "high": [size] * 3},
        "start": start,
        "goal": goal,
        "obstacles": [],
    }
    kinds = ["box", "sphere", "cylinder"]
    for index in range(obstacles):
        for _ in range(max_tries):
            kind = kinds[index % 3]
            center = rng.uniform(1.0, size - 1.0, 3).round(3)
            extent = rng.uniform(0.6, 2.4, 3).round(3)
            if kind == "box":
                spec = {"type": "box", "min": (center - extent / 2).round(4).tolist(),
                        "max": (center + extent / 2).round(4).tolist()}
            elif kind == "sphere":
                spec = {"type": "sphere", "center": center.tolist(), "radius": round(float(extent[0] / 2), 4)}
            else:
                base = [float(center[0]), float(center[1]), round(float(max(center[2] - extent[2], 0.0)), 4)]
                spec = {"type": "cylinder", "base": base, "radius": round(float(extent[0] / 2), 4),
                        "height": round(float(2 * extent[2]), 4)}
            try:  # an obstacle is refused only for swallowing the start or the goal, whatever the others are
                scene_from_dict(dict(document, obstacles=[spec]))
            except ValueError:
                continue  # draw again
            document["obstacles"].append(spec)
            break
        else:
            raise RuntimeError(f"could not place obstacle {index} in {max_tries} tries")
    return document


def write_random_scene(
    path: str | os.PathLike[str], seed: int, obstacles: int = 12, name: str | None = None
) -> dict[str, Any]:
    """Write :func:`random_scene_document` as YAML; returns the document."""
    document = random_scene_document(seed, obstacles, name)
    write_text_atomic(path, yaml.safe_dump(document, sort_keys=False, default_flow_style=None))
    return document


def constant_density_side(obstacles: int) -> float:
    """float: the cube's edge that holds ``obstacles`` at the density of 12 in the paper's 10-unit cube.

    ``10 * (obstacles / 12) ** (1 / 3)``: 10 at 12 obstacles, 27.1 at 240, 34.2 at 480.
    """
    if obstacles < 1:
        raise ValueError(f"obstacles must be >= 1, got {obstacles}")
    return DENSITY_SIDE * (obstacles / DENSITY_OBSTACLES) ** (1.0 / 3.0)


def constant_density_scene_document(seed: int, obstacles: int, name: str | None = None) -> dict[str, Any]:
    """A random scene whose world grows with its obstacle count at a fixed density (for scaling studies).

    The obstacles are those of :func:`random_scene_document` (a third each of boxes, spheres and vertical
    cylinders, sized 0.6 to 2.4), in a cube of edge :func:`constant_density_side`; start and goal are opposite
    corners, 0.5 inside the bounds.  ``benchmarks/sds_scaling.py`` plans on these at 12 to 480 obstacles.

    Returns
    -------
    document : dict
        Named ``dense_{obstacles}_{seed}`` unless ``name`` is given.
    """
    return random_scene_document(
        seed, obstacles, name or f"dense_{obstacles}_{seed}", size=round(constant_density_side(obstacles), 4)
    )
