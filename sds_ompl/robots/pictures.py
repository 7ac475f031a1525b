"""Pictures of the arm following a checked path: poses along it beside the obstacles, and an animation."""

from pathlib import Path

import numpy as np

from ..geometry.drawing import draw_obstacles
from .check import ArmCheck
from .rv2f import RV2F

__all__ = ["draw_arm_poses", "animate_arm"]


def _arm(axis, robot, q, colour, width=3.0):
    chain = _arm_chain(robot, q)
    axis.plot(*chain.T, color=colour, linewidth=width, solid_capstyle="round")
    return chain


def _frame(scene, title):
    import matplotlib.pyplot as plt  # noqa: PLC0415 - matplotlib loads only when pictures are drawn

    figure = plt.figure(figsize=(7, 6))
    axis = figure.add_subplot(projection="3d")
    draw_obstacles(axis, scene.obstacles)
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
    """(8, 3) float: the base origin, then each joint frame's origin (the arm's skeleton)."""
    return robot.link_poses(q)[:, :3, 3]
