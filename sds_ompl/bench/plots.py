"""PNG plots of a benchmark campaign (matplotlib, no display needed)."""

import os
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from ..geometry.drawing import draw_obstacles

if TYPE_CHECKING:
    from ..scene.loader import Scene

__all__ = ["write_plots", "PANELS_PER_ROW"]


#: Most scene panels in one row of a box plot.
PANELS_PER_ROW = 4


def _box_plot(runs, column, label, target, log_scale=False):
    import matplotlib.pyplot as plt  # noqa: PLC0415 - after write_plots chose the Agg backend

    scenes = list(dict.fromkeys(runs["scene"]))
    columns = min(PANELS_PER_ROW, len(scenes))
    rows = int(np.ceil(len(scenes) / columns))
    figure, axes = plt.subplots(rows, columns, figsize=(4.5 * columns, 4.2 * rows), squeeze=False)
    for axis in axes.ravel()[len(scenes):]:
        axis.set_visible(False)
    for axis, scene in zip(axes.ravel(), scenes):
        of_scene = runs[runs["scene"] == scene]
        planners = list(dict.fromkeys(of_scene["planner"]))
        good = of_scene[of_scene["exact"].astype(bool) & of_scene[column].notna()]
        data = [good.loc[good["planner"] == planner, column].to_numpy(dtype=float) for planner in planners]
        axis.boxplot([values if len(values) else np.array([np.nan]) for values in data], showfliers=True)
        # Runs that were not exact, or whose path collides, are drawn as red crosses beside the boxes.
        bad = of_scene[~of_scene["exact"].astype(bool) | ~of_scene["collision_free"].eq(True)]
        for position, planner in enumerate(planners, start=1):
            values = bad.loc[(bad["planner"] == planner) & bad[column].notna(), column].to_numpy(dtype=float)
            axis.plot(np.full(len(values), position + 0.25), values, "x", color="tab:red", markersize=5)
        axis.set_xticks(range(1, len(planners) + 1), planners, rotation=45, ha="right", fontsize=8)
        axis.set_title(scene, fontsize=9)
        axis.set_ylabel(label)
        if log_scale and (of_scene[column] > 0).any():
            axis.set_yscale("log")
        if column == "min_clearance":
            axis.axhline(0.0, color="red", linewidth=0.8)
    figure.suptitle("red crosses: runs that are not exact or whose path collides", fontsize=9)
    figure.tight_layout()
    figure.savefig(target, dpi=100)
    plt.close(figure)


def _scene_view(scene, runs, out_dir, target):
    import matplotlib.pyplot as plt  # noqa: PLC0415 - after write_plots chose the Agg backend

    figure = plt.figure(figsize=(6.5, 5.5))
    axis = figure.add_subplot(projection="3d")
    left_out = draw_obstacles(axis, scene.obstacles)
    of_scene = runs[(runs["scene"] == scene.name) & (runs["run"] == 0)].set_index("planner")
    for folder in sorted((out_dir / "paths" / scene.name).glob("*")):
        run0 = folder / "0.csv"
        if run0.exists():
            path = pd.read_csv(run0).to_numpy(dtype=float)
            followable = folder.name in of_scene.index and bool(of_scene.loc[folder.name, "exact"]) and \
                bool(of_scene.loc[folder.name, "collision_free"])
            style = "-" if followable else ":"
            label = folder.name if followable else f"{folder.name} (not exact or colliding)"
            axis.plot(*path.T, style, linewidth=1.6, label=label)
    axis.scatter(*scene.start, color="green", s=30)
    axis.scatter(*scene.goal, color="blue", s=30)
    title = scene.name if not left_out else f"{scene.name} ({left_out} obstacles not drawn)"
    axis.set(xlim=(scene.low[0], scene.high[0]), ylim=(scene.low[1], scene.high[1]), zlim=(scene.low[2], scene.high[2]),
             xlabel=f"x ({scene.units})", ylabel=f"y ({scene.units})", zlabel=f"z ({scene.units})", title=title)
    axis.set_box_aspect(tuple(np.asarray(scene.high) - np.asarray(scene.low)))
    if axis.get_legend_handles_labels()[0]:  # no path at all (every run crashed): no legend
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
        _scene_view(scene, runs, Path(out_dir), target)
        written.append(target)
    return written
