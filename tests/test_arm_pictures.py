"""The arm's pictures: a key for the poses' colours, and tick labels that stay clear of one another."""

import itertools

import matplotlib
import numpy as np
import pytest
from conftest import SCENES

from sds_ompl.robots import check_scene_path
from sds_ompl.robots.check import robot_for_scene
from sds_ompl.robots.pictures import MAX_TICKS, arm_poses_figure, draw_arm_poses
from sds_ompl.scene import load_scene

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def arm_case():
    """The Section 4 scene, its arm and the arm's check of SDS's tool path there."""
    from sds_ompl.query import plan

    scene = load_scene(SCENES / "paper_rv2f_cylinder.yaml")
    return scene, robot_for_scene(scene), check_scene_path(scene, plan(scene, "sds")["path"])


@pytest.fixture
def drawn_figure(arm_case):
    import matplotlib.pyplot as plt

    scene, robot, check = arm_case
    figure = arm_poses_figure(robot, scene, check)
    figure.canvas.draw()  # the tick labels have their places only once drawn
    yield figure
    plt.close(figure)


def _shown_tick_labels(axis):
    """The tick labels drawn on ``axis`` (all three axes of a 3-D one), each with its box in the window.

    Read from the ticks as the last draw left them: ``get_ticklabels()`` would first re-place a 3-D axis's labels
    in 2-D and so move them.  Only ticks inside the view are drawn.
    """
    alongs = [axis.xaxis, axis.yaxis, *([axis.zaxis] if axis.name == "3d" else [])]
    shown = []
    for along in alongs:
        low, high = sorted(along.get_view_interval())
        for tick in along.get_major_ticks():
            if low <= tick.get_loc() <= high:
                shown.extend((label.get_text(), label.get_window_extent()) for label in (tick.label1, tick.label2)
                             if label.get_visible() and label.get_text())
    return shown


def test_the_poses_colour_has_a_labelled_key_over_the_paths_length(drawn_figure, arm_case):
    _, _, check = arm_case
    keys = [axis for axis in drawn_figure.axes if axis.name != "3d"]
    assert len(keys) == 1  # the colour bar, beside the one 3-D view
    assert keys[0].get_ylabel() == "arm pose: arc length along the tool path (mm)"
    low, high = keys[0].get_ylim()
    assert low == 0.0 and high == pytest.approx(check.arc[-1])
    poses = [line for line in drawn_figure.axes[0].get_lines() if line.get_linewidth() == 3.0]
    assert len(poses) == 6 and len({tuple(np.round(line.get_color(), 6)) for line in poses}) == 6


def test_no_two_tick_labels_overlap(drawn_figure):
    for axis in drawn_figure.axes:
        labels = _shown_tick_labels(axis)
        assert len(labels) >= 3
        overlapping = [(first, second) for (first, one), (second, other) in itertools.combinations(labels, 2)
                       if one.overlaps(other)]
        assert overlapping == [], (axis.name, overlapping)
    view = drawn_figure.axes[0]
    assert all(len(along.get_major_locator()()) <= MAX_TICKS + 2 for along in (view.xaxis, view.yaxis, view.zaxis))


def test_draw_arm_poses_writes_the_png(arm_case, tmp_path):
    scene, robot, check = arm_case
    png = draw_arm_poses(robot, scene, check, tmp_path / "arm.png")
    assert png.read_bytes()[:4] == b"\x89PNG"
