"""A scene survives the round trip: Scene -> to_dict -> the JSON Schema -> scene_from_dict -> the same scene."""

from pathlib import Path

import jsonschema
import numpy as np
import pytest

from sds_ompl.scene import load_scene, random_scene_document, scene_from_dict, scene_schema

SCENES = Path(__file__).resolve().parents[1] / "scenes"
FILES = sorted(SCENES.glob("*.yaml")) + sorted((SCENES / "random").glob("*_000.yaml"))[:3]


def _same_obstacle(first, second):
    assert first.kind == second.kind
    if first.kind == "mesh":
        assert first.file == second.file and len(first.pieces) == len(second.pieces)
        for one, other in zip(first.pieces, second.pieces):
            assert np.allclose(one.vertices, other.vertices, atol=1e-12)
        return
    fields = {"box": ("center", "size", "rotation"), "sphere": ("center", "radius"),
              "cylinder": ("base", "radius", "height", "rotation"), "convex": ("vertices",)}[first.kind]
    for name in fields:
        assert np.allclose(getattr(first, name), getattr(second, name), atol=1e-12), name


@pytest.mark.parametrize("path", FILES, ids=lambda path: path.stem)
def test_a_shipped_scene_round_trips(path):
    scene = load_scene(path)
    document = scene.to_dict()
    jsonschema.validate(document, scene_schema())
    again = scene_from_dict(document, source=path, base_dir=path.parent)
    assert (again.name, again.units, again.description) == (scene.name, scene.units, scene.description)
    for name in ("low", "high", "start", "goal"):
        assert np.array_equal(getattr(again, name), getattr(scene, name)), name
    assert again.energy_overrides == scene.energy_overrides
    assert len(again.obstacles) == len(scene.obstacles)
    for first, second in zip(scene.obstacles, again.obstacles):
        _same_obstacle(first, second)
    if scene.robot is not None:
        for key in ("model", "tool_radius"):
            assert again.robot[key] == scene.robot[key]
        assert np.allclose(again.robot["orientation"], scene.robot["orientation"])
        assert np.allclose(again.robot["tool"], scene.robot["tool"])
    assert again.to_dict() == document


def test_a_turned_box_and_a_turned_tool_keep_their_rotations():
    half = float(np.sqrt(0.5))
    document = random_scene_document(seed=3, obstacles=3)
    document["obstacles"].append({"type": "box", "center": [5, 5, 5], "size": [1, 2, 3], "rotation": [half, 0, 0, half]})
    scene = scene_from_dict(document)
    written = scene.to_dict()["obstacles"][-1]
    assert written["type"] == "box" and np.allclose(written["rotation"], [half, 0, 0, half])
    assert np.allclose(written["size"], [1, 2, 3]) and np.allclose(written["center"], [5, 5, 5])


def test_a_box_by_its_corners_is_written_by_centre_and_size():
    document = random_scene_document(seed=1, obstacles=0)
    document["obstacles"] = [{"type": "box", "min": [1, 2, 3], "max": [3, 6, 4]}]
    written = scene_from_dict(document).to_dict()["obstacles"][0]
    assert written == {"type": "box", "center": [2.0, 4.0, 3.5], "size": [2.0, 4.0, 1.0], "rotation": [1.0, 0.0, 0.0, 0.0]}


def test_the_installed_copies_of_the_paper_scenes_are_the_repositorys():
    """An installed package benchmarks the paper's scenes without the repository: its copies must not drift."""
    copies = sorted((Path(__file__).resolve().parents[1] / "sds_ompl" / "scene" / "paper").glob("*.yaml"))
    assert [path.name for path in copies] == [path.name for path in sorted(SCENES.glob("paper_*.yaml"))]
    for copy in copies:
        assert copy.read_bytes() == (SCENES / copy.name).read_bytes(), copy.name
