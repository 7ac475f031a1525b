"""Scenes from the field's formats: a hand-written OMPL.app problem with its COLLADA world, and MoveIt .scene files."""

from pathlib import Path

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
    assert "1 body: 1 solid, 0 surfaces; 1 convex mesh piece" in capsys.readouterr().out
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


#: A COLLADA world written by hand: a tetrahedron with its corner at the origin and legs 1, 2 and 3 along x, y
#: and z, placed by its node at (10, 20, 30); UP_AXIS and METER are filled in per test.
HAND_WRITTEN_DAE = """<?xml version="1.0" encoding="UTF-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="METER" name="unit"/><up_axis>UP_AXIS</up_axis></asset>
  <library_geometries>
    <geometry id="tetrahedron"><mesh>
      <source id="positions"><float_array id="values" count="12">0 0 0 1 0 0 0 2 0 0 0 3</float_array>
        <technique_common><accessor source="#values" count="4" stride="3"><param name="X" type="float"/>
          <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
      <vertices id="vertices"><input semantic="POSITION" source="#positions"/></vertices>
      <triangles count="4"><input semantic="VERTEX" source="#vertices" offset="0"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="placed">
    <matrix>1 0 0 10 0 1 0 20 0 0 1 30 0 0 0 1</matrix><instance_geometry url="#tetrahedron"/>
  </node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
"""

#: The tetrahedron's corners in OMPL.app's frame, by hand: raw (10, 20, 30), (11, 20, 30), (10, 22, 30),
#: (10, 20, 33); Z_UP turned by (x, y, z) -> (x, z, -y); X_UP by (x, y, z) -> (-y, x, z); then the unit.
TURNED_CORNERS = {
    ("Z_UP", "1"): [[10, 30, -20], [11, 30, -20], [10, 30, -22], [10, 33, -20]],
    ("Y_UP", "1"): [[10, 20, 30], [11, 20, 30], [10, 22, 30], [10, 20, 33]],
    ("X_UP", "0.01"): [[-0.2, 0.1, 0.3], [-0.2, 0.11, 0.3], [-0.22, 0.1, 0.3], [-0.2, 0.1, 0.33]],
}


def _hand_written_problem(folder, up_axis, meter, cfg_text):
    (folder / "world.dae").write_text(HAND_WRITTEN_DAE.replace("UP_AXIS", up_axis).replace("METER", meter))
    (folder / "problem.cfg").write_text(cfg_text)
    return folder / "problem.cfg"


def _cfg(start, goal, volume=None):
    lines = ["[problem]", "world = world.dae", "robot = robot.dae"]
    lines += [f"{name}.{axis} = {value}" for name, point in (("start", start), ("goal", goal))
              for axis, value in zip("xyz", point)]
    if volume is not None:
        lines += [f"volume.{end}.{axis} = {value}" for end, corner in zip(("min", "max"), volume)
                  for axis, value in zip("xyz", corner)]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(("up_axis", "meter"), list(TURNED_CORNERS))
def test_a_collada_world_lands_where_assimp_puts_it(up_axis, meter, tmp_path, isolated_cache):
    """OMPL.app reads its worlds through assimp, which turns them to Y-up and applies the unit: the cfg's frame."""
    corners = np.array(TURNED_CORNERS[(up_axis, meter)], dtype=float)
    low, high = corners.min(axis=0), corners.max(axis=0)
    margin = high - low
    cfg = _hand_written_problem(tmp_path, up_axis, meter, _cfg(low - margin, high + margin,
                                                                (low - 2 * margin, high + 2 * margin)))
    out = tmp_path / "scene.yaml"
    assert main(["scene", "import", str(cfg), "--out", str(out)]) == 0
    scene = load_scene(out)
    vertices = scene.obstacles[0].mesh.vertices
    np.testing.assert_allclose(np.unique(vertices.round(9), axis=0), np.unique(corners.round(9), axis=0), atol=1e-9)
    assert f"{up_axis} turned to Y-up as assimp reads it" in yaml.safe_load(out.read_text())["description"]


def test_the_placement_agrees_with_assimp_itself(tmp_path, isolated_cache):
    """The assimp command-line tool (which the test extra's pinocchio brings) as an independent reading."""
    import shutil
    import subprocess
    import sys

    assimp = shutil.which("assimp", path=str(Path(sys.executable).parent)) or shutil.which("assimp")
    if assimp is None:
        pytest.skip("no assimp command here (the test extra's pin package brings one)")
    for (up_axis, meter), corners in TURNED_CORNERS.items():
        folder = tmp_path / f"{up_axis}_{meter}"
        folder.mkdir()
        cfg = _hand_written_problem(folder, up_axis, meter, _cfg([-99, -99, -99], [99, 99, 99]))
        subprocess.run([assimp, "export", str(folder / "world.dae"), str(folder / "assimp.obj")], check=True,
                       capture_output=True)
        by_assimp = np.array([[float(value) for value in line.split()[1:4]]
                              for line in (folder / "assimp.obj").read_text().splitlines() if line.startswith("v ")])
        scene = load_scene(_write(folder, importers_document(cfg, folder)))
        ours = scene.obstacles[0].mesh.vertices
        np.testing.assert_allclose(np.unique(by_assimp.round(5), axis=0), np.unique(ours.round(5), axis=0),
                                   atol=1e-5)  # assimp writes single precision
        np.testing.assert_allclose(np.unique(ours.round(9), axis=0), np.unique(np.round(corners, 9), axis=0))


def importers_document(cfg, folder):
    from sds_ompl.scene import importers

    return importers.import_ompl_app(cfg, folder)


def _write(folder, document):
    path = folder / "scene.yaml"
    path.write_text(yaml.safe_dump(document))
    return path


def test_without_a_volume_the_bounds_are_the_worlds_box_with_start_and_goal(tmp_path, isolated_cache):
    """As OMPL.app infers them (inferEnvironmentBounds, then the start and goal)."""
    cfg = _hand_written_problem(tmp_path, "Z_UP", "1", _cfg([10.5, 29, -21], [10.5, 34, -19]))
    document = importers_document(cfg, tmp_path)
    assert document["bounds"] == {"low": [10, 29, -22], "high": [11, 34, -19]}  # exactly: no 1e-15 from the turn
    assert "the cfg has no volume" in document["description"]
    assert document["name"] == "problem"  # the file's stem, where the cfg names none
    cfg.write_text(cfg.read_text().replace("[problem]\n", "[problem]\nname = easy env\n"))
    assert importers_document(cfg, tmp_path)["name"] == "easy_env"  # the cfg's own name, made a scene name


#: A solution path in the two forms OMPL.app ships (cubicles.path is printed, Easy.path is a matrix), SE(3).
SOLUTION_FORMS = {
    "matrix": lambda points: "".join(f"{x} {y} {z} 0 0 0 1\n" for x, y, z in points),
    "printed": lambda points: "".join(f"Compound state [\nRealVectorState [{x} {y} {z}]\nSO3State [0 0 0 1]\n]\n"
                                      for x, y, z in points),
}


@pytest.mark.parametrize("form", list(SOLUTION_FORMS))
def test_the_shipped_solution_path_of_a_z_up_problem_is_clear(form, tmp_path, isolated_cache, capsys):
    """A Z_UP wall between start and goal, and a solution path in OMPL.app's matrix form (SE(3): x y z and a
    quaternion a line) that goes over it in the cfg's frame: clear there, and through the wall if the world were
    left in the file's raw frame (as the importer placed it before)."""
    import trimesh

    # the wall in the cfg's frame: x in [4, 6], y (up) in [0, 5], z in [-10, 10]; raw (x, -z, y) before the turn
    wall = trimesh.creation.box(bounds=[[4.0, -10.0, 0.0], [6.0, 10.0, 5.0]])
    text = trimesh.exchange.dae.export_collada(wall)
    text = (text.decode() if isinstance(text, bytes) else text).replace("<up_axis>Y_UP</up_axis>",
                                                                        "<up_axis>Z_UP</up_axis>")
    (tmp_path / "world.dae").write_text(text)
    (tmp_path / "problem.cfg").write_text(_cfg([1, 2, 2], [9, 2, 2], ([0, -1, -11], [10, 8, 11])))
    (tmp_path / "problem.path").write_text(SOLUTION_FORMS[form]([(1, 2, 2), (3, 6, 2), (7, 6, 2), (9, 2, 2)]))
    out = tmp_path / "scene.yaml"
    assert main(["scene", "import", str(tmp_path / "problem.cfg"), "--out", str(out)]) == 0
    capsys.readouterr()
    assert main(["clearance", str(out), str(tmp_path / "problem.path"), "--json"]) == 0
    import json

    report = json.loads(capsys.readouterr().out)
    assert report["collision_free"] and report["min_clearance"] == pytest.approx(1.0, abs=1e-6)  # 1 over the top
    raw = yaml.safe_load(out.read_text())
    del raw["obstacles"][0]["rotation"]
    out.write_text(yaml.safe_dump(raw))
    assert main(["clearance", str(out), str(tmp_path / "problem.path"), "--json"]) == 3  # 3: the path collides
    assert not json.loads(capsys.readouterr().out)["collision_free"]


@pytest.mark.parametrize(("text", "message"), [
    ("[problem]\nworld = world.dae\n", r"problem\.cfg: \[problem\] start\.x: missing"),
    ("[problem]\nworld = nowhere.dae\n", r"\[problem\] world: cannot read mesh .*nowhere\.dae"),
    ("[other]\nx = 1\n", r"\[problem\]: missing"),
    ("no sections here\n", r"line 1: not an OMPL.app problem \(INI\) file: no \[section\] before"),
    (CFG.replace("goal.y = 9.5", "goal.y = north"), r"\[problem\] goal\.y: must be a number, got 'north'"),
    (CFG.replace("volume.max.y = 10\n", ""), r"\[problem\] volume\.max\.y: missing \(the cfg gives volume\.min\.x"),
], ids=["no start", "no world file", "no problem section", "not INI", "not a number", "part of a volume"])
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
    (lambda text: "This is a note about my robot cell, not a scene.\n", r"bad\.scene: line 1: not a MoveIt scene: it "
     r"ends without the closing '\.' line \(last line 'This is a note"),
    (lambda text: text.replace("\n.\n", "\n"), r"line 37: not a MoveIt scene: it ends without the closing '\.' line"),
    (lambda text: text + "more\n", r"line 39: not a MoveIt scene: text after the closing '\.': 'more'"),
], ids=["unknown shape", "short size", "bad triangle", "truncated", "prose", "no closing dot", "after the dot"])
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


@pytest.mark.parametrize(("text", "message"), [
    ("1 2 3\n4 5 6 7\n", r"line 2: a state of 4 numbers, the first line has 3"),
    ("1 2 3 4\n", r"line 1: a state of 4 numbers; expected 3 \(R\^3\) or 7"),
    ("1 2 3\n4 five 6\n", r"line 2: not a state of numbers separated by spaces: '4 five 6'"),
    ("1 2 3\n", r"a path needs at least 2 waypoints, got 1"),
    ("Compound state [\nRealVectorState [1 2]\nSO3State [0 0 0 1]\n]\n", r"line 2: a position of 3 numbers expected"),
    ("Compound state [\nSO3State [0 0 0 1]\n]\n", r"line 3: a compound state without a RealVectorState position"),
    ("Compound state [\nRealVectorState [1 2 3]\n", r"ends inside a compound state"),
    ("RealVectorState [1 2 3]\nhello\n", r"line 2: not a state as OMPL prints one: 'hello'"),
], ids=["ragged", "4 wide", "a word", "one state", "printed: 2 wide", "printed: no position", "printed: unclosed",
        "printed: a word"])
def test_a_bad_ompl_matrix_path_gets_one_line_and_exit_2(text, message, tmp_path, capsys):
    path = tmp_path / "bad.path"
    path.write_text(text)
    assert main(["clearance", str(Path(__file__).parents[1] / "scenes" / "paper_single_cuboid.yaml"),
                 str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "bad.path" in err
    import re

    assert re.search(message, err), err


def test_an_se3_matrix_path_reads_as_its_positions(tmp_path):
    from sds_ompl.files import read_waypoints

    path = tmp_path / "solution.path"
    path.write_text("270.0 160.0 -200.0 0.0 0.0 0.0 1.0\n\n268.039 160.556 -206.867 -0.03 0.05 0.05 0.997\n")
    assert read_waypoints(path) == [(270.0, 160.0, -200.0), (268.039, 160.556, -206.867)]
    path.write_text("1 2 3\n4 5 6\n")
    assert read_waypoints(path) == [(1.0, 2.0, 3.0), (4.0, 5.0, 6.0)]
    path.write_text("Geometric path with 2 states\nRealVectorState [1 2 3]\nRealVectorState [4 5 6]\n\n")
    assert read_waypoints(path) == [(1.0, 2.0, 3.0), (4.0, 5.0, 6.0)]


def test_the_shipped_moveit_scene_imports_and_plans(tmp_path, isolated_cache, capsys):
    """scenes/moveit/workcell.scene, shown whole in docs/scenes.md: a table, a post, a ball and a turned cone."""
    shipped = Path(__file__).parents[1] / "scenes" / "moveit" / "workcell.scene"
    assert shipped.read_text() in (Path(__file__).parents[1] / "docs" / "scenes.md").read_text().replace("\n    ", "\n")
    out = tmp_path / "workcell.yaml"
    assert main(["scene", "import", str(shipped), "--out", str(out), "--start", "0.3", "-0.5", "0.6",
                 "--goal", "0.9", "0.5", "0.6"]) == 0
    scene = load_scene(out)
    assert [obstacle.kind for obstacle in scene.obstacles] == ["box", "cylinder", "sphere", "convex"]
    np.testing.assert_allclose(scene.obstacles[1].base, [0.6, 0.0, 0.35])  # MoveIt's cylinders are centred
    cone = np.array(yaml.safe_load(out.read_text())["obstacles"][3]["vertices"])
    # the funnel's pose turns it 90 degrees about x: its axis (apex at +0.1 along z) now points along -y
    np.testing.assert_allclose(cone[-1], [0.75, -0.35, 0.5], atol=1e-12)
    capsys.readouterr()
    assert main(["plan", str(out), "--out", str(tmp_path / "path.csv")]) == 0
    assert "exact" in capsys.readouterr().out
