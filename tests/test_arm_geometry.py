"""The arm's links are the maker's meshes: the shipped convex pieces hold them, and distances from the pieces
agree with an independent library (pinocchio's kinematics, coal on the full-resolution meshes)."""

import numpy as np
import pytest

from sds_ompl.geometry.shapes import Sphere
from sds_ompl.robots import RV2F, check_path, link_clearances
from sds_ompl.robots.link_model import MAKER_MESH_LINKS

ROBOT = RV2F()
MESHES = RV2F.urdf_path().parent / "meshes"
#: How much nearer than the real link the pieces may be (mm), on the agreement test's 1,045 distances: measured
#: median 0.00, 99th percentile 1.76, worst 2.23 mm (the base).
CONSERVATIVE_BY_AT_MOST = 3.0
#: Two GJK answers on the same surface point differ by this much (mm): coal's default tolerance, in metres for
#: the full meshes and in millimetres for the pieces.
GJK_AGREEMENT = 1e-3


@pytest.fixture(scope="module")
def full_meshes():
    """link name -> trimesh.Trimesh of the maker's full-resolution mesh, in mm."""
    import trimesh

    meshes = {}
    for link in MAKER_MESH_LINKS:
        mesh = trimesh.load(MESHES / f"{link}.STL", force="mesh")
        mesh.apply_scale(1000.0)
        meshes[link] = mesh
    return meshes


@pytest.fixture(scope="module")
def pinocchio_arm():
    """pinocchio's model and collision geometry of the shipped URDF, the meshes loaded as coal BVH models."""
    pinocchio = pytest.importorskip("pinocchio")
    path = RV2F.urdf_path()
    model = pinocchio.buildModelFromUrdf(str(path))
    geometry = pinocchio.buildGeomFromUrdf(model, str(path), pinocchio.GeometryType.COLLISION,
                                           package_dirs=[str(path.parent)])
    return pinocchio, model, geometry


def _inside_hull(points, hull_points, tolerance):
    from scipy.spatial import ConvexHull

    planes = ConvexHull(hull_points).equations
    return np.all(points @ planes[:, :3].T + planes[:, 3] <= tolerance, axis=1)


@pytest.mark.parametrize("link", MAKER_MESH_LINKS)
def test_every_vertex_of_the_full_mesh_lies_in_the_shipped_pieces(link, full_meshes):
    pieces = ROBOT.geometry.links[MAKER_MESH_LINKS.index(link)].points
    vertices = np.asarray(full_meshes[link].vertices)
    held = np.zeros(len(vertices), dtype=bool)
    for piece in pieces:
        near = ~held & np.all(vertices >= piece.min(axis=0) - 1e-6, axis=1) & \
            np.all(vertices <= piece.max(axis=0) + 1e-6, axis=1)
        held[near] = _inside_hull(vertices[near], piece, 1e-6)
    assert held.all(), f"{(~held).sum()} of {len(vertices)} vertices of the {link} lie outside its pieces"


def test_the_shipped_urdf_names_the_meshes_and_loads_in_pinocchio(pinocchio_arm):
    _, model, geometry = pinocchio_arm
    assert model.nq == 6
    names = [obj.name for obj in geometry.geometryObjects]
    assert names == [f"rv2fr_{link}_0" for link in MAKER_MESH_LINKS]
    for obj in geometry.geometryObjects:
        assert obj.meshPath.endswith(".STL") and obj.geometry.num_tris > 0


def _random_obstacles(rng, poses, count):
    """Balls near the arm: centres 5-150 mm off a random vertex of a random link's pieces (mm)."""
    balls = []
    for _ in range(count):
        link = int(rng.integers(len(MAKER_MESH_LINKS)))
        points = np.concatenate(ROBOT.geometry.links[link].points)
        anchor = poses[link, :3, :3] @ points[rng.integers(len(points))] + poses[link, :3, 3]
        direction = rng.normal(size=3)
        radius = float(rng.uniform(5.0, 60.0))
        balls.append(Sphere(tuple(anchor + direction / np.linalg.norm(direction) * (radius + rng.uniform(5, 150))),
                            radius))
    return balls


def test_distances_agree_with_coal_on_the_full_meshes_posed_by_pinocchio(pinocchio_arm):
    import coal

    pinocchio, model, geometry = pinocchio_arm
    data, geometry_data = model.createData(), geometry.createData()
    rng = np.random.default_rng(11)
    request, result = coal.DistanceRequest(), coal.DistanceResult()
    compared, gaps, worst_link = 0, [], []
    objects = {obj.name.removeprefix("rv2fr_").rsplit("_", 1)[0]: k for k, obj in enumerate(geometry.geometryObjects)}
    for q in rng.uniform(ROBOT.lower, ROBOT.upper, (200, 6)):
        pinocchio.updateGeometryPlacements(model, data, geometry, geometry_data, q)
        poses = ROBOT.link_poses(q)
        balls = _random_obstacles(rng, poses, 3)
        ours = link_clearances(ROBOT, balls, q)  # (7,)
        for index, link in enumerate(MAKER_MESH_LINKS):
            obj = objects[link]
            placement = geometry_data.oMg[obj]
            mesh_pose = coal.Transform3s(placement.rotation, placement.translation)
            real = np.inf
            for ball in balls:
                result.clear()
                sphere = coal.Sphere(ball.radius / 1000.0)
                at = coal.Transform3s(np.eye(3), np.asarray(ball.center) / 1000.0)
                real = min(real, 1000.0 * coal.distance(geometry.geometryObjects[obj].geometry, mesh_pose, sphere, at,
                                                        request, result))
            if real <= 0:  # the ball meets the hollow mesh: its distance says nothing; ours must say collision
                assert ours[index] <= 1e-6
                continue
            assert ours[index] <= real + GJK_AGREEMENT, f"{link}: the pieces are farther than the real link"
            if ours[index] <= 0:  # inside the pieces: inside the solid (the hollow mesh's distance is then
                continue          # positive), or in a hollow that a piece fills: collision, conservatively
            gaps.append(real - ours[index])
            worst_link.append(link)
            compared += 1
    assert compared > 1000
    print(f"{compared} distances: the pieces nearer than the real link by median {np.median(gaps):.3f} mm, "
          f"99th percentile {np.percentile(gaps, 99):.2f}, worst {max(gaps):.2f} ({worst_link[int(np.argmax(gaps))]})")
    assert max(gaps) <= CONSERVATIVE_BY_AT_MOST, f"worst {max(gaps):.2f} mm, 99th percentile {np.percentile(gaps, 99):.2f}"


def test_coal_is_right_outside_a_slanted_face():
    import coal

    from sds_ompl.geometry.coal_shapes import coal_convex

    corner = coal_convex([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    at = coal.Transform3s(np.eye(3), np.full(3, 2.0 / 3.0))
    distance = coal.distance(corner, coal.Transform3s(), coal.Sphere(0.1), at, coal.DistanceRequest(),
                             coal.DistanceResult())
    assert distance == pytest.approx((2.0 - 1.0) / np.sqrt(3.0) - 0.1, abs=1e-9)  # by hand: the face x+y+z=1


@pytest.mark.parametrize("link", MAKER_MESH_LINKS)
def test_a_ball_one_millimetre_inside_a_real_link_fails_the_check(link, full_meshes):
    q = np.radians([20.0, 30.0, 90.0, 10.0, 40.0, 0.0])
    pose = ROBOT.fk(q)
    index = MAKER_MESH_LINKS.index(link)
    link2base = ROBOT.link_poses(q)[index]
    mesh = full_meshes[link]
    vertex = int(np.argmax(mesh.vertices @ np.array([0.3, 1.0, 0.2])))  # a vertex on the outside, seen from +y
    normal = mesh.vertex_normals[vertex]
    inside = link2base[:3, :3] @ (mesh.vertices[vertex] - 1.0 * normal) + link2base[:3, 3]
    ball = Sphere(tuple(inside), 2.0)
    check = check_path(ROBOT, [ball], [pose[:3, 3]], orientation=pose[:3, :3], start_q=q)
    np.testing.assert_allclose(check.joints[0], q, atol=1e-9)
    assert not check.feasible and check.link_collision
    assert check.reason.startswith("the ") and "collides with an obstacle" in check.reason
    assert link_clearances(ROBOT, [ball], q)[index] < 0  # and it is this link that meets it


def test_a_ball_17_mm_clear_of_every_link_passes(pinocchio_arm):
    import coal

    pinocchio, model, geometry = pinocchio_arm
    data, geometry_data = model.createData(), geometry.createData()
    q = np.radians([20.0, 30.0, 90.0, 10.0, 40.0, 0.0])
    pinocchio.updateGeometryPlacements(model, data, geometry, geometry_data, q)
    pose = ROBOT.fk(q)
    rng = np.random.default_rng(5)
    passed = 0
    for _ in range(20):
        # a ball whose nearest point on the real arm is 17 mm away: walk in from far off (so it stays outside
        # the solid, where the hollow meshes' distances mean clearance), then bisect the step that crossed 17 mm
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        target = ROBOT.link_poses(q)[int(rng.integers(2, 6)), :3, 3]
        radius = 10.0

        def real_clearance(along, target=target, direction=direction, radius=radius):
            at = coal.Transform3s(np.eye(3), (target + along * direction) / 1000.0)
            return min(1000.0 * coal.distance(obj.geometry, coal.Transform3s(place.rotation, place.translation),
                                              coal.Sphere(radius / 1000.0), at, coal.DistanceRequest(),
                                              coal.DistanceResult())
                       for obj, place in zip(geometry.geometryObjects, geometry_data.oMg))

        high = 800.0
        while high > 0 and real_clearance(high - 5.0) >= 17.0:
            high -= 5.0
        low = high - 5.0
        for _ in range(30):
            middle = 0.5 * (low + high)
            low, high = (middle, high) if real_clearance(middle) < 17.0 else (low, middle)
        center, real = target + high * direction, real_clearance(high)
        if not 16.9 < real < 17.1:
            continue
        check = check_path(ROBOT, [Sphere(tuple(center), radius)], [pose[:3, 3]], orientation=pose[:3, :3],
                           start_q=q)
        assert check.feasible, check.reason
        assert 0 < check.min_link_clearance <= 17.0 + 1e-6
        passed += 1
    assert passed >= 10
