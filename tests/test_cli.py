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


def run_cli(*argv):
    """Run the real console script in a subprocess (OMPL's log and exit behaviour included)."""
    import subprocess
    import sys

    return subprocess.run(
        [sys.executable, "-c", "from sds_ompl.cli import console_main; console_main()", *argv],
        capture_output=True, text=True, timeout=300,
    )


PLAN_FIELDS = {
    "status": str, "planner": str, "time_s": float, "iterations": int, "initial_energy": float,
    "final_energy": float, "path_length": float, "nodes": int, "path": list,
}


@pytest.mark.parametrize(
    "extra", [[], ["--variable-step"], ["--node-reduction"], ["--step", "0.01"], ["--planner", "sds-0.1"]],
    ids=["default", "variable", "reduction", "fixed-0.01", "paper-fixed-0.1"],
)
def test_plan_json_fields_and_schemes(extra, tmp_path):
    out = tmp_path / "path.csv"
    result = run_cli("plan", str(SCENES / "paper_single_cuboid.yaml"), "--json", "--out", str(out), *extra)
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)  # nothing but the JSON object on stdout
    for key, kind in PLAN_FIELDS.items():
        assert isinstance(report[key], kind), key
    assert report["status"] in ("exact", "approximate")
    assert report["initial_energy"] == pytest.approx(13.18, abs=0.01)
    assert report["nodes"] == len(report["path"]) == 100
    assert all(len(point) == 3 for point in report["path"])
    lines = out.read_text().splitlines()
    assert lines[0] == "x,y,z"
    assert len(lines) == 101
    assert "leaked" not in result.stderr


def test_plan_default_is_exact_from_13_18():
    result = run_cli("plan", str(SCENES / "paper_single_cuboid.yaml"), "--json")
    report = json.loads(result.stdout)
    assert report["status"] == "exact"
    assert report["initial_energy"] == pytest.approx(13.18, abs=0.01)
    assert report["final_energy"] < report["initial_energy"]


def test_plan_with_rrtconnect(capsys):
    assert main(["plan", str(SCENES / "paper_multi_obstacle.yaml"), "--planner", "rrtconnect", "--seed", "3", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["planner"] == "rrtconnect"
    assert report["status"] == "exact"
    assert report["iterations"] >= 2  # tree vertices


@pytest.mark.parametrize(
    ("argv", "message"),
    [(["--step", "0"], "--step must be > 0"), (["--step", "-0.1"], "--step must be > 0"),
     (["--nodes", "2"], "--nodes must be >= 3"), (["--time-limit", "0"], "--time-limit must be > 0"),
     (["--planner", "nope"], "invalid choice"), (["--planner", "rrt", "--variable-step"], "are SDS options")],
)
def test_plan_bad_options_exit_2(argv, message):
    result = run_cli("plan", str(SCENES / "paper_single_cuboid.yaml"), *argv)
    assert result.returncode == 2
    assert message in result.stderr
    assert "Traceback" not in result.stderr


def test_plan_bad_scene_exits_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\n")
    result = run_cli("plan", str(bad))
    assert result.returncode == 2
    assert str(bad) in result.stderr and "is a required property" in result.stderr


def test_plan_unwritable_out_keeps_nothing_half_written(tmp_path):
    result = run_cli("plan", str(SCENES / "paper_single_cuboid.yaml"), "--out", str(tmp_path / "missing" / "p.csv"))
    assert result.returncode == 2
    assert "cannot write the path" in result.stderr
    assert not (tmp_path / "missing").exists()
