"""IRRT's three rules, and that it solves the paper's scenes."""

import numpy as np
import pytest
from conftest import SCENES
from ompl import base as ob

from sds_ompl.core.irrt import IRRTSettings, sample_target
from sds_ompl.geometry.clearance import path_clearance
from sds_ompl.planners import path_to_array, scene_setup
from sds_ompl.planners.irrt import IRRT
from sds_ompl.scene import load_scene


def solve(scene_name, seconds=10.0, **options):
    scene = load_scene(SCENES / f"{scene_name}.yaml")
    setup, checker = scene_setup(scene)
    planner = IRRT(setup.getSpaceInformation(), seed=options.pop("seed", 3), **options)
    setup.setPlanner(planner)
    status = setup.solve(ob.timedPlannerTerminationCondition(seconds))
    return scene, setup, planner, status, checker


@pytest.mark.parametrize("scene_name", ["paper_single_cuboid", "paper_multi_obstacle", "paper_rv2f_cylinder"])
def test_irrt_solves_the_paper_scenes(scene_name):
    scene, setup, planner, status, _ = solve(scene_name)
    assert status.getStatus() == ob.PlannerStatus.EXACT_SOLUTION
    path = path_to_array(setup.getSolutionPath())
    np.testing.assert_array_equal(path[0], scene.start)
    np.testing.assert_allclose(path[-1], scene.goal)
    assert path_clearance(scene, path).collision_free
    assert planner.vertices == len(planner.tree.positions) >= 2


def test_node_screening_keeps_nodes_apart():
    scene, setup, planner, status, _ = solve("paper_multi_obstacle")
    step = 0.05 * np.linalg.norm(scene.high - scene.low)
    gaps = np.linalg.norm(planner.tree.positions[:, None] - planner.tree.positions[None], axis=2)
    np.fill_diagonal(gaps, np.inf)
    assert gaps.min() >= 0.25 * step - 1e-12
    assert planner.tree.screened > 0


def test_secondary_parent_selection_picks_the_cheapest_valid_parent():
    scene, setup, planner, status, checker = solve("paper_multi_obstacle")
    step = 0.05 * np.linalg.norm(scene.high - scene.low)
    world = checker.world
    tree = planner.tree
    positions, parents, costs = tree.positions, tree.parents, tree.costs
    for node in range(1, len(positions)):
        parent = parents[node]
        assert parent < node
        assert costs[node] == pytest.approx(costs[parent] + np.linalg.norm(positions[node] - positions[parent]))
        for earlier in range(node):
            distance = np.linalg.norm(positions[node] - positions[earlier])
            if distance <= 2 * step and world.segment_valid(positions[earlier], positions[node]):
                assert costs[earlier] + distance >= costs[node] - 1e-9
    assert tree.reparented > 0


def test_goal_bias_one_grows_straight_at_the_goal():
    scene, setup, planner, status, _ = solve("paper_rv2f_cylinder", goal_bias=1.0, subtarget_bias=0.0, seconds=0.5)
    direction = (scene.goal - scene.start) / np.linalg.norm(scene.goal - scene.start)
    first = planner.tree.positions[1] - planner.tree.positions[0]
    np.testing.assert_allclose(first / np.linalg.norm(first), direction, atol=1e-12)


def test_subtarget_samples_lie_ahead_of_the_node_nearest_the_goal(shipped_scene):
    scene = shipped_scene("paper_single_cuboid")
    step = 0.5
    settings = IRRTSettings(step, goal_bias=0.0, subtarget_bias=1.0, subtarget_spread=0.1)
    rng = np.random.default_rng(1)
    tree = np.array([[1.0, 1.0, 1.0]])
    samples = np.array(
        [sample_target(tree, scene.goal, scene.low, scene.high, settings, rng, None) for _ in range(400)]
    )
    expected = np.array([1.0, 1.0, 1.0]) + step * (scene.goal - 1.0) / np.linalg.norm(scene.goal - 1.0)
    np.testing.assert_allclose(samples.mean(axis=0), expected, atol=0.02)
    assert samples.std(axis=0) == pytest.approx([0.1 * step] * 3, rel=0.2)


def test_seeded_runs_repeat():
    paths = [path_to_array(solve("paper_multi_obstacle", seed=11)[1].getSolutionPath()) for _ in range(2)]
    np.testing.assert_array_equal(*paths)


def test_tight_time_limit_never_claims_exact_without_the_goal():
    # How promptly it returns is measured in benchmarks/time_limits.py.
    scene, setup, planner, status, _ = solve("paper_multi_obstacle", seconds=2e-3)
    if status.getStatus() == ob.PlannerStatus.EXACT_SOLUTION:
        np.testing.assert_allclose(path_to_array(setup.getSolutionPath())[-1], scene.goal)
    else:
        assert status.getStatus() in (ob.PlannerStatus.APPROXIMATE_SOLUTION, ob.PlannerStatus.TIMEOUT)
        assert not setup.haveExactSolutionPath()


@pytest.mark.parametrize(
    ("options", "message"),
    [({"goal_bias": 1.5}, "goal_bias must be in"), ({"goal_bias": 0.6, "subtarget_bias": 0.6}, "must be <= 1"),
     ({"range": 0.0}, "range must be > 0"), ({"screen_radius": -1.0}, "screen_radius must be > 0")],
)
def test_bad_parameters(shipped_scene, options, message):
    setup, _ = scene_setup(shipped_scene("paper_single_cuboid"))
    with pytest.raises(ValueError, match=message):
        IRRT(setup.getSpaceInformation(), **options)
