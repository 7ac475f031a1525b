"""The SDS core on hand-checkable cases, both engines."""

from dataclasses import replace

import numpy as np
import pytest
from conftest import SCENES

from sds_ompl.core.energy import EnergyParams, ObstacleEnergy, pack_obstacles
from sds_ompl.core.paths import straight_line
from sds_ompl.core.search import (
    SIX_DIRECTIONS,
    SearchOptions,
    evaluate_path,
    six_direction_search,
    supplement_nodes,
    variable_step,
)
from sds_ompl.geometry.obstacle_geometry import ObstacleGeometry
from sds_ompl.geometry.shapes import Box, Sphere
from sds_ompl.scene import load_scene

SCHEMES = {
    "fixed": SearchOptions(step=0.1),
    "variable": SearchOptions(step=0.1, variable_step=True),
    "reduction": SearchOptions(step=0.1, node_reduction=True),
    "reduction+variable": SearchOptions(step=0.1, node_reduction=True, variable_step=True),
    "coarse": SearchOptions(step=0.1, coarse_nodes=(25,)),
    "coarse2": SearchOptions(step=0.1, coarse_nodes=(13, 40)),
}


@pytest.fixture(scope="module")
def cuboid():
    scene = load_scene(SCENES / "paper_single_cuboid.yaml")
    return scene, scene.energy()


@pytest.fixture(scope="module")
def multi():
    scene = load_scene(SCENES / "paper_multi_obstacle.yaml")
    return scene, scene.energy()


def test_six_directions_are_eq8_unit_moves():
    # Eq. (8) with j = 1..4, k = 2..4 (the distinct moves among the 12 combinations).
    moves = {
        tuple(np.round([np.cos(j * np.pi / 2) * np.sin(k * np.pi / 2), np.sin(j * np.pi / 2) * np.sin(k * np.pi / 2),
                        np.cos(k * np.pi / 2)], 12) + 0.0)
        for j in range(1, 5) for k in range(2, 5)
    }
    assert moves == {tuple(row) for row in SIX_DIRECTIONS}


@pytest.mark.parametrize("scheme", sorted(SCHEMES))
def test_no_obstacle_path_stays_straight(scheme):
    params = EnergyParams(nodes=20)
    line = straight_line((0, 0, 0), (4, 2, 1), 20)
    options = SCHEMES[scheme]
    if options.coarse_nodes:
        options = replace(options, coarse_nodes=(5, 10))  # below the 20 nodes
    result = six_direction_search(line, pack_obstacles([]), params, options)
    direction = (line[-1] - line[0]) / np.linalg.norm(line[-1] - line[0])
    offsets = result.path - line[0]
    off_line = offsets - (offsets @ direction)[:, None] * direction
    np.testing.assert_allclose(off_line, 0.0, atol=1e-12)
    assert np.all(np.diff(offsets @ direction) > 0)  # in order from start to goal
    assert result.status == "converged"
    assert result.iterations == 0
    np.testing.assert_allclose(result.path, line, atol=1e-12)


def test_one_sweep_matches_hand_computation():
    # Three nodes, one interior node at (1, 0, 0) between (0, 0, 0) and (2, 0, 0), a sphere below it.
    # Its local energy for a move m is |p+m - a|^2 + |b - p - m|^2 + w_c q(p + m); the hand computation
    # picks the best of the six moves, or none, exactly as eq. (8) describes.
    sphere = Sphere(center=np.array([1.0, 0.0, -0.9]), radius=1.0)
    params = EnergyParams(nodes=3, collision_weight=2.0)  # strong enough that the sphere wins over L
    packed = ObstacleGeometry([sphere]).energy_obstacles()
    model = ObstacleEnergy(packed, params)
    path = np.array([[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]])
    step = 0.25
    a, p, b = path

    def local(point):
        return np.sum((point - a) ** 2) + np.sum((b - point) ** 2) + params.collision_weight * model.collision_energy(point)[0]

    energies = [local(p + step * move) for move in SIX_DIRECTIONS]
    best = int(np.argmin(energies))
    assert energies[best] < local(p)
    expected = p + step * SIX_DIRECTIONS[best]
    np.testing.assert_allclose(expected, [1.0, 0.0, 0.25])  # up, away from the sphere
    result = six_direction_search(path, packed, params, SearchOptions(step=step, max_iterations=1))
    np.testing.assert_allclose(result.path[1], expected, atol=1e-12)
    assert result.total_energy[1] == pytest.approx(
        np.sum(np.diff([a, expected, b], axis=0) ** 2) + params.collision_weight * model.collision_energy([a, expected, b]).sum(),
        rel=1e-12,
    )


@pytest.mark.parametrize("scheme", sorted(SCHEMES))
def test_energy_never_increases_and_ends_stay_fixed(cuboid, scheme):
    scene, model = cuboid
    line = straight_line(scene.start, scene.goal, 100)
    result = six_direction_search(line, model.packed, model.params, SCHEMES[scheme])
    for first, last in zip(result.phase_starts, [*result.phase_starts[1:], len(result.total_energy)]):
        assert np.all(np.diff(result.total_energy[first:last]) < 0)
    np.testing.assert_array_equal(result.path[0], scene.start)
    np.testing.assert_array_equal(result.path[-1], scene.goal)
    assert result.initial_energy == pytest.approx(13.18, abs=0.01)
    assert result.final_energy < 0.5 * result.initial_energy


@pytest.mark.parametrize("scheme", sorted(SCHEMES))
def test_reported_energies_match_the_model(multi, scheme):
    scene, model = multi
    result = six_direction_search(straight_line(scene.start, scene.goal, 100), model.packed, model.params, SCHEMES[scheme])
    recomputed = model.evaluate(result.path)
    assert result.final_energy == pytest.approx(recomputed.total_energy, rel=1e-10)
    assert result.collision_energy[-1] == pytest.approx(recomputed.collision_energy, rel=1e-10)
    assert result.path_energy[-1] == pytest.approx(recomputed.path_energy, rel=1e-12)


@pytest.mark.parametrize("scheme", ["fixed", "variable", "reduction", "coarse"])
def test_compiled_and_plain_engines_agree(multi, scheme):
    # The multi-obstacle scene has no mirror symmetry, so no two moves tie exactly and rounding
    # differences between the engines cannot pick different moves.
    scene, model = multi
    line = straight_line(scene.start, scene.goal, 100)
    compiled = six_direction_search(line, model.packed, model.params, SCHEMES[scheme])
    sequential = replace(SCHEMES[scheme], node_order="sequential")
    plain = six_direction_search(line, model.collision_energy, model.params, sequential)
    assert compiled.iterations == plain.iterations
    np.testing.assert_allclose(compiled.path, plain.path, atol=1e-9)
    np.testing.assert_allclose(compiled.total_energy, plain.total_energy, rtol=1e-10)


@pytest.mark.parametrize("scheme", ["fixed", "variable"])
def test_red_black_order_never_raises_the_energy_and_reaches_a_comparable_minimum(multi, scheme):
    scene, model = multi
    line = straight_line(scene.start, scene.goal, 100)
    options = replace(SCHEMES[scheme], node_order="red-black")
    red_black = six_direction_search(line, model.collision_energy, model.params, options)
    sequential = six_direction_search(line, model.packed, model.params, SCHEMES[scheme])
    assert red_black.status == "converged"
    assert np.all(np.diff(red_black.total_energy) <= 1e-12)
    assert red_black.final_energy == pytest.approx(model.evaluate(red_black.path).total_energy, rel=1e-10)
    assert red_black.final_energy == pytest.approx(sequential.final_energy, rel=0.1)
    # the same network, evaluated vectorised, drives the red-black order when asked for with PackedObstacles
    packed = six_direction_search(line, model.packed, model.params, options)
    np.testing.assert_allclose(packed.path, red_black.path, atol=1e-9)


@pytest.mark.parametrize("order", ["sequential", "red-black"])
def test_moves_never_leave_the_bounds(multi, order):
    # Along the floor z = 0 through the cuboid [3, 6] x [2, 4] x [0, 7]: unbounded, nodes dive below the floor.
    scene, model = multi
    low, high = np.zeros(3), np.full(3, 10.0)
    line = straight_line([0.0, 3.0, 0.0], [10.0, 3.0, 0.0], 40)
    energy = model.packed if order == "sequential" else model.collision_energy
    options = SearchOptions(step=0.1, node_order=order)
    unbounded = six_direction_search(line, energy, model.params, options)
    assert unbounded.path[:, 2].min() < 0
    bounded = six_direction_search(line, energy, model.params, options, bounds=(low, high))
    assert np.all(bounded.path >= low) and np.all(bounded.path <= high)
    assert bounded.final_energy <= bounded.initial_energy


def test_length_scale_gives_the_same_search_in_mm():
    box = Box(center=np.array([5.5, 5.5, 4.0]), size=np.array([5.0, 5.0, 8.0]))
    box_mm = Box(center=box.center * 1000, size=box.size * 1000)
    metres = six_direction_search(
        straight_line((0, 0, 0), (10, 10, 10), 100), ObstacleGeometry([box]).energy_obstacles(), EnergyParams(), SearchOptions(step=0.1)
    )
    params_mm = EnergyParams(length_scale=1000.0)
    millimetres = six_direction_search(
        straight_line((0, 0, 0), (10000, 10000, 10000), 100), ObstacleGeometry([box_mm]).energy_obstacles(1000.0), params_mm,
        SearchOptions(step=100.0),
    )
    assert millimetres.iterations == metres.iterations
    np.testing.assert_allclose(millimetres.path / 1000, metres.path, atol=1e-9)
    np.testing.assert_allclose(millimetres.total_energy, metres.total_energy, rtol=1e-9)


def test_variable_step_is_eq9_with_floor():
    assert variable_step(np.array([0.1, 0.9, 0.3]), 0.1, 0.01) == pytest.approx(0.09)
    assert variable_step(np.array([0.01, 0.02]), 0.1, 0.01) == pytest.approx(0.01)
    assert variable_step(np.array([]), 0.1, 0.01) == pytest.approx(0.01)


def test_variable_step_history_shrinks_with_collision_energy(cuboid):
    scene, model = cuboid
    result = six_direction_search(
        straight_line(scene.start, scene.goal, 100), model.packed, model.params, SearchOptions(variable_step=True)
    )
    assert result.step[0] == pytest.approx(0.1 * model.collision_energy(straight_line(scene.start, scene.goal, 100)).max())
    assert result.step[-1] == pytest.approx(0.01)  # at the floor once the path has left the cuboid
    assert np.all(result.step <= 0.1)


def test_supplement_nodes_is_algorithm1():
    path = np.array([[0.0, 0, 0], [2.0, 0, 0], [2.0, 4, 0]])
    doubled = supplement_nodes(path, 5)
    np.testing.assert_allclose(doubled, [[0, 0, 0], [1, 0, 0], [2, 0, 0], [2, 2, 0], [2, 4, 0]])
    even = supplement_nodes(path, 6)  # the 5 nodes resampled evenly: arc length 6 in 5 equal parts
    np.testing.assert_allclose(even, [[0, 0, 0], [1.2, 0, 0], [2, 0.4, 0], [2, 1.6, 0], [2, 2.8, 0], [2, 4, 0]])
    with pytest.raises(ValueError, match="turns 3 nodes into 5"):
        supplement_nodes(path, 7)


def test_node_reduction_runs_two_phases(cuboid):
    scene, model = cuboid
    result = six_direction_search(
        straight_line(scene.start, scene.goal, 100), model.packed, model.params, SearchOptions(node_reduction=True)
    )
    assert len(result.phase_iterations) == 2
    assert result.iterations == sum(result.phase_iterations)
    assert len(result.path) == 100
    assert result.phase_starts == (0, result.phase_iterations[0] + 1)


def test_max_iterations_and_termination(cuboid):
    scene, model = cuboid
    line = straight_line(scene.start, scene.goal, 100)
    limited = six_direction_search(line, model.packed, model.params, SearchOptions(max_iterations=5))
    assert limited.iterations == 5
    assert limited.status == "max_iterations"
    stopped = six_direction_search(line, model.packed, model.params, should_stop=lambda: True)
    assert stopped.status == "terminated"
    assert stopped.iterations == 0
    np.testing.assert_array_equal(stopped.path, line)


def test_half_energy_iteration(cuboid):
    scene, model = cuboid
    result = six_direction_search(straight_line(scene.start, scene.goal, 100), model.packed, model.params)
    iteration, energy = result.iterations_to_fraction(0.5)
    assert energy <= 0.5 * result.initial_energy < result.total_energy[iteration - 1]


def test_seed_path_is_resampled(cuboid):
    scene, model = cuboid
    seed = np.array([scene.start, (0, 0, 9), (10, 10, 9), scene.goal], dtype=float)
    result = six_direction_search(seed, model.packed, model.params)
    assert len(result.path) == 100
    assert not scene.obstacles[0].contains(result.path).any()


def test_evaluate_path_engines_agree(multi):
    scene, model = multi
    line = straight_line(scene.start, scene.goal, 100)
    np.testing.assert_allclose(evaluate_path(line, model.packed, model.params), tuple(model.evaluate(line)), rtol=1e-12)
    np.testing.assert_allclose(evaluate_path(line, model.collision_energy, model.params), tuple(model.evaluate(line)))


@pytest.mark.parametrize(
    ("options", "message"),
    [(dict(step=0.0), "step must be > 0"), (dict(step=-1.0), "step must be > 0"),
     (dict(max_iterations=0), "max_iterations must be >= 1"), (dict(tolerance=-1.0), "tolerance must be >= 0"),
     (dict(step_floor=0.0), "step_floor must be > 0"),
     (dict(coarse_nodes=(50, 25)), "coarse_nodes must be increasing"),
     (dict(coarse_nodes=(2,)), "coarse_nodes must be increasing node counts >= 3"),
     (dict(coarse_nodes=(25,), node_reduction=True), "give one")],
)
def test_bad_options(options, message):
    with pytest.raises(ValueError, match=message):
        SearchOptions(**options)


def test_bad_energy_argument():
    with pytest.raises(TypeError, match="PackedObstacles or a callable"):
        six_direction_search(straight_line((0, 0, 0), (1, 1, 1), 100), "not an energy")


def local_minimum_violations(path, model, step, bounds):
    """Interior nodes of which some axis move by ``step`` inside the bounds lowers ``L + w_c C``, by the model.

    Written against :class:`ObstacleEnergy` and eq. (7) directly, not the search's incremental sums.
    """
    weight, violations = model.params.collision_weight, []
    for i in range(1, len(path) - 1):
        moves = path[i] + step * SIX_DIRECTIONS
        inside = np.all((moves >= bounds[0]) & (moves <= bounds[1]), axis=1)
        candidates = np.vstack([path[i], moves[inside]])
        segments = ((candidates - path[i - 1]) ** 2).sum(axis=1) + ((path[i + 1] - candidates) ** 2).sum(axis=1)
        energies = segments + weight * model.collision_energy(candidates)
        if energies[1:].min(initial=np.inf) < energies[0] - 1e-12:
            violations.append(i)
    return violations


@pytest.mark.parametrize("name", ["paper_single_cuboid", "paper_multi_obstacle", "random/random_16_002"])
def test_coarse_to_fine_ends_in_a_minimum_of_the_papers_energy_at_the_full_count(name):
    scene = load_scene(SCENES / f"{name}.yaml")
    model = scene.energy()
    line = straight_line(scene.start, scene.goal, 100)
    bounds = (scene.low, scene.high)
    result = six_direction_search(line, model.packed, model.params, SCHEMES["coarse"], bounds=bounds)
    assert result.status == "converged" and len(result.phase_iterations) == 2
    assert result.path.shape == (100, 3)
    np.testing.assert_array_equal(result.path[[0, -1]], [scene.start, scene.goal])
    assert np.all((result.path >= scene.low) & (result.path <= scene.high))
    assert local_minimum_violations(result.path, model, 0.1, bounds) == []
    assert result.initial_energy == pytest.approx(model.evaluate(line).total_energy, rel=1e-12)


def test_coarse_levels_keep_the_step_a_fraction_of_the_spacing_and_scale_the_weight(cuboid):
    scene, model = cuboid
    line = straight_line(scene.start, scene.goal, 100)
    result = six_direction_search(line, model.packed, model.params, SCHEMES["coarse2"])
    first, second, full = result.phase_starts
    # by hand: 99 / 12 = 8.25 and 99 / 39 = 2.538... times the step
    assert result.step[first] == pytest.approx(0.825)
    assert result.step[second] == pytest.approx(0.1 * 99 / 39)
    assert result.step[full] == pytest.approx(0.1)
    # the first row of each level is its resampled start: L by eq. (7) at its node count, C weighted by
    # w_c * 100 * 99 / (n (n - 1)): 63.46 for 13 nodes
    start13 = straight_line(scene.start, scene.goal, 13)
    energy13 = model.evaluate(start13)
    assert result.path_energy[first] == pytest.approx(energy13.path_energy)
    assert result.total_energy[first] == pytest.approx(
        energy13.path_energy + 0.25 * 100 * 99 / (13 * 12) * energy13.collision_energy)


def test_coarse_levels_must_be_below_the_full_count(cuboid):
    scene, model = cuboid
    with pytest.raises(ValueError, match="below the full count of 100 nodes"):
        six_direction_search(straight_line(scene.start, scene.goal, 100), model.packed, model.params,
                             SearchOptions(coarse_nodes=(100,)))


def test_moving_nodes_start_only_the_marked_nodes(cuboid):
    scene, model = cuboid
    line = straight_line(scene.start, scene.goal, 100)
    converged = six_direction_search(line, model.packed, model.params, SCHEMES["fixed"])
    still = six_direction_search(converged.path, model.packed, model.params, SCHEMES["fixed"],
                                 moving_nodes=np.zeros(100, dtype=bool))
    assert still.iterations == 0
    np.testing.assert_array_equal(still.path, converged.path)
    first_movable = local_minimum_violations(line, model, 0.1, (scene.low, scene.high))[0]  # the first that can move
    moving = np.zeros(100, dtype=bool)
    moving[first_movable] = True
    first_sweep = replace(SCHEMES["fixed"], max_iterations=1)
    local = six_direction_search(line, model.packed, model.params, first_sweep, moving_nodes=moving)
    assert local.iterations == 1 and local.total_energy[1] < local.total_energy[0]
    # in one sweep a move reaches only nodes after the marked one (visited later in the same sweep)
    np.testing.assert_array_equal(local.path[:first_movable], line[:first_movable])
    assert not np.array_equal(local.path[first_movable], line[first_movable])
    with pytest.raises(ValueError, match=r"moving_nodes must be \(100,\) bool"):
        six_direction_search(line, model.packed, model.params, SCHEMES["fixed"], moving_nodes=np.ones(99, bool))
    with pytest.raises(ValueError, match="without coarse levels"):
        six_direction_search(line, model.packed, model.params, SCHEMES["coarse"], moving_nodes=moving)


def test_resampling_rounds_as_numpy_interp_does():
    # The paper's schemes are chaotic near ties: a last-bit difference in a resampled path changes their sweep
    # counts, so the compiled resampling must give numpy's values to the bit.
    from sds_ompl.core.paths import resample_path

    rng = np.random.default_rng(11)
    for trial in range(300):
        path = rng.normal(size=(int(rng.integers(2, 60)), int(rng.integers(1, 7))))
        if trial % 3 == 0:
            path = np.repeat(path, 2, axis=0)  # zero-length segments
        nodes = int(rng.integers(2, 120))
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
        targets = np.linspace(0.0, arc[-1], nodes)
        expected = np.column_stack([np.interp(targets, arc, path[:, axis]) for axis in range(path.shape[1])])
        np.testing.assert_array_equal(resample_path(path, nodes), expected)
    np.testing.assert_array_equal(resample_path(np.zeros((3, 2)), 4), np.zeros((4, 2)))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_repairs_check_asks_only_for_the_segments_whose_ends_moved(seed):
    """_SegmentChecks hands segments_valid the runs of segments with a moved end, each as one polyline, and
    keeps the other verdicts: against a check of the whole path every time, the same verdicts."""
    from sds_ompl.core.repair import _SegmentChecks

    rng = np.random.default_rng(seed)
    asked = []

    def segments_valid(points):
        asked.append(len(points) - 1)
        return np.linalg.norm(np.diff(points, axis=0), axis=1) < 1.0  # any deterministic verdict per segment

    checks = _SegmentChecks(segments_valid)
    path = rng.uniform(0.0, 2.0, size=(12, 3))
    assert checks.invalid(path) == [i for i in range(11) if np.linalg.norm(path[i + 1] - path[i]) >= 1.0]
    assert asked == [11]
    for _ in range(20):
        moved = rng.random(12) < 0.25
        path = path.copy()
        path[moved] += rng.normal(scale=0.3, size=(int(moved.sum()), 3))
        asked.clear()
        expected = [i for i in range(11) if np.linalg.norm(path[i + 1] - path[i]) >= 1.0]
        assert checks.invalid(path) == expected
        stale = moved[:-1] | moved[1:]
        assert sum(asked) == int(stale.sum())  # only the stale segments were asked for
        runs = int(np.sum(stale[1:] & ~stale[:-1]) + stale[0])
        assert len(asked) == runs  # each run of them in one call
