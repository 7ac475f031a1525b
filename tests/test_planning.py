"""Every registered planner on the shared checker; exact means collision-free by the clearance module."""

import numpy as np
import pytest
from conftest import SCENES

from sds_ompl.core.paths import straight_line
from sds_ompl.planners import SDS, scene_setup
from sds_ompl.planners.registry import PLANNERS, make_planner, planner_names
from sds_ompl.query import plan
from sds_ompl.scene import load_scene


@pytest.fixture(scope="module")
def multi():
    return load_scene(SCENES / "paper_multi_obstacle.yaml")


#: The plain fixed-step schemes and both readings of node reduction converge with nodes inside the cuboid
#: on this scene (README, Table 3):
#: deterministic, so they return the valid prefix of their path, approximate, every time; every other planner
#: solves this open scene in 0.3 s.
ENDS_IN_COLLISION = {"sds-0.1", "sds-reduce", "sds-reduce-fixed"}


@pytest.mark.parametrize("name", planner_names())
def test_every_planner_uses_the_shared_checker_and_exact_means_collision_free(multi, name):
    report = plan(multi, name, time_limit=0.3)
    assert report["checker"] == "SceneValidityChecker" and report["motion_validator"] == "SceneMotionValidator"
    path = np.array(report["path"])
    np.testing.assert_allclose(path[0], multi.start)
    assert report["collision_free"] is True and report["min_clearance"] > 0  # exact or approximate: followable
    if name in ENDS_IN_COLLISION:
        assert report["status"] == "approximate" and report["returned"] == "prefix"
        assert np.linalg.norm(path[-1] - multi.goal) > 1.0
    else:
        np.testing.assert_allclose(path[-1], multi.goal)
        assert report["status"] == "exact"
        assert report["collision_free"] is True and report["min_clearance"] > 0


def test_registry_names_the_paper_schemes(multi):
    assert {"sds", "sds-0.1", "sds-0.01", "sds-var", "sds-reduce", "rrt", "rrtconnect"} <= set(PLANNERS)
    setup, _ = scene_setup(multi)
    planner = make_planner("sds-var", setup.getSpaceInformation(), multi)
    assert isinstance(planner, SDS) and planner.search.variable_step and planner.repair.refinements == 0
    assert planner.settings()["variable_step"] and planner.settings()["refinements"] == 0
    with pytest.raises(ValueError, match="unknown planner irrt-x"):
        make_planner("irrt-x", setup.getSpaceInformation(), multi)


def test_sds_step_scales_with_the_scene_length_scale(shipped_scene):
    scene = shipped_scene("paper_rv2f_cylinder")  # length_scale 20 (mm per model unit)
    setup, _ = scene_setup(scene)
    si = setup.getSpaceInformation()
    assert make_planner("sds", si, scene).step == pytest.approx(2.0)
    assert make_planner("sds-0.01", si, scene).step == pytest.approx(0.2)
    assert make_planner("sds", si, scene, step=5.0).step == pytest.approx(5.0)
    # The class scales its own step, so the README's SDS(si, scene) plans with the step `sds-ompl plan` uses.
    assert SDS(si, scene).step == pytest.approx(2.0)


def test_sds_minimises_the_scenes_own_energy(tmp_path):
    text = (SCENES / "paper_single_cuboid.yaml").read_text()
    (tmp_path / "warm.yaml").write_text(text + "energy: {temperature: 0.3, collision_weight: 0.5, nodes: 60}\n")
    scene = load_scene(tmp_path / "warm.yaml")
    setup, _ = scene_setup(scene)
    planner = SDS(setup.getSpaceInformation(), scene)
    params = planner.energy_params
    assert (params.temperature, params.collision_weight, params.nodes) == (0.3, 0.5, 60)
    report = plan(scene, "sds")
    line = scene.energy().evaluate(straight_line(scene.start, scene.goal, 60))
    assert report["straight_line_energy"] == pytest.approx(line.total_energy, rel=1e-12)
    assert report["straight_line_nodes"] == 60
    assert report["nodes"] == 60


def test_seed_is_set_once_per_process():
    import subprocess
    import sys

    program = (
        "from sds_ompl.query import seed_ompl\n"
        "assert seed_ompl(5) == 5 and seed_ompl(5) == 5\n"
        "try:\n    seed_ompl(6)\nexcept ValueError as error:\n    print('refused:', error)\n"
    )
    result = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "refused: OMPL was seeded with 5 in this process; it cannot be reseeded with 6" in result.stdout


@pytest.mark.parametrize(
    ("name", "expected_status"),
    [("sds-reduce-fixed", "approximate"), ("sds-reduce", "exact")],
    ids=["on-fixed-step", "on-variable-step"],
)
def test_the_two_readings_of_node_reduction_on_the_single_cuboid(shipped_scene, name, expected_status):
    # Table 2 says node reduction avoids the cuboid; only the reading on the variable step does (README).
    scene = shipped_scene("paper_single_cuboid")
    report = plan(scene, name, time_limit=1.0)
    assert report["status"] == expected_status
    if expected_status == "exact":
        path = np.array(report["path"])
        np.testing.assert_allclose(path[[0, -1]], [scene.start, scene.goal])
        (box,) = scene.obstacles
        inside = np.all(np.abs(path - box.center) < np.asarray(box.size) / 2, axis=1)
        assert not inside.any()
        assert report["search_final_energy"] < plan(scene, "sds-var", time_limit=1.0)["search_final_energy"]
