"""End-to-end command-line behaviour."""

import json
import re
import shutil

import numpy as np
import pytest
from conftest import SCENES

from sds_ompl.cli import main


def test_energy_json_reports_the_papers_13_18(capsys):
    assert main(["energy", str(SCENES / "paper_single_cuboid.yaml"), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["nodes"] == 100
    assert {"path_energy", "collision_energy", "total_energy"} <= set(report)
    assert all(isinstance(report[key], float) for key in ("path_energy", "collision_energy", "total_energy"))
    assert report["total_energy"] == pytest.approx(13.18, abs=0.01)
    assert report["total_energy"] == pytest.approx(report["path_energy"] + 0.25 * report["collision_energy"])


def test_plan_reports_the_straight_line_energy_that_energy_gives_for_the_scenes_own_parameters(tmp_path, capsys):
    scene = tmp_path / "own_energy.yaml"
    scene.write_text(
        (SCENES / "paper_single_cuboid.yaml").read_text() + "energy: {temperature: 0.35, collision_weight: 0.6}\n"
    )
    assert main(["energy", str(scene), "--json"]) == 0
    energy = json.loads(capsys.readouterr().out)
    assert (energy["temperature"], energy["collision_weight"]) == (0.35, 0.6)
    assert main(["plan", str(scene), "--json"]) == 0
    planned = json.loads(capsys.readouterr().out)
    assert planned["straight_line_energy"] == energy["total_energy"]
    assert energy["total_energy"] != pytest.approx(13.18, abs=0.5)  # not the default calibration's


def test_energy_nodes_option_changes_the_path_energy(capsys):
    assert main(["energy", str(SCENES / "paper_single_cuboid.yaml"), "--json", "--nodes", "11"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["nodes"] == 11
    assert report["path_energy"] == pytest.approx(30.0)  # 10 segments of squared length 3


@pytest.mark.parametrize(
    ("option", "value", "message"),
    [("--nodes", "2", "--nodes must be >= 3"), ("--nodes", "ten", "must be an integer"),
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
    "status": str, "planner": str, "time_s": float, "iterations": int, "straight_line_energy": float,
    "straight_line_nodes": int, "returned_path_energy": float, "returned": str, "fallback": bool,
    "search_initial_energy": float, "search_final_energy": float, "path_length": float, "nodes": int, "path": list,
}


@pytest.mark.parametrize(
    "extra", [[], ["--variable-step"], ["--node-reduction"], ["--step", "0.01"], ["--planner", "sds-0.1"]],
    ids=["default", "variable", "reduction", "fixed-0.01", "paper-fixed-0.1"],
)
def test_plan_json_fields_and_schemes(extra, tmp_path):
    out = tmp_path / "path.csv"
    result = run_cli("plan", str(SCENES / "paper_single_cuboid.yaml"), "--json", "--out", str(out), *extra)
    report = json.loads(result.stdout)  # nothing but the JSON object on stdout
    assert result.returncode == (0 if report["status"] == "exact" else 3), result.stderr
    for key, kind in PLAN_FIELDS.items():
        assert isinstance(report[key], kind), key
    assert report["status"] in ("exact", "approximate")
    assert report["straight_line_energy"] == pytest.approx(13.18, abs=0.01)
    assert report["nodes"] == len(report["path"])
    assert report["collision_free"] is True  # an approximate solution is the search's valid prefix
    if report["status"] == "exact":
        assert report["returned"] == "search" and report["nodes"] == 100
        np.testing.assert_allclose(report["path"][-1], [10, 10, 10])
    else:
        assert report["returned"] == "prefix" and 2 <= report["nodes"] < 100
    assert all(len(point) == 3 for point in report["path"])
    lines = out.read_text().splitlines()
    assert lines[0] == "x,y,z"
    assert len(lines) == report["nodes"] + 1
    assert "leaked" not in result.stderr


def test_plan_default_is_exact_from_13_18():
    result = run_cli("plan", str(SCENES / "paper_single_cuboid.yaml"), "--json")
    report = json.loads(result.stdout)
    assert report["status"] == "exact"
    assert report["straight_line_energy"] == report["search_initial_energy"] == pytest.approx(13.18, abs=0.01)
    assert report["returned_path_energy"] == report["search_final_energy"] < report["straight_line_energy"]


def test_plan_with_rrtconnect():
    result = run_cli("plan", str(SCENES / "paper_multi_obstacle.yaml"), "--planner", "rrtconnect", "--seed", "3", "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["planner"] == "rrtconnect"
    assert report["status"] == "exact"
    assert report["iterations"] >= 2  # tree vertices


def energy_and_plan(capsys, scene_file, planner, out, *options, plan_options=()):
    """``energy --json`` and ``plan --json --out`` of one scene with the same settings, and ``plan``'s text line."""
    assert main(["energy", str(scene_file), "--json", *options]) == 0
    energy = json.loads(capsys.readouterr().out)
    plan_argv = ["plan", str(scene_file), "--planner", planner, *options, *plan_options]
    assert main([*plan_argv, "--json", "--out", str(out)]) in (0, 3)
    report = json.loads(capsys.readouterr().out)
    assert main(plan_argv) in (0, 3)
    line = capsys.readouterr().out.strip()
    return energy, report, line


def check_plan_energies(scene_file, energy, report, out, nodes=None):
    """The straight line's energy is ``energy``'s total; the returned path's is the same model's on ``--out``'s file."""
    from sds_ompl.files import read_waypoints
    from sds_ompl.scene import load_scene

    assert report["straight_line_energy"] == energy["total_energy"]
    assert report["straight_line_nodes"] == energy["nodes"]
    scene = load_scene(scene_file)
    written = np.array(read_waypoints(out))
    assert len(written) == report["nodes"]  # scored on its own nodes, not resampled
    model = scene.energy(scene.energy_params(nodes=nodes))
    assert report["returned_path_energy"] == pytest.approx(model.evaluate(written).total_energy, rel=1e-12)


ORIGIN_LABELS = {
    "rrtconnect": r"rrtconnect's path", "rrt": r"rrt's path", "irrt": r"irrt's path",
    "sds": r"SDS's own search", "sds-rrtconnect": r"refined seed path|seed planner's path as it came",
    "sds-0.1": r"the valid prefix of SDS's search",
}


@pytest.mark.parametrize("planner", list(ORIGIN_LABELS))
@pytest.mark.parametrize("nodes", [None, 41], ids=["default-nodes", "41-nodes"])
def test_plan_states_the_straight_lines_and_the_returned_paths_energy(planner, nodes, tmp_path, capsys):
    out = tmp_path / "path.csv"
    options = [] if nodes is None else ["--nodes", str(nodes)]
    energy, report, line = energy_and_plan(capsys, CUBOID, planner, out, *options)
    check_plan_energies(CUBOID, energy, report, out, nodes)
    assert report["returned"] == ("path" if planner in ("rrtconnect", "rrt", "irrt") else report["returned"])
    assert re.search(rf"energy: straight line {energy['total_energy']:.4f}, returned path \d+\.\d{{4}} "
                     rf"\(({ORIGIN_LABELS[planner]})\)$", line), line


def test_plan_names_the_fallbacks_path_and_its_energy(tmp_path, capsys):
    scene_file = tmp_path / "hole.yaml"  # a wall across the straight line with a hole far from it
    scene_file.write_text(WALL + HOLE_WALLS)
    out = tmp_path / "path.csv"
    energy, report, line = energy_and_plan(capsys, scene_file, "sds", out)
    assert report["status"] == "exact" and report["fallback"] and report["returned"] in ("refined", "seed")
    check_plan_energies(scene_file, energy, report, out)
    assert re.search(r"energy: straight line \d+\.\d{4}, returned path \d+\.\d{4} "
                     r"\((refined fallback path|fallback path as it came)\)$", line), line


def test_plan_says_the_fallback_found_nothing(tmp_path, capsys):
    scene_file = tmp_path / "closed.yaml"  # a wall across the whole box: no path at all
    scene_file.write_text(WALL + "  - {type: box, min: [4.5, -1, -1], max: [5.5, 11, 11]}\n")
    out = tmp_path / "path.csv"
    energy, report, line = energy_and_plan(capsys, scene_file, "sds", out, plan_options=["--time-limit", "0.3"])
    assert report["status"] == "approximate" and report["fallback"] and report["returned"] == "prefix"
    check_plan_energies(scene_file, energy, report, out)
    assert line.endswith("(the valid prefix of SDS's search; the fallback planner found no path)"), line


WALL = """name: wall
units: m
bounds: {low: [0, 0, 0], high: [10, 10, 10]}
start: [1, 3, 3]
goal: [9, 3, 3]
obstacles:
"""
HOLE_WALLS = """  - {type: box, min: [4.5, 0, 0], max: [5.5, 7, 10]}
  - {type: box, min: [4.5, 9, 0], max: [5.5, 10, 10]}
  - {type: box, min: [4.5, 7, 0], max: [5.5, 9, 7]}
  - {type: box, min: [4.5, 7, 9], max: [5.5, 9, 10]}
"""


@pytest.mark.parametrize(
    ("argv", "message"),
    [(["--step", "0"], "--step must be > 0"), (["--step", "-0.1"], "--step must be > 0"),
     (["--nodes", "2"], "--nodes must be >= 3"), (["--time-limit", "0"], "--time-limit must be > 0"),
     (["--planner", "nope"], "--planner: unknown planner nope"), (["--planner", "rrt", "--variable-step"], "are SDS options")],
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


def independent_clearance_of_multi_obstacle_path(path, samples_per_segment=400):
    """Closed-form point distances to the Section 3.4 obstacles, written out here, at dense samples.

    The cuboid [3, 6] x [2, 4] x [0, 7], the cylinder of base (2, 8, 0), r = 1, h = 8, and the sphere
    (7, 7, 7), r = 1.5; only valid outside them (the path is collision-free).
    """
    low, high = np.array([3.0, 2.0, 0.0]), np.array([6.0, 4.0, 7.0])
    best = np.inf
    for first, second in zip(path[:-1], path[1:]):
        points = first + np.linspace(0, 1, samples_per_segment)[:, None] * (second - first)
        to_box = np.linalg.norm(np.maximum(np.maximum(low - points, points - high), 0), axis=1)
        radial = np.maximum(np.hypot(points[:, 0] - 2, points[:, 1] - 8) - 1, 0)
        axial = np.maximum(np.maximum(-points[:, 2], points[:, 2] - 8), 0)
        to_cylinder = np.hypot(radial, axial)
        to_sphere = np.linalg.norm(points - [7, 7, 7], axis=1) - 1.5
        best = min(best, to_box.min(), to_cylinder.min(), to_sphere.min())
    return best


def test_plan_min_clearance_matches_an_independent_closed_form():
    result = run_cli("plan", str(SCENES / "paper_multi_obstacle.yaml"), "--json")
    report = json.loads(result.stdout)
    assert report["status"] == "exact" and report["collision_free"] is True
    path = np.array(report["path"])
    assert report["min_clearance"] == pytest.approx(independent_clearance_of_multi_obstacle_path(path), abs=1e-3)
    assert report["min_clearance"] > 0


def test_clearance_command_json(tmp_path):
    path = tmp_path / "path.csv"
    path.write_text("x,y,z\n0,3,3.5\n9,3,3.5\n")  # along the middle of the cuboid [3, 6] x [2, 4] x [0, 7]
    result = run_cli("clearance", str(SCENES / "paper_multi_obstacle.yaml"), str(path), "--json")
    assert result.returncode == 3, result.stderr  # 3: the path collides, as plan's 3 for no exact solution
    report = json.loads(result.stdout)
    assert report["collision_free"] is False and report["outside_bounds"] == 0
    assert report["max_penetration"] == pytest.approx(1.0, abs=1e-9)  # 1 from the y faces at the middle
    assert report["min_clearance"] == pytest.approx(-1.0, abs=1e-9)
    assert (report["segment"], report["obstacle"]) == (0, 0)
    on_path, on_obstacle = np.array(report["nearest_points"])
    assert np.linalg.norm(on_path - on_obstacle) == pytest.approx(1.0, abs=1e-9)
    assert 4.0 - 1e-6 <= on_path[0] <= 5.0 + 1e-6  # the segment is deepest (1.0) for x in [4, 5]


def test_plan_and_clearance_agree_through_the_csv(tmp_path):
    out = tmp_path / "p.csv"
    planned = json.loads(run_cli("plan", str(SCENES / "paper_single_cuboid.yaml"), "--json", "--out", str(out)).stdout)
    checked = json.loads(run_cli("clearance", str(SCENES / "paper_single_cuboid.yaml"), str(out), "--json").stdout)
    assert checked["min_clearance"] == pytest.approx(planned["min_clearance"], abs=1e-12)
    assert checked["collision_free"] == planned["collision_free"]


@pytest.mark.parametrize(
    ("text", "field", "message"),
    [("", "", "the file is empty"), ("a,b,c\n1,2,3\n4,5,6\n", "header", "must be x,y,z"),
     ("x,y,z\n1,2\n3,4,5\n", "row 2", "needs 3 values"), ("x,y,z\n1,2,3\n4,nope,6\n", "row 3.y", "not a number"),
     ("x,y,z\n1,2,3\n4,inf,6\n", "row 3.y", "must be a finite number"), ("x,y,z\n1,2,3\n", "", "a path needs at least 2 waypoints")],
    ids=["empty", "header", "short-row", "not-a-number", "infinite", "one-point"],
)
def test_clearance_bad_csv_exits_2(text, field, message, tmp_path, capsys):
    path = tmp_path / "path.csv"
    path.write_text(text)
    assert main(["clearance", str(SCENES / "paper_multi_obstacle.yaml"), str(path)]) == 2
    error = capsys.readouterr().err
    assert f"{path}: {field + ': ' if field else ''}{message}" in error
    assert "Traceback" not in error


def test_written_files_honour_the_umask(tmp_path):
    import os

    from sds_ompl.files import write_points_csv

    previous = os.umask(0o022)
    try:
        write_points_csv(tmp_path / "path.csv", [[0, 0, 0], [1, 1, 1]])
    finally:
        os.umask(previous)
    assert (tmp_path / "path.csv").stat().st_mode & 0o777 == 0o644


def test_plan_exits_3_without_an_exact_solution(capsys):
    # The paper's plain fixed step ends in collision on the multi-obstacle scene: a valid prefix, approximate.
    assert main(["plan", str(SCENES / "paper_multi_obstacle.yaml"), "--planner", "sds-0.1", "--json"]) == 3
    assert json.loads(capsys.readouterr().out)["status"] == "approximate"
    assert main(["plan", str(SCENES / "paper_multi_obstacle.yaml"), "--json"]) == 0


def test_top_level_help_is_plain_text(capsys):
    with pytest.raises(SystemExit, match="0"):
        main(["--help"])
    text = capsys.readouterr().out
    assert "``" not in text and "Exit status: 0" in text


# --- bad input never ends in a traceback: one line on stderr and exit status 2, for every subcommand -------------

CUBOID = str(SCENES / "paper_single_cuboid.yaml")


def _bad_files(folder):
    """Files of the kinds users get wrong, written fresh for each test."""
    files = {
        "missing": folder / "missing.yaml",
        "not_yaml": folder / "not_yaml.yaml",
        "typo_key": folder / "typo_key.yaml",
        "bad_csv": folder / "bad.csv",
        "good_csv": folder / "good.csv",
        "a_file": folder / "a_file",
    }
    files["not_yaml"].write_text("name: [unclosed\n")
    files["typo_key"].write_text((SCENES / "paper_multi_obstacle.yaml").read_text().replace("center:", "centre:", 1))
    files["bad_csv"].write_text("x,y,z\n1,2\n")
    files["good_csv"].write_text("x,y,z\n0,0,0\n1,1,1\n")
    files["a_file"].write_text("")
    return {name: str(path) for name, path in files.items()}


def _exit_and_error_lines(argv, capsys):
    """(exit status, non-empty stderr lines) of one command line run in this process."""
    try:
        status = main(argv)
    except SystemExit as exit_:
        status = exit_.code
    return status, [line for line in capsys.readouterr().err.splitlines() if line.strip()]


BAD_INPUTS = [
    ("no command", []),
    ("unknown command", ["fly"]),
    ("scene check: missing file", ["scene", "check", "{missing}"]),
    ("scene check: not YAML", ["scene", "check", "{not_yaml}"]),
    ("scene check: a typo'd key", ["scene", "check", "{typo_key}"]),
    ("scene random: seed not a number", ["scene", "random", "--seed", "x"]),
    ("scene random: negative obstacles", ["scene", "random", "--seed", "1", "--obstacles", "-3"]),
    ("scene random: unwritable out", ["scene", "random", "--seed", "1", "--out", "{a_file}/x.yaml"]),
    ("energy: missing file", ["energy", "{missing}"]),
    ("energy: two nodes", ["energy", CUBOID, "--nodes", "2"]),
    ("plan: missing file", ["plan", "{missing}"]),
    ("plan: unknown planner", ["plan", CUBOID, "--planner", "nope"]),
    ("plan: seed beyond OMPL's range", ["plan", CUBOID, "--seed", "18446744073709551616"]),
    ("plan: negative seed", ["plan", CUBOID, "--seed", "-1"]),
    ("plan: zero time limit", ["plan", CUBOID, "--time-limit", "0"]),
    ("plan: step with an OMPL planner", ["plan", CUBOID, "--planner", "rrt", "--step", "0.1"]),
    ("plan: unwritable out", ["plan", CUBOID, "--out", "{a_file}/path.csv"]),
    ("plan: arm check without a robot", ["plan", CUBOID, "--check-arm"]),
    ("clearance: missing path", ["clearance", CUBOID, "{missing}"]),
    ("clearance: short CSV row", ["clearance", CUBOID, "{bad_csv}"]),
    ("arm check: no robot block", ["arm", "check", CUBOID, "{good_csv}"]),
    ("arm melfa: a name with a line break", ["arm", "melfa", str(SCENES / "paper_rv2f_cylinder.yaml"), "{good_csv}",
                                              "--out", "{folder}/p.prg", "--name", "bad\nname"]),
    ("arm fk: five angles", ["arm", "fk", "0", "0", "0", "0", "0"]),
    ("arm fk: seven angles", ["arm", "fk", "0", "0", "0", "0", "0", "0", "0"]),
    ("arm fk: not a number", ["arm", "fk", "a", "0", "0", "0", "0", "0"]),
    ("arm ik: two coordinates", ["arm", "ik", "1", "2"]),
    ("bench: missing file", ["bench", "{missing}", "--out", "{folder}/out"]),
    ("bench: unknown planner", ["bench", CUBOID, "--planners", "nope", "--out", "{folder}/out"]),
    ("bench: zero runs", ["bench", CUBOID, "--runs", "0", "--out", "{folder}/out"]),
    ("bench: out is a file", ["bench", CUBOID, "--runs", "1", "--planners", "rrt", "--out", "{a_file}"]),
    ("view: missing path file", ["view", CUBOID, "{missing}", "--out", "{folder}/v.html"]),
    ("view: short CSV row", ["view", CUBOID, "{bad_csv}", "--out", "{folder}/v.html"]),
    ("view: arm without a robot", ["view", CUBOID, "{good_csv}", "--arm", "--out", "{folder}/v.html"]),
    ("view: out in no folder", ["view", CUBOID, "--out", "{folder}/no/v.html"]),
    ("view: out in an unwritable place", ["view", CUBOID, "--out", "/proc/v.html"]),
    ("view: out is a folder", ["view", CUBOID, "--out", "{folder}"]),
    ("view: no out", ["view", CUBOID]),
    ("report: not a folder", ["report", "{a_file}"]),
    ("report: a folder with no campaign", ["report", "{folder}"]),
]


@pytest.mark.parametrize(("case", "argv"), BAD_INPUTS, ids=[case for case, _ in BAD_INPUTS])
def test_bad_input_is_one_line_and_exit_2(case, argv, tmp_path, capsys):
    files = _bad_files(tmp_path)
    status, lines = _exit_and_error_lines([word.format(folder=tmp_path, **files) for word in argv], capsys)
    assert status == 2 and len(lines) == 1, (case, lines)
    assert lines[0].startswith("sds-ompl") and "Traceback" not in lines[0], lines


def test_a_typo_d_key_names_the_typo_and_the_missing_key(tmp_path, capsys):
    files = _bad_files(tmp_path)
    assert main(["scene", "check", files["typo_key"]]) == 2
    err = capsys.readouterr().err
    assert "centre" in err and "center" in err, err


def test_plan_start_equal_to_goal_is_a_one_state_exact_solution(tmp_path, capsys):
    scene = tmp_path / "here.yaml"
    scene.write_text((SCENES / "paper_single_cuboid.yaml").read_text().replace("goal: [10, 10, 10]", "goal: [0, 0, 0]"))
    assert main(["plan", str(scene), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert (report["status"], report["returned"], report["nodes"]) == ("exact", "start", 1)
    assert report["path"] == [[0.0, 0.0, 0.0]]


def test_a_campaign_interrupted_before_any_scene_finished_says_it_holds_no_results(tmp_path, capsys):
    out = tmp_path / "campaign"
    assert main(["bench", CUBOID, "--planners", "rrtconnect", "--runs", "1", "--out", str(out)]) == 0
    for item in out.iterdir():  # what an interrupt before the first scene's end leaves
        if item.name not in ("campaign.json", "environment.json"):
            shutil.rmtree(item) if item.is_dir() else item.unlink()
    capsys.readouterr()
    assert main(["bench", CUBOID, "--planners", "rrtconnect", "--runs", "1", "--out", str(out)]) == 2
    assert "interrupted before any scene finished, so it holds no results" in capsys.readouterr().err
    assert main(["bench", CUBOID, "--planners", "rrtconnect", "--runs", "1", "--out", str(out), "--resume"]) == 0


def test_ctrl_c_in_plan_has_its_own_message(monkeypatch, capsys):
    import sds_ompl.query as query

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(query, "plan", interrupted)
    assert main(["plan", CUBOID]) == 130
    err = capsys.readouterr().err
    assert err.strip() == "sds-ompl: interrupted; no file was left half-written"


def test_an_unforeseen_error_is_one_line_with_exit_1(monkeypatch, capsys):
    import sds_ompl.query as query

    def broken(*args, **kwargs):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(query, "plan", broken)
    monkeypatch.delenv("SDS_OMPL_TRACEBACK", raising=False)
    assert main(["plan", CUBOID]) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "internal error: ZeroDivisionError: a bug" in err
    monkeypatch.setenv("SDS_OMPL_TRACEBACK", "1")
    with pytest.raises(ZeroDivisionError, match="a bug"):
        main(["plan", CUBOID])


ABSURD_INPUTS = [
    ("plan: a step that overflows", ["plan", CUBOID, "--step", "1e308"]),
    ("plan: a hundred million nodes", ["plan", CUBOID, "--nodes", "100000000"]),
    ("plan: a time limit past OMPL's clock", ["plan", CUBOID, "--time-limit", "1e10"]),
    ("plan: seed 0", ["plan", CUBOID, "--seed", "0"]),
    ("energy: a hundred million nodes", ["energy", CUBOID, "--nodes", "100000000"]),
    ("bench: a time limit past OMPL's clock", ["bench", CUBOID, "--time-limit", "1e308", "--out", "{folder}/out"]),
    ("bench: an empty planner name", ["bench", CUBOID, "--planners", "sds,,", "--out", "{folder}/out"]),
    ("scene random: a name with a space", ["scene", "random", "--seed", "7", "--name", "a b", "--out", "{folder}/r.yaml"]),
    ("scene random: a hundred million obstacles",
     ["scene", "random", "--seed", "7", "--obstacles", "100000000", "--out", "{folder}/r.yaml"]),
    ("scene check: a goal at 1e300", ["scene", "check", "{huge_goal}"]),
    ("clearance: waypoints at 1e17", ["clearance", CUBOID, "{huge_path}"]),
    ("arm ik: a tool at 1e308", ["arm", "ik", "150", "-50", "170", "--tool", "1e308", "0", "0"]),
]


@pytest.mark.parametrize(("case", "argv"), ABSURD_INPUTS, ids=[case for case, _ in ABSURD_INPUTS])
def test_absurd_numbers_are_refused_in_one_line(case, argv, tmp_path, capsys):
    huge_goal, huge_path = tmp_path / "huge_goal.yaml", tmp_path / "huge.csv"
    huge_goal.write_text((SCENES / "paper_single_cuboid.yaml").read_text().replace("goal: [10, 10, 10]",
                                                                                   "goal: [1e300, 10, 10]"))
    huge_path.write_text("x,y,z\n-1e17,-1e17,-1e17\n1e17,1e17,1e17\n")
    argv = [word.format(folder=tmp_path, huge_goal=huge_goal, huge_path=huge_path) for word in argv]
    status, lines = _exit_and_error_lines(argv, capsys)
    assert status == 2 and len(lines) == 1, (case, lines)
    assert "Traceback" not in lines[0] and "Warning" not in lines[0], lines


def test_plan_help_names_every_sds_scheme_of_the_registry(capsys):
    from sds_ompl.cli import build_parser
    from sds_ompl.planners.registry import PLANNERS

    with pytest.raises(SystemExit, match="0"):
        build_parser().parse_args(["plan", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    schemes = [name for name in PLANNERS if name.startswith("sds") and name.count("-") <= 2
               and not any(name == f"sds-{other}" for other in PLANNERS if not other.startswith("sds"))]
    assert schemes and all(name in text for name in schemes), [name for name in schemes if name not in text]


@pytest.mark.parametrize(("spelling", "name"), [
    ("RRTConnect", "rrtconnect"), ("RRT-Connect", "rrtconnect"), ("rrt_connect", "rrtconnect"), ("SDS", "sds"),
    ("RRTstar", "rrtstar"), ("KPIECE1", "kpiece1"), ("sds-RRTConnect", "sds-rrtconnect"), ("irrt", "irrt")])
def test_planner_names_take_omplss_own_spelling(spelling, name):
    from sds_ompl.planners.registry import resolve_planner_name

    assert resolve_planner_name(spelling) == name


@pytest.mark.parametrize(("argv", "message"), [
    (["plan", CUBOID, "--planner", "rrtconect"], "--planner: unknown planner rrtconect; did you mean rrtconnect"),
    (["plan", CUBOID, "--planner", "RRTConect"], "did you mean rrtconnect"),
    (["bench", CUBOID, "--planners", "sds,rrtconect", "--out", "unused"], "--planners: unknown planner rrtconect; "
                                                                         "did you mean rrtconnect"),
])
def test_a_misspelt_planner_gets_a_suggestion(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_plan_and_bench_take_omplss_class_names(tmp_path, capsys):
    assert main(["plan", CUBOID, "--planner", "RRTConnect", "--json", "--seed", "3"]) == 0
    assert json.loads(capsys.readouterr().out)["planner"] == "rrtconnect"
    from sds_ompl.bench.campaign import Campaign

    assert Campaign(scenes=[CUBOID], planners=["RRTConnect", "SDS"], runs=1).planners == ["rrtconnect", "sds"]
    with pytest.raises(ValueError, match=r"planners named more than once: rrtconnect"):
        Campaign(scenes=[CUBOID], planners=["RRTConnect", "rrtconnect"], runs=1)


def test_version_names_the_package_and_ompl():
    from importlib.metadata import version

    result = run_cli("--version")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == (f"sds-ompl {version('sds_ompl')} (ompl {version('ompl')}, python "
                                     f"{'.'.join(map(str, __import__('sys').version_info[:3]))})")


def test_scene_check_counts_in_the_singular_too(capsys):
    assert main(["scene", "check", str(SCENES / "paper_rv2f_cylinder.yaml")]) == 0
    assert capsys.readouterr().out.strip().endswith(", 1 obstacle: 1 cylinder")


def test_clearance_warns_of_waypoints_outside_the_bounds(tmp_path, capsys):
    path = tmp_path / "path.csv"
    path.write_text("x,y,z\n1,1,1\n1,1,12\n2,2,13\n")  # the cuboid's scene ends at z = 10
    assert main(["clearance", CUBOID, str(path), "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["outside_bounds"] == 2
    assert captured.err.strip() == (f"sds-ompl: warning: {path}: 2 waypoints outside the scene's bounds [0, 0, 0] .. "
                                    "[10, 10, 10]; the first is waypoint 1, at [1, 1, 12]")


def _every_command_line(parser, prefix=()):
    """The argv prefixes of every subcommand of ``parser`` (``("arm", "ik")``, ...), found through argparse."""
    import argparse

    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, subparser in action.choices.items():
                yield (*prefix, name)
                yield from _every_command_line(subparser, (*prefix, name))


def test_every_subcommands_help_prints_with_its_units(capsys):
    from sds_ompl.cli import build_parser

    commands = list(_every_command_line(build_parser()))
    assert ("arm", "ik") in commands and ("scene", "import") in commands
    for command in commands:
        with pytest.raises(SystemExit, match="0"):
            build_parser().parse_args([*command, "--help"])
        assert capsys.readouterr().out.startswith(f"usage: sds-ompl {' '.join(command)}")
    with pytest.raises(SystemExit, match="0"):
        build_parser().parse_args(["arm", "ik", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--quaternion W X Y Z" in text and "the tool point's x, y and z in the base frame, mm" in text


def test_plan_reports_a_planner_that_raises_as_a_crash_with_its_reason(tmp_path, capsys):
    """InformedRRT* of the OMPL 2.0.1 wheel raises on a start already in its goal: one line, status crash, 3."""
    scene = tmp_path / "start_in_goal.yaml"
    scene.write_text((SCENES / "paper_single_cuboid.yaml").read_text().replace("goal: [10, 10, 10]",
                                                                               "goal: [0, 0, 0]"))
    assert main(["plan", str(scene), "--planner", "informedrrtstar", "--json"]) == 3
    report = json.loads(capsys.readouterr().out)
    assert report["status"] == "crash" and report["error"].startswith("RuntimeError: The transformation is not")
    assert main(["plan", str(scene), "--planner", "informedrrtstar"]) == 3
    assert "crash in" in capsys.readouterr().out
    assert main(["plan", str(scene), "--planner", "rrtconnect", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["error"] is None
