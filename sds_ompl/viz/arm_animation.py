"""The RV-2F-D following a checked path, as Plotly animation frames with a slider and a play button.

The links are the maker's meshes (``sds_ompl/robots/maker/meshes``, 174,000 triangles in all), decimated by
vertex clustering (:func:`sds_ompl.viz.meshes.cluster_decimate`) to :data:`LINK_TRIANGLES` (about 5,000
triangles; trimesh's quadric decimation would need the optional ``fast_simplification``), and posed by
:meth:`sds_ompl.robots.RV2F.link_poses`.  The base never moves and is drawn once; the six moving links are one
merged mesh whose vertices each frame carries (float32), so a frame costs about 25 kB of the page.  The
trajectory is :func:`sds_ompl.robots.check_scene_path`'s samples, subsampled to at most :data:`MAX_FRAMES`.
"""

from collections.abc import Sequence
from functools import lru_cache
from importlib import resources
from typing import Any, cast

import numpy as np
import plotly.graph_objects as go  # type: ignore[import-untyped]
from numpy.typing import NDArray

from ..robots import RV2F, ArmCheck, robot_for_scene
from ..scene.loader import Scene
from .meshes import cluster_decimate
from .scene_figure import compact_indices, extend_view

__all__ = ["MAX_FRAMES", "LINK_TRIANGLES", "LINK_COLOURS", "link_meshes", "frame_indices", "posed_links",
           "add_arm_animation"]

#: Most animation frames.
MAX_FRAMES = 60
#: Triangles kept of each of the maker's link meshes (their full meshes have 1,176 to 66,452).
LINK_TRIANGLES = {"base": 1500, "shoulder": 1100, "upper_arm": 700, "elbow": 900, "forearm": 500, "wrist": 700,
                  "hand_flange": 300}
#: Colour per link (the base darker, the hand flange where the tool sits darker again).
LINK_COLOURS = {"base": "#6b7079", "shoulder": "#e4e6ea", "upper_arm": "#cfd4dc", "elbow": "#e4e6ea",
                "forearm": "#cfd4dc", "wrist": "#e4e6ea", "hand_flange": "#8d939c"}
_LIGHTING = {"ambient": 0.65, "diffuse": 0.7, "specular": 0.1, "roughness": 0.7}


@lru_cache(maxsize=1)
def link_meshes() -> tuple[tuple[NDArray[np.float64], NDArray[np.int64]], ...]:
    """The maker's seven link meshes, decimated, in each link's own frame (mm), in :attr:`RV2F.link_names` order.

    Returns
    -------
    meshes : tuple of ((v_i, 3) float, (f_i, 3) int)
        Vertices and faces; ``f_i <= LINK_TRIANGLES[name]``.
    """
    import trimesh  # noqa: PLC0415 - trimesh loads only when the arm is drawn

    folder = resources.files("sds_ompl.robots").joinpath("maker/meshes")
    meshes = []
    for name in RV2F.link_names:
        with folder.joinpath(f"{name}.STL").open("rb") as handle:
            mesh = cast(Any, trimesh.load(handle, file_type="stl", force="mesh"))
        vertices = np.asarray(mesh.vertices, dtype=float) * 1000.0  # the maker's meshes are in metres
        meshes.append(cluster_decimate(vertices, np.asarray(mesh.faces), LINK_TRIANGLES[name]))
    return tuple(meshes)


def frame_indices(samples: int, frames: int = MAX_FRAMES) -> NDArray[np.int64]:
    """(n,) int: at most ``frames`` sample indices spread evenly over ``samples``, the first and the last included."""
    if samples < 1:
        return np.zeros(0, dtype=np.int64)
    return np.unique(np.linspace(0, samples - 1, max(1, min(frames, samples))).round().astype(np.int64))


def posed_links(robot: RV2F, joints: NDArray[np.float64], links: Sequence[int]) -> NDArray[np.float32]:
    """(n, v, 3) float32: the vertices of ``links`` (indices into :func:`link_meshes`) at each of ``joints`` (n, 6)."""
    poses = robot.link_poses(np.atleast_2d(joints))  # (n, 7, 4, 4) link2base
    meshes = link_meshes()
    posed = [np.einsum("nij,vj->nvi", poses[:, link, :3, :3], meshes[link][0]) + poses[:, link, None, :3, 3]
             for link in links]
    return np.concatenate(posed, axis=1).astype(np.float32)


def _merged_faces(links):
    meshes, faces, offset = link_meshes(), [], 0
    for link in links:
        faces.append(meshes[link][1] + offset)
        offset += len(meshes[link][0])
    return compact_indices(np.concatenate(faces))


def _link_colours(links):
    meshes = link_meshes()
    return [LINK_COLOURS[RV2F.link_names[link]] for link in links for _ in range(len(meshes[link][0]))]


def add_arm_animation(figure: Any, scene: Scene, check: ArmCheck, label: str = "the path",
                      frames: int = MAX_FRAMES) -> Any:
    """Add the arm following ``check``'s trajectory to a scene figure: frames, a slider and a play button.

    Three traces are added (the base, the moving links as one mesh, the tool from the flange to the tool point);
    each frame updates the last two.  The view grows to hold the arm at every frame.

    Parameters
    ----------
    figure : plotly.graph_objects.Figure
        A :func:`sds_ompl.viz.scene_figure.scene_figure` of ``scene``.
    scene : Scene
        With a ``robot`` block (mm).
    check : ArmCheck
        :func:`sds_ompl.robots.check_scene_path` of the path to follow; a check that failed part way shows
        the samples before the failure.
    label : str
        The path's name, for the title.
    frames : int
        Most frames (:data:`MAX_FRAMES`).

    Returns
    -------
    figure : plotly.graph_objects.Figure
        The same figure.

    Raises
    ------
    ValueError
        When the scene has no robot block, or the check has no sample (the arm cannot reach the path's start).
    """
    robot = robot_for_scene(scene)
    if not len(check.joints):
        raise ValueError(f"the arm cannot follow {label} from its start: {check.reason or 'no sample reached'}")
    indices = frame_indices(len(check.joints), frames)
    joints, tools, times = check.joints[indices], check.points[indices], check.times[indices]
    moving = list(range(1, len(RV2F.link_names)))
    posed = posed_links(robot, joints, moving)  # (n, v, 3)
    base = posed_links(robot, joints[:1], [0])[0]
    flanges = robot.link_poses(joints)[:, -1, :3, 3]  # (n, 3): the J6 frame, where the tool is mounted
    base_faces, arm_faces = compact_indices(link_meshes()[0][1]), _merged_faces(moving)

    figure.add_trace(go.Mesh3d(
        x=base[:, 0], y=base[:, 1], z=base[:, 2], i=base_faces[:, 0], j=base_faces[:, 1], k=base_faces[:, 2],
        color=LINK_COLOURS["base"], flatshading=True, lighting=_LIGHTING, name="RV-2F-D base", legendgroup="arm",
        showlegend=True, hoverinfo="skip"))
    figure.add_trace(go.Mesh3d(
        x=posed[0, :, 0], y=posed[0, :, 1], z=posed[0, :, 2], i=arm_faces[:, 0], j=arm_faces[:, 1],
        k=arm_faces[:, 2], vertexcolor=_link_colours(moving), flatshading=True, lighting=_LIGHTING, name="RV-2F-D",
        legendgroup="arm", showlegend=True, hoverinfo="skip"))
    figure.add_trace(go.Scatter3d(
        x=[flanges[0, 0], tools[0, 0]], y=[flanges[0, 1], tools[0, 1]], z=[flanges[0, 2], tools[0, 2]],
        mode="lines+markers", line={"color": "#333333", "width": 6}, marker={"size": [2, 5], "color": "#333333"},
        name="tool", legendgroup="arm", hovertemplate="tool point (%{x:.1f}, %{y:.1f}, %{z:.1f}) mm<extra></extra>"))
    arm_trace, tool_trace = len(figure.data) - 2, len(figure.data) - 1

    figure.frames = [go.Frame(name=str(number), traces=[arm_trace, tool_trace], data=[
        go.Mesh3d(x=posed[number, :, 0], y=posed[number, :, 1], z=posed[number, :, 2]),
        go.Scatter3d(x=[flanges[number, 0], tools[number, 0]], y=[flanges[number, 1], tools[number, 1]],
                     z=[flanges[number, 2], tools[number, 2]]),
    ]) for number in range(len(indices))]
    step_ms = max(40, int(1000 * float(times[-1] - times[0]) / max(1, len(indices) - 1)))
    still = {"mode": "immediate", "frame": {"duration": 0, "redraw": True}, "transition": {"duration": 0}}
    figure.update_layout(
        # the steps' labels are the times, shown as the current value; under it they would crowd, so they are clear
        sliders=[{"active": 0, "x": 0.12, "len": 0.86, "y": 0.04, "yanchor": "top", "font": {"color": "rgba(0,0,0,0)"},
                  "currentvalue": {"prefix": "t = ", "suffix": " s", "font": {"color": "#222222"}},
                  "steps": [{"label": f"{times[number]:.2f}", "method": "animate",
                             "args": [[str(number)], still]} for number in range(len(indices))]}],
        updatemenus=[{"type": "buttons", "direction": "left", "x": 0.0, "y": 0.04, "xanchor": "left",
                      "yanchor": "bottom", "showactive": False, "buttons": [
                          {"label": "play", "method": "animate", "args": [None, {
                              "frame": {"duration": step_ms, "redraw": True}, "fromcurrent": True,
                              "transition": {"duration": 0}}]},
                          {"label": "pause", "method": "animate", "args": [[None], still]}]}],
    )
    verdict = "feasible" if check.feasible else f"not feasible: {check.reason}"
    figure.update_layout(title={"text": f"{scene.name}: the RV-2F-D following {label} ({verdict})"})
    extend_view(figure, [posed.reshape(-1, 3), base])
    return figure
