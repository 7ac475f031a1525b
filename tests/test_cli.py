"""End-to-end command-line behaviour."""

import json

import pytest

from sds_ompl.cli import main

from conftest import SCENES


def test_energy_json_reports_the_papers_13_18(capsys):
    assert main(["energy", str(SCENES / "paper_single_cuboid.yaml"), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["nodes"] == 100
    assert {"path_energy", "collision_energy", "total_energy"} <= set(report)
    assert all(isinstance(report[key], float) for key in ("path_energy", "collision_energy", "total_energy"))
    assert report["total_energy"] == pytest.approx(13.18, abs=0.01)
    assert report["total_energy"] == pytest.approx(report["path_energy"] + 0.25 * report["collision_energy"])


def test_energy_nodes_option_changes_the_path_energy(capsys):
    assert main(["energy", str(SCENES / "paper_single_cuboid.yaml"), "--json", "--nodes", "11"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["nodes"] == 11
    assert report["path_energy"] == pytest.approx(30.0)  # 10 segments of squared length 3


@pytest.mark.parametrize(
    ("option", "value", "message"),
    [("--nodes", "2", "--nodes must be >= 3"), ("--nodes", "ten", "must be a int"),
     ("--temperature", "0", "--temperature must be > 0"), ("--temperature", "nan", "must be finite")],
)
def test_energy_bad_options_exit_2(option, value, message, capsys):
    with pytest.raises(SystemExit, match="2"):
        main(["energy", str(SCENES / "paper_single_cuboid.yaml"), option, value])
    assert message in capsys.readouterr().err


def test_energy_human_output(capsys):
    assert main(["energy", str(SCENES / "paper_multi_obstacle.yaml")]) == 0
    assert "paper_multi_obstacle: straight line with 100 nodes" in capsys.readouterr().out


def test_scene_check_prints_one_line_per_file(capsys):
    files = sorted(SCENES.glob("*.yaml"))
    assert main(["scene", "check", *map(str, files)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(files)
    assert all(": ok: " in line for line in lines)
