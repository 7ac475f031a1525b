"""Certified culling: the bounds hold, and the culled sweep takes the uncut sweep's moves."""

from dataclasses import replace

import numpy as np
import pytest
from conftest import SCENES

from sds_ompl.core.culling import (
    REMOTE_GAP,
    SIGMOID_UPPER_TABLE,
    obstacle_index,
    remote_spreads,
    sigmoid_upper,
    spread_bounds,
)
from sds_ompl.core.energy import EnergyParams, ObstacleEnergy, sigmoid
from sds_ompl.core.network import build_network, network_of
from sds_ompl.core.paths import straight_line
from sds_ompl.core.repair import search_with_repairs
from sds_ompl.core.search import SIX_DIRECTIONS, SearchOptions, six_direction_search
from sds_ompl.geometry.obstacle_geometry import ObstacleGeometry
from sds_ompl.geometry.shapes import Box, Cylinder, Sphere
from sds_ompl.scene import constant_density_scene_document, load_scene, scene_from_dict

PAPER_SCENES = ["paper_single_cuboid.yaml", "paper_multi_obstacle.yaml"]


def test_sigmoid_upper_bounds_the_sigmoid_and_is_exact_at_quarters():
    x = np.linspace(-300.0, 10.0, 200_001)
    upper = np.array([sigmoid_upper(value) for value in x[::7]])
    assert np.all(upper >= sigmoid(x[::7]))
    assert np.all(upper <= 1.0)
    quarters = -np.arange(1, 400) / 4.0  # sigmoid_upper(x) is 1 for x >= 0
    assert np.allclose([sigmoid_upper(value) for value in quarters], sigmoid(quarters), rtol=2e-14, atol=0)
    assert sigmoid_upper(-1e6) == SIGMOID_UPPER_TABLE[-1] > 0.0


def _shapes(rng):
    """A box, a sphere, an upright cylinder, a rotated box (a general polytope) and a tilted cylinder."""
    quaternion = rng.normal(size=4)
    tilt = 0.3  # radians about y
    return [
        Box(center=rng.uniform(3, 7, 3), size=rng.uniform(0.6, 2.4, 3)),
        Sphere(center=rng.uniform(3, 7, 3), radius=rng.uniform(0.3, 1.2)),
        Cylinder(base=rng.uniform(3, 7, 3), radius=rng.uniform(0.3, 1.2), height=rng.uniform(0.6, 3.0)),
        Box(center=rng.uniform(3, 7, 3), size=rng.uniform(0.6, 2.4, 3), rotation=quaternion / np.linalg.norm(quaternion)),
        Cylinder(base=rng.uniform(3, 7, 3), radius=0.8, height=2.0,
                 rotation=np.array([np.cos(tilt / 2), 0.0, np.sin(tilt / 2), 0.0])),
    ]


@pytest.mark.parametrize("seed", range(6))
def test_spread_bounds_hold_for_every_kind_of_obstacle(seed):
    """Sampled |o_j(p + delta e_a) - o_j(p)| over the cube never exceeds the bound beta_a(j)."""
    rng = np.random.default_rng(seed)
    params = EnergyParams()
    geometry = ObstacleGeometry(_shapes(rng))
    packed = geometry.energy_obstacles()
    network = build_network(packed, params)
    index = obstacle_index(network)
    assert sorted(index.kinds) == [0, 0, 1, 2, 3]  # the rotated box and the tilted cylinder are bounded in full
    model = ObstacleEnergy(packed, params)
    step, drift = 0.1, 0.2
    for center in rng.uniform(0.0, 10.0, (12, 3)):
        bounds = spread_bounds(network, index, center, drift + step, step)
        points = center + rng.uniform(-drift, drift, (400, 3))
        here = model.obstacle_energies(points)
        for axis in range(3):
            for sign in (1.0, -1.0):
                moved = model.obstacle_energies(points + sign * step * np.eye(3)[axis])
                spread = np.abs(moved - here).max(axis=0)
                assert np.all(spread <= bounds[:, axis] * (1 + 1e-9) + 1e-15), (center, axis, spread, bounds[:, axis])


@pytest.mark.parametrize("seed", range(3))
def test_move_change_kernels_equal_the_outputs_differences(seed):
    """Each kind's kernel of the culled sweep gives o_j(p + delta e_a) - o_j(p) for the six moves, as eq. (5)
    evaluated twice does, also for a tilted cylinder's moves along z, which change its radial neuron."""
    from sds_ompl.core.culled_moves import _add_polytope_changes, _box_changes, _cylinder_changes, _sphere_changes
    from sds_ompl.core.culled_sweep import cull_sweep, culled_nodes

    rng = np.random.default_rng(seed)
    params = EnergyParams()
    shapes = _shapes(rng)
    packed = ObstacleGeometry(shapes).energy_obstacles()
    network = build_network(packed, params)
    index = obstacle_index(network)
    model = ObstacleEnergy(packed, params)
    step, inverse_t = 0.1, network.inverse_t
    factors = culled_nodes(np.zeros((3, 3)), network, step).factors
    into = cull_sweep(network, step, 1e-9, 0.25, np.full(3, -np.inf), np.full(3, np.inf)).move_factor
    polytopes, spheres = len(network.offsets) - 1, len(network.spheres)
    planes, scratch = network.neuron_planes, np.empty((2, int(np.diff(network.offsets).max()) + 1))
    centres = np.array([ObstacleGeometry([shape]).clearance.bounding_centers[0] for shape in shapes])
    for j, centre in enumerate(centres):
        points = centre + rng.uniform(-1.5, 1.5, (60, 3))  # round the surface, inside and out
        for point in points:
            x, y, z = point
            expected = [model.obstacle_energies((point + sign * step * np.eye(3)[axis])[None])[0, j]
                        - model.obstacle_energies(point[None])[0, j] for axis in range(3) for sign in (1.0, -1.0)]
            if j < polytopes and index.kinds[j] == 1:
                low, high = index.low[j], index.high[j]
                changes = _box_changes(x, y, z, *low, *high, 7, inverse_t, into, 1.0 / into)
            elif j < polytopes:
                change = np.zeros(6)
                _add_polytope_changes(x, y, z, network.offsets[j], network.offsets[j + 1], 7, planes, factors,
                                      inverse_t, scratch, change)
                changes = change
            elif j < polytopes + spheres:
                changes = _sphere_changes(x, y, z, *network.spheres[j - polytopes], 7, inverse_t, network.exponent,
                                          step)
            else:
                c = j - polytopes - spheres
                base = network.offsets[polytopes] + 2 * c
                changes = _cylinder_changes(x, y, z, *network.cylinders[c, :7], tuple(planes[base]),
                                            tuple(planes[base + 1]), tuple(factors[:6, base]),
                                            tuple(factors[:6, base + 1]), 7, inverse_t, step)
            np.testing.assert_allclose(changes, expected, rtol=1e-9, atol=1e-13, err_msg=f"{type(shapes[j])} {point}")


def test_remote_bound_holds_for_obstacles_far_along_every_axis():
    rng = np.random.default_rng(7)
    params = EnergyParams()
    shapes = [Box(center=(5, 5, 5), size=(2.4, 1.0, 0.6)), Sphere(center=(5, 5, 5), radius=1.2),
              Cylinder(base=(5, 5, 4), radius=1.2, height=2.4)]
    packed = ObstacleGeometry(shapes).energy_obstacles()
    network = build_network(packed, params)
    index = obstacle_index(network)
    model = ObstacleEnergy(packed, params)
    step, drift = 0.1, 0.2
    remote = remote_spreads(drift + step, step, network.inverse_t, network.exponent)
    for j, kind in enumerate(index.kinds):
        corner = index.high[j] + drift + step + REMOTE_GAP  # the cube's nearest corner is REMOTE_GAP away per axis
        points = corner + drift + rng.uniform(-drift, drift, (400, 3)) + rng.uniform(0, 3, (1, 3))
        here = model.obstacle_energies(points)[:, j]
        spread = max(np.abs(model.obstacle_energies(points + step * direction)[:, j] - here).max()
                     for direction in SIX_DIRECTIONS)
        assert spread <= remote[kind], (kind, spread, remote[kind])


def _dense_scene(count, seed):
    return scene_from_dict(constant_density_scene_document(seed, count))


def _tilted_scene(count, seed):
    """A dense scene whose cylinders lean 0.4 rad about x and whose every other box is turned 0.3 rad about z:
    general cylinders and polytopes, which the culled sweep bounds and evaluates by their own kernels."""
    document = constant_density_scene_document(seed, count)
    lean, turn = [np.cos(0.2), np.sin(0.2), 0.0, 0.0], [np.cos(0.15), 0.0, 0.0, np.sin(0.15)]
    boxes = 0
    for spec in document["obstacles"]:
        if spec["type"] == "cylinder":
            spec["rotation"] = lean
        elif spec["type"] == "box":
            boxes += 1
            if boxes % 2:
                low, high = np.asarray(spec.pop("min")), np.asarray(spec.pop("max"))
                spec.update(center=((low + high) / 2).tolist(), size=(high - low).tolist(), rotation=turn)
    return scene_from_dict(document)


def _both(scene, options):
    params = scene.energy_params()
    packed = scene.geometry.energy_obstacles(params.length_scale)
    line = straight_line(scene.start, scene.goal, params.nodes)
    bounds = (scene.low, scene.high)
    uncut = six_direction_search(line, packed, params, options, bounds=bounds)
    culled = six_direction_search(line, packed, params, replace(options, cull=True), bounds=bounds)
    return uncut, culled


@pytest.mark.parametrize("coarse", [(), (25,)], ids=["single", "coarse"])
@pytest.mark.parametrize("scene_name", [*PAPER_SCENES, "dense_12", "dense_48", "dense_120", "dense_240", "tilted_48"])
def test_culled_sweep_takes_the_uncut_sweeps_moves(scene_name, coarse):
    if scene_name.startswith("dense"):
        scenes = [_dense_scene(int(scene_name.split("_")[1]), seed) for seed in range(3)]
    elif scene_name.startswith("tilted"):
        scenes = [_tilted_scene(int(scene_name.split("_")[1]), seed) for seed in range(3)]
    else:
        scenes = [load_scene(SCENES / scene_name)]
    for scene in scenes:
        uncut, culled = _both(scene, SearchOptions(step=0.1, coarse_nodes=coarse))
        assert culled.phase_iterations == uncut.phase_iterations
        assert np.array_equal(culled.path, uncut.path), scene.name
        assert culled.status == uncut.status
        # the culled history holds L only; the final energies are evaluated in full when read
        assert np.isnan(culled.total_energy[-1])
        assert np.array_equal(culled.path_energy, uncut.path_energy)
        assert culled.final_energy == pytest.approx(uncut.final_energy, rel=1e-12)
        assert culled.initial_energy == pytest.approx(uncut.initial_energy, rel=1e-12)
        counts = culled.cull_counts
        assert counts.evaluations == counts.first_tier + counts.later_tiers + counts.full
        # the full count's anchors start from the coarse level's lists; without a coarse level there are none
        assert (counts.coarse_anchors > 0) == bool(coarse), scene.name
        assert counts.widened <= counts.coarse_anchors


def test_finer_anchors_widened_to_every_obstacle_keep_the_uncut_moves(monkeypatch):
    """A finer anchor made from too few of its coarse node's tiers cannot certify some moves: the node is then
    anchored again from every obstacle, and the moves stay the uncut sweep's."""
    import functools

    import sds_ompl.core.compiled_sweep as compiled

    monkeypatch.setattr(compiled, "parent_lists", functools.partial(compiled.parent_lists, covers=1))
    widened = 0
    for seed in range(3):
        uncut, culled = _both(_dense_scene(240, seed), SearchOptions(step=0.1, coarse_nodes=(25,)))
        assert np.array_equal(culled.path, uncut.path)
        assert culled.phase_iterations == uncut.phase_iterations
        widened += culled.cull_counts.widened
    assert widened > 0


def test_parent_lists_take_the_coarse_tiers_that_hold_the_finer_ones():
    """parent_lists keeps the coarse tiers down to the first at or below the finer phase's covered tier."""
    from sds_ompl.core.culled_sweep import CullState, cull_sweep, culled_nodes, parent_lists

    scene = _dense_scene(12, 0)
    params = scene.energy_params()
    network = network_of(scene.geometry.energy_obstacles(params.length_scale), params)
    coarse_tiers = np.array([1e-3, 1e-4, 1e-5, 1e-6, 1e-8])
    fine_tiers = np.array([1e-2, 1e-3, 5e-5, 2e-6, 1e-9])
    coarse_sweep = cull_sweep(network, 0.4, 1e-9, 1.0, np.full(3, -np.inf), np.full(3, np.inf))
    coarse_sweep = coarse_sweep._replace(tiers=coarse_tiers, half_width=1.0)
    state = CullState(network, coarse_sweep, culled_nodes(np.zeros((25, 3)), network, 0.4), None)
    assert parent_lists(state, fine_tiers, covers=3).tiers == 3  # 1e-5 is the first coarse tier <= 5e-5
    assert parent_lists(state, fine_tiers, covers=1).tiers == 1  # 1e-3 <= 1e-2 already
    assert parent_lists(state, fine_tiers, covers=4).tiers == 4
    assert parent_lists(state, fine_tiers, covers=5).tiers == 5  # 1e-8 <= 1e-9 fails: every coarse tier
    assert parent_lists(state, fine_tiers, covers=3).half_width == 1.0


@pytest.mark.parametrize("anchors_a_call", [1, 3])
def test_a_culled_sweep_left_part_of_the_way_goes_on_as_if_it_had_not_stopped(anchors_a_call, monkeypatch):
    """Under a termination condition a culled call anchors a bounded number of nodes, then returns mid-sweep
    (so that a first sweep at a thousand obstacles cannot outlast a limit of milliseconds); the next call
    continues that sweep: the same moves, sweep count and history as one uninterrupted call."""
    import sds_ompl.core.compiled_sweep as compiled

    calls = []
    real_run = compiled.run_culled

    def counting_run(*arguments, **keywords):
        calls.append(arguments[-1])  # max_anchors
        return real_run(*arguments, **keywords)

    monkeypatch.setattr(compiled, "run_culled", counting_run)
    monkeypatch.setattr(compiled, "_FIRST_ANCHORS", anchors_a_call)
    monkeypatch.setattr(compiled, "_SECONDS_PER_ANCHOR", {})
    monkeypatch.setattr(compiled, "_POLL_SECONDS", 0.0)  # every later call: one anchor
    for seed in range(2):
        scene = _dense_scene(240, seed)
        params = scene.energy_params()
        packed = scene.geometry.energy_obstacles(params.length_scale)
        line = straight_line(scene.start, scene.goal, params.nodes)
        options = SearchOptions(step=0.1, coarse_nodes=(25,), cull=True)
        whole = six_direction_search(line, packed, params, options, bounds=(scene.low, scene.high))
        unlimited_calls = len(calls)
        parted = six_direction_search(line, packed, params, options, bounds=(scene.low, scene.high),
                                      should_stop=lambda: False)
        assert len(calls) - unlimited_calls > whole.iterations + 2  # the limited search did stop mid-sweep
        assert max(calls[unlimited_calls:]) <= anchors_a_call
        assert np.array_equal(parted.path, whole.path)
        assert parted.phase_iterations == whole.phase_iterations and parted.status == whole.status
        assert np.array_equal(parted.path_energy, whole.path_energy)
        assert parted.cull_counts.anchors == whole.cull_counts.anchors
        calls.clear()


def test_culled_repairs_take_the_uncut_repairs_moves():
    """The weight repairs (which reuse the anchors of the search before them) move as uncut repairs do."""
    for seed in range(3):
        scene = _dense_scene(120, seed)
        params = scene.energy_params()
        packed = scene.geometry.energy_obstacles(params.length_scale)
        line = straight_line(scene.start, scene.goal, params.nodes)
        world = scene.geometry  # any deterministic stand-in for a validator: fail near the first obstacle's centre
        centre = world.clearance.bounding_centers[0]

        def segments_valid(path, centre=centre):
            return np.linalg.norm(0.5 * (path[1:] + path[:-1]) - centre, axis=1) > 1.5

        options = SearchOptions(step=0.1, coarse_nodes=(25,))
        runs = [search_with_repairs(line, packed, params, replace(options, cull=cull), segments_valid, 3,
                                       bounds=(scene.low, scene.high)) for cull in (False, True)]
        assert len(runs[0].results) == len(runs[1].results)
        for uncut, culled in zip(runs[0].results, runs[1].results):
            assert np.array_equal(uncut.path, culled.path)
            assert uncut.iterations == culled.iterations


def test_culling_needs_far_fewer_obstacle_evaluations_in_a_large_world():
    """The point of culling, counted (not timed): at 480 obstacles a node evaluates a few per cent of them."""
    scene = _dense_scene(480, 0)
    _, culled = _both(scene, SearchOptions(step=0.1))
    counts = culled.cull_counts
    per_evaluation = counts.evaluated_obstacles / counts.evaluations
    assert per_evaluation < 0.1 * len(scene.obstacles)
    assert counts.full <= 0.01 * counts.evaluations


def _inside_any(points, document):
    """(m,) bool: points strictly inside one of the scene document's boxes, spheres or upright cylinders."""
    inside = np.zeros(len(points), dtype=bool)
    for spec in document["obstacles"]:
        if spec["type"] == "box":
            inside |= np.all((points > spec["min"]) & (points < spec["max"]), axis=1)
        elif spec["type"] == "sphere":
            inside |= np.linalg.norm(points - spec["center"], axis=1) < spec["radius"]
        else:
            base = np.asarray(spec["base"])
            radial = np.linalg.norm(points[:, :2] - base[:2], axis=1)
            inside |= (radial < spec["radius"]) & (points[:, 2] > base[2]) & (points[:, 2] < base[2] + spec["height"])
    return inside


@pytest.mark.parametrize("count", [12, 120, 480])
def test_default_sds_is_exact_and_free_by_a_dense_check_of_its_own(count):
    """Every segment of the default sds's exact path, sampled every 1 mm, is outside every obstacle."""
    from ompl import base as ob

    from sds_ompl.planners import path_to_array
    from sds_ompl.query import prepared_setup

    for seed in range(2):
        document = constant_density_scene_document(seed, count)
        scene = scene_from_dict(document)
        setup, checker, planner = prepared_setup(scene, "sds")
        status = setup.solve(ob.timedPlannerTerminationCondition(10.0))
        assert status.getStatus() == ob.PlannerStatus.EXACT_SOLUTION
        path = path_to_array(setup.getSolutionPath())
        assert np.allclose(path[0], scene.start) and np.allclose(path[-1], scene.goal)
        for first, second in zip(path[:-1], path[1:]):
            samples = np.linspace(0.0, 1.0, max(2, int(np.ceil(np.linalg.norm(second - first) / 1e-3)) + 1))
            points = first + samples[:, None] * (second - first)
            assert not _inside_any(points, document).any(), (scene.name, first, second)
            assert np.all((points >= scene.low) & (points <= scene.high))


def test_cull_reports_what_is_in_force(shipped_scene):
    """On from CULL_FROM_OBSTACLES obstacles by default, off wherever it cannot apply, whatever was asked."""
    from sds_ompl.planners import CULL_FROM_OBSTACLES, SDS, SDSSearch, scene_setup

    few = shipped_scene("paper_multi_obstacle")
    many = _dense_scene(CULL_FROM_OBSTACLES, 0)
    cases = [
        (few, SDSSearch(), False), (few, SDSSearch(cull=True), True), (many, SDSSearch(), True),
        (many, SDSSearch(cull=False), False), (many, SDSSearch(variable_step=True, cull=True), False),
        (many, SDSSearch(node_order="red-black"), False),
    ]
    for scene, search, expected in cases:
        setup, checker = scene_setup(scene)
        planner = SDS(setup.getSpaceInformation(), scene, search=search)
        assert planner.cull is expected, search
        assert planner.settings()["cull"] is expected
        assert planner.search_options.cull is expected and planner.refine_options.cull is expected
    with pytest.raises(ValueError, match="cull must be None, True or False"):
        SDSSearch(cull="yes")
