"""The smoothing pass: shortcuts that never make a valid path invalid nor bring it closer to the obstacles."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sds_ompl.core.paths import path_length, resample_path
from sds_ompl.core.smoothing import shortcut_keeping_clearance
from sds_ompl.geometry.clearance import path_clearance, point_distances, segment_distances, segments_reach
from sds_ompl.scene import scene_from_dict
from sds_ompl.scene.random_scenes import random_scene_document

SCENES = {seed: scene_from_dict(random_scene_document(seed, obstacles=14)) for seed in (1, 2, 3)}


def distances_of(scene):
    """The pass's two distance callables for a scene: node distances and the threshold test."""
    world = scene.geometry.clearance
    return (lambda points: point_distances(world, points),
            lambda starts, ends, thresholds: segments_reach(world, starts, ends, thresholds))


def valid_by_distance(scene):
    """An independent validator: the exact segment distance, not the code under test."""
    return lambda points: segment_distances(scene.geometry.clearance, points[:-1], points[1:]) > 1e-9


def greedy_valid_path(scene, draws):
    """A valid polyline from the start through those drawn points that a valid segment reaches, to the goal."""
    valid = valid_by_distance(scene)
    path = [np.asarray(scene.start, dtype=float)]
    for point in [*draws, scene.goal]:
        point = np.asarray(point, dtype=float)
        repeated = any((point == earlier).all() for earlier in path)  # each node once: the test maps them back
        if not repeated and valid(np.array([path[-1], point]))[0]:
            path.append(point)
    return np.array(path)


def split_segments(path, parts):
    """The same polyline with each segment cut into ``parts`` equal pieces."""
    fractions = np.arange(parts)[:, None] / parts
    pieces = [first + fractions * (second - first) for first, second in zip(path[:-1], path[1:])]
    return np.vstack([*pieces, path[-1:]])


@pytest.mark.parametrize("scope", ["run", "path"])
@given(data=st.data())
def test_smoothing_keeps_validity_end_points_and_clearance(scope, data):
    scene = SCENES[data.draw(st.sampled_from(sorted(SCENES)))]
    coordinate = st.floats(0.0, 10.0, allow_nan=False)
    draws = data.draw(st.lists(st.tuples(coordinate, coordinate, coordinate), min_size=1, max_size=12))
    path = greedy_valid_path(scene, draws)
    path = split_segments(path, data.draw(st.integers(1, 8)))  # denser, same polyline: more to shortcut
    assert valid_by_distance(scene)(path).all()
    smoothed = shortcut_keeping_clearance(path, *distances_of(scene), valid_by_distance(scene), scope=scope,
                                          segment_clearance=lambda s, e: segment_distances(scene.geometry.clearance, s, e))
    if len(path) == 1:  # a single point has nothing to shortcut
        np.testing.assert_array_equal(smoothed, path)
    else:
        assert len(smoothed) >= 2 and valid_by_distance(scene)(smoothed).all()  # both ends kept, still valid
    np.testing.assert_array_equal(smoothed[0], path[0])
    np.testing.assert_array_equal(smoothed[-1], path[-1])
    indices = [int(np.flatnonzero((path == point).all(axis=1))[0]) for point in smoothed]
    assert indices == sorted(set(indices))  # a subsequence, in order
    before, after = path_clearance(scene, path), path_clearance(scene, smoothed)
    assert after.min_clearance >= before.min_clearance - 1e-12
    if scope == "run":
        for (first, second), clearance in zip(zip(indices[:-1], indices[1:]), after.segment_clearance):
            assert clearance >= before.segment_clearance[first:second].min() - 1e-12  # never closer where replaced
    assert path_length(smoothed) <= path_length(path) + 1e-9


def test_a_staircase_in_free_space_becomes_one_segment():
    steps = [[1, 1, 1], [2, 1, 1], [2, 2, 1], [2, 2, 2], [5, 5, 5], [9, 9, 9]]
    smoothed = shortcut_keeping_clearance(steps, lambda points: np.full(len(points), np.inf),
                                          lambda starts, ends, thresholds: np.ones(len(starts), dtype=bool),
                                          lambda points: np.ones(len(points) - 1, dtype=bool), scope="run")
    np.testing.assert_array_equal(smoothed, [[1, 1, 1], [9, 9, 9]])


def test_an_invalid_path_is_returned_unchanged():
    path = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]])
    smoothed = shortcut_keeping_clearance(path, lambda points: np.ones(len(points)),
                                          lambda starts, ends, thresholds: np.ones(len(starts), dtype=bool),
                                          lambda points: np.array([True, False]), scope="run")
    np.testing.assert_array_equal(smoothed, path)


@pytest.mark.parametrize("name", ["paper_single_cuboid", "paper_multi_obstacle", "random/random_16_002"])
def test_sds_smooth_returns_a_shorter_path_no_closer_to_the_obstacles(name):
    from conftest import SCENES as SCENE_FILES
    from ompl import base as ob

    from sds_ompl.geometry.fcl_check import fcl_points_collide
    from sds_ompl.planners import make_planner, path_to_array, scene_setup
    from sds_ompl.scene import load_scene

    scene = load_scene(SCENE_FILES / f"{name}.yaml")
    setup, checker = scene_setup(scene)
    planner = make_planner("sds-smooth", setup.getSpaceInformation(), scene)
    setup.setPlanner(planner)
    assert setup.solve(ob.timedPlannerTerminationCondition(10.0)).getStatus() == ob.PlannerStatus.EXACT_SOLUTION
    path, own = path_to_array(setup.getSolutionPath()), planner.last_run.unsmoothed_path
    np.testing.assert_array_equal(path, planner.last_run.path)
    np.testing.assert_array_equal(path[[0, -1]], own[[0, -1]])
    assert len(path) < len(own) and path_length(path) < path_length(own)
    assert path_clearance(scene, path).min_clearance >= path_clearance(scene, own).min_clearance - 1e-12
    samples = np.concatenate([resample_path(path[i:i + 2], 200) for i in range(len(path) - 1)])
    assert not fcl_points_collide(scene.geometry, samples).any()  # FCL, independently


@pytest.mark.parametrize("seed", sorted(SCENES))
def test_segments_reach_is_the_exact_distance_compared_with_the_threshold(seed):
    world = SCENES[seed].geometry.clearance
    rng = np.random.default_rng(seed)
    starts, ends = rng.uniform(0.0, 10.0, (400, 3)), rng.uniform(0.0, 10.0, (400, 3))
    ends[:50] = starts[:50] + rng.normal(0.0, 0.05, (50, 3))  # short segments, near their own end points
    exact = segment_distances(world, starts, ends)
    thresholds = exact + rng.choice([-1e-6, 1e-6, -0.3, 0.3], len(exact))
    np.testing.assert_array_equal(segments_reach(world, starts, ends, thresholds), exact >= thresholds)
    np.testing.assert_array_equal(segments_reach(world, starts, ends, exact), np.ones(len(exact), dtype=bool))


def test_point_distances_are_the_nearest_obstacles_signed_distance():
    world = SCENES[1].geometry.clearance
    points = np.random.default_rng(5).uniform(0.0, 10.0, (50, 3))
    np.testing.assert_allclose(point_distances(world, points), world.signed_distance(points)[0].min(axis=1))
    zero_length = segment_distances(world, points, points)
    np.testing.assert_allclose(point_distances(world, points), zero_length, atol=1e-9)


def test_the_path_scope_needs_the_segment_distances_and_a_known_scope():
    path = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]])
    callables = (lambda points: np.ones(len(points)), lambda starts, ends, thresholds: np.ones(len(starts), bool),
                 lambda points: np.ones(len(points) - 1, bool))
    with pytest.raises(ValueError, match="needs segment_clearance"):
        shortcut_keeping_clearance(path, *callables, scope="path")
    with pytest.raises(ValueError, match="scope must be one of"):
        shortcut_keeping_clearance(path, *callables, scope="everywhere")


@pytest.mark.parametrize("seed", sorted(SCENES))
def test_the_paths_minimum_asks_only_segments_that_could_be_below_it_and_is_exact(seed):
    from sds_ompl.core.smoothing import _path_minimum

    scene = SCENES[seed]
    world = scene.geometry.clearance
    path = greedy_valid_path(scene, np.random.default_rng(seed).uniform(0.0, 10.0, (12, 3)))
    path = split_segments(path, 10)
    asked = []

    def counted(starts, ends):
        asked.append(len(starts))
        return segment_distances(world, starts, ends)

    minimum = _path_minimum(path, point_distances(world, path), counted)
    assert minimum == segment_distances(world, path[:-1], path[1:]).min()
    assert sum(asked) < len(path) - 1  # the node distances ruled some segments out
