"""Scene files: every shipped scene loads; bad input is named by file and field."""

import re
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from conftest import SCENES

from sds_ompl.core.paths import straight_line
from sds_ompl.errors import SceneError
from sds_ompl.geometry.shapes import Box
from sds_ompl.scene import load_scene, scene_from_dict, scene_schema

SHIPPED = sorted(SCENES.glob("*.yaml"))
MESH_SCENES = [path for path in SHIPPED if path.name.startswith("mesh_")]

VALID = """\
name: test_scene
units: m
bounds: {low: [0, 0, 0], high: [10, 10, 10]}
start: [0, 0, 0]
goal: [10, 10, 10]
obstacles:
  - {type: box, min: [3, 3, 0], max: [8, 8, 8]}
"""


def test_shipped_scenes_include_the_paper_and_mesh_scenes():
    names = {path.stem for path in SHIPPED}
    assert {"paper_single_cuboid", "paper_multi_obstacle", "paper_rv2f_cylinder", "paper_figure2_cuboid"} <= names
    assert len(MESH_SCENES) >= 2


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_scene_loads(path):
    scene = load_scene(path)
    assert scene.name == path.stem
    assert scene.units in ("m", "mm")
    assert np.all(scene.low < scene.high)
    assert not any(obstacle.contains(scene.start)[0] or obstacle.contains(scene.goal)[0] for obstacle in scene.obstacles)


def test_units_are_kept_not_converted(shipped_scene):
    scene = shipped_scene("paper_rv2f_cylinder")
    assert scene.units == "mm"
    np.testing.assert_array_equal(scene.start, [150, -50, 170])
    assert scene.obstacles[0].radius == 20


@pytest.mark.parametrize("path", MESH_SCENES, ids=lambda p: p.stem)
def test_mesh_scene_energy_is_the_same_with_and_without_cache(path, tmp_path, isolated_cache):
    # A copy of the scene and mesh without the shipped cache beside it: the first load decomposes and
    # writes the user cache, the second reads it, and a load with the cache off decomposes again.
    copy = tmp_path / "scene"
    shutil.copytree(SCENES, copy, ignore=shutil.ignore_patterns("*.convex.npz"))
    uncached = load_scene(copy / path.name, use_mesh_cache=False)
    first = load_scene(copy / path.name)
    assert len(list(isolated_cache.glob("*.convex.npz"))) == 1
    cached = load_scene(copy / path.name)
    shipped = load_scene(path)
    line = straight_line(shipped.start, shipped.goal, 100)
    reference = uncached.energy().evaluate(line)
    for scene in (first, cached, shipped):
        np.testing.assert_allclose(scene.energy().evaluate(line), reference, rtol=1e-12)


def test_corrupt_cache_is_ignored(tmp_path, isolated_cache):
    copy = tmp_path / "scene"
    shutil.copytree(SCENES, copy)
    (copy / "meshes" / "arch.stl.convex.npz").write_bytes(b"not an archive")
    mesh = load_scene(copy / "mesh_arch.yaml").obstacles[0]
    assert len(mesh.pieces) == len(load_scene(SCENES / "mesh_arch.yaml").obstacles[0].pieces)


def test_cache_is_keyed_by_mesh_file_contents(tmp_path, isolated_cache):
    import trimesh

    copy = tmp_path / "scene"
    shutil.copytree(SCENES, copy)  # with the shipped 3-piece cache of the arch beside the mesh
    replacement = trimesh.creation.box(extents=[1, 1, 1])
    replacement.apply_translation([5, 5, 5])
    replacement.export(copy / "meshes" / "arch.stl")
    mesh = load_scene(copy / "mesh_arch.yaml").obstacles[0]
    assert len(mesh.pieces) == 1  # the stale cache of the old file was not used
    np.testing.assert_allclose(mesh.pieces[0].hull_vertices.min(axis=0), [4.5, 4.5, 4.5])


def test_non_convex_mesh_is_split_and_its_inside_is_solid():
    arch = load_scene(SCENES / "mesh_arch.yaml").obstacles[0]
    assert not arch.mesh.is_convex
    assert len(arch.pieces) >= 3
    # In the beam, in a leg, and in the tunnel under the beam.
    inside = arch.contains([(5.0, 5.0, 6.0), (2.5, 5.0, 1.0), (5.0, 5.0, 2.0)])
    np.testing.assert_array_equal(inside, [True, True, False])


def test_mesh_transform_is_applied():
    trap = load_scene(SCENES / "mesh_corner_trap.yaml").obstacles[0]
    np.testing.assert_allclose(trap.mesh.bounds, [[4, 4, 4], [8, 8, 8]], atol=1e-9)


def test_rotated_box_contains():
    quarter_turn_about_z = np.array([np.cos(np.pi / 8), 0, 0, np.sin(np.pi / 8)])  # 45 degrees
    box = Box(center=np.zeros(3), size=np.array([2.0, 2.0, 2.0]), rotation=quarter_turn_about_z)
    # (1.3, 0, 0) lies beyond the unrotated face x = 1 but inside the rotated box (half-diagonal sqrt 2).
    np.testing.assert_array_equal(box.contains([(1.3, 0, 0), (0.9, 0.9, 0)]), [True, False])


def test_empty_obstacle_list_is_fine():
    scene = scene_from_dict({**_valid_dict(), "obstacles": []})
    assert scene.obstacles == ()
    assert "no obstacles" in scene.summary()


def test_schema_is_a_json_schema_with_the_obstacle_types():
    schema = scene_schema()
    assert schema["$schema"].endswith("2020-12/schema")
    assert set(schema["$defs"]["obstacle"]["properties"]["type"]["enum"]) == {"box", "sphere", "cylinder", "convex", "mesh"}


def _valid_dict():
    import yaml

    return yaml.safe_load(VALID)


BAD_SCENES = {
    "malformed-yaml": ("name: [unclosed\n", "", "malformed YAML"),
    "not-a-mapping": ("- 1\n- 2\n", "", "must be a YAML mapping"),
    "missing-field": (VALID.replace("goal: [10, 10, 10]\n", ""), "", "'goal' is a required property"),
    "unknown-type": (VALID.replace("type: box, min: [3, 3, 0], max: [8, 8, 8]", "type: pyramid, apex: [1, 1, 1]"),
                     "obstacles[0].type", "unknown obstacle type 'pyramid'"),
    "zero-radius": (VALID + "  - {type: sphere, center: [5, 5, 9], radius: 0}\n", "obstacles[1].radius", "must be > 0"),
    "negative-radius": (VALID + "  - {type: cylinder, base: [1, 8, 0], radius: -1, height: 2}\n",
                        "obstacles[1].radius", "must be > 0"),
    "zero-size": (VALID + "  - {type: box, center: [1, 8, 1], size: [1, 0, 1]}\n", "obstacles[1].size[1]", "must be > 0"),
    "nan": (VALID.replace("start: [0, 0, 0]", "start: [0, .nan, 0]"), "start[1]", "must be a finite number"),
    "infinity": (VALID + "  - {type: sphere, center: [5, 5, 9], radius: .inf}\n", "obstacles[1].radius",
                 "must be a finite number"),
    "start-outside-bounds": (VALID.replace("start: [0, 0, 0]", "start: [-1, 0, 0]"), "start", "outside the bounds"),
    "goal-inside-obstacle": (VALID.replace("goal: [10, 10, 10]", "goal: [5, 5, 5]"), "goal", "inside obstacles[0]"),
    "low-above-high": (VALID.replace("low: [0, 0, 0]", "low: [0, 20, 0]"), "bounds.high", "must be > bounds.low"),
    "box-max-below-min": (VALID.replace("max: [8, 8, 8]", "max: [8, 2, 8]"), "obstacles[0].max", "must be > min"),
    "box-mixed-forms": (VALID.replace("max: [8, 8, 8]", "max: [8, 8, 8], size: [1, 1, 1]"), "obstacles[0]",
                        "either min and max, or center and size"),
    "bad-units": (VALID.replace("units: m", "units: ft"), "units", "is not one of"),
    "unknown-field": (VALID.replace("name: test_scene", "name: test_scene\ncolour: red"), "", "unknown field"),
    "non-unit-quaternion": (VALID + "  - {type: box, center: [1, 8, 1], size: [1, 1, 1], rotation: [2, 0, 0, 0]}\n",
                            "obstacles[1].rotation", "unit quaternion"),
    "flat-convex": (VALID + "  - {type: convex, vertices: [[0, 5, 5], [1, 5, 5], [0, 6, 5], [1, 6, 5]]}\n",
                    "obstacles[1].vertices", "do not span a 3D volume"),
    "missing-mesh": (VALID + "  - {type: mesh, file: meshes/nowhere.stl}\n", "obstacles[1].file", "cannot read mesh"),
    "unreadable-mesh": (VALID + "  - {type: mesh, file: garbage.stl}\n", "obstacles[1].file", "cannot read mesh"),
}


@pytest.fixture(params=sorted(BAD_SCENES), ids=str)
def bad_scene(request, tmp_path):
    text, field, message = BAD_SCENES[request.param]
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    (tmp_path / "garbage.stl").write_bytes(b"\x00\x01 this is not a mesh at all")
    return path, field, message


def test_bad_scene_raises_scene_error_naming_file_and_field(bad_scene):
    path, field, message = bad_scene
    with pytest.raises(SceneError, match=re.escape(message)) as caught:
        load_scene(path)
    assert caught.value.source == str(path)
    assert caught.value.field == field


def test_bad_scene_check_exits_2_without_traceback(bad_scene, capsys):
    from sds_ompl.cli import main

    path, field, message = bad_scene
    assert main(["scene", "check", str(path)]) == 2
    captured = capsys.readouterr()
    assert str(path) in captured.err
    assert message in captured.err
    assert field in captured.err
    assert "Traceback" not in captured.err


def test_scene_check_in_a_real_process_reports_each_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(VALID.replace("radius", "r").replace("min: [3, 3, 0]", "min: [3, 3, .nan]"))
    good = SCENES / "paper_single_cuboid.yaml"
    result = subprocess.run(
        [sys.executable, "-m", "sds_ompl.cli", "scene", "check", str(good), str(bad)],
        capture_output=True, text=True, timeout=120,
    )
    assert result.returncode == 2
    assert "paper_single_cuboid, units m" in result.stdout
    assert f"{bad}: obstacles[0].min[2]: must be a finite number" in result.stderr
    assert "Traceback" not in result.stderr


def test_missing_scene_file(tmp_path):
    with pytest.raises(SceneError, match="cannot read the file"):
        load_scene(tmp_path / "absent.yaml")


def test_mm_scene_with_text_wrapped_description_loads(tmp_path):
    path = tmp_path / "mm.yaml"
    path.write_text(textwrap.dedent("""\
        name: mm
        description: a millimetre scene
        units: mm
        bounds: {low: [0, 0, 0], high: [1000, 1000, 1000]}
        start: [10, 10, 10]
        goal: [900, 900, 900]
        energy: {length_scale: 100, temperature: 0.1}
        obstacles: []
        """))
    scene = load_scene(path)
    assert scene.energy_overrides == {"length_scale": 100, "temperature": 0.1}


@pytest.mark.parametrize("extension", ["ply", "glb", "obj", "stl"])
def test_mesh_formats_load_through_trimesh(extension, tmp_path, isolated_cache):
    import trimesh

    box = trimesh.creation.box(extents=[1, 2, 3])
    box.apply_translation([5, 5, 5])
    box.export(tmp_path / f"box.{extension}")
    path = tmp_path / "scene.yaml"
    path.write_text(VALID.replace("  - {type: box, min: [3, 3, 0], max: [8, 8, 8]}",
                                  f"  - {{type: mesh, file: box.{extension}}}"))
    mesh = load_scene(path).obstacles[0]
    assert len(mesh.pieces) == 1  # convex: no decomposition
    np.testing.assert_allclose(mesh.pieces[0].hull_vertices.min(axis=0), [4.5, 4, 3.5], atol=1e-9)


RANDOM_SUITE = sorted((SCENES / "random").glob("*.yaml"))


def test_random_suite_has_20_valid_scenes():
    assert len(RANDOM_SUITE) >= 20
    names = [load_scene(path).name for path in RANDOM_SUITE]
    assert names == [path.stem for path in RANDOM_SUITE]


def test_random_generator_is_seeded_and_valid():
    from sds_ompl.scene.random_scenes import random_scene_document

    first, again, other = (random_scene_document(seed, 15) for seed in (4, 4, 5))
    assert first == again and first != other
    scene = scene_from_dict(first)
    assert len(scene.obstacles) == 15
    assert {obstacle.kind for obstacle in scene.obstacles} == {"box", "sphere", "cylinder"}


def test_cli_scene_random(tmp_path, capsys):
    from sds_ompl.cli import main

    out = tmp_path / "r.yaml"
    assert main(["scene", "random", "--seed", "9", "--obstacles", "6", "--out", str(out)]) == 0
    assert "6 obstacles" in capsys.readouterr().out
    assert load_scene(out).name == "random_6_9"


def test_a_key_given_twice_is_an_error_naming_it(tmp_path):
    text = (SCENES / "paper_single_cuboid.yaml").read_text().replace("goal: [10, 10, 10]", "goal: [10, 10, 10]\ngoal: [9, 9, 9]")
    (tmp_path / "twice.yaml").write_text(text)
    with pytest.raises(SceneError, match=r"twice.yaml: goal: given twice in one mapping \(again at line \d+\)"):
        load_scene(tmp_path / "twice.yaml")


def test_exponents_without_a_dot_are_numbers(tmp_path):
    text = (SCENES / "paper_single_cuboid.yaml").read_text().replace("goal: [10, 10, 10]", "goal: [1e1, 1.0e1, 10]")
    (tmp_path / "exponents.yaml").write_text(text)
    np.testing.assert_array_equal(load_scene(tmp_path / "exponents.yaml").goal, [10.0, 10.0, 10.0])
