"""The benchmark harness writes every output, keeps going past a crashing planner, and resumes."""

import json
import sqlite3

import numpy as np
import pandas as pd
import pytest
from conftest import SCENES

from sds_ompl.bench import RUN_COLUMNS, Campaign, add_columns_to_log, run_campaign, summarise
from sds_ompl.bench.folder import CampaignFolderError
from sds_ompl.geometry.clearance import path_clearance
from sds_ompl.planners import SDS, registry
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


class ExplodingSDS(SDS):
    """A planner whose every solve raises."""

    def plan(self, ptc):
        raise RuntimeError("boom")


def test_a_planner_that_raises_is_a_failed_run_and_the_campaign_goes_on(tmp_path, monkeypatch):
    def exploding(si, scene, **options):
        return ExplodingSDS(si, scene, name="exploding")

    spec = registry.PlannerSpec("exploding", "test")
    monkeypatch.setitem(registry.PLANNERS, "exploding", spec)
    original = registry.make_planner
    monkeypatch.setattr(
        "sds_ompl.bench.harness.make_planner",
        lambda name, si, scene, **kw: exploding(si, scene) if name == "exploding" else original(name, si, scene, **kw),
    )
    campaign = Campaign(**{**SMALL, "scenes": SMALL["scenes"][:1], "planners": ["exploding", "rrtconnect"],
                           "save_paths": False})
    runs, summary = run_campaign(campaign, tmp_path, show_progress=False, plots=False, log=lambda line: None)
    exploded = runs[runs["planner"] == "exploding"]
    assert len(exploded) == 2 and (exploded["status"] == "crash").all() and not exploded["solved"].any()
    assert (runs[runs["planner"] == "rrtconnect"]["status"] == "exact").all()
    assert summary.set_index("planner").loc["exploding", "crashes"] == 2


def test_log_rewriting_adds_columns(tmp_path):
    log = tmp_path / "x.log"
    log.write_text(
        "geometric_sds\n1 common properties\na = 1\n2 properties for each run\ntime REAL\nsolved BOOLEAN\n"
        "2 runs\n0.1; 1; \n0.2; 0; \n.\n"
    )
    add_columns_to_log(log, {"sds": [{"iterations": 5, "min_clearance": 0.25, "collision_free": True}, {}]})
    text = log.read_text().splitlines()
    assert text[3] == "11 properties for each run"
    assert "min_clearance REAL" in text and "arm_feasible BOOLEAN" in text
    runs_at = text.index("2 runs")
    assert text[runs_at + 1] == "0.1; 1; 5; 0.25; 1; ; ; ; ; ; ; "
    assert text[runs_at + 2] == "0.2; 0; ; ; ; ; ; ; ; ; ; "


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


def test_a_planner_that_crashes_ompl_benchmark_is_refused_up_front(tmp_path, capsys):
    from sds_ompl.cli import main

    assert main(["bench", str(SCENES / "paper_rv2f_cylinder.yaml"), "--planners", "sds,aorrtc", "--out",
                 str(tmp_path / "out")]) == 2
    assert "aorrtc cannot be benchmarked" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_cli_bench_bad_scene_runs_nothing(tmp_path, capsys):
    from sds_ompl.cli import main

    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\n")
    assert main(["bench", str(SCENES / "paper_rv2f_cylinder.yaml"), str(bad), "--out", str(tmp_path / "out")]) == 2
    assert "is a required property" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_parallel_scenes_each_in_their_own_process(tmp_path):
    campaign = Campaign(**{**SMALL, "planners": ["rrtconnect", "sds"], "save_paths": False, "seed": 7})
    runs, summary = run_campaign(campaign, tmp_path, jobs=2, show_progress=False, plots=False, log=lambda line: None)
    assert len(runs) == 2 * 2 * 2
    assert (runs["status"] == "exact").all()
    from sds_ompl.bench.harness import scene_seed

    seeds = runs.groupby("scene")["seed"].first()
    assert seeds.to_dict() == {name: scene_seed(7, name) for name in ("paper_single_cuboid", "paper_multi_obstacle")}
    assert list(dict.fromkeys(runs["scene"])) == ["paper_single_cuboid", "paper_multi_obstacle"]


def test_a_planner_reporting_its_own_iterations_keeps_them_and_the_database_builds(tmp_path):
    campaign = Campaign(scenes=[SMALL["scenes"][0]], planners=["rrtstar", "sds"], runs=1, time_limit=0.2,
                        simplify=False)
    run_campaign(campaign, tmp_path, show_progress=False, plots=False, log=lambda line: None)
    log = (tmp_path / "logs" / "paper_single_cuboid.log").read_text()
    rrtstar = log[log.index("geometric_rrtstar"):log.index("geometric_sds")]
    per_run = rrtstar[:rrtstar.index("progress properties")]  # RRT* reports iterations as progress too
    assert per_run.count("\niterations INTEGER") == 1 and "\nmin_clearance REAL" in per_run
    with sqlite3.connect(tmp_path / "benchmark.db") as database:
        assert database.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 2


def test_ctrl_c_stops_after_the_scene_with_130_and_the_folder_resumes(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    scenes = [str(SCENES / "paper_single_cuboid.yaml"), str(SCENES / "paper_multi_obstacle.yaml")]
    command = [sys.executable, "-c", "from sds_ompl.cli import console_main; console_main()", "bench", *scenes,
               "--planners", "rrtstar", "--runs", "3", "--time-limit", "0.4", "--no-simplify", "--out", str(tmp_path)]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not (tmp_path / "campaign.json").exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.3)  # inside the first scene's runs
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130, err[-2000:]
    assert "sds-ompl: interrupted; every finished scene is on disk (bench --resume continues)" in err
    assert "Traceback" not in err and "terminate called" not in err
    assert (tmp_path / "parts" / "paper_single_cuboid.csv").exists()
    assert not (tmp_path / "parts" / "paper_multi_obstacle.csv").exists()
    campaign = Campaign(scenes=scenes, planners=["rrtstar"], runs=3, time_limit=0.4, simplify=False)
    runs, _ = run_campaign(campaign, tmp_path, resume=True, show_progress=False, plots=False, log=lambda line: None)
    assert len(runs) == 6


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


def test_a_scenes_rows_are_the_same_alone_after_another_scene_and_resumed_with_jobs(tmp_path):
    from sds_ompl.bench.harness import scene_seed

    cuboid, multi = SMALL["scenes"]
    options = dict(planners=["rrtconnect", "irrt"], runs=2, time_limit=2.0, simplify=False)
    columns = ["planner", "run", "seed", "status", "iterations", "path_length", "min_clearance"]

    def rows_of(scenes, folder, **kwargs):
        runs, _ = run_campaign(Campaign(scenes=scenes, **options), folder, jobs=2, show_progress=False,
                               plots=False, log=lambda line: None, **kwargs)
        return runs[runs["scene"] == "paper_multi_obstacle"][columns].reset_index(drop=True)

    alone = rows_of([multi], tmp_path / "alone")
    after = rows_of([cuboid, multi], tmp_path / "after")
    pd.testing.assert_frame_equal(alone, after)
    rows_of([cuboid], tmp_path / "resumed")
    resumed = rows_of([cuboid, multi], tmp_path / "resumed", resume=True)
    pd.testing.assert_frame_equal(alone, resumed)
    assert (alone["seed"] == scene_seed(1, "paper_multi_obstacle")).all()


def test_a_dask_run_gives_the_rows_of_a_local_run(tmp_path):
    distributed = pytest.importorskip("distributed")
    from sds_ompl.bench.harness import scene_seed

    campaign = Campaign(scenes=SMALL["scenes"], planners=["rrtconnect", "sds"], runs=2, time_limit=2.0,
                        simplify=False)
    local, _ = run_campaign(campaign, tmp_path / "local", jobs=2, show_progress=False, plots=False,
                            log=lambda line: None)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True, dashboard_address=None) as cluster:
        remote, _ = run_campaign(campaign, tmp_path / "dask", scheduler=cluster.scheduler_address,
                                 show_progress=False, plots=False, log=lambda line: None)
    columns = ["scene", "planner", "run", "seed", "status", "iterations", "path_length", "min_clearance"]
    pd.testing.assert_frame_equal(local[columns], remote[columns])
    assert (remote["seed"] == remote["scene"].map(lambda name: scene_seed(1, name))).all()
    assert (tmp_path / "dask" / "benchmark.db").exists() and (tmp_path / "dask" / "logs" / "paper_multi_obstacle.log").exists()
