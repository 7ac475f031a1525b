"""Every registered planner on the shared checker; exact means collision-free by the clearance module."""

import pytest
from conftest import SCENES

from sds_ompl.bench.query import plan
from sds_ompl.planners import SDS, scene_setup
from sds_ompl.planners.registry import PLANNERS, make_planner, planner_names
from sds_ompl.scene import load_scene


@pytest.fixture(scope="module")
def multi():
    return load_scene(SCENES / "paper_multi_obstacle.yaml")


@pytest.mark.parametrize("name", planner_names())
def test_every_planner_uses_the_shared_checker_and_exact_means_collision_free(multi, name):
    report = plan(multi, name, time_limit=0.3)
    assert report["status"] in ("exact", "approximate", "failed")
    if report["status"] == "exact":
        assert report["collision_free"] is True
        assert report["min_clearance"] > 0
    assert report["checker"] == "SceneValidityChecker" and report["motion_validator"] == "SceneMotionValidator"


def test_registry_names_the_paper_schemes(multi):
    assert {"sds", "sds-0.1", "sds-0.01", "sds-var", "sds-reduce", "rrt", "rrtconnect"} <= set(PLANNERS)
    setup, _ = scene_setup(multi)
    planner = make_planner("sds-var", setup.getSpaceInformation(), multi)
    assert isinstance(planner, SDS) and planner.variable_step and planner.refinements == 0
    with pytest.raises(ValueError, match="unknown planner 'irrt-x'"):
        make_planner("irrt-x", setup.getSpaceInformation(), multi)


def test_sds_step_scales_with_the_scene_length_scale():
    scene = load_scene(SCENES / "paper_rv2f_cylinder.yaml")  # length_scale 20 (mm per model unit)
    setup, _ = scene_setup(scene)
    assert make_planner("sds", setup.getSpaceInformation(), scene).step == pytest.approx(2.0)
    assert make_planner("sds", setup.getSpaceInformation(), scene, step=5.0).step == pytest.approx(5.0)


def test_seed_is_set_once_per_process():
    import subprocess
    import sys

    program = (
        "from sds_ompl.bench.query import seed_ompl\n"
        "assert seed_ompl(5) == 5 and seed_ompl(5) == 5\n"
        "try:\n    seed_ompl(6)\nexcept ValueError as error:\n    print('refused:', error)\n"
    )
    result = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "refused: OMPL was seeded with 5 in this process; it cannot be reseeded with 6" in result.stdout
