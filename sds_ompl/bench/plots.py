"""PNG plots of a benchmark campaign (matplotlib, no display needed)."""

import os
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from ..core.tolerances import TOL
from ..geometry.primitives import flatten_obstacles

if TYPE_CHECKING:
    from ..scene.loader import Scene

__all__ = ["write_plots"]


def _box_plot(runs, column, label, target, log_scale=False):
    import matplotlib.pyplot as plt  # noqa: PLC0415 - after write_plots chose the Agg backend

    scenes = list(dict.fromkeys(runs["scene"]))
    figure, axes = plt.subplots(1, len(scenes), figsize=(4.5 * len(scenes), 4.2), squeeze=False)
    for axis, scene in zip(axes[0], scenes):
        group = runs[(runs["scene"] == scene) & runs[column].notna()]
        planners = list(dict.fromkeys(runs.loc[runs["scene"] == scene, "planner"]))
        data = [group.loc[group["planner"] == planner, column].to_numpy(dtype=float) for planner in planners]
        shown = [values if len(values) else np.array([np.nan]) for values in data]
        axis.boxplot(shown, showfliers=True)
        axis.set_xticks(range(1, len(planners) + 1), planners, rotation=45, ha="right", fontsize=8)
        axis.set_title(scene, fontsize=9)
        axis.set_ylabel(label)
        if log_scale and (group[column] > 0).any():
            axis.set_yscale("log")
        if column == "min_clearance":
            axis.axhline(0.0, color="red", linewidth=0.8)
    figure.tight_layout()
    figure.savefig(target, dpi=100)
    plt.close(figure)


def _primitive_outline(axis, obstacle):
    if obstacle.kind == "box":
        corners = obstacle.vertices()
        for i in range(8):
            for j in range(i + 1, 8):
                # corners that differ along exactly one box axis are joined by an edge
                differs = np.abs(obstacle.matrix.T @ (corners[i] - corners[j])) > TOL.coplanar
                if np.count_nonzero(differs) == 1:
                    axis.plot(*zip(corners[i], corners[j]), color="0.45", linewidth=0.8)
    elif obstacle.kind == "sphere":
        u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.linspace(0, np.pi, 12))
        x = obstacle.center[0] + obstacle.radius * np.cos(u) * np.sin(v)
        y = obstacle.center[1] + obstacle.radius * np.sin(u) * np.sin(v)
        z = obstacle.center[2] + obstacle.radius * np.cos(v)
        axis.plot_wireframe(x, y, z, color="0.6", linewidth=0.4)
    elif obstacle.kind == "cylinder":
        angles = np.linspace(0, 2 * np.pi, 40)
        axis_vector = obstacle.axis
        helper = np.array([1.0, 0, 0]) if abs(axis_vector[0]) < 0.9 else np.array([0, 1.0, 0])
        first = np.cross(axis_vector, helper)
        first /= np.linalg.norm(first)
        second = np.cross(axis_vector, first)
        for height in (0.0, obstacle.height):
            ring = obstacle.base + height * axis_vector + obstacle.radius * (
                np.cos(angles)[:, None] * first + np.sin(angles)[:, None] * second
            )
            axis.plot(*ring.T, color="0.45", linewidth=0.8)
    else:
        for corners in obstacle.hull_corners:
            axis.plot(*np.vstack([corners, corners[:1]]).T, color="0.7", linewidth=0.3)


def _scene_view(scene, out_dir, target):
    import matplotlib.pyplot as plt  # noqa: PLC0415 - after write_plots chose the Agg backend

    figure = plt.figure(figsize=(6.5, 5.5))
    axis = figure.add_subplot(projection="3d")
    for _, shape in flatten_obstacles(scene.obstacles):
        _primitive_outline(axis, shape)
    for folder in sorted((out_dir / "paths" / scene.name).glob("*")):
        run0 = folder / "0.csv"
        if run0.exists():
            path = pd.read_csv(run0).to_numpy(dtype=float)
            axis.plot(*path.T, linewidth=1.6, label=folder.name)
    axis.scatter(*scene.start, color="green", s=30)
    axis.scatter(*scene.goal, color="blue", s=30)
    axis.set(xlim=(scene.low[0], scene.high[0]), ylim=(scene.low[1], scene.high[1]), zlim=(scene.low[2], scene.high[2]),
             xlabel=f"x ({scene.units})", ylabel=f"y ({scene.units})", zlabel=f"z ({scene.units})", title=scene.name)
    axis.legend(fontsize=7, loc="upper left")
    figure.tight_layout()
    figure.savefig(target, dpi=100)
    plt.close(figure)


def write_plots(runs: pd.DataFrame, scenes: "Iterable[Scene]", out_dir: str | os.PathLike[str]) -> list[Path]:
    """Box plots of time and minimum clearance per planner and scene, and a 3D view per scene.

    Parameters
    ----------
    runs : pandas.DataFrame
        ``runs.csv``.
    scenes : list of Scene
    out_dir : Path
        The campaign folder; plots go to ``out_dir / "plots"``.

    Returns
    -------
    written : list of Path
    """
    import matplotlib  # noqa: PLC0415 - matplotlib loads only when plots are written

    matplotlib.use("Agg")
    folder = Path(out_dir) / "plots"
    folder.mkdir(parents=True, exist_ok=True)
    written = [folder / "time.png", folder / "min_clearance.png"]
    _box_plot(runs, "time_s", "planning time (s)", written[0], log_scale=True)
    _box_plot(runs, "min_clearance", "minimum clearance (scene units)", written[1])
    for scene in scenes:
        target = folder / f"{scene.name}_paths.png"
        _scene_view(scene, Path(out_dir), target)
        written.append(target)
    return written
