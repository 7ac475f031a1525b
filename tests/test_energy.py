"""Energy model, eqs. (1)-(7), against values worked out by hand."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from sds_ompl.core.energy import EnergyParams, ObstacleEnergy, path_energy
from sds_ompl.core.paths import straight_line
from sds_ompl.core.search import evaluate_path
from sds_ompl.geometry.obstacle_geometry import ObstacleGeometry
from sds_ompl.geometry.shapes import Box, ConvexPolytope, Cylinder, Sphere
from sds_ompl.scene import load_scene

T = 0.2


def logistic(x):
    if x >= 0:
        return 1.0 / (1.0 + math.exp(-x))
    return math.exp(x) / (1.0 + math.exp(x))  # no overflow for very negative x


def box_energy_by_hand(point, low, high, temperature=T):
    """Eqs. (3) and (5) for an axis-aligned box, written out face by face."""
    x, y, z = point
    signed = [x - low[0], high[0] - x, y - low[1], high[1] - y, z - low[2], high[2] - z]
    neuron_sum = sum(logistic(s / temperature) for s in signed)
    return logistic((neuron_sum - 5.5) / temperature)


def model_of(*obstacles, **params):
    params = EnergyParams(**params)
    return ObstacleEnergy(ObstacleGeometry(obstacles).energy_obstacles(params.length_scale), params)


def test_box_half_spaces_are_the_papers_figure2_coefficients():
    box = Box(center=np.array([5.0, 5.0, 3.0]), size=np.array([6.0, 4.0, 4.0]))
    # Section 2.1: w_x1 = 1, sigma_1 = -2; w_x2 = -1, sigma_2 = 8; ... w_z6 = -1, sigma_6 = 5.
    expected = np.array(
        [[1, 0, 0, -2], [-1, 0, 0, 8], [0, 1, 0, -3], [0, -1, 0, 7], [0, 0, 1, -1], [0, 0, -1, 5]], dtype=float
    )
    np.testing.assert_allclose(box.half_spaces(), expected, atol=1e-12)


@pytest.mark.parametrize(
    "point",
    [(5.0, 5.0, 3.0), (2.0, 5.0, 3.0), (8.0, 7.0, 3.0), (1.5, 5.0, 3.0), (50.0, -20.0, 9.0)],
    ids=["centre", "on-face", "on-edge", "just-outside", "far"],
)
def test_box_energy_matches_hand_computation(point):
    model = model_of(Box(center=np.array([5.0, 5.0, 3.0]), size=np.array([6.0, 4.0, 4.0])))
    expected = box_energy_by_hand(point, (2, 3, 1), (8, 7, 5))
    assert model.collision_energy(point)[0] == pytest.approx(expected, rel=1e-9)


def test_box_energy_levels():
    model = model_of(Box(center=np.array([5.0, 5.0, 3.0]), size=np.array([6.0, 4.0, 4.0])))
    centre, face, prism, corner = model.collision_energy([(5, 5, 3), (2, 5, 3), (-500, 5, 3), (500, 500, 500)])
    # Deep inside all six u are ~1, so o -> logistic(0.5 / T); on a face one u is 1/2, so o -> 1/2.
    # Beyond one face (inside the other four slabs) five u are ~1 however far: a plateau of logistic(-0.5 / T);
    # beyond a corner three u are ~1: logistic(-2.5 / T).
    assert centre == pytest.approx(logistic(0.5 / T), abs=1e-3)  # faces 2-3 away: u = 1 - 5e-5
    assert face == pytest.approx(0.5, abs=1e-3)
    assert prism == pytest.approx(logistic(-0.5 / T), rel=1e-2)  # the y and z faces are only 2 away
    assert corner == pytest.approx(logistic(-2.5 / T), rel=1e-9)


@pytest.mark.parametrize("exponent", [2, 3])
def test_sphere_energy_matches_eq4(exponent):
    sphere = Sphere(center=np.array([7.0, 7.0, 7.0]), radius=1.5)
    model = model_of(sphere, sphere_exponent=exponent)
    points = [(7, 7, 7), (8.5, 7, 7), (7, 7, 10)]
    expected = []
    for point in points:
        u = 1.5**exponent - sum((p - 7.0) ** 2 for p in point)  # eq. (4)
        expected.append(logistic((u - 0.5) / T))  # eq. (5), sigma_o = 0.5
    np.testing.assert_allclose(model.collision_energy(points), expected, rtol=1e-12)


def test_cylinder_energy_matches_radial_and_cap_neurons():
    cylinder = Cylinder(base=np.array([2.0, 8.0, 0.0]), radius=1.0, height=8.0)
    model = model_of(cylinder)
    points = [(2, 8, 4), (3, 8, 4), (2, 8, 8), (3, 8, 8), (2, 11, 4)]
    expected = []
    for x, y, z in points:
        rho = math.hypot(x - 2, y - 8)
        neuron_sum = logistic((1 - rho) / T) + logistic(z / T) + logistic((8 - z) / T)
        expected.append(logistic((neuron_sum - 2.5) / T))
    np.testing.assert_allclose(model.collision_energy(points), expected, rtol=1e-12)
    # On the side surface half-way up: the radial neuron is 1/2, the caps ~1.
    assert model.collision_energy([(3, 8, 4)])[0] == pytest.approx(0.5, abs=1e-3)


def test_convex_tetrahedron_faces_and_energy():
    tetrahedron = ConvexPolytope(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float))
    s = 1 / math.sqrt(3)
    expected_faces = {(1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (-s, -s, -s, s)}
    faces = {tuple(np.round(row, 12) + 0.0) for row in tetrahedron.half_spaces()}
    assert faces == {tuple(np.round(row, 12) + 0.0) for row in expected_faces}
    centroid = (0.25, 0.25, 0.25)
    signed = [0.25, 0.25, 0.25, (1 - 0.75) * s]
    expected = logistic((sum(logistic(d / T) for d in signed) - 3.5) / T)
    assert model_of(tetrahedron).collision_energy(centroid)[0] == pytest.approx(expected, rel=1e-12)


def test_convex_merges_coplanar_hull_triangles():
    cube = ConvexPolytope(np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float))
    assert len(cube.half_spaces()) == 6  # qhull gives 12 triangles, i.e. 2 per face


def test_paper_straight_line_energy_is_13_18(scene_dir):
    scene = load_scene(scene_dir / "paper_single_cuboid.yaml")
    energy = scene.energy().evaluate(straight_line(scene.start, scene.goal, 100))
    assert energy.path_energy == pytest.approx(300 / 99, rel=1e-12)  # 99 segments of squared length 3 / 99^2 * 100
    assert energy.total_energy == pytest.approx(13.180, abs=0.01)


def test_path_energy_eq7_by_hand():
    assert path_energy([(0, 0, 0), (1, 2, 2), (1, 2, 5)]) == pytest.approx(9 + 9)


def reference_energy(point, obstacles, temperature=T, exponent=2):
    """A plain per-point, per-neuron loop over the shapes' own parameters."""
    total = 0.0
    for obstacle in obstacles:
        if obstacle.kind == "sphere":
            u = obstacle.radius**exponent - float(np.sum((np.asarray(point) - obstacle.center) ** 2))
            total += logistic((u - 0.5) / temperature)
        elif obstacle.kind == "cylinder":
            axial, radial = obstacle.axial_radial(np.asarray(point, dtype=float))
            neurons = [obstacle.radius - radial[0], axial[0], obstacle.height - axial[0]]
            total += logistic((sum(logistic(n / temperature) for n in neurons) - 2.5) / temperature)
        else:
            faces = obstacle.half_spaces()
            neuron_sum = sum(logistic((row[:3] @ point + row[3]) / temperature) for row in faces)
            total += logistic((neuron_sum - (len(faces) - 0.5)) / temperature)
    return total


MIXED = (
    Box(center=np.array([4.5, 3.0, 3.5]), size=np.array([3.0, 2.0, 7.0])),
    Box(center=np.array([6.0, 6.0, 2.0]), size=np.array([1.0, 2.0, 3.0]), rotation=np.array([0.9238795, 0.0, 0.3826834, 0.0])),
    Cylinder(base=np.array([2.0, 8.0, 0.0]), radius=1.0, height=8.0),
    Cylinder(base=np.array([8.0, 2.0, 1.0]), radius=0.5, height=3.0, rotation=np.array([0.7071068, 0.7071068, 0.0, 0.0])),
    Sphere(center=np.array([7.0, 7.0, 7.0]), radius=1.5),
    ConvexPolytope(np.array([[1, 1, 6], [3, 1, 6], [1, 3, 6], [1, 1, 9]], dtype=float)),
)
coordinates = st.floats(min_value=-2.0, max_value=12.0, allow_nan=False)


@given(arrays(np.float64, (7, 3), elements=coordinates))
def test_vectorised_energy_equals_per_point_loop(points):
    model = model_of(*MIXED)
    expected = [reference_energy(point, MIXED) for point in points]
    np.testing.assert_allclose(model.collision_energy(points), expected, rtol=1e-9, atol=1e-12)


@given(arrays(np.float64, (5, 3), elements=coordinates))
def test_compiled_kernel_equals_vectorised_model(points):
    model = model_of(*MIXED)
    # The compiled search's node energies (evaluate_path sums them) against the vectorised network, point by point.
    compiled = [evaluate_path([point, point], model.packed, model.params)[1] / 2 for point in points]
    np.testing.assert_allclose(compiled, model.collision_energy(points), rtol=1e-12, atol=1e-15)


@given(arrays(np.float64, (9, 3), elements=st.floats(min_value=-1e8, max_value=1e8, allow_nan=False)))
def test_energy_is_finite_and_non_negative_everywhere(points):
    energies = model_of(*MIXED).obstacle_energies(points)
    assert np.all(np.isfinite(energies))
    assert np.all(energies >= 0.0)
    assert np.all(energies < 1.0)  # each o_j is a logistic output


def test_length_scale_makes_mm_scene_match_metre_scene():
    metres = model_of(*MIXED)
    millimetres_obstacles = [
        Box(center=o.center * 1000, size=o.size * 1000, rotation=o.rotation) if o.kind == "box"
        else Cylinder(base=o.base * 1000, radius=o.radius * 1000, height=o.height * 1000, rotation=o.rotation)
        if o.kind == "cylinder"
        else Sphere(center=o.center * 1000, radius=o.radius * 1000) if o.kind == "sphere"
        else ConvexPolytope(o.vertices * 1000)
        for o in MIXED
    ]
    millimetres = model_of(*millimetres_obstacles, length_scale=1000.0)
    path = straight_line((0, 0, 0), (10, 10, 10), 50)
    a, b = metres.evaluate(path), millimetres.evaluate(path * 1000)
    np.testing.assert_allclose(b, a, rtol=1e-10)


def test_no_obstacles_gives_zero_collision_energy():
    model = model_of()
    assert model.obstacle_energies([(1, 2, 3)]).shape == (1, 0)
    assert model.evaluate(straight_line((0, 0, 0), (1, 1, 1), 5)).collision_energy == 0.0


@pytest.mark.parametrize(
    ("field", "value"),
    [("temperature", 0.0), ("collision_weight", -1.0), ("nodes", 2), ("sphere_exponent", 4), ("length_scale", float("nan"))],
)
def test_invalid_energy_parameters_are_refused(field, value):
    with pytest.raises(ValueError, match=f"invalid energy parameter {field}"):
        EnergyParams(**{field: value})
