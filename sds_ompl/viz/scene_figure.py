"""A scene as an interactive Plotly figure: obstacles, start, goal, bounds, and paths with their nearest approach.

The traces, in order:

1. one ``mesh3d`` per kind of obstacle present (:data:`sds_ompl.viz.meshes.KINDS` order: boxes, spheres,
   cylinders, convex shapes, meshes), every obstacle of that kind merged into it
   (:func:`sds_ompl.viz.meshes.obstacle_meshes`); hovering names the obstacle's index in the scene;
2. the bounds as a wireframe (one ``scatter3d`` of 12 edges);
3. the start, then the goal (a marker each);
4. per path: the path (its label in the legend, with its clearance), then its nearest approach to the obstacles
   (a marker on the path and a dotted line to the obstacle's nearest point, from
   :func:`sds_ompl.geometry.clearance.path_clearance`; left out when the scene has no obstacles).

So a scene with ``K`` kinds of obstacle and ``P`` paths has ``K + 3 + 2 P`` traces (``K + 3 + P`` without
obstacles), whatever its number of obstacles: :func:`trace_count`.
"""

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import plotly.graph_objects as go  # type: ignore[import-untyped]
from numpy.typing import ArrayLike, NDArray

from ..core.paths import check_points
from ..geometry.clearance import PathClearance, path_clearance
from ..scene.loader import Scene
from .meshes import KINDS, TriangleMesh, obstacle_meshes

__all__ = [
    "PATH_COLOURS",
    "OBSTACLE_COLOURS",
    "KIND_NAMES",
    "scene_figure",
    "add_path",
    "obstacle_traces",
    "bounds_trace",
    "scene_layout",
    "trace_count",
    "as_labelled_paths",
    "compact_indices",
    "extend_view",
]

#: Path colours, one per path in order (Plotly's D3 palette), repeating after ten.
PATH_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf",
                "#bcbd22", "#7f7f7f")
#: Obstacle colour per kind.
OBSTACLE_COLOURS = {"box": "#8da0cb", "sphere": "#e5c494", "cylinder": "#a6d854", "convex": "#b3b3b3",
                    "mesh": "#b8b0d8"}
#: Legend name per kind.
KIND_NAMES = {"box": "boxes", "sphere": "spheres", "cylinder": "cylinders", "convex": "convex shapes",
              "mesh": "meshes"}
OBSTACLE_OPACITY = 0.5
_LIGHTING = {"ambient": 0.55, "diffuse": 0.7, "specular": 0.05, "roughness": 0.9, "fresnel": 0.1}


def as_labelled_paths(paths: Mapping[str, ArrayLike] | Iterable[tuple[str, ArrayLike]]
                      ) -> list[tuple[str, NDArray[np.float64]]]:
    """list of (label, (m, 3) float): ``paths`` as a dict or as (label, points) pairs, checked."""
    items = paths.items() if isinstance(paths, Mapping) else paths
    labelled = []
    for label, points in items:
        points = check_points(points)
        if len(points) < 2 or not np.all(np.isfinite(points)):
            raise ValueError(f"path {label!r}: needs at least 2 finite waypoints (m, 3), got shape {points.shape}")
        labelled.append((str(label), points))
    return labelled


def obstacle_traces(scene: Scene) -> list[Any]:
    """list of plotly.graph_objects.Mesh3d: one per kind of obstacle present, every obstacle of it merged."""
    traces = []
    for kind, mesh in obstacle_meshes(scene.obstacles).items():
        traces.append(_mesh_trace(mesh, kind, f"{KIND_NAMES[kind]} ({len(np.unique(mesh.owners))})"))
    return traces


def compact_indices(values: ArrayLike) -> NDArray[np.integer]:
    """Non-negative integers in the smallest unsigned type that holds them (uint16 below 65,536), for a
    smaller page (Plotly writes numpy arrays as typed binary)."""
    values = np.asarray(values)
    return values.astype(np.uint16 if not len(values) or values.max() < 2 ** 16 else np.uint32)


def _mesh_trace(mesh: TriangleMesh, kind: str, name: str) -> Any:
    faces = compact_indices(mesh.faces)
    return go.Mesh3d(
        x=mesh.vertices[:, 0].astype(np.float32), y=mesh.vertices[:, 1].astype(np.float32),
        z=mesh.vertices[:, 2].astype(np.float32), i=faces[:, 0], j=faces[:, 1], k=faces[:, 2],
        customdata=compact_indices(mesh.owners), name=name, legendgroup=f"obstacles-{kind}", showlegend=True,
        color=OBSTACLE_COLOURS[kind], opacity=OBSTACLE_OPACITY, flatshading=kind != "sphere", lighting=_LIGHTING,
        hovertemplate=f"{kind}, obstacle %{{customdata}}<extra></extra>",
    )


def _box_edges(low: NDArray[np.float64], high: NDArray[np.float64]) -> tuple[list, list, list]:
    """Edges (12 pairs of corners) of the axis-aligned box low-high as x, y, z lists with None between edges."""
    corners = np.array([[(low, high)[(index >> axis) & 1][axis] for axis in range(3)] for index in range(8)])
    xs: list[float | None] = []
    ys: list[float | None] = []
    zs: list[float | None] = []
    for first in range(8):
        for axis in range(3):
            second = first | (1 << axis)
            if second != first:
                for values, coordinate in zip((xs, ys, zs), range(3)):
                    values.extend([float(corners[first][coordinate]), float(corners[second][coordinate]), None])
    return xs, ys, zs


def bounds_trace(scene: Scene) -> Any:
    """plotly.graph_objects.Scatter3d: the scene's bounds as a wireframe box."""
    xs, ys, zs = _box_edges(np.asarray(scene.low, dtype=float), np.asarray(scene.high, dtype=float))
    return go.Scatter3d(x=xs, y=ys, z=zs, mode="lines", line={"color": "#555555", "width": 2}, name="bounds",
                        hoverinfo="skip", connectgaps=False)


def _point_trace(point, name, symbol, colour, units, where):
    point = np.asarray(point, dtype=float)
    return go.Scatter3d(
        x=[point[0]], y=[point[1]], z=[point[2]], mode="markers+text", text=[name], textposition=where,
        marker={"size": 6, "symbol": symbol, "color": colour, "line": {"color": "#000000", "width": 1}}, name=name,
        hovertemplate=f"{name} (%{{x:.4g}}, %{{y:.4g}}, %{{z:.4g}}) {units}<extra></extra>",
    )


def _describe(clearance: PathClearance, scene: Scene, label: str) -> str:
    obstacle = scene.obstacles[clearance.obstacle]
    distance = f"{clearance.min_clearance:.4g} {scene.units}"
    if clearance.min_clearance < 0:
        what = f"penetrates by {-clearance.min_clearance:.4g} {scene.units}"
    else:
        what = f"nearest approach {distance}"
    return f"{label}: {what}<br>segment {clearance.segment}, obstacle {clearance.obstacle} ({obstacle.kind})"


def add_path(figure: Any, scene: Scene, label: str, points: ArrayLike, colour: str) -> PathClearance | None:
    """Add a path and its nearest approach to ``figure``.

    Parameters
    ----------
    figure : plotly.graph_objects.Figure
    scene : Scene
    label : str
        The legend name (a planner's name, a file's stem).
    points : (m, 3) float
        Waypoints in the scene's units.
    colour : str

    Returns
    -------
    clearance : PathClearance or None
        The path's :func:`~sds_ompl.geometry.clearance.path_clearance`; None (and no nearest-approach trace)
        when the scene has no obstacles.
    """
    points = check_points(points)
    units = scene.units
    clearance = path_clearance(scene, points) if scene.obstacles else None
    if clearance is None:
        name = label
    elif clearance.collision_free:
        name = f"{label}: clearance {clearance.min_clearance:.3g} {units}"
    else:
        name = f"{label}: in collision, {-clearance.min_clearance:.3g} {units} deep"
    figure.add_trace(go.Scatter3d(
        x=points[:, 0], y=points[:, 1], z=points[:, 2], mode="lines+markers", name=name, legendgroup=label,
        line={"color": colour, "width": 5}, marker={"size": 2.5, "color": colour},
        hovertemplate=f"{label}, waypoint %{{pointNumber}}<br>(%{{x:.4g}}, %{{y:.4g}}, %{{z:.4g}}) {units}"
                      "<extra></extra>",
    ))
    if clearance is not None:
        near = np.asarray(clearance.nearest_points, dtype=float)
        text = _describe(clearance, scene, label)
        figure.add_trace(go.Scatter3d(
            x=near[:, 0], y=near[:, 1], z=near[:, 2], mode="lines+markers", name=f"{label}: nearest approach",
            legendgroup=label, showlegend=False, line={"color": colour, "width": 4, "dash": "dot"},
            marker={"size": [9, 5], "color": colour, "symbol": ["circle", "circle-open"],
                    "line": {"color": "#000000", "width": 1.5}},
            hovertext=[text, text], hoverinfo="text",
        ))
    return clearance


def scene_layout(scene: Scene, extra_points: Sequence[ArrayLike] = (), title: str | None = None,
                 height: int | None = None) -> dict[str, Any]:
    """dict: a 3-D layout with equal scales on the axes, showing the bounds and ``extra_points`` (each (k, 3)).

    Parameters
    ----------
    scene : Scene
    extra_points : sequence of (k, 3) float
        Whatever must be in view besides the bounds (paths, the arm).
    title : str or None
        Default: the scene's name and units.
    height : int or None
        Pixels; None lets the page decide.
    """
    low, high = np.asarray(scene.low, dtype=float), np.asarray(scene.high, dtype=float)
    for points in extra_points:
        points = check_points(points)
        if len(points):
            low, high = np.minimum(low, points.min(axis=0)), np.maximum(high, points.max(axis=0))
    extent = np.maximum(high - low, 1e-9)
    pad = 0.02 * extent.max()
    low, high = low - pad, high + pad
    ratio = (high - low) / (high - low).max()
    axes = {
        f"{name}axis": {"range": [float(low[index]), float(high[index])], "title": {"text": f"{name} ({scene.units})"},
                        "backgroundcolor": "#f4f5f7", "gridcolor": "#ffffff", "showbackground": True}
        for index, name in enumerate("xyz")
    }
    layout: dict[str, Any] = {
        "title": {"text": title if title is not None else f"{scene.name} ({scene.units})", "x": 0.02},
        "scene": {**axes, "aspectmode": "manual",
                  "aspectratio": {name: float(value) for name, value in zip("xyz", ratio)},
                  "camera": {"eye": {"x": 1.4, "y": -1.5, "z": 1.0}}},
        "legend": {"x": 0.01, "y": 0.95, "bgcolor": "rgba(255,255,255,0.7)"},
        "margin": {"l": 0, "r": 0, "t": 40, "b": 0},
        "uirevision": "scene",
        "template": "plotly_white",
    }
    if height is not None:
        layout["height"] = int(height)
    return layout


def extend_view(figure: Any, points: Sequence[ArrayLike]) -> None:
    """Grow ``figure``'s 3-D axis ranges (and aspect ratio, scales kept equal) to hold ``points`` (each (k, 3))."""
    axes = [figure.layout.scene[f"{name}axis"] for name in "xyz"]
    low = np.array([axis.range[0] for axis in axes], dtype=float)
    high = np.array([axis.range[1] for axis in axes], dtype=float)
    stacked = [check_points(block) for block in points if len(np.asarray(block))]
    if not stacked:
        return
    every = np.concatenate(stacked)
    pad = 0.02 * float(np.max(high - low))
    low, high = np.minimum(low, every.min(axis=0) - pad), np.maximum(high, every.max(axis=0) + pad)
    ratio = (high - low) / (high - low).max()
    figure.update_layout(scene={
        **{f"{name}axis": {"range": [float(low[index]), float(high[index])]} for index, name in enumerate("xyz")},
        "aspectratio": {name: float(value) for name, value in zip("xyz", ratio)}})


def scene_figure(scene: Scene, paths: Mapping[str, ArrayLike] | Iterable[tuple[str, ArrayLike]] = (),
                 title: str | None = None, height: int | None = None, colours: Mapping[str, str] | None = None
                 ) -> Any:
    """The scene and its paths as one interactive 3-D figure (the traces are listed in the module text).

    Parameters
    ----------
    scene : Scene
        A 3-D scene.
    paths : dict or iterable of (label, (m, 3) float)
        Paths in the scene's units, each drawn in its own colour (:data:`PATH_COLOURS`) with its label.
    title : str or None
        Default: the scene's name and units.
    height : int or None
        Pixels; None fills the page's plot box.
    colours : dict or None
        Label -> colour, for paths that must match other plots; the others take :data:`PATH_COLOURS` in order.

    Returns
    -------
    figure : plotly.graph_objects.Figure
        ``figure.layout.meta`` holds ``{"clearances": {label: min_clearance or None}}``.
    """
    labelled = as_labelled_paths(paths)
    figure = go.Figure(layout=scene_layout(scene, [points for _, points in labelled], title, height))
    for trace in obstacle_traces(scene):
        figure.add_trace(trace)
    figure.add_trace(bounds_trace(scene))
    figure.add_trace(_point_trace(scene.start, "start", "diamond", "#ffffff", scene.units, "top right"))
    figure.add_trace(_point_trace(scene.goal, "goal", "square", "#222222", scene.units, "top center"))
    clearances = {}
    for index, (label, points) in enumerate(labelled):
        colour = (colours or {}).get(label, PATH_COLOURS[index % len(PATH_COLOURS)])
        clearance = add_path(figure, scene, label, points, colour)
        clearances[label] = None if clearance is None else float(clearance.min_clearance)
    figure.update_layout(meta={"clearances": clearances})
    return figure


def trace_count(scene: Scene, paths: int) -> int:
    """int: the number of traces :func:`scene_figure` draws for ``scene`` with ``paths`` paths."""
    kinds = len({obstacle.kind for obstacle in scene.obstacles} & set(KINDS))
    return kinds + 3 + paths * (2 if scene.obstacles else 1)
