"""Pictures of the arm following a checked path: poses along it beside the obstacles, with a key to their colours
and at most a few ticks per axis (so no two tick labels overlap), and an animation."""

from pathlib import Path

import numpy as np

from ..geometry.drawing import draw_obstacles
from .check import ArmCheck
from .rv2f import RV2F

__all__ = ["MAX_TICKS", "arm_poses_figure", "draw_arm_poses", "animate_arm"]


def _arm(axis, robot, q, colour, width=3.0):
    chain = _arm_chain(robot, q)
    axis.plot(*chain.T, color=colour, linewidth=width, solid_capstyle="round")
    return chain


#: Most ticks per axis of the arm's pictures: more crowd the 3-D axes' labels into one another at the corners.
MAX_TICKS = 4


def _frame(scene, title, figsize=(7, 6)):
    import matplotlib.pyplot as plt  # noqa: PLC0415 - matplotlib loads only when pictures are drawn
    from matplotlib.ticker import MaxNLocator  # noqa: PLC0415 - as above

    figure = plt.figure(figsize=figsize)
    axis = figure.add_subplot(projection="3d")
    draw_obstacles(axis, scene.obstacles)
    axis.set(xlim=(-100, 500), ylim=(-300, 300), zlim=(0, 900), xlabel="x (mm)", ylabel="y (mm)", zlabel="z (mm)",
             title=title)
    axis.set_box_aspect((600, 600, 900))
    for along in (axis.xaxis, axis.yaxis, axis.zaxis):
        along.set_major_locator(MaxNLocator(nbins=MAX_TICKS, steps=[1, 2, 2.5, 5, 10]))
    return figure, axis


def arm_poses_figure(robot: RV2F, scene, check: ArmCheck, poses: int = 6, title: str = ""):
    """The picture :func:`draw_arm_poses` writes, as a matplotlib figure (the caller closes it).

    Parameters
    ----------
    robot : RV2F
    scene : Scene
        Its obstacles are drawn.
    check : ArmCheck
        A checked path (:func:`sds_ompl.robots.check.check_path`): its tool points and joint angles.
    poses : int
        Arms drawn, evenly along the samples, first and last included.
    title : str
        Default: the scene's name and what the picture shows.

    Returns
    -------
    matplotlib.figure.Figure
        The tool path, the arm at each pose coloured by its arc length along the tool path, and a colour bar
        that says so (the key of the poses' colours).
    """
    import matplotlib.pyplot as plt  # noqa: PLC0415 - matplotlib loads only when pictures are drawn
    from matplotlib.colors import ListedColormap, Normalize  # noqa: PLC0415 - as above
    from matplotlib.ticker import MaxNLocator  # noqa: PLC0415 - as above

    figure, axis = _frame(scene, title or f"{scene.name}: the arm along the path", figsize=(8, 6))
    axis.plot(*check.points.T, color="tab:blue", linewidth=2, label="tool path")
    # viridis without its last tenth: its pale yellow end vanishes against the white background
    colour_map = ListedColormap(plt.get_cmap("viridis")(np.linspace(0, 0.9, 256)))
    length = float(check.arc[-1]) if len(check.arc) else 0.0
    scale = Normalize(vmin=0.0, vmax=length if length > 0 else 1.0)
    for index in np.linspace(0, len(check.joints) - 1, poses).astype(int):
        colour = colour_map(scale(check.arc[index]))
        chain = _arm(axis, robot, check.joints[index], colour)
        axis.plot(*np.vstack([chain[-1], check.points[index]]).T, color=colour, linewidth=1.2)  # the tool
    axis.legend(loc="upper left", fontsize=8)
    key = figure.colorbar(plt.cm.ScalarMappable(norm=scale, cmap=colour_map), ax=axis, shrink=0.6, pad=0.04)
    key.set_label("arm pose: arc length along the tool path (mm)")
    key.locator = MaxNLocator(nbins=MAX_TICKS + 1)
    key.update_ticks()
    figure.tight_layout()
    return figure


def draw_arm_poses(robot: RV2F, scene, check: ArmCheck, target, poses: int = 6, title: str = "") -> Path:
    """Write a PNG: the tool path, the arm at ``poses`` samples along it coloured by where along the path it
    is (with the colour bar that says so), and the obstacles (:func:`arm_poses_figure`)."""
    import matplotlib  # noqa: PLC0415 - matplotlib loads only when pictures are drawn

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415 - after the backend is chosen

    figure = arm_poses_figure(robot, scene, check, poses, title)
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
