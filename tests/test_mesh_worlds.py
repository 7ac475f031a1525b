"""Mesh worlds: triangle soups split into bodies, open surfaces as walls, generated worlds planned without a false
exact path (judged by a segment-triangle test written here, not the package's)."""

import numpy as np
import pytest
import yaml

from sds_ompl.errors import MeshWarning
from sds_ompl.geometry.clearance import path_clearance
from sds_ompl.scene import load_scene
from sds_ompl.scene.mesh_worlds import MESH_WORLDS, mesh_world


def segments_cross_triangles(starts, ends, triangles, chunk=4096):
    """(s,) bool: whether each segment meets any triangle (Moller-Trumbore on the segment's parameter range,
    with the triangles' bounding boxes as a first cut; touching counts)."""
    starts, ends = np.atleast_2d(starts).astype(float), np.atleast_2d(ends).astype(float)
    low, high = triangles.min(axis=1), triangles.max(axis=1)
    crossed = np.zeros(len(starts), dtype=bool)
    for index, (start, end) in enumerate(zip(starts, ends)):
        near = np.flatnonzero(np.all(low <= np.maximum(start, end) + 1e-12, axis=1)
                              & np.all(high >= np.minimum(start, end) - 1e-12, axis=1))
        for block in np.array_split(near, max(1, len(near) // chunk)):
            a, b, c = triangles[block, 0], triangles[block, 1], triangles[block, 2]
            direction = end - start
            edge1, edge2 = b - a, c - a
            p = np.cross(direction, edge2)
            determinant = np.einsum("ij,ij->i", edge1, p)
            usable = np.abs(determinant) > 1e-14
            inverse = np.where(usable, 1.0 / np.where(usable, determinant, 1.0), 0.0)
            offset = start - a
            u = np.einsum("ij,ij->i", offset, p) * inverse
            q = np.cross(offset, edge1)
            v = (q @ direction) * inverse
            t = np.einsum("ij,ij->i", edge2, q) * inverse
            hit = usable & (u >= -1e-12) & (v >= -1e-12) & (u + v <= 1 + 1e-12) & (t >= -1e-12) & (t <= 1 + 1e-12)
            if hit.any():
                crossed[index] = True
                break
    return crossed


def write_scene(folder, mesh, name="world", low=(-5, -5, -5), high=(5, 5, 5), start=(-4, 0, 0), goal=(4, 0, 0)):
    mesh.export(folder / f"{name}.stl")
    document = {"name": name, "units": "m", "bounds": {"low": list(low), "high": list(high)},
                "start": list(start), "goal": list(goal), "obstacles": [{"type": "mesh", "file": f"{name}.stl"}]}
    (folder / f"{name}.yaml").write_text(yaml.safe_dump(document))
    return folder / f"{name}.yaml"


def test_the_segment_triangle_test_of_this_file_is_right():
    triangle = np.array([[[0.0, -1.0, -1.0], [0.0, 1.0, -1.0], [0.0, 0.0, 1.0]]])
    assert segments_cross_triangles([[-1, 0, 0]], [[1, 0, 0]], triangle)[0]  # through it
    assert not segments_cross_triangles([[-1, 0, 0]], [[-0.1, 0, 0]], triangle)[0]  # stops short
    assert not segments_cross_triangles([[-1, 0, 2]], [[1, 0, 2]], triangle)[0]  # passes above


@pytest.fixture
def wall_scene(tmp_path, isolated_cache):
    """A wall of two triangles, 6 x 6, across the straight line from start to goal."""
    import trimesh

    vertices = np.array([[0.0, -3.0, -3.0], [0.0, 3.0, -3.0], [0.0, 3.0, 3.0], [0.0, -3.0, 3.0]])
    wall = trimesh.Trimesh(vertices, [[0, 1, 2], [0, 2, 3]], process=False)
    return load_scene(write_scene(tmp_path, wall)), vertices[[[0, 1, 2], [0, 2, 3]]]


def test_a_wall_of_two_triangles_is_one_surface_and_a_segment_through_it_collides(wall_scene):
    scene, _ = wall_scene
    mesh = scene.obstacles[0]
    assert (mesh.solid_bodies, mesh.surface_bodies, len(mesh.pieces)) == (0, 1, 1)  # one convex patch: one slab
    assert "1 body: 0 solid, 1 surface; 1 convex mesh piece" in scene.summary()
    assert not path_clearance(scene, np.array([[-4.0, 0.0, 0.0], [4.0, 0.0, 0.0]])).collision_free
    beside = path_clearance(scene, np.array([[-4.0, 0.0, 4.0], [4.0, 0.0, 4.0]]))
    assert beside.collision_free and beside.min_clearance == pytest.approx(1.0, abs=1e-3)  # the wall's top edge


@pytest.mark.parametrize("planner", ["sds", "rrtconnect", "rrt"])
def test_no_exact_path_crosses_a_thin_wall(planner, wall_scene):
    from sds_ompl.query import plan

    scene, triangles = wall_scene
    report = plan(scene, planner, time_limit=5.0)
    assert report["status"] == "exact"
    path = np.asarray(report["path"])
    assert not segments_cross_triangles(path[:-1], path[1:], triangles).any()


def test_an_icosphere_is_one_piece_and_a_soup_of_300_boxes_300(tmp_path, isolated_cache):
    import trimesh

    sphere = load_scene(write_scene(tmp_path, trimesh.creation.icosphere(subdivisions=4, radius=2.0), "ball"))
    assert len(sphere.obstacles[0].pieces) == 1 and len(sphere.obstacles[0].mesh.faces) == 5120
    assert sphere.obstacles[0].pieces[0].half_spaces().shape == (5120, 4)  # no two facets of a sphere coplanar
    rng = np.random.default_rng(0)
    boxes = []
    for _ in range(300):
        box = trimesh.creation.box(extents=rng.uniform(0.2, 0.8, 3))
        box.apply_translation(rng.uniform(-10, 10, 3))
        boxes.append(box)
    soup = load_scene(write_scene(tmp_path, trimesh.util.concatenate(boxes), "soup", (-12,) * 3, (12,) * 3,
                                  (-11.5,) * 3, (11.5,) * 3))
    mesh = soup.obstacles[0]
    assert (mesh.solid_bodies, mesh.surface_bodies, len(mesh.pieces)) == (300, 0, 300)
    assert all(piece.half_spaces().shape == (6, 4) for piece in mesh.pieces)  # each box's 12 triangles: 6 faces


def test_the_pieces_of_closed_non_convex_bodies_hold_what_the_winding_number_calls_inside(tmp_path, isolated_cache):
    import trimesh
    from test_collision import winding_numbers

    from sds_ompl.planners.validity import CollisionWorld

    torus = trimesh.creation.torus(major_radius=2.0, minor_radius=0.8, major_sections=12, minor_sections=8)
    ring = trimesh.creation.annulus(r_min=1.0, r_max=2.0, height=2.0, sections=12)
    ring.apply_translation([0.0, 0.0, -3.5])
    scene = load_scene(write_scene(tmp_path, trimesh.util.concatenate([torus, ring]), "rings", (-5,) * 3, (5,) * 3,
                                   (-4.5,) * 3, (4.5,) * 3))
    mesh = scene.obstacles[0]
    assert (mesh.solid_bodies, mesh.surface_bodies) == (2, 0) and len(mesh.pieces) > 2
    points = np.random.default_rng(1).uniform(-4.5, 4.5, (30000, 3))
    inside = points[winding_numbers(points, mesh.mesh.triangles) > 0.5]
    world = CollisionWorld(scene, 0.0)
    assert len(inside) > 1000 and not any(world.point_valid(point) for point in inside)


def test_a_nearly_closed_body_is_a_surface_with_a_warning_naming_the_body(tmp_path, isolated_cache):
    import trimesh

    box = trimesh.creation.icosphere(subdivisions=2)
    open_box = trimesh.Trimesh(box.vertices, box.faces[1:], process=False)  # one triangle missing
    path = write_scene(tmp_path, open_box, "holed")
    with pytest.warns(MeshWarning, match=r"holed\.stl: body 0 \(319 triangles\) is open, with 0\.6 % of its edges on "
                                         r"holes: taken as a surface"):
        scene = load_scene(path)
    assert scene.obstacles[0].surface_bodies == 1


def test_scene_check_prints_the_warning_as_one_line(tmp_path, isolated_cache, capsys):
    import trimesh

    from sds_ompl.cli import main

    box = trimesh.creation.icosphere(subdivisions=2)
    path = write_scene(tmp_path, trimesh.Trimesh(box.vertices, box.faces[1:], process=False), "holed")
    assert main(["scene", "check", str(path)]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("sds-ompl: warning: ") and "taken as a surface" in err[0]


@pytest.mark.parametrize("kind", MESH_WORLDS)
def test_generated_worlds_plan_without_a_false_exact_path(kind, tmp_path, isolated_cache):
    import trimesh

    from sds_ompl.query import plan

    scene_path = mesh_world(kind, 1, tmp_path)
    scene = load_scene(scene_path)
    triangles = trimesh.load(scene_path.with_suffix(".stl"), force="mesh").triangles  # the file, not the scene's
    for planner in ("sds", "rrtconnect"):
        report = plan(scene, planner, time_limit=10.0)
        if report["status"] != "exact":
            continue
        path = np.asarray(report["path"])
        assert not segments_cross_triangles(path[:-1], path[1:], triangles).any(), planner


@pytest.mark.parametrize(("faces", "warned"), [
    ([[0, 1, 2], [0, 3, 1], [1, 3, 2], [0, 2, 3]], False),  # wound inside out: the same solid, no assumption
    ([[0, 2, 1], [0, 3, 1], [1, 2, 3], [0, 3, 2]], True),  # wound inconsistently: taken as solid, said so
], ids=["inside-out", "inconsistent"])
def test_a_tetrahedron_wound_badly_is_still_one_convex_piece(faces, warned, tmp_path, isolated_cache):
    import trimesh

    corners = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    path = write_scene(tmp_path, trimesh.Trimesh(corners, faces, process=False), "tetra")
    if warned:
        with pytest.warns(MeshWarning, match=r"body 0 is closed but wound inconsistently: taken as solid"):
            scene = load_scene(path)
    else:
        scene = load_scene(path)
    mesh = scene.obstacles[0]
    assert (mesh.solid_bodies, len(mesh.pieces)) == (1, 1)
    assert mesh.contains([[0.1, 0.1, 0.1]])[0] and not mesh.contains([[0.5, 0.5, 0.5]])[0]


def test_scene_world_writes_a_world_that_bench_runs_on(tmp_path, isolated_cache, capsys):
    from sds_ompl.cli import main

    assert main(["scene", "world", "office", "--seed", "2", "--out", str(tmp_path / "worlds")]) == 0
    assert "ok: office_2" in capsys.readouterr().out and (tmp_path / "worlds" / "office_2.stl").is_file()
    assert main(["bench", str(tmp_path / "worlds" / "office_2.yaml"), "--planners", "rrtconnect", "--runs", "1",
                 "--out", str(tmp_path / "results")]) == 0
    assert (tmp_path / "results" / "runs.csv").is_file()


@pytest.mark.parametrize(("faces", "pieces"), [
    ([[0, 1, 2], [0, 2, 3], [0, 2, 4]], 1),  # a triangle of no area (vertex 4 halfway along 0-2)
    ([[0, 1, 2], [0, 2, 3], [0, 1, 2]], 1),  # a repeated triangle
], ids=["no-area triangle", "repeated triangle"])
def test_degenerate_triangles_are_dropped(faces, pieces, tmp_path, isolated_cache):
    import trimesh

    vertices = np.array([[0.0, -3.0, -3.0], [0.0, 3.0, -3.0], [0.0, 3.0, 3.0], [0.0, -3.0, 3.0], [0.0, 0.0, 0.0]])
    scene = load_scene(write_scene(tmp_path, trimesh.Trimesh(vertices, faces, process=False)))
    assert len(scene.obstacles[0].pieces) == pieces
    assert not path_clearance(scene, np.array([[-4.0, 0.0, 0.0], [4.0, 0.0, 0.0]])).collision_free


def test_a_flat_closed_body_is_a_surface_and_a_damaged_cache_is_recomputed(tmp_path, isolated_cache):
    import trimesh

    square = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])
    flat = trimesh.Trimesh(square, [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]], process=False)
    path = write_scene(tmp_path, flat, "flat")
    with pytest.warns(MeshWarning, match=r"body 0 is closed but flat \(no volume\): taken as a surface"):
        first = load_scene(path)
    assert (first.obstacles[0].solid_bodies, first.obstacles[0].surface_bodies) == (0, 1)
    for cache_file in isolated_cache.glob("*.npz"):
        cache_file.write_bytes(cache_file.read_bytes()[:50])  # a writer killed half-way, a full disk
    with pytest.warns(MeshWarning, match="flat"):
        again = load_scene(path)
    assert len(again.obstacles[0].pieces) == len(first.obstacles[0].pieces)
