"""Obstacles drawn into a matplotlib 3-D axis: the one drawing the benchmark plots and the arm pictures share.

Only the axis is touched here (matplotlib is imported by the caller); surfaces are coarse and the number of
primitives drawn is bounded, so a scene of thousands of obstacles draws in bounded time.
"""

from collections.abc import Iterable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..core.tolerances import TOL
from .primitives import flatten_obstacles

__all__ = ["draw_obstacles", "MAX_DRAWN"]

#: Most primitives drawn into one view; the rest are counted, not drawn.
MAX_DRAWN = 300


def _ring_frame(axis_vector: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    helper = np.array([1.0, 0.0, 0.0]) if abs(axis_vector[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    first = np.cross(axis_vector, helper)
    first /= np.linalg.norm(first)
    return first, np.cross(axis_vector, first)


def _draw(axis: Any, shape: Any, colour: str) -> None:
    if shape.kind == "cylinder":
        angles = np.linspace(0, 2 * np.pi, 32)
        first, second = _ring_frame(shape.axis)
        ring = shape.radius * (np.cos(angles)[:, None] * first + np.sin(angles)[:, None] * second)
        surface = shape.base + np.array([0.0, shape.height])[:, None, None] * shape.axis + ring[None, :, :]
        axis.plot_surface(*np.moveaxis(surface, -1, 0), color=colour, alpha=0.55, linewidth=0)
    elif shape.kind == "sphere":
        u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 20), np.linspace(0, np.pi, 10))
        unit = np.array([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])
        axis.plot_surface(*(shape.center[:, None, None] + shape.radius * unit), color=colour, alpha=0.55,
                          linewidth=0)
    elif shape.kind == "box":
        corners = shape.vertices()
        for i in range(8):
            for j in range(i + 1, 8):
                # corners that differ along exactly one box axis are joined by an edge
                differs = np.abs(shape.matrix.T @ (corners[i] - corners[j])) > TOL.coplanar
                if np.count_nonzero(differs) == 1:
                    axis.plot(*zip(corners[i], corners[j]), color="0.35", linewidth=0.8)
    else:
        for corners in shape.hull_corners:
            axis.plot(*np.vstack([corners, corners[:1]]).T, color="0.6", linewidth=0.3)


def draw_obstacles(axis: Any, obstacles: Iterable[Any], limit: int = MAX_DRAWN, colour: str = "0.55") -> int:
    """Draw a scene's obstacles (their convex primitives) into ``axis``; returns how many were not drawn.

    Parameters
    ----------
    axis : mpl_toolkits.mplot3d.Axes3D
    obstacles : sequence of sds_ompl.geometry shapes
    limit : int
        Most primitives drawn (the first ones, in scene order).
    colour : str
    """
    primitives = flatten_obstacles(obstacles)
    for _, shape in primitives[:limit]:
        _draw(axis, shape, colour)
    return max(0, len(primitives) - limit)
