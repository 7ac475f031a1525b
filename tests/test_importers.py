"""Scenes from the field's formats: a hand-written OMPL.app problem with its COLLADA world, and MoveIt .scene files."""

import numpy as np
import pytest
import yaml

from sds_ompl.cli import main
from sds_ompl.scene import load_scene

CFG = """[problem]
robot = robot.dae
world = world.dae
start.x = 0.5
start.y = 0.5
start.z = 0.5
start.theta = 0
start.axis.x = 0
start.axis.y = 0
start.axis.z = 1
goal.x = 9.5
goal.y = 9.5
goal.z = 9.5
volume.min.x = 0
volume.min.y = 0
volume.min.z = 0
volume.max.x = 10
volume.max.y = 10
volume.max.z = 10

[benchmark]
time_limit = 10
"""


@pytest.fixture
def ompl_app_problem(tmp_path, isolated_cache):
    """A cfg and a Y-up COLLADA world: a 1 x 2 x 3 box at (5, 6, 7) in the file's raw frame."""
    import trimesh

    box = trimesh.creation.box(extents=[1.0, 2.0, 3.0])
    box.apply_translation([5.0, 6.0, 7.0])
    text = trimesh.exchange.dae.export_collada(box)
    text = text.decode() if isinstance(text, bytes) else text
    assert "<up_axis>Y_UP</up_axis>" in text
    (tmp_path / "world.dae").write_text(text)
    (tmp_path / "problem.cfg").write_text(CFG)
    return tmp_path


def test_an_ompl_app_problem_becomes_a_scene_in_the_cfgs_frame(ompl_app_problem, capsys):
    out = ompl_app_problem / "scene.yaml"
    assert main(["scene", "import", str(ompl_app_problem / "problem.cfg"), "--out", str(out)]) == 0
    assert "1 bodies: 1 solid, 0 surfaces; 1 convex mesh pieces" in capsys.readouterr().out
    scene = load_scene(out)
    np.testing.assert_allclose(scene.start, [0.5, 0.5, 0.5])
    np.testing.assert_allclose(scene.goal, [9.5, 9.5, 9.5])
    np.testing.assert_allclose([scene.low, scene.high], [[0, 0, 0], [10, 10, 10]])
    world = scene.obstacles[0].mesh.bounds
    np.testing.assert_allclose(world, [[4.5, 5.0, 5.5], [5.5, 7.0, 8.5]], atol=1e-9)  # the raw frame
    assert np.all(world[0] >= scene.low) and np.all(world[1] <= scene.high)  # the volume contains the world
    assert "planned as a point" in yaml.safe_load(out.read_text())["description"]


def test_a_world_that_trimesh_turns_to_z_up_is_turned_back(ompl_app_problem, monkeypatch):
    from sds_ompl.geometry import meshes
    from sds_ompl.scene import importers

    real = meshes.load_mesh_file

    def turned_reading(path):  # what earlier trimesh versions returned for a Y-up file: (x, y, z) -> (x, -z, y)
        mesh = real(path)
        mesh.apply_transform([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
        return mesh

    monkeypatch.setattr(meshes, "load_mesh_file", turned_reading)
    document = importers.import_ompl_app(ompl_app_problem / "problem.cfg", ompl_app_problem)
    assert document["obstacles"][0]["rotation"] == pytest.approx(list(importers.YUP_TO_RAW))


@pytest.mark.parametrize(("text", "message"), [
    ("[problem]\nworld = world.dae\n", r"problem\.cfg: \[problem\] start\.x: missing"),
    ("[problem]\nworld = nowhere.dae\n", r"\[problem\] world: cannot read mesh .*nowhere\.dae"),
    ("[other]\nx = 1\n", r"\[problem\]: missing"),
    ("no sections here\n", r"line 1: not an OMPL.app problem \(INI\) file: no \[section\] before"),
    (CFG.replace("goal.y = 9.5", "goal.y = north"), r"\[problem\] goal\.y: must be a number, got 'north'"),
], ids=["no start", "no world file", "no problem section", "not INI", "not a number"])
def test_a_malformed_cfg_gets_one_line_and_exit_2(text, message, ompl_app_problem, capsys):
    (ompl_app_problem / "problem.cfg").write_text(text)
    out = ompl_app_problem / "scene.yaml"
    assert main(["scene", "import", str(ompl_app_problem / "problem.cfg"), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("sds-ompl: error: ")
    import re

    assert re.search(message, err), err
    assert not out.exists()


MOVEIT_SCENE = """shelf
* table
1
box
1.0 2.0 0.1
0.5 0.0 0.4
0 0 0 1
0.5 0.5 0.5 1
* post
0.0 0.0 0.0
0 0 0.7071067811865476 0.7071067811865476
2
cylinder
0.05 0.8
1.0 0.0 0.4
0 0 0 1
0 0 0 1
sphere
0.1
1.0 0.5 0.9
0 0 0 1
0 0 0 1
* wedge
1
mesh
4 4
0 0 0
0.2 0 0
0 0.2 0
0 0 0.2
0 2 1
0 1 3
1 2 3
0 3 2
-0.5 -0.5 0.0
0 0 0 1
0 0 0 1
.
"""


def test_a_moveit_scene_becomes_a_scene(tmp_path, isolated_cache, capsys):
    (tmp_path / "shelf.scene").write_text(MOVEIT_SCENE)
    out = tmp_path / "shelf.yaml"
    assert main(["scene", "import", str(tmp_path / "shelf.scene"), "--out", str(out), "--start", "-1", "-1", "1",
                 "--goal", "1.5", "1", "1"]) == 0
    assert "4 obstacles: 1 box, 1 cylinder, 1 sphere, 1 mesh" in capsys.readouterr().out
    scene = load_scene(out)
    box, cylinder, sphere, wedge = scene.obstacles
    np.testing.assert_allclose(box.center, [0.5, 0.0, 0.4])
    np.testing.assert_allclose(box.size, [1.0, 2.0, 0.1])
    # the post's object pose turns it 90 degrees about z: the cylinder's (1, 0, 0.4) goes to (0, 1, 0.4)
    np.testing.assert_allclose(cylinder.center, [0.0, 1.0, 0.4], atol=1e-12)
    assert cylinder.radius == 0.05 and cylinder.height == pytest.approx(0.8)
    np.testing.assert_allclose(sphere.center, [-0.5, 1.0, 0.9], atol=1e-12)
    np.testing.assert_allclose(wedge.mesh.bounds, [[-0.5, -0.5, 0.0], [-0.3, -0.3, 0.2]], atol=1e-6)
    assert (tmp_path / "shelf_wedge_0.stl").is_file()
    assert np.all(scene.low <= [-1, -1, 0.0]) and np.all(scene.high >= [1.5, 1.0, 1.0])


@pytest.mark.parametrize(("edit", "message"), [
    (lambda text: text.replace("box\n", "pyramid\n", 1), r"line 4: table, shape 0: unknown shape type 'pyramid'"),
    (lambda text: text.replace("1.0 2.0 0.1", "1.0 2.0"), r"line 5: table, shape 0: box size: expected 3"),
    (lambda text: text.replace("0 2 1\n", "0 2 9\n"), r"wedge, shape 0: a triangle names a missing vertex"),
    (lambda text: "\n".join(text.splitlines()[:5]), r"ends early: expected table, shape 0: position"),
], ids=["unknown shape", "short size", "bad triangle", "truncated"])
def test_a_malformed_moveit_scene_gets_one_line_and_exit_2(edit, message, tmp_path, capsys):
    import re

    (tmp_path / "bad.scene").write_text(edit(MOVEIT_SCENE))
    out = tmp_path / "bad.yaml"
    assert main(["scene", "import", str(tmp_path / "bad.scene"), "--out", str(out), "--start", "0", "0", "0",
                 "--goal", "1", "1", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and re.search(message, err), err
    assert not out.exists() and not list(tmp_path.glob("*.stl"))


def test_a_moveit_scene_needs_a_start_and_goal(tmp_path, capsys):
    (tmp_path / "shelf.scene").write_text(MOVEIT_SCENE)
    assert main(["scene", "import", str(tmp_path / "shelf.scene"), "--out", str(tmp_path / "s.yaml")]) == 2
    assert "give --start X Y Z and --goal X Y Z" in capsys.readouterr().err


def test_newer_moveit_subframes_are_read_past(tmp_path, isolated_cache, capsys):
    """MoveIt's writer ends each object with its subframes: a count, then a name, position and quaternion each."""
    text = MOVEIT_SCENE.replace("0.5 0.5 0.5 1\n* post", "0.5 0.5 0.5 1\n0\n* post").replace(
        "0 0 0 1\n* wedge", "0 0 0 1\n1\ntop\n0 0 0.8\n0 0 0 1\n* wedge")
    (tmp_path / "shelf.scene").write_text(text)
    assert main(["scene", "import", str(tmp_path / "shelf.scene"), "--out", str(tmp_path / "shelf.yaml"),
                 "--start", "-1", "-1", "1", "--goal", "1.5", "1", "1"]) == 0
    assert "4 obstacles: 1 box, 1 cylinder, 1 sphere, 1 mesh" in capsys.readouterr().out


def test_an_import_error_names_the_input_file_and_a_cfg_line(ompl_app_problem, capsys):
    (ompl_app_problem / "problem.cfg").write_text(CFG.replace("start.x = 0.5", "start.x = 5.0").replace(
        "start.y = 0.5", "start.y = 6.0").replace("start.z = 0.5", "start.z = 7.0"))  # inside the box
    out = ompl_app_problem / "scene.yaml"
    assert main(["scene", "import", str(ompl_app_problem / "problem.cfg"), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "problem.cfg: the imported scene's start:" in err and "scene.yaml" not in err and not out.exists()
    (ompl_app_problem / "problem.cfg").write_text(CFG.replace("start.z = 0.5", "start.z 0.5"))
    assert main(["scene", "import", str(ompl_app_problem / "problem.cfg"), "--out", str(out)]) == 2
    assert "problem.cfg: line 6: not an INI line ('key = value'): start.z 0.5" in capsys.readouterr().err


def test_matrix_to_quaternion_round_trips_random_rotations():
    from sds_ompl.geometry.transforms import matrix_to_quaternion, quaternion_to_matrix

    rng = np.random.default_rng(4)
    quaternions = rng.normal(size=(500, 4))
    quaternions[:4] = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]  # each branch of the method
    for quaternion in quaternions / np.linalg.norm(quaternions, axis=1, keepdims=True):
        expected = quaternion if quaternion[0] >= 0 else -quaternion
        np.testing.assert_allclose(matrix_to_quaternion(quaternion_to_matrix(quaternion)), expected, atol=1e-12)
