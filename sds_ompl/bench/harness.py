"""The benchmark harness: SDS beside RRT, RRT-Connect, IRRT and any OMPL planner, through ``ompl.tools.Benchmark``.

One experiment per scene, every planner on the scene's one validity checker
and motion validator.  Outputs in the campaign folder:

* ``runs.csv``: one row per run, columns :data:`RUN_COLUMNS` (see :func:`result_row`);
* ``summary.csv``: per scene and planner (see :func:`summarise`);
* ``logs/SCENE.log``: OMPL's benchmark log, with this package's per-run
  columns added, and ``benchmark.db``, the Planner Arena database built from
  the logs by ``ompl.tools.readBenchmarkLog``;
* ``paths/SCENE/PLANNER/RUN.csv`` (header ``x,y,z``): every run with ``save_paths``, run 0 always;
* ``plots/``: time and minimum-clearance box plots, one 3D view per scene.

Each scene's results are written when it finishes (``parts/SCENE.csv`` and
its configuration), and ``runs.csv``, ``summary.csv`` and the database are
rebuilt from the parts, so a crash loses at most the scene in progress and
``resume`` skips scenes already complete with the same configuration.
"""

import contextlib
import hashlib
import json
import math
import multiprocessing
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Mapping
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd
from ompl import tools as ot
from tqdm import tqdm

from ..files import write_points_csv, write_text_atomic
from ..planners.irrt import IRRT
from ..planners.problem import scene_setup
from ..planners.registry import PLANNERS, make_planner
from ..scene import Scene, load_scene
from .folder import prepare_folder, write_environment
from .ompl_log import add_columns_to_log, add_planner_settings, write_database
from .query import STATUS_NAMES, measure_run, quiet_ompl, seed_ompl, warm_up

__all__ = [
    "RUN_COLUMNS",
    "DEFAULT_PLANNERS",
    "Campaign",
    "result_row",
    "summarise",
    "run_scene",
    "run_campaign",
    "scene_seed",
]

#: ``runs.csv`` columns, in order, with their units.  Lengths and clearances are in the scene's units;
#: times in seconds; energies are the paper's (dimensionless); ``iterations`` is the sweep count for SDS
#: and the number of tree (or roadmap) vertices for every other planner.
RUN_COLUMNS: dict[str, str] = {
    "scene": "scene name",
    "planner": "registry name",
    "run": "run index from 0",
    "seed": "OMPL's process-wide random seed (IRRT's own generator is seeded from it and the run)",
    "status": "exact, approximate, timeout, crash, invalid_start, invalid_goal, unrecognized_goal_type, ...",
    "solved": "OMPL found a path (exact or approximate)",
    "exact": "OMPL's exact solution",
    "time_s": "planning time reported by OMPL, s",
    "iterations": "SDS sweeps; tree or roadmap vertices otherwise",
    "path_length": "length of the returned path",
    "segments": "segments of the returned path",
    "min_clearance": "exact minimum signed distance to the obstacles over whole segments (negative: inside)",
    "mean_clearance": "mean of the checker's clearance() over the waypoints (OMPL's 'solution clearance')",
    "collision_free": "no segment within TOL.contact (1e-9) of an obstacle, by the exact clearance",
    "smoothness": "OMPL's path smoothness (sum of squared turning terms; lower is smoother)",
    "total_energy": "E = L + w_c C of the path resampled to the energy's nodes (SDS: its own path)",
    "collision_energy": "C of that path",
    "path_energy": "L of that path",
    "nodes": "waypoints of the returned path",
    "simplified_length": "length after OMPL's PathSimplifier (empty without simplification)",
    "simplified_min_clearance": "exact minimum clearance of the simplified path",
    "arm_feasible": "the scene's robot can follow the path (sds_ompl.robots; empty without a robot block)",
    "arm_min_clearance": "smallest distance between the robot's links and the obstacles along the path, mm",
}

DEFAULT_PLANNERS: list[str] = ["sds", "sds-var", "sds-reduce", "sds-0.01", "rrt", "rrtconnect", "irrt"]


@dataclass(frozen=True)
class Campaign:
    """What a benchmark campaign runs.

    Attributes
    ----------
    scenes : list of str
        Scene files.
    planners : list of str
        Registry names.
    runs : int
        Runs per scene and planner.
    time_limit : float
        Seconds per run.
    seed : int
        OMPL's random seed (in each worker process: :func:`scene_seed` of it and the scene's name).
    simplify : bool
        Also simplify each path with OMPL's PathSimplifier and report it.
    save_paths : bool
        Write every run's path as CSV.
    """

    scenes: list[str]
    planners: list[str] = field(default_factory=lambda: list(DEFAULT_PLANNERS))
    runs: int = 20
    time_limit: float = 10.0
    seed: int = 1
    simplify: bool = True
    save_paths: bool = False

    def __post_init__(self):
        for name in self.planners:
            if name not in PLANNERS:
                raise ValueError(f"unknown planner {name!r}")
            if PLANNERS[name].benchmark_failure:
                raise ValueError(f"{name} cannot be benchmarked: {PLANNERS[name].benchmark_failure}")
        if self.runs < 1:
            raise ValueError(f"runs must be >= 1, got {self.runs}")
        if not self.time_limit > 0:
            raise ValueError(f"time_limit must be > 0, got {self.time_limit}")

    def scene_config(self) -> dict[str, Any]:
        """dict: the settings that make a finished scene reusable by ``resume``."""
        return {"planners": list(self.planners), "runs": self.runs, "time_limit": self.time_limit,
                "seed": self.seed, "simplify": self.simplify, "save_paths": self.save_paths}


def _number(value):
    return None if value is None or (isinstance(value, float) and math.isnan(value)) else value


def result_row(
    scene: str,
    planner: str,
    run: int,
    seed: int,
    ompl_run: Mapping[str, Any],
    measured: Mapping[str, Any],
) -> dict[str, Any]:
    """One row of ``runs.csv``: the single definition of a benchmark result.

    Parameters
    ----------
    scene, planner : str
    run, seed : int
    ompl_run : dict
        OMPL's recorded properties of the run (``RunProperties.to_dict()``), keys with their types.
    measured : dict
        What the harness measured on the run's path (see :data:`RUN_COLUMNS`).

    Returns
    -------
    row : dict
        Keys exactly :data:`RUN_COLUMNS`.
    """

    def ompl(name, kind=float):
        for key, value in ompl_run.items():
            if key.rsplit(" ", 1)[0] == name:
                try:
                    return kind(float(value))
                except ValueError:
                    return None
        return None

    status_code = ompl("status", int)
    status = measured.get("status") or STATUS_NAMES.get(status_code, "unknown")
    solved = bool(ompl("solved", int)) if ompl("solved", int) is not None else False
    row = {
        "scene": scene,
        "planner": planner,
        "run": int(run),
        "seed": int(seed),
        "status": status,
        "solved": solved and status in ("exact", "approximate"),
        "exact": status == "exact",
        "time_s": ompl("time"),
        "iterations": measured.get("iterations"),
        "path_length": ompl("solution length") if solved else None,
        "segments": ompl("solution segments", int) if solved else None,
        "min_clearance": measured.get("min_clearance"),
        "mean_clearance": ompl("solution clearance") if solved else None,
        "collision_free": measured.get("collision_free"),
        "smoothness": ompl("solution smoothness") if solved else None,
        "total_energy": measured.get("total_energy"),
        "collision_energy": measured.get("collision_energy"),
        "path_energy": measured.get("path_energy"),
        "nodes": measured.get("nodes"),
        "simplified_length": measured.get("simplified_length"),
        "simplified_min_clearance": measured.get("simplified_min_clearance"),
        "arm_feasible": measured.get("arm_feasible"),
        "arm_min_clearance": measured.get("arm_min_clearance"),
    }
    return {key: _number(row[key]) for key in RUN_COLUMNS}


def _quantiles(column):
    values = column.dropna()
    if values.empty:
        return (None, None, None)
    return tuple(float(values.quantile(q)) for q in (0.25, 0.5, 0.75))


def summarise(runs: pd.DataFrame) -> pd.DataFrame:
    """Per scene and planner: runs, success rates, and quartiles of time, iterations, length and clearance.

    Parameters
    ----------
    runs : pandas.DataFrame
        ``runs.csv``.

    Returns
    -------
    summary : pandas.DataFrame
        ``success_rate``: share of runs with an exact solution; ``exact_collision_free_rate``: exact and
        collision-free by the clearance module; ``*_q1``, ``*_median``, ``*_q3`` over the exact runs.
    """
    rows = []
    for (scene, planner), group in runs.groupby(["scene", "planner"], sort=False):
        exact = group[group["exact"].astype(bool)]
        row = {
            "scene": scene, "planner": planner, "runs": len(group),
            "success_rate": float(group["exact"].astype(bool).mean()),
            "exact_collision_free_rate": float(
                (group["exact"].astype(bool) & group["collision_free"].eq(True)).mean()
            ),
            "crashes": int((group["status"] == "crash").sum()),
        }
        for column in ("time_s", "iterations", "path_length", "min_clearance"):
            q1, median, q3 = _quantiles(exact[column])
            row.update({f"{column}_q1": q1, f"{column}_median": median, f"{column}_q3": q3})
        rows.append(row)
    return pd.DataFrame(rows)


def run_scene(
    scene: Scene,
    campaign: Campaign,
    out_dir: Path,
    progress: Callable[[], Any] | None = None,
    seed: int | None = None,
) -> list[dict[str, Any]]:
    """Benchmark every planner of a campaign on one scene.

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
    campaign : Campaign
    out_dir : Path
        The campaign folder (``logs/`` and ``paths/`` are written under it).
    progress : callable or None
        Called with no argument after each run.
    seed : int or None
        OMPL's seed for this process; default ``campaign.seed``.

    Returns
    -------
    rows : list of dict
        :func:`result_row` rows, planners in campaign order, runs in order.
    """
    seed = seed_ompl(campaign.seed if seed is None else seed)
    setup, checker = scene_setup(scene)
    si = setup.getSpaceInformation()
    warm_up(scene, checker)
    benchmark = ot.Benchmark(setup, scene.name)
    planners = {}
    for name in campaign.planners:
        planner = make_planner(name, si, scene)
        planners[planner.getName()] = planner
        benchmark.addPlanner(planner)
    run_index = {name: 0 for name in planners}
    measured = {name: [] for name in planners}

    def before_run(planner):
        python_planner = planners.get(planner.getName())
        if isinstance(python_planner, IRRT):
            python_planner.seed = [seed, run_index[planner.getName()]]

    def after_run(planner, run):
        name = planner.getName()
        index = run_index[name]
        # Run 0 is always kept: the 3D plot shows it.
        keep = campaign.save_paths or index == 0
        try:
            values = measure_run(scene, setup, planners[name], simplify=campaign.simplify)
            if keep and "path" in values:
                save_to = out_dir / "paths" / scene.name / name / f"{index}.csv"
                save_to.parent.mkdir(parents=True, exist_ok=True)
                write_points_csv(save_to, values["path"])
        except Exception as error:
            values = {"status": "crash", "error": f"{type(error).__name__}: {error}"}
        measured[name].append(values)
        run_index[name] = index + 1
        if progress is not None:
            progress()

    benchmark.setPreRunEvent(before_run)
    benchmark.setPostRunEvent(after_run)
    request = ot.Request(
        maxTime=float(campaign.time_limit), maxMem=4096.0, runCount=int(campaign.runs),
        displayProgress=False, saveConsoleOutput=False, simplify=False,
    )
    benchmark.benchmark(request)
    log = out_dir / "logs" / f"{scene.name}.log"
    log.parent.mkdir(parents=True, exist_ok=True)
    benchmark.saveResultsToFile(str(log))
    experiment = benchmark.getRecordedExperimentData()
    rows = []
    for planner_data in experiment.planners:
        name = planner_data.name.removeprefix("geometric_")
        for index, run in enumerate(planner_data.runs):
            values = measured[name][index] if index < len(measured[name]) else {"status": "crash"}
            rows.append(result_row(scene.name, name, index, seed, run.to_dict(), values))
    add_columns_to_log(log, {name: measured[name] for name in measured})
    add_planner_settings(log, {name: planner.settings() for name, planner in planners.items()
                               if hasattr(planner, "settings") and callable(planner.settings)})
    return rows


def _write_tables(out_dir, scene_order=()):
    order = {name: index for index, name in enumerate(scene_order)}
    parts = sorted((out_dir / "parts").glob("*.csv"), key=lambda part: (order.get(part.stem, len(order)), part.stem))
    if parts:
        runs = pd.concat([pd.read_csv(part) for part in parts], ignore_index=True)
    else:
        runs = pd.DataFrame(columns=list(RUN_COLUMNS))
    runs = runs[list(RUN_COLUMNS)]
    write_text_atomic(out_dir / "runs.csv", runs.to_csv(index=False))
    summary = summarise(runs) if len(runs) else pd.DataFrame()
    write_text_atomic(out_dir / "summary.csv", summary.to_csv(index=False))
    return runs, summary


def _scene_done(out_dir, scene_name, config):
    marker = out_dir / "parts" / f"{scene_name}.json"
    part = out_dir / "parts" / f"{scene_name}.csv"
    if not (marker.exists() and part.exists() and (out_dir / "logs" / f"{scene_name}.log").exists()):
        return False
    try:
        return json.loads(marker.read_text()) == config
    except (OSError, ValueError):
        return False


def _record_scene(out_dir, scene_name, rows, config):
    parts = out_dir / "parts"
    parts.mkdir(parents=True, exist_ok=True)
    write_text_atomic(parts / f"{scene_name}.csv", pd.DataFrame(rows, columns=list(RUN_COLUMNS)).to_csv(index=False))
    write_text_atomic(parts / f"{scene_name}.json", json.dumps(config, sort_keys=True))


def _worker(scene_file, campaign_fields, out_dir, seed):
    """Run one scene in a worker process (``jobs > 1``)."""
    quiet_ompl()
    campaign = Campaign(**campaign_fields)
    scene = load_scene(scene_file)
    return scene.name, run_scene(scene, campaign, Path(out_dir), seed=seed)


def _crash_rows(scene_name, campaign, seed):
    return [
        result_row(scene_name, planner, run, seed, {}, {"status": "crash"})
        for planner in campaign.planners for run in range(campaign.runs)
    ]


def run_campaign(
    campaign: Campaign,
    out_dir: str | os.PathLike[str],
    resume: bool = False,
    jobs: int = 1,
    show_progress: bool = True,
    overwrite: bool = False,
    scheduler: str | None = None,
    plots: bool = True,
    log: Callable[[str], Any] = print,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Run a campaign and write every output (see the module text).

    Parameters
    ----------
    campaign : Campaign
    out_dir : str or Path
    resume : bool
        Continue the same campaign in ``out_dir``: skip scenes already complete there.
    overwrite : bool
        Remove what the tool wrote in ``out_dir`` first.  Without ``resume`` or ``overwrite`` a folder that
        holds a campaign's results is refused (:class:`~sds_ompl.bench.folder.CampaignFolderError`).
    scheduler : str or None
        The address of a ``dask.distributed`` scheduler: the scenes run as tasks on its workers (each in a
        fresh process there, seeded as with ``jobs`` > 1, so a Dask run gives a local run's rows).  Scene
        files, their meshes and ``out_dir`` must be on a filesystem every worker sees; the rows come back to
        this process, which writes the tables.  Needs the ``dist`` extra.
    jobs : int
        Scenes run in parallel worker processes when > 1, each with the seed
        :func:`scene_seed` of its name (so its rows are the same for any
        ``jobs`` > 1, any order and any resume) and isolated from a crash of
        another; 1 runs them all in this process, on one seed stream.
    show_progress : bool
        A progress bar over all runs on the terminal.
    plots : bool
        Write the PNG plots.
    log : callable
        Receives one line per finished or skipped scene.

    Returns
    -------
    runs, summary : pandas.DataFrame
    """
    out_dir = Path(out_dir)
    config = campaign.scene_config()
    scenes = [load_scene(path) for path in campaign.scenes]  # validate them all before running any
    # One process for all scenes draws one seed stream; a process per scene draws a seed of its own: the two
    # give different rows, so which one ran is part of what a campaign is (the number of processes is not).
    mode = "one process" if jobs <= 1 and scheduler is None else "a process per scene"
    prepare_folder(out_dir, {**config, "scenes": [scene.name for scene in scenes], "processes": mode},
                   resume=resume, overwrite=overwrite)
    write_environment(out_dir, campaign.seed)
    pending = []
    for index, scene in enumerate(scenes):
        if resume and _scene_done(out_dir, scene.name, config):
            log(f"{scene.name}: complete in {out_dir}, skipped (--resume)")
        else:
            pending.append((index, scene))
    order = [scene.name for scene in scenes]
    total = len(pending) * len(campaign.planners) * campaign.runs
    bar = _progress_bar(total, show_progress)
    started = time.perf_counter()
    try:
        if scheduler is not None:
            _run_on_dask(scheduler, pending, campaign, out_dir, bar, config, log, started, order)
        elif jobs <= 1:
            with _interrupt_between_scenes(log) as interrupted:
                for _, scene in pending:
                    rows = run_scene(scene, campaign, out_dir, progress=bar.update if bar else None)
                    _finish_scene(out_dir, scene.name, rows, config, log, started, order)
                    if interrupted():
                        raise KeyboardInterrupt
        else:
            _run_parallel(pending, campaign, out_dir, jobs, bar, config, log, started, order)
    finally:
        if bar is not None:
            bar.close()
    runs, summary = _write_tables(out_dir, order)
    write_database(out_dir)
    if plots and len(runs):
        from .plots import write_plots  # noqa: PLC0415 - matplotlib loads only when plots are written

        try:
            write_plots(runs, scenes, out_dir)
        except Exception as error:
            log(f"plots: not written ({type(error).__name__}: {error})")
    return runs, summary


def _finish_scene(out_dir, scene_name, rows, config, log, started, scene_order):
    _record_scene(out_dir, scene_name, rows, config)
    _write_tables(out_dir, scene_order)  # runs.csv is current after every scene
    log(f"{scene_name}: {len(rows)} runs written ({time.perf_counter() - started:.1f} s so far)")


@contextlib.contextmanager
def _interrupt_between_scenes(log):
    """While a scene runs in this process, Ctrl-C asks to stop after it (a second Ctrl-C stops at once).

    A ``KeyboardInterrupt`` raised inside a Python callback that OMPL's C++ code called (a validity
    checker, a planner) would end the process with ``std::terminate``; so the first Ctrl-C only sets a
    flag, read between scenes, and the second ends the process with status 130 at once.
    """
    if threading.current_thread() is not threading.main_thread():
        yield lambda: False
        return
    requests = []

    def on_interrupt(signum, frame):
        requests.append(signum)
        if len(requests) == 1:
            log("interrupted: stopping after the scene in progress (Ctrl-C again stops at once, losing it)")
        else:
            sys.stderr.write("sds-ompl: interrupted; every finished scene is on disk (bench --resume continues)\n")
            sys.stderr.flush()
            os._exit(130)

    previous = signal.signal(signal.SIGINT, on_interrupt)
    try:
        yield lambda: bool(requests)
    finally:
        signal.signal(signal.SIGINT, previous)


def scene_seed(seed: int, scene_name: str) -> int:
    """int: OMPL's seed for a scene run in its own process, from the campaign seed and the scene's name alone.

    So a scene's rows do not depend on the other scenes, their order, ``--resume`` or the number of jobs.
    """
    digest = hashlib.sha256(f"{int(seed)}:{scene_name}".encode()).digest()
    return int.from_bytes(digest[:4], "big") % (2**31 - 1) + 1


def _run_scene_in_own_process(scene, campaign, out_dir):
    """One scene in a fresh spawned process; a crash of that process is this scene's alone."""
    context = multiprocessing.get_context("spawn")  # OMPL and numba are not fork-safe
    seed = scene_seed(campaign.seed, scene.name)
    with ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
        job = pool.submit(_worker, str(Path(scene.source)), asdict(campaign), str(out_dir), seed)
        return job.result()


def _run_parallel(pending, campaign, out_dir, jobs, bar, config, log, started, scene_order):
    # Threads only wait; each scene gets its own process: OMPL takes one seed per process, and a segfault
    # (BrokenProcessPool) ends that scene's process without touching the others.
    with ThreadPoolExecutor(max_workers=jobs) as threads:
        futures = {threads.submit(_run_scene_in_own_process, scene, campaign, out_dir): scene for _, scene in pending}
        _collect_scenes(as_completed(futures), futures, "worker", campaign, out_dir, bar, config, log, started,
                        scene_order)


def _collect_scenes(finished, futures, runner, campaign, out_dir, bar, config, log, started, scene_order):
    """Record each scene as its future finishes; a future that failed (``runner``: who ran it) gives crash rows."""
    for future in finished:
        scene = futures[future]
        try:
            name, rows = future.result()
        except Exception as error:
            log(f"{scene.name}: the {runner} failed ({type(error).__name__}: {error}); "
                "its runs are recorded as crashes")
            name, rows = scene.name, _crash_rows(scene.name, campaign, scene_seed(campaign.seed, scene.name))
        if bar is not None:
            bar.update(len(campaign.planners) * campaign.runs)
        _finish_scene(out_dir, name, rows, config, log, started, scene_order)


def _dask_client(scheduler):
    try:
        from distributed import Client  # noqa: PLC0415 - the optional dist extra loads only for --scheduler
    except ImportError:
        raise ImportError(
            "running on a Dask cluster needs dask.distributed: pip install 'sds_ompl[dist]'"
        ) from None
    return Client(scheduler)


def _scene_task(scene_file, scene_name, campaign_fields, out_dir):
    """A Dask task: one scene in a fresh process on the worker (OMPL takes one seed per process).

    Dask's workers are daemonic and may not start multiprocessing children, so the scene runs in a plain
    subprocess (:mod:`sds_ompl.bench.worker`).
    """
    seed = scene_seed(campaign_fields["seed"], scene_name)
    with tempfile.TemporaryDirectory() as folder:
        rows_file = Path(folder) / "rows.json"
        command = [sys.executable, "-m", "sds_ompl.bench.worker", scene_file, json.dumps(campaign_fields),
                   str(out_dir), str(seed), str(rows_file)]
        finished = subprocess.run(command, capture_output=True, text=True, check=False)
        if finished.returncode != 0 or not rows_file.exists():
            raise RuntimeError(f"the scene's process ended with status {finished.returncode}: "
                               f"{finished.stderr.strip().splitlines()[-1:] or ''}")
        result = json.loads(rows_file.read_text())
    return result["scene"], result["rows"]


def _run_on_dask(scheduler, pending, campaign, out_dir, bar, config, log, started, scene_order):
    from distributed import as_completed as completed  # noqa: PLC0415 - as in _dask_client

    client = _dask_client(scheduler)
    folder = str(Path(out_dir).resolve())
    try:
        futures = {
            client.submit(_scene_task, str(Path(scene.source).resolve()), scene.name, asdict(campaign), folder,
                          pure=False): scene
            for _, scene in pending
        }
        _collect_scenes(completed(futures), futures, "task", campaign, out_dir, bar, config, log, started,
                        scene_order)
    finally:
        client.close()


def _progress_bar(total, show):
    if not show or total == 0:
        return None
    return tqdm(total=total, unit="run", desc="benchmark", file=sys.stderr, disable=not sys.stderr.isatty())
