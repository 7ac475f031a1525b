"""Collision and clearance geometry against closed-form values and against FCL."""

import math

import numpy as np
import pytest
from conftest import SCENES
from hypothesis import given
from hypothesis import strategies as st

from sds_ompl.core.tolerances import TOL
from sds_ompl.geometry.clearance import path_clearance, segment_distances
from sds_ompl.geometry.fcl_check import fcl_path_clearance, fcl_points_collide
from sds_ompl.geometry.transforms import quaternion_to_matrix
from sds_ompl.planners import scene_setup
from sds_ompl.planners.validity import CollisionWorld
from sds_ompl.scene import load_scene, scene_from_dict

ANALYTIC = TOL.analytic_distance  # closed-form kernels: 1e-6
ITERATIVE = TOL.fcl_distance  # FCL's GJK on cylinders: 1e-3


def scene_with(*obstacles, low=-10.0, high=10.0):
    return scene_from_dict({
        "name": "geometry", "units": "m", "bounds": {"low": [low] * 3, "high": [high] * 3},
        "start": [low] * 3, "goal": [high] * 3, "obstacles": list(obstacles),
    })


BOX = {"type": "box", "center": [0, 0, 0], "size": [2, 2, 2]}
ROTATED_BOX = {"type": "box", "center": [0, 0, 0], "size": [2, 2, 2],
               "rotation": [math.cos(math.pi / 8), 0, 0, math.sin(math.pi / 8)]}  # 45 degrees about z
SPHERE = {"type": "sphere", "center": [1, 2, 3], "radius": 1.5}
CYLINDER = {"type": "cylinder", "base": [0, 0, 0], "radius": 1, "height": 2}
TETRAHEDRON = {"type": "convex", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]}

# (obstacle, segment start, segment end, closed-form signed distance); a point is a zero-length segment.
CASES = {
    "box-face-point": (BOX, [3, 0.2, 0.3], [3, 0.2, 0.3], 2.0),
    "box-corner-point": (BOX, [2, 2, 2], [2, 2, 2], math.sqrt(3)),
    "box-inside-point": (BOX, [0.5, 0.2, 0.1], [0.5, 0.2, 0.1], -0.5),
    "box-parallel-segment": (BOX, [2.5, -3, 0], [2.5, 3, 0], 1.5),
    "box-edge-segment": (BOX, [3, 1, 1], [1, 3, 1], math.sqrt(2)),
    "box-through-segment": (BOX, [-3, 0, 0], [3, 0, 0], -1.0),
    "rotated-box-point": (ROTATED_BOX, [3, 0, 0], [3, 0, 0], 3 - math.sqrt(2)),
    "rotated-box-face-point": (ROTATED_BOX, [2, 2, 0], [2, 2, 0], 2 * math.sqrt(2) - 1),
    "rotated-box-inside": (ROTATED_BOX, [0, 0, 0.5], [0, 0, 0.5], -0.5),
    "sphere-point": (SPHERE, [1, 2, 7], [1, 2, 7], 2.5),
    "sphere-inside": (SPHERE, [1, 2, 3.5], [1, 2, 3.5], -1.0),
    "sphere-segment": (SPHERE, [-4, 4, 3], [6, 4, 3], 0.5),
    "sphere-through": (SPHERE, [1, -4, 3], [1, 8, 3], -1.5),
    "cylinder-side": (CYLINDER, [3, 0, 1], [3, 0, 1], 2.0),
    "cylinder-cap": (CYLINDER, [0.3, 0.2, 5], [0.3, 0.2, 5], 3.0),
    "cylinder-rim": (CYLINDER, [2, 0, 3], [2, 0, 3], math.sqrt(2)),
    "cylinder-inside-side": (CYLINDER, [0.7, 0, 1], [0.7, 0, 1], -0.3),
    "cylinder-inside-cap": (CYLINDER, [0, 0, 1.9], [0, 0, 1.9], -0.1),
    "cylinder-segment-side": (CYLINDER, [-3, 2, 1], [3, 2, 1], 1.0),
    "cylinder-segment-rim": (CYLINDER, [2, -3, 3], [2, 3, 3], math.sqrt(2)),
    "tetrahedron-slanted-face": (TETRAHEDRON, [1, 1, 1], [1, 1, 1], 2 / math.sqrt(3)),
    "tetrahedron-vertex": (TETRAHEDRON, [2, -1, -1], [2, -1, -1], math.sqrt(3)),
    "tetrahedron-inside": (TETRAHEDRON, [0.1, 0.2, 0.3], [0.1, 0.2, 0.3], -0.1),
    "tetrahedron-segment": (TETRAHEDRON, [-1, -1, 0.2], [-1, 2, 0.2], 1.0),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_signed_distance_against_closed_form(case):
    obstacle, start, end, expected = CASES[case]
    clearance = path_clearance(scene_with(obstacle), [start, end])
    assert clearance.min_clearance == pytest.approx(expected, abs=ANALYTIC)
    assert clearance.collision_free == (expected >= 0)
    assert clearance.max_penetration == pytest.approx(max(-expected, 0.0), abs=ANALYTIC)
    on_path, on_obstacle = clearance.nearest_points
    assert np.linalg.norm(on_path - on_obstacle) == pytest.approx(abs(expected), abs=1e-6)


@pytest.mark.parametrize("case", sorted(name for name in CASES if CASES[name][3] > 0))
def test_fcl_agrees_outside(case):
    obstacle, start, end, expected = CASES[case]
    measured = fcl_path_clearance(scene_with(obstacle), [start, end]).min_clearance
    tolerance = ITERATIVE if obstacle["type"] == "cylinder" else ANALYTIC
    assert measured == pytest.approx(expected, abs=tolerance)


def test_slanted_face_distance_is_right_whatever_fcl_convex_says(record_property):
    import fcl

    # (1, 1, 1) faces the slanted face x + y + z = 1 of the unit corner tetrahedron: (3 - 1) / sqrt(3) away.
    true_distance = 2 / math.sqrt(3)
    point = [[1, 1, 1], [1, 1, 1]]
    assert path_clearance(scene_with(TETRAHEDRON), point).min_clearance == pytest.approx(true_distance, abs=1e-12)
    # FCL's triangle mesh of the same hull (what the cross-check uses) agrees.
    assert fcl_path_clearance(scene_with(TETRAHEDRON), point).min_clearance == pytest.approx(true_distance, abs=ANALYTIC)
    # python-fcl 0.7's Convex answers sqrt(2), a vertex distance, which is why the package does not use it for
    # distances; recorded (pytest's junit properties), not required to stay wrong.
    tetrahedron = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    faces = np.array([3, 0, 2, 1, 3, 0, 1, 3, 3, 0, 3, 2, 3, 1, 2, 3])
    convex = fcl.CollisionObject(fcl.Convex(tetrahedron, 4, faces), fcl.Transform())
    probe = fcl.CollisionObject(fcl.Sphere(0.0), fcl.Transform(np.array([1.0, 1.0, 1.0])))
    record_property("fcl_convex_distance", fcl.distance(convex, probe, fcl.DistanceRequest(), fcl.DistanceResult()))


def test_segment_cutting_a_box_corner_collides_though_its_ends_are_clear():
    scene = scene_with(BOX)
    start, end = [1.4, 0.5, 0.0], [0.5, 1.4, 0.0]  # both outside the box; the middle (0.95, 0.95) is inside
    world = CollisionWorld(scene)
    assert world.point_valid(start) and world.point_valid(end)
    assert not world.segment_valid(start, end)
    clearance = path_clearance(scene, [start, end])
    assert not clearance.collision_free
    assert clearance.max_penetration == pytest.approx(0.05, abs=ANALYTIC)  # (0.95, 0.95) is 0.05 deep


def test_point_inside_a_closed_mesh_is_in_collision():
    scene = load_scene(SCENES / "mesh_arch.yaml")
    world = CollisionWorld(scene)
    beam, under_the_beam = (5.0, 5.0, 6.0), (5.0, 5.0, 2.0)
    assert not world.point_valid(beam)
    assert world.point_valid(under_the_beam)
    assert path_clearance(scene, [beam, beam]).min_clearance < 0
    assert world.point_clearance(beam) < 0  # FCL, through the convex pieces


@pytest.mark.parametrize("kind", [BOX, ROTATED_BOX, SPHERE, CYLINDER, TETRAHEDRON], ids=lambda o: o["type"])
def test_compiled_point_tests_match_fcl_collisions(kind):
    scene = scene_with(kind)
    world = CollisionWorld(scene)
    rng = np.random.default_rng(11)
    points = rng.uniform(-2.5, 4.5, (400, 3))
    compiled = np.array([not world.point_valid(p) for p in points])
    fcl_answer = fcl_points_collide(scene.geometry, points)
    distances, _ = scene.geometry.clearance.signed_distance(points)
    clear_of_surface = np.abs(distances[:, 0]) > 1e-6  # FCL and the closed form may differ on the surface
    np.testing.assert_array_equal(compiled[clear_of_surface], fcl_answer[clear_of_surface])
    np.testing.assert_array_equal(compiled, distances[:, 0] < TOL.contact)


def random_rigid_transform(draw):
    angle = draw(st.floats(0, 2 * math.pi))
    axis = np.array([draw(st.floats(-1, 1)) for _ in range(3)]) + [0, 0, 1e-3]
    axis /= np.linalg.norm(axis)
    quaternion = np.array([math.cos(angle / 2), *(math.sin(angle / 2) * axis)])
    shift = np.array([draw(st.floats(-5, 5)) for _ in range(3)])
    return quaternion, shift


def quaternion_product(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    ])


def transformed(obstacles, quaternion, shift):
    matrix = quaternion_to_matrix(quaternion)
    moved = []
    for obstacle in obstacles:
        obstacle = dict(obstacle)
        rotation = obstacle.get("rotation", [1, 0, 0, 0])
        if obstacle["type"] == "box":
            obstacle["center"] = (matrix @ obstacle["center"] + shift).tolist()
            obstacle["rotation"] = quaternion_product(quaternion, rotation).tolist()
        elif obstacle["type"] == "sphere":
            obstacle["center"] = (matrix @ obstacle["center"] + shift).tolist()
        elif obstacle["type"] == "cylinder":
            obstacle["base"] = (matrix @ obstacle["base"] + shift).tolist()
            obstacle["rotation"] = quaternion_product(quaternion, rotation).tolist()
        else:
            obstacle["vertices"] = (np.asarray(obstacle["vertices"]) @ matrix.T + shift).tolist()
        moved.append(obstacle)
    return moved


@given(st.data())
def test_clearance_is_invariant_under_a_rigid_transform_of_the_scene(data):
    obstacles = [
        {"type": "box", "center": [0, 0, 0], "size": [2, 1, 3], "rotation": [0.9238795, 0.3826834, 0, 0]},
        {"type": "sphere", "center": [4, 1, 0], "radius": 1.2},
        {"type": "cylinder", "base": [-4, 0, -1], "radius": 0.8, "height": 2.5},
        {"type": "convex", "vertices": [[0, 4, 0], [1.5, 4, 0], [0, 5.5, 0], [0, 4, 1.5], [1, 5, 1]]},
    ]
    path = np.array([[data.draw(st.floats(-6, 6)) for _ in range(3)] for _ in range(4)])
    quaternion, shift = random_rigid_transform(data.draw)
    quaternion = quaternion / np.linalg.norm(quaternion)
    before = path_clearance(scene_with(*obstacles, low=-30, high=30), path)
    after = path_clearance(
        scene_with(*transformed(obstacles, quaternion, shift), low=-30, high=30),
        path @ quaternion_to_matrix(quaternion).T + shift,
    )
    assert after.min_clearance == pytest.approx(before.min_clearance, abs=1e-9)
    np.testing.assert_allclose(after.segment_clearance, before.segment_clearance, atol=1e-9)


@pytest.mark.parametrize("name", ["paper_single_cuboid", "paper_multi_obstacle", "mesh_arch", "mesh_corner_trap"])
def test_validity_checker_agrees_with_path_clearance_on_random_paths(name):
    scene = load_scene(SCENES / f"{name}.yaml")
    setup, checker = scene_setup(scene)
    motion = checker.motion_validator
    world = scene.geometry.clearance
    rng = np.random.default_rng(5)
    agreed = 0
    for _ in range(60):
        path = rng.uniform(scene.low, scene.high, (5, 3))
        clearance = path_clearance(world, path)
        valid = motion.segments_valid(path)
        for segment, distance in enumerate(clearance.segment_clearance):
            if abs(distance) < 1e-6:
                continue  # grazing contact: either answer is right within the tolerance
            assert valid[segment] == (distance > 0), (segment, distance)
            agreed += 1
    assert agreed > 200


def test_fcl_and_closed_form_agree_on_random_clear_paths(shipped_scene):
    scene = shipped_scene("paper_multi_obstacle")
    rng = np.random.default_rng(3)
    compared = 0
    for _ in range(300):
        path = rng.uniform(scene.low, scene.high, (2, 3))
        analytic = path_clearance(scene, path)
        if not analytic.collision_free:
            continue
        by_fcl = fcl_path_clearance(scene, path)
        tolerance = ITERATIVE if scene.obstacles[analytic.obstacle].kind == "cylinder" else ANALYTIC
        assert by_fcl.min_clearance == pytest.approx(analytic.min_clearance, abs=tolerance)
        compared += 1
    assert compared > 30


def test_margin_makes_points_near_obstacles_invalid():
    scene = scene_with(BOX, SPHERE)
    strict, careful = CollisionWorld(scene), CollisionWorld(scene, margin=0.3)
    near_box, near_sphere = (1.2, 0, 0), (1, 2, 4.7)
    assert strict.point_valid(near_box) and strict.point_valid(near_sphere)
    assert not careful.point_valid(near_box) and not careful.point_valid(near_sphere)
    with pytest.raises(ValueError, match="margin must be >= 0"):
        CollisionWorld(scene, margin=-1.0)


def test_bounds_are_part_of_validity():
    scene = scene_with(BOX, low=-2, high=2)
    world = CollisionWorld(scene)
    assert not world.point_valid((2.5, 0, 0))
    assert not world.segment_valid((1.5, 1.5, 1.5), (2.5, 1.5, 1.5))


def test_no_obstacles():
    clearance = path_clearance(scene_with(), [[0, 0, 0], [1, 1, 1]])
    assert clearance.collision_free and clearance.min_clearance == math.inf


@pytest.mark.parametrize("name", ["paper_multi_obstacle", "paper_rv2f_cylinder", "mesh_arch", "mesh_corner_trap",
                                  "random/random_30_004"])
def test_segment_distances_skip_only_what_cannot_be_nearest(name):
    """Bounding-sphere culling gives exactly the minimum over every primitive (path_clearance does not cull)."""
    scene = load_scene(SCENES / f"{name}.yaml")
    rng = np.random.default_rng(7)
    low, high = np.asarray(scene.low), np.asarray(scene.high)
    starts = rng.uniform(low, high, (150, 3))
    ends = starts + rng.normal(0.0, 0.1 * (high - low).max(), (150, 3))
    ends[:5] = starts[:5]  # zero-length segments too
    culled = segment_distances(scene.geometry.clearance, starts, ends)
    every = [path_clearance(scene, np.array([start, end])).min_clearance for start, end in zip(starts, ends)]
    np.testing.assert_array_equal(culled, every)
    world = scene.geometry.clearance
    points = rng.uniform(low, high, (400, 3))
    distances, _ = world.signed_distance(points)
    to_spheres = np.linalg.norm(points[:, None] - world.bounding_centers[None], axis=2) - world.bounding_radii
    assert (distances >= to_spheres - 1e-9).all()  # the bound the culling relies on


def winding_numbers(points, triangles, chunk=2000):
    """Independent inside test: the generalised winding number of a closed triangle mesh (0 out, 1 in)."""
    numbers = np.zeros(len(points))
    for start in range(0, len(points), chunk):
        offset = points[start:start + chunk, None, :]
        a, b, c = (triangles[None, :, k, :] - offset for k in range(3))
        la, lb, lc = (np.linalg.norm(v, axis=-1) for v in (a, b, c))
        numerator = np.einsum("ijk,ijk->ij", a, np.cross(b, c))
        denominator = (la * lb * lc + np.einsum("ijk,ijk->ij", a, b) * lc + np.einsum("ijk,ijk->ij", a, c) * lb
                       + np.einsum("ijk,ijk->ij", b, c) * la)
        numbers[start:start + chunk] = (2.0 * np.arctan2(numerator, denominator)).sum(axis=1) / (4.0 * np.pi)
    return numbers


@pytest.mark.parametrize("name", ["mesh_corner_trap", "mesh_arch"])
def test_no_point_inside_a_mesh_passes_between_its_pieces(name, monkeypatch):
    from sds_ompl.planners.validity import CollisionWorld

    def accepted_inside(scene):
        mesh = scene.obstacles[0].mesh
        points = np.random.default_rng(0).uniform(*mesh.bounds, (40000, 3))
        inside = points[winding_numbers(points, mesh.triangles) > 0.5]
        world = CollisionWorld(scene, 0.0)
        return len(inside), sum(world.point_valid(point) for point in inside)

    inside, accepted = accepted_inside(load_scene(SCENES / f"{name}.yaml"))
    assert inside > 10000 and accepted == 0
    monkeypatch.setattr("sds_ompl.scene.loader.MESH_SEAM_CLOSURE", 0.0)  # the pieces as CoACD left them
    assert accepted_inside(load_scene(SCENES / f"{name}.yaml"))[1] > 0  # so the test can fail


def test_a_segment_along_a_seam_of_the_corner_trap_collides():
    scene = load_scene(SCENES / "mesh_corner_trap.yaml")
    segment = np.array([[6.8539, 6.5, 6.5], [6.8539, 8.5, 6.5]])  # inside the wall, along CoACD's seam
    assert not path_clearance(scene, segment).collision_free


@pytest.mark.parametrize("obstacle", [BOX, ROTATED_BOX, SPHERE], ids=["box", "rotated-box", "sphere"])
def test_closed_form_segment_distance_is_the_minimum_along_the_segment(obstacle):
    """Boxes and spheres are minimised along a segment in closed form: no sample of the segment is nearer,
    and the nearest sample is within the samples' spacing (the SDF is 1-Lipschitz)."""
    scene = scene_with(obstacle)
    world = scene.geometry.clearance
    rng = np.random.default_rng(3)
    starts = rng.uniform(-4.0, 4.0, (300, 3))
    ends = starts + rng.normal(0.0, 3.0, (300, 3))
    ends[:20] = -starts[:20]  # through the middle
    ends[20:40] = starts[20:40] + rng.normal(0.0, 1e-3, (20, 3))  # short ones
    closed = segment_distances(world, starts, ends)
    samples = 4001
    fractions = np.linspace(0.0, 1.0, samples)
    for start, end, distance in zip(starts, ends, closed):
        along = start + fractions[:, None] * (end - start)
        sampled = world.signed_distance(along)[0].min(axis=1)
        spacing = np.linalg.norm(end - start) / (samples - 1)
        assert distance <= sampled.min() + 1e-12
        assert distance >= sampled.min() - spacing - 1e-12


@pytest.mark.parametrize("name", ["paper_multi_obstacle", "paper_rv2f_cylinder", "mesh_arch", "mesh_corner_trap",
                                  "random/random_30_004"])
def test_bounding_sphere_cull_of_the_batch_segment_test_changes_no_answer(name):
    """segments_valid (bounding spheres first) answers as segment_valid, one segment at a time, does."""
    scene = load_scene(SCENES / f"{name}.yaml")
    world = CollisionWorld(scene)
    rng = np.random.default_rng(3)
    low, high = scene.low, scene.high
    hits = 0
    for _ in range(40):
        path = rng.uniform(low, high, (rng.integers(2, 30), 3))
        path[1::3] = path[0::3][: len(path[1::3])] + rng.normal(scale=0.05 * (high - low), size=(len(path[1::3]), 3))
        path = np.clip(path, low, high)
        batch = world.segments_valid(path)
        single = np.array([world.segment_valid(a, b) for a, b in zip(path[:-1], path[1:])])
        assert np.array_equal(batch, single)
        hits += int((~batch).sum())
    assert hits > 0  # some segments do collide, so the cull was put to the test


