"""The benchmark harness writes every output, keeps going past a crashing planner, and resumes."""

import json
import sqlite3

import numpy as np
import pandas as pd
import pytest
from conftest import REPO, SCENES

from sds_ompl.bench import RUN_COLUMNS, Campaign, format_log, run_campaign, run_seed, summarise
from sds_ompl.bench.folder import CampaignFolderError, prepare_folder, scene_file_record
from sds_ompl.geometry.clearance import path_clearance
from sds_ompl.scene import load_scene

SMALL = dict(
    scenes=[str(SCENES / "paper_single_cuboid.yaml"), str(SCENES / "paper_multi_obstacle.yaml")],
    planners=["sds", "rrtconnect", "irrt"], runs=2, time_limit=2.0, seed=1, save_paths=True,
)


@pytest.fixture(scope="module")
def campaign_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("campaign")
    runs, summary = run_campaign(Campaign(**SMALL), folder, show_progress=False, log=lambda line: None)
    return folder, runs, summary


def test_every_output_is_written(campaign_folder):
    folder, runs, summary = campaign_folder
    for name in ("runs.csv", "summary.csv", "benchmark.db", "logs/paper_single_cuboid.log",
                 "logs/paper_multi_obstacle.log", "plots/time.png", "plots/min_clearance.png",
                 "plots/paper_single_cuboid_paths.png", "plots/paper_multi_obstacle_paths.png"):
        assert (folder / name).is_file(), name
    assert len(list((folder / "paths").rglob("*.csv"))) == 2 * 3 * 2
    assert (folder / "paths" / "paper_multi_obstacle" / "irrt" / "1.csv").read_text().startswith("x,y,z\n")


def test_runs_csv_columns_and_types(campaign_folder):
    folder, _, _ = campaign_folder
    runs = pd.read_csv(folder / "runs.csv")
    assert list(runs.columns) == list(RUN_COLUMNS)
    assert len(runs) == 2 * 3 * 2
    assert set(runs["planner"]) == {"sds", "rrtconnect", "irrt"}
    assert list(dict.fromkeys(runs["scene"])) == ["paper_single_cuboid", "paper_multi_obstacle"]  # campaign order
    assert runs["status"].isin(["exact", "approximate", "timeout", "crash"]).all()
    for column in ("time_s", "path_length", "min_clearance", "mean_clearance", "smoothness", "total_energy",
                   "collision_energy", "path_energy", "simplified_length", "simplified_min_clearance"):
        assert pd.api.types.is_float_dtype(runs[column]), column
    for column in ("run", "seed", "iterations", "segments", "nodes"):
        assert pd.api.types.is_integer_dtype(runs[column]), column
    for column in ("solved", "exact", "collision_free"):
        assert pd.api.types.is_bool_dtype(runs[column]), column
    assert runs["exact"].all() and runs["collision_free"].all()
    sds = runs[runs["planner"] == "sds"]
    assert (sds.groupby("scene")["iterations"].nunique() == 1).all()  # deterministic sweeps
    assert (sds["nodes"] == 100).all()


def test_summary(campaign_folder):
    folder, runs, _ = campaign_folder
    summary = pd.read_csv(folder / "summary.csv")
    assert len(summary) == 6
    row = summary[(summary["scene"] == "paper_multi_obstacle") & (summary["planner"] == "irrt")].iloc[0]
    group = runs[(runs["scene"] == "paper_multi_obstacle") & (runs["planner"] == "irrt")]
    assert row["runs"] == 2 and row["success_rate"] == 1.0
    assert row["time_s_median"] == pytest.approx(group["time_s"].median())
    assert row["min_clearance_q1"] <= row["min_clearance_median"] <= row["min_clearance_q3"]


def test_database_holds_the_runs_and_the_extra_columns(campaign_folder):
    folder, runs, _ = campaign_folder
    with sqlite3.connect(folder / "benchmark.db") as database:
        columns = {row[1] for row in database.execute("PRAGMA table_info(runs)")}
        assert {"time", "solution_length", "iterations", "min_clearance", "collision_free", "total_energy"} <= columns
        assert database.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == len(runs)
        stored = database.execute(
            "SELECT r.min_clearance, r.iterations FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id "
            "JOIN experiments e ON r.experimentid = e.id WHERE p.name = 'geometric_sds' AND e.name = 'paper_multi_obstacle'"
        ).fetchall()
    expected = runs[(runs["scene"] == "paper_multi_obstacle") & (runs["planner"] == "sds")]
    np.testing.assert_allclose([value for value, _ in stored], expected["min_clearance"], rtol=1e-12)
    assert [count for _, count in stored] == expected["iterations"].tolist()


def test_saved_paths_agree_with_the_csv(campaign_folder):
    folder, runs, _ = campaign_folder
    for row in runs.itertuples():
        path = pd.read_csv(folder / "paths" / row.scene / row.planner / f"{row.run}.csv").to_numpy()
        clearance = path_clearance(load_scene(SCENES / f"{row.scene}.yaml"), path)
        assert clearance.min_clearance == pytest.approx(row.min_clearance, abs=1e-12)
        assert clearance.collision_free == row.collision_free
        assert len(path) == row.nodes


def test_resume_does_not_repeat_finished_scenes(tmp_path):
    campaign = Campaign(**{**SMALL, "scenes": SMALL["scenes"][:1], "planners": ["sds", "rrtconnect"], "save_paths": False})
    run_campaign(campaign, tmp_path, show_progress=False, plots=False, log=lambda line: None)
    part = tmp_path / "parts" / "paper_single_cuboid.csv"
    first = part.stat().st_mtime_ns
    lines = []
    extended = Campaign(**{**SMALL, "scenes": SMALL["scenes"], "planners": ["sds", "rrtconnect"], "save_paths": False})
    runs, _ = run_campaign(extended, tmp_path, resume=True, show_progress=False, plots=False, log=lines.append)
    assert part.stat().st_mtime_ns == first
    assert any("paper_single_cuboid: complete" in line for line in lines)
    assert len(runs) == 2 * 2 * 2
    changed = Campaign(**{**SMALL, "scenes": SMALL["scenes"][:1], "planners": ["sds"], "save_paths": False})
    with pytest.raises(CampaignFolderError, match=r"another campaign.*planners: \['sds', 'rrtconnect'\] there, \['sds'\] now"):
        run_campaign(changed, tmp_path, resume=True, show_progress=False, plots=False, log=lines.append)
    assert part.stat().st_mtime_ns == first  # refused before anything ran


def test_scene_files_are_recorded_relative_to_the_campaign_folder_then_absolute(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    record = scene_file_record("runs/first", {"inside": "runs/first/scenes/a.yaml", "beside": "scenes/b.yaml",
                                              "given_absolute": tmp_path / "c.yaml"})
    assert record == {"inside": ["scenes/a.yaml", str(tmp_path / "runs/first/scenes/a.yaml")],
                      "beside": ["../../scenes/b.yaml", str(tmp_path / "scenes/b.yaml")],
                      "given_absolute": ["../../c.yaml", str(tmp_path / "c.yaml")]}


def test_resume_from_another_working_folder_is_the_same_campaign(tmp_path):
    description = {"planners": ["sds"], "runs": 1, "scenes": ["a"], "scene_files": {"a": ["../a.yaml", "/x/a.yaml"]}}
    prepare_folder(tmp_path / "out", description)
    (tmp_path / "out" / "runs.csv").write_text("scene\n")
    moved = {**description, "scene_files": {"a": ["../../elsewhere/a.yaml", "/y/a.yaml"]}}
    prepare_folder(tmp_path / "out", moved, resume=True)  # where the scene files are is no difference
    assert json.loads((tmp_path / "out" / "campaign.json").read_text())["scene_files"] == moved["scene_files"]
    with pytest.raises(CampaignFolderError, match=r"runs: 1 there, 2 now"):
        prepare_folder(tmp_path / "out", {**moved, "runs": 2}, resume=True)


def test_a_used_folder_is_refused_and_overwrite_leaves_nothing_stale(tmp_path):
    first = Campaign(**{**SMALL, "scenes": SMALL["scenes"][:1], "planners": ["rrtconnect", "sds"], "runs": 1})
    run_campaign(first, tmp_path, show_progress=False, plots=False, log=lambda line: None)
    assert (tmp_path / "paths" / "paper_single_cuboid" / "sds" / "0.csv").exists()
    (tmp_path / "my_notes.txt").write_text("mine")
    second = Campaign(**{**SMALL, "scenes": SMALL["scenes"][:1], "planners": ["rrt"], "runs": 1})
    with pytest.raises(CampaignFolderError, match="already holds a campaign's results"):
        run_campaign(second, tmp_path, show_progress=False, plots=False, log=lambda line: None)
    runs, _ = run_campaign(second, tmp_path, overwrite=True, show_progress=False, plots=False, log=lambda line: None)
    assert set(runs["planner"]) == {"rrt"}
    assert not (tmp_path / "paths" / "paper_single_cuboid" / "sds").exists()  # nothing of the first campaign
    assert (tmp_path / "my_notes.txt").read_text() == "mine"  # nor of anyone else's files lost
    environment = json.loads((tmp_path / "environment.json").read_text())
    assert environment["packages"]["ompl"] and environment["seed"] == 1 and environment["cpu_count"] >= 1


def test_cli_refuses_a_used_folder_with_exit_2(tmp_path, capsys):
    from sds_ompl.cli import main

    scene = str(SCENES / "paper_single_cuboid.yaml")
    assert main(["bench", scene, "--planners", "rrtconnect", "--runs", "1", "--out", str(tmp_path)]) == 0
    assert main(["bench", scene, "--planners", "rrt", "--runs", "1", "--out", str(tmp_path)]) == 2
    assert "use --resume to continue the same campaign, --overwrite to replace it" in capsys.readouterr().err


PLUGIN = """
import os
import time

from ompl import base as ob

from sds_ompl.planners import SDS, register_planner


class ExplodingSDS(SDS):
    def plan(self, ptc):
        raise RuntimeError("boom")


class HangingSDS(SDS):
    def plan(self, ptc):
        time.sleep(60)  # ignores the termination condition
        return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)


class DyingSDS(SDS):
    def plan(self, ptc):
        os._exit(9)  # the worker process dies mid-solve


class RaisingPlanner(ob.Planner):  # not one of the package's planners: its exception goes through OMPL

    def __init__(self, si):
        super().__init__(si, "raising")

    def solve(self, ptc):
        raise RuntimeError("solve raised")


for name, cls in (("exploding", ExplodingSDS), ("hanging", HangingSDS), ("dying", DyingSDS)):
    register_planner(f"{name}-{PREFIX}", lambda si, scene, cls=cls: cls(si, scene))
register_planner(f"raising-{PREFIX}", lambda si, scene: RaisingPlanner(si))
register_planner(f"badfactory-{PREFIX}", lambda si, scene: 1 / 0)
"""


@pytest.fixture
def plugin(tmp_path, monkeypatch, request):
    """A plugin module registering misbehaving planners; the workers import it through PYTHONPATH."""
    prefix = request.node.name.replace("[", "_").replace("]", "_")[:40]
    folder = tmp_path / "plugin"
    folder.mkdir()
    module = f"misbehaving_{abs(hash(prefix)) % 10**8}"
    (folder / f"{module}.py").write_text(f"PREFIX = {prefix!r}\n" + PLUGIN)
    monkeypatch.syspath_prepend(str(folder))
    monkeypatch.setenv("PYTHONPATH", str(folder))
    return module, prefix


def test_a_planner_that_raises_is_a_failed_run_and_the_campaign_goes_on(tmp_path, plugin):
    module, prefix = plugin
    campaign = Campaign(**{**SMALL, "scenes": SMALL["scenes"][:1], "planners": [f"exploding-{prefix}", "rrtconnect"],
                           "save_paths": False, "plugins": [module]})
    runs, summary = run_campaign(campaign, tmp_path / "out", show_progress=False, plots=False, log=lambda line: None)
    exploded = runs[runs["planner"] == f"exploding-{prefix}"]
    assert len(exploded) == 2 and (exploded["status"] == "crash").all() and not exploded["solved"].any()
    assert (runs[runs["planner"] == "rrtconnect"]["status"] == "exact").all()
    assert summary.set_index("planner").loc[f"exploding-{prefix}", "crashes"] == 2


def test_a_hung_planner_is_a_timeout_a_dead_worker_a_crash_and_the_campaign_goes_on(tmp_path, plugin):
    module, prefix = plugin
    planners = [f"hanging-{prefix}", f"dying-{prefix}", "rrtconnect"]
    campaign = Campaign(scenes=SMALL["scenes"][:1], planners=planners, runs=2, time_limit=0.2, grace=0.5,
                        simplify=False, plugins=[module])
    lines = []
    runs, _ = run_campaign(campaign, tmp_path / "out", show_progress=False, plots=False, log=lines.append)
    status = runs.groupby("planner")["status"].agg(list).to_dict()
    assert status == {planners[0]: ["timeout"] * 2, planners[1]: ["crash"] * 2, "rrtconnect": ["exact"] * 2}
    hung = runs[runs["planner"] == planners[0]]
    assert (hung["time_s"] >= 0.7).all() and (hung["time_s"] < 30).all()  # stopped at limit + grace, not at 60 s
    assert sum("a timeout" in line for line in lines) == 2 and sum("status 9" in line for line in lines) == 2
    seeds = runs.set_index(["planner", "run"])["seed"]
    assert seeds[("rrtconnect", 1)] == run_seed(1, "paper_single_cuboid", "rrtconnect", 1)
    with sqlite3.connect(tmp_path / "out" / "benchmark.db") as database:
        assert database.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 6


def test_a_planner_or_factory_that_raises_costs_only_its_own_runs(tmp_path, plugin):
    module, prefix = plugin
    planners = [f"raising-{prefix}", f"badfactory-{prefix}", "rrtconnect"]
    campaign = Campaign(scenes=SMALL["scenes"][:1], planners=planners, runs=2, time_limit=1.0, simplify=False,
                        plugins=[module])
    lines = []
    runs, _ = run_campaign(campaign, tmp_path / "out", show_progress=False, plots=True, log=lines.append)
    status = runs.groupby("planner")["status"].agg(list).to_dict()
    assert status == {planners[0]: ["crash"] * 2, planners[1]: ["crash"] * 2, "rrtconnect": ["exact"] * 2}
    assert (tmp_path / "out" / "plots" / "time.png").exists()
    assert any(f"{planners[0]}: 2 of 2 runs crashed; run 0: RuntimeError: solve raised" in line for line in lines)
    assert any(f"{planners[1]}: 2 of 2 runs crashed; run 0: ZeroDivisionError" in line for line in lines)
    text = (tmp_path / "out" / "runs.csv").read_text().splitlines()
    header = text[0].split(",")
    exact_row = next(line.split(",") for line in text[1:] if ",rrtconnect,0," in line)
    assert "." not in exact_row[header.index("iterations")] and "." not in exact_row[header.index("segments")]


def test_a_campaign_names_each_planner_and_scene_once(tmp_path):
    from sds_ompl.bench.harness import CampaignError

    with pytest.raises(ValueError, match="planners named more than once: sds"):
        Campaign(scenes=SMALL["scenes"], planners=["sds", "rrt", "sds"])
    twice = Campaign(scenes=[SMALL["scenes"][0]] * 2, planners=["rrt"], runs=1)
    with pytest.raises(CampaignError, match="scenes given more than once .*paper_single_cuboid"):
        run_campaign(twice, tmp_path / "out", show_progress=False, log=lambda line: None)
    assert not (tmp_path / "out").exists()


def test_cli_leaves_no_output_folder_when_it_refuses_a_campaign(tmp_path, capsys):
    from sds_ompl.cli import main

    scene = SMALL["scenes"][0]
    assert main(["bench", scene, scene, "--out", str(tmp_path / "a" / "b")]) == 2
    assert "SCENE: scenes given more than once" in capsys.readouterr().err
    assert not (tmp_path / "a").exists()
    (tmp_path / "file").write_text("x")
    assert main(["bench", scene, "--out", str(tmp_path / "file")]) == 2
    assert "cannot create the output folder: a file of that name exists" in capsys.readouterr().err


def test_an_unreachable_scheduler_is_refused_before_anything_is_written(tmp_path):
    pytest.importorskip("distributed")
    from sds_ompl.bench.harness import CampaignError

    campaign = Campaign(scenes=SMALL["scenes"][:1], planners=["rrt"], runs=1)
    with pytest.raises(CampaignError, match="cannot reach the Dask scheduler 'tcp://127.0.0.1:bad'"):
        run_campaign(campaign, tmp_path / "out", scheduler="tcp://127.0.0.1:bad", show_progress=False,
                     log=lambda line: None)
    assert not (tmp_path / "out").exists()


def test_aorrtc_runs_in_the_harness(tmp_path):
    campaign = Campaign(scenes=SMALL["scenes"][:1], planners=["aorrtc"], runs=1, time_limit=0.1, simplify=False)
    runs, _ = run_campaign(campaign, tmp_path, show_progress=False, plots=False, log=lambda line: None)
    assert runs["status"].tolist() == ["exact"] and runs["collision_free"].all()


def test_the_log_is_ompls_format_and_planner_arena_reads_it(tmp_path):
    from ompl import tools as ot

    from sds_ompl.bench.ompl_log import LOG_COLUMNS

    experiment = {"name": "toy", "started": "2026-01-02 03:04:05", "seed": 7, "time_limit": 2.5,
                  "memory_limit": 4096, "runs": 2, "duration": 1.25, "host": "h", "cpu": "a cpu"}
    records = {"sds": [
        {"seed": 11, "properties": {"time REAL": "0.1", "status ENUM": "6", "solved BOOLEAN": "1"},
         "measured": {"iterations": 5, "min_clearance": 0.25, "collision_free": True}},
        {"seed": 12, "properties": {"time REAL": "0.2", "status ENUM": "4", "solved BOOLEAN": "0"}, "measured": {}},
    ]}
    text = format_log(experiment, "the setup", {"sds": {"step": "0.1", "nodes": "100"}}, records)
    lines = text.splitlines()
    assert lines[1:5] == ["Experiment toy", "0 experiment properties", "Running on h", "Starting at 2026-01-02 03:04:05"]
    assert "2.5 seconds per run" in lines and "7 is the random seed" in lines
    at = lines.index("geometric_sds")
    assert lines[at + 1:at + 4] == ["2 common properties", "nodes = 100", "step = 0.1"]
    assert lines[at + 4] == f"{3 + len(LOG_COLUMNS)} properties for each run"
    assert lines[at + 5:at + 8] == ["solved BOOLEAN", "status ENUM", "time REAL"]  # sorted, as OMPL writes them
    runs_at = lines.index("2 runs")
    assert lines[runs_at + 1] == "1; 6; 0.1; 11; 5; 0.25; 1; ; ; ; ; ; ; ; "
    assert lines[runs_at + 2] == "0; 4; 0.2; 12; ; ; ; ; ; ; ; ; ; ; "
    (tmp_path / "toy.log").write_text(text)
    ot.readBenchmarkLog(str(tmp_path / "toy.db"), [str(tmp_path / "toy.log")], False)
    with sqlite3.connect(tmp_path / "toy.db") as database:
        assert database.execute("SELECT timelimit, seed, runcount FROM experiments").fetchone() == (2.5, "7", 2)
        assert database.execute("SELECT settings FROM plannerConfigs").fetchone()[0] == "nodes = 100\n;step = 0.1\n;"
        assert database.execute("SELECT time, status, seed, min_clearance, iterations FROM runs").fetchall() == [
            (0.1, 6, 11, 0.25, 5), (0.2, 4, 12, None, None)]


def test_summarise_counts_collision_free_exact_runs():
    runs = pd.DataFrame({
        "scene": ["s"] * 3, "planner": ["p"] * 3, "exact": [True, True, False], "collision_free": [True, False, None],
        "status": ["exact", "exact", "timeout"], "time_s": [1.0, 3.0, 9.0], "iterations": [1, 2, 3],
        "path_length": [1.0, 2.0, None], "min_clearance": [0.5, -0.1, None],
    })
    row = summarise(runs).iloc[0]
    assert row["success_rate"] == pytest.approx(2 / 3)
    assert row["exact_collision_free_rate"] == pytest.approx(1 / 3)
    assert row["time_s_median"] == pytest.approx(2.0)  # over exact runs only


def test_cli_bench_small(tmp_path):
    from sds_ompl.cli import main

    status = main(["bench", str(SCENES / "paper_rv2f_cylinder.yaml"), "--planners", "sds,rrt", "--runs", "2",
                   "--out", str(tmp_path), "--no-simplify"])
    assert status == 0
    runs = pd.read_csv(tmp_path / "runs.csv")
    assert runs["simplified_length"].isna().all()
    assert (runs["status"] == "exact").all()


@pytest.mark.parametrize(
    ("argv", "message"),
    [(["--runs", "0"], "--runs must be >= 1"), (["--time-limit", "-1"], "--time-limit must be > 0")],
)
def test_cli_bench_bad_options(argv, message, capsys, tmp_path):
    from sds_ompl.cli import main

    with pytest.raises(SystemExit, match="2"):
        main(["bench", "--out", str(tmp_path), *argv])
    assert message in capsys.readouterr().err


def test_cli_bench_unknown_planner_runs_nothing(capsys, tmp_path):
    from sds_ompl.cli import main

    assert main(["bench", "--out", str(tmp_path / "out"), "--planners", "sds,bogus"]) == 2
    assert "sds-ompl: error: --planners: unknown planner bogus" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_cli_bench_bad_scene_runs_nothing(tmp_path, capsys):
    from sds_ompl.cli import main

    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\n")
    assert main(["bench", str(SCENES / "paper_rv2f_cylinder.yaml"), str(bad), "--out", str(tmp_path / "out")]) == 2
    assert "is a required property" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_parallel_scenes_give_one_process_rows_and_each_run_its_own_seed(tmp_path):
    campaign = Campaign(**{**SMALL, "planners": ["rrtconnect", "sds"], "save_paths": False, "seed": 7})
    columns = ["scene", "planner", "run", "seed", "status", "iterations", "path_length", "min_clearance"]
    one, _ = run_campaign(campaign, tmp_path / "one", jobs=1, show_progress=False, plots=False, log=lambda line: None)
    two, _ = run_campaign(campaign, tmp_path / "two", jobs=2, show_progress=False, plots=False, log=lambda line: None)
    pd.testing.assert_frame_equal(one[columns], two[columns])
    assert len(two) == 2 * 2 * 2 and (two["status"] == "exact").all()
    assert two["seed"].tolist() == [run_seed(7, row.scene, row.planner, row.run) for row in two.itertuples()]
    assert two["seed"].nunique() == len(two)
    assert list(dict.fromkeys(two["scene"])) == ["paper_single_cuboid", "paper_multi_obstacle"]


def test_log_columns_are_unique_and_the_database_builds(tmp_path):
    campaign = Campaign(scenes=[SMALL["scenes"][0]], planners=["rrtstar", "sds"], runs=1, time_limit=0.2,
                        simplify=False)
    run_campaign(campaign, tmp_path, show_progress=False, plots=False, log=lambda line: None)
    log = (tmp_path / "logs" / "paper_single_cuboid.log").read_text().splitlines()
    at = next(index for index, line in enumerate(log) if line.endswith("properties for each run"))
    names = [line.rsplit(" ", 1)[0] for line in log[at + 1:at + 1 + int(log[at].split()[0])]]
    assert len(names) == len(set(names)) and {"time", "iterations", "min_clearance"} <= set(names)
    with sqlite3.connect(tmp_path / "benchmark.db") as database:
        assert database.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 2


def test_ctrl_c_stops_at_once_with_130_and_the_folder_resumes(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    scenes = [str(SCENES / "paper_single_cuboid.yaml"), str(SCENES / "paper_multi_obstacle.yaml")]
    command = [sys.executable, "-c", "from sds_ompl.cli import console_main; console_main()", "bench", *scenes,
               "--planners", "rrtstar", "--runs", "3", "--time-limit", "0.5", "--no-simplify", "--out", str(tmp_path)]
    # Ctrl-C's default action in the child even where this process was started with SIGINT ignored (a
    # background job of a non-interactive shell), which the child would inherit and so never see the signal
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while not (tmp_path / "parts" / "paper_single_cuboid.csv").exists() and time.monotonic() < deadline:
        time.sleep(0.02)
    time.sleep(0.3)  # inside the second scene's runs
    interrupted = time.monotonic()
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=120)
    assert time.monotonic() - interrupted < 5  # at once, not after the scene's remaining runs
    assert process.returncode == 130, err[-2000:]
    assert err.strip().splitlines()[-1] == "sds-ompl: interrupted; every finished scene is on disk (bench --resume continues)"
    assert "Traceback" not in err and "terminate called" not in err
    assert not (tmp_path / "parts" / "paper_multi_obstacle.csv").exists()
    campaign = Campaign(scenes=scenes, planners=["rrtstar"], runs=3, time_limit=0.5, simplify=False)
    lines = []
    runs, _ = run_campaign(campaign, tmp_path, resume=True, show_progress=False, plots=False, log=lines.append)
    assert len(runs) == 6 and "paper_single_cuboid: complete" in lines[0]


def test_python_planners_settings_reach_the_log_and_planner_arena(tmp_path):
    campaign = Campaign(scenes=[SMALL["scenes"][0]], planners=["sds", "sds-var", "irrt"], runs=1, time_limit=2.0,
                        simplify=False)
    run_campaign(campaign, tmp_path, show_progress=False, plots=False, log=lambda line: None)
    log = (tmp_path / "logs" / "paper_single_cuboid.log").read_text()
    sds_specs = log[log.index("Planner sds specs:"):log.index("Planner sds-var specs:")]
    assert "Reports approximate solutions: Yes" in sds_specs and "step nodes temperature" in sds_specs
    with sqlite3.connect(tmp_path / "benchmark.db") as database:
        configs = dict(database.execute("SELECT name, settings FROM plannerConfigs").fetchall())
    assert "variable_step = 0" in configs["geometric_sds"] and "variable_step = 1" in configs["geometric_sds-var"]
    assert "goal_bias = 0.05" in configs["geometric_irrt"]


def test_plots_wrap_at_four_panels_and_large_scenes_draw_a_bounded_number_of_obstacles(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image

    from sds_ompl.bench.plots import write_plots
    from sds_ompl.geometry.drawing import MAX_DRAWN, draw_obstacles
    from sds_ompl.scene import scene_from_dict
    from sds_ompl.scene.random_scenes import random_scene_document

    rows = [{**{column: None for column in RUN_COLUMNS}, "scene": f"s{k}", "planner": "p", "run": 0,
             "exact": k != 3, "collision_free": k != 3, "time_s": 0.001 * (k + 1), "min_clearance": 0.1}
            for k in range(9)]
    write_plots(pd.DataFrame(rows), [], tmp_path)
    with Image.open(tmp_path / "plots" / "time.png") as image:
        width, height = image.size
    assert width == 4 * 450 and height == 3 * 420  # 9 scenes: 4 a row, 3 rows
    big = scene_from_dict(random_scene_document(1, obstacles=MAX_DRAWN + 50))
    figure = plt.figure()
    assert draw_obstacles(figure.add_subplot(projection="3d"), big.obstacles) == 50
    plt.close(figure)


def test_a_scenes_rows_are_the_same_alone_after_another_scene_resumed_and_with_jobs(tmp_path):
    cuboid, multi = SMALL["scenes"]
    # rrt and kpiece1 own generators from their construction; irrt has its own; simplification draws too
    options = dict(planners=["rrtconnect", "irrt", "rrt", "kpiece1"], runs=2, time_limit=2.0, simplify=True)
    columns = ["planner", "run", "seed", "status", "iterations", "path_length", "min_clearance",
               "simplified_length"]

    def rows_of(scenes, folder, jobs=1, **kwargs):
        runs, _ = run_campaign(Campaign(scenes=scenes, **options), folder, jobs=jobs, show_progress=False,
                               plots=False, log=lambda line: None, **kwargs)
        return runs[runs["scene"] == "paper_multi_obstacle"][columns].reset_index(drop=True)

    alone = rows_of([multi], tmp_path / "alone")
    pd.testing.assert_frame_equal(alone, rows_of([multi], tmp_path / "again"))
    pd.testing.assert_frame_equal(alone, rows_of([cuboid, multi], tmp_path / "after"))
    pd.testing.assert_frame_equal(alone, rows_of([cuboid, multi], tmp_path / "jobs", jobs=2))
    rows_of([cuboid], tmp_path / "resumed")
    pd.testing.assert_frame_equal(alone, rows_of([cuboid, multi], tmp_path / "resumed", resume=True))
    assert alone["seed"].tolist() == [run_seed(1, "paper_multi_obstacle", row.planner, row.run)
                                      for row in alone.itertuples()]


def test_a_dask_run_gives_the_rows_of_a_local_run(tmp_path):
    distributed = pytest.importorskip("distributed")

    campaign = Campaign(scenes=SMALL["scenes"], planners=["rrtconnect", "sds"], runs=2, time_limit=2.0,
                        simplify=False)
    local, _ = run_campaign(campaign, tmp_path / "local", show_progress=False, plots=False, log=lambda line: None)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True, dashboard_address=None) as cluster:
        remote, _ = run_campaign(campaign, tmp_path / "dask", scheduler=cluster.scheduler_address,
                                 show_progress=False, plots=False, log=lambda line: None)
    columns = ["scene", "planner", "run", "seed", "status", "iterations", "path_length", "min_clearance"]
    pd.testing.assert_frame_equal(local[columns], remote[columns])
    assert remote["seed"].tolist() == [run_seed(1, row.scene, row.planner, row.run) for row in remote.itertuples()]
    assert (tmp_path / "dask" / "benchmark.db").exists() and (tmp_path / "dask" / "logs" / "paper_multi_obstacle.log").exists()



@pytest.mark.parametrize(("source", "message"), [
    (None, "cannot import 'broken_plugin_for_sds': ModuleNotFoundError"),
    ("def oops(:\n", "cannot import 'broken_plugin_for_sds': SyntaxError"),
    ("from sds_ompl.planners import register_planner\nregister_planner('sds', lambda si, scene: None)\n",
     "cannot import 'broken_plugin_for_sds': ValueError: planner name 'sds' is taken"),
])
def test_cli_bench_names_a_plugin_it_cannot_import(tmp_path, capsys, monkeypatch, source, message):
    import sys

    from sds_ompl.cli import main

    if source is not None:
        (tmp_path / "broken_plugin_for_sds.py").write_text(source)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "broken_plugin_for_sds", raising=False)
    assert main(["bench", "--plugin", "broken_plugin_for_sds", "--out", str(tmp_path / "out")]) == 2
    assert f"sds-ompl: error: --plugin: {message}" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_every_output_of_a_campaign_honours_the_umask(tmp_path):
    import os

    previous = os.umask(0o022)
    try:
        campaign = Campaign(scenes=SMALL["scenes"][:1], planners=["rrtconnect", "sds"], runs=1, simplify=False)
        run_campaign(campaign, tmp_path / "out", show_progress=False, log=lambda line: None)
    finally:
        os.umask(previous)
    files = [path for path in (tmp_path / "out").rglob("*") if path.is_file()]
    folders = [path for path in (tmp_path / "out").rglob("*") if path.is_dir()]
    assert {"runs.csv", "benchmark.db", "paper_single_cuboid.log", "0.csv", "time.png"} <= {path.name for path in files}
    assert {path.relative_to(tmp_path): oct(path.stat().st_mode & 0o777) for path in files
            if path.stat().st_mode & 0o777 != 0o644} == {}
    assert all(path.stat().st_mode & 0o777 == 0o755 for path in folders)


def test_a_piped_campaign_gets_a_progress_line_every_ten_seconds():
    import io

    from sds_ompl.bench.executors import PlainProgress

    now = [0.0]
    stream = io.StringIO()
    progress = PlainProgress(560, stream, every=10.0, clock=lambda: now[0])
    for second in range(1, 26):  # a run a second for 25 s: lines at 10 and 20 s, and one at the end
        now[0] = float(second)
        progress.update()
    progress.close()
    assert stream.getvalue().splitlines() == ["benchmark: 10 of 560 runs (2 %), 10 s",
                                              "benchmark: 20 of 560 runs (4 %), 20 s",
                                              "benchmark: 25 of 560 runs (4 %), 25 s"]


def test_bench_piped_prints_progress_lines_not_a_bar(tmp_path):
    import subprocess
    import sys

    result = subprocess.run(
        [sys.executable, "-c", "from sds_ompl.cli import console_main; console_main()", "bench",
         str(SCENES / "paper_single_cuboid.yaml"), "--planners", "rrtconnect", "--runs", "2", "--no-report",
         "--out", str(tmp_path / "out")], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    assert "benchmark: 2 of 2 runs (100 %)" in result.stderr and "\r" not in result.stderr


def test_paper_tables_says_its_table_3_runs_are_not_the_campaigns(tmp_path):
    """The main job writes summary.csv (the campaign's runs) and paper_tables.md (Table 3's own runs): the random
    planners' figures differ between them, and paper_tables.md says why beside its Table 3."""
    import subprocess
    import sys

    result = subprocess.run([sys.executable, str(REPO / "benchmarks" / "paper_tables.py"), "--runs", "2",
                             "--repeats", "1", "--out", str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-2000:]
    table3 = (tmp_path / "paper_tables.md").read_text().split("## Table 3")[1]
    assert "The benchmark campaign (`runs.csv`, `summary.csv`" in table3 and "differ between the two" in table3
