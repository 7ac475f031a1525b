"""Pictures of the arm following a checked path: poses along it beside the obstacles, and an animation."""

from pathlib import Path

import numpy as np

from ..geometry.primitives import flatten_obstacles
from .check import ArmCheck
from .rv2f import RV2F

__all__ = ["draw_arm_poses", "animate_arm"]


def _cylinder_surface(axis, shape, colour="0.55"):
    angles = np.linspace(0, 2 * np.pi, 40)
    heights = np.linspace(0.0, shape.height, 2)
    helper = np.array([1.0, 0, 0]) if abs(shape.axis[0]) < 0.9 else np.array([0, 1.0, 0])
    first = np.cross(shape.axis, helper)
    first /= np.linalg.norm(first)
    second = np.cross(shape.axis, first)
    ring = shape.radius * (np.cos(angles)[:, None] * first + np.sin(angles)[:, None] * second)
    surface = shape.base + heights[:, None, None] * shape.axis + ring[None, :, :]
    axis.plot_surface(surface[..., 0], surface[..., 1], surface[..., 2], color=colour, alpha=0.6, linewidth=0)


def _obstacles(axis, obstacles):
    for _, shape in flatten_obstacles(obstacles):
        if shape.kind == "cylinder":
            _cylinder_surface(axis, shape)
        elif shape.kind == "sphere":
            u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.linspace(0, np.pi, 12))
            axis.plot_surface(*(shape.center[:, None, None] + shape.radius * np.array(
                [np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])), color="0.55", alpha=0.6, linewidth=0)
        else:
            for corners in getattr(shape, "hull_corners", np.zeros((0, 3, 3))):
                axis.plot(*np.vstack([corners, corners[:1]]).T, color="0.6", linewidth=0.4)


def _arm(axis, robot, q, colour, width=3.0):
    chain = _arm_chain(robot, q)
    axis.plot(*chain.T, color=colour, linewidth=width, solid_capstyle="round")
    return chain


def _frame(scene, title):
    import matplotlib.pyplot as plt  # noqa: PLC0415 - matplotlib loads only when pictures are drawn

    figure = plt.figure(figsize=(7, 6))
    axis = figure.add_subplot(projection="3d")
    _obstacles(axis, scene.obstacles)
    axis.set(xlim=(-100, 500), ylim=(-300, 300), zlim=(0, 900), xlabel="x (mm)", ylabel="y (mm)", zlabel="z (mm)",
             title=title)
    axis.set_box_aspect((600, 600, 900))
    return figure, axis


def draw_arm_poses(robot: RV2F, scene, check: ArmCheck, target, poses: int = 6, title: str = "") -> Path:
    """Write a PNG: the tool path, the arm at ``poses`` samples along it, and the obstacles."""
    import matplotlib  # noqa: PLC0415 - matplotlib loads only when pictures are drawn

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415 - after the backend is chosen

    figure, axis = _frame(scene, title or f"{scene.name}: the arm along the path")
    axis.plot(*check.points.T, color="tab:blue", linewidth=2, label="tool path")
    colours = plt.cm.viridis(np.linspace(0, 0.9, poses))
    for colour, index in zip(colours, np.linspace(0, len(check.joints) - 1, poses).astype(int)):
        chain = _arm(axis, robot, check.joints[index], colour)
        axis.plot(*np.vstack([chain[-1], check.points[index]]).T, color=colour, linewidth=1.2)  # the tool
    axis.legend(loc="upper left", fontsize=8)
    figure.tight_layout()
    target = Path(target)
    figure.savefig(target, dpi=110)
    plt.close(figure)
    return target


def animate_arm(robot: RV2F, scene, check: ArmCheck, target, frames: int = 40) -> Path:
    """Write a GIF of the arm following the path (Pillow, which matplotlib brings)."""
    import matplotlib  # noqa: PLC0415 - matplotlib loads only when pictures are drawn

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415 - after the backend is chosen
    from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: PLC0415 - as above

    figure, axis = _frame(scene, f"{scene.name}: the arm following the path")
    axis.plot(*check.points.T, color="tab:blue", linewidth=1.5)
    (line,) = axis.plot([], [], [], color="tab:orange", linewidth=4, solid_capstyle="round")
    (tool,) = axis.plot([], [], [], color="tab:orange", linewidth=1.2)
    indices = np.linspace(0, len(check.joints) - 1, frames).astype(int)

    def show(frame):
        chain = _arm_chain(robot, check.joints[indices[frame]])
        line.set_data(chain[:, 0], chain[:, 1])
        line.set_3d_properties(chain[:, 2])
        reach = np.vstack([chain[-1], check.points[indices[frame]]])
        tool.set_data(reach[:, 0], reach[:, 1])
        tool.set_3d_properties(reach[:, 2])
        return line, tool

    animation = FuncAnimation(figure, show, frames=len(indices), blit=False)
    target = Path(target)
    animation.save(target, writer=PillowWriter(fps=12))
    plt.close(figure)
    return target


def _arm_chain(robot, q):
    segments = robot.link_segments(q)
    return np.vstack([segments[0, 0], segments[:, 1]])
