"""The benchmark harness: SDS beside RRT, RRT-Connect, IRRT and any OMPL planner, on one checker per scene.

One experiment per scene, every planner on the scene's one validity checker and motion validator, each
run timed by its own loop (:mod:`sds_ompl.bench.runs` says why not ``ompl.tools.Benchmark``) in a
worker process that is watched (:mod:`sds_ompl.bench.supervisor`: a hung planner becomes a timeout row,
a dead worker a crash row, and the campaign goes on).  Outputs in the campaign folder:

* ``runs.csv``: one row per run, columns :data:`RUN_COLUMNS` (see :func:`result_row`);
* ``summary.csv``: per scene and planner (see :func:`summarise`);
* ``logs/SCENE.log``: OMPL's benchmark log format with this package's per-run columns, and
  ``benchmark.db``, the Planner Arena database built from the logs by ``ompl.tools.readBenchmarkLog``;
* ``paths/SCENE/PLANNER/RUN.csv`` (header ``x,y,z``): every run with ``save_paths``, run 0 always;
* ``plots/``: time and minimum-clearance box plots, one 3D view per scene.

Each scene's results are written when it finishes (``parts/SCENE.csv`` and its configuration), and
``runs.csv``, ``summary.csv`` and the database are rebuilt from the parts, so an interruption loses at
most the scenes in progress and ``resume`` skips scenes already complete with the same configuration.
"""

import datetime
import functools
import importlib
import json
import math
import os
import queue
import sys
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd
from tqdm import tqdm

from ..files import write_text_atomic
from ..planners.registry import PLANNERS
from ..scene import load_scene
from .folder import prepare_folder, write_environment
from .ompl_log import cpu_info, write_database, write_log
from .query import STATUS_NAMES
from .runs import run_seed
from .supervisor import DEFAULT_GRACE, SceneResult, failed_record, stop_all_workers, supervise_scene

__all__ = [
    "CampaignError",
    "RUN_COLUMNS",
    "DEFAULT_PLANNERS",
    "MEMORY_LIMIT_MB",
    "Campaign",
    "result_row",
    "summarise",
    "run_campaign",
]

#: ``runs.csv`` columns, in order, with their units.  Lengths and clearances are in the scene's units;
#: times in seconds; energies are the paper's (dimensionless); ``iterations`` is the sweep count for SDS
#: and the number of tree (or roadmap) vertices for every other planner.
RUN_COLUMNS: dict[str, str] = {
    "scene": "scene name",
    "planner": "registry name",
    "run": "run index from 0",
    "seed": "the run's own OMPL seed, from the campaign seed, scene, planner and run (sds_ompl.bench.runs.run_seed)",
    "status": "exact, approximate, timeout, crash, invalid_start, invalid_goal, unrecognized_goal_type, ...",
    "solved": "OMPL found a path (exact or approximate)",
    "exact": "OMPL's exact solution",
    "time_s": "the solve's wall time, s (SimpleSetup.solve with a thread-free termination condition)",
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

#: Seconds to wait for a Dask scheduler to answer.
DASK_CONNECT_TIMEOUT = 10.0

#: The memory limit OMPL's log records per run, MB (recorded, not enforced: OMPL's loop enforces it).
MEMORY_LIMIT_MB = 4096.0


class CampaignError(ValueError):
    """A campaign that cannot start: a scene given twice, a Dask scheduler out of reach.

    Attributes
    ----------
    field : str
        What is at fault, as the command line names it (``SCENE``, ``--scheduler``).
    """

    def __init__(self, field: str, message: str):
        super().__init__(message)
        self.field = field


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
        The campaign seed: each run is seeded with :func:`~sds_ompl.bench.runs.run_seed` of it, the scene,
        the planner and the run index.
    simplify : bool
        Also simplify each path with OMPL's PathSimplifier and report it.
    save_paths : bool
        Write every run's path as CSV.
    grace : float
        Seconds a solve may run past ``time_limit`` before its worker is stopped and the run is a timeout.
    plugins : list of str
        Modules every worker imports first: they may register planners
        (:func:`sds_ompl.planners.registry.register_planner`) that the campaign then names.
    """

    scenes: list[str]
    planners: list[str] = field(default_factory=lambda: list(DEFAULT_PLANNERS))
    runs: int = 20
    time_limit: float = 10.0
    seed: int = 1
    simplify: bool = True
    save_paths: bool = False
    grace: float = DEFAULT_GRACE
    plugins: list[str] = field(default_factory=list)

    def __post_init__(self):
        for module in self.plugins:
            importlib.import_module(module)
        repeated = sorted({name for name in self.planners if self.planners.count(name) > 1})
        if repeated:
            raise ValueError(f"planners named more than once: {', '.join(repeated)}")
        for name in self.planners:
            if name not in PLANNERS:
                raise ValueError(f"unknown planner {name!r}")
        if self.runs < 1:
            raise ValueError(f"runs must be >= 1, got {self.runs}")
        if not self.time_limit > 0:
            raise ValueError(f"time_limit must be > 0, got {self.time_limit}")
        if not self.grace >= 0:
            raise ValueError(f"grace must be >= 0, got {self.grace}")

    def scene_config(self) -> dict[str, Any]:
        """dict: the settings that make a finished scene reusable by ``resume``."""
        return {"planners": list(self.planners), "runs": self.runs, "time_limit": self.time_limit,
                "seed": self.seed, "simplify": self.simplify, "save_paths": self.save_paths,
                "plugins": list(self.plugins)}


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
    solved = ompl("solution length") is not None  # OMPL records a solution's properties only when there is one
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


def _scene_rows(scene_name, campaign, records):
    return [result_row(scene_name, planner, record["run"], record["seed"], record["properties"], record["measured"])
            for planner in campaign.planners for record in records[planner]]


def _write_scene_log(out_dir, result, campaign, started, duration):
    description = result["description"] or {"setup": "", "planners": {}}
    planners = {name: description["planners"].get(name, {}).get("common", {}) for name in campaign.planners}
    experiment = {"name": result["scene"], "started": started, "seed": campaign.seed,
                  "time_limit": campaign.time_limit, "memory_limit": MEMORY_LIMIT_MB, "runs": campaign.runs,
                  "duration": duration, "cpu": _cpu_info()}
    write_log(out_dir / "logs" / f"{result['scene']}.log", experiment, description["setup"], planners,
              result["records"])


@functools.cache
def _cpu_info():
    return cpu_info()  # lscpu once per process


def _write_tables(out_dir, scene_order=()):
    order = {name: index for index, name in enumerate(scene_order)}
    parts = sorted((out_dir / "parts").glob("*.csv"), key=lambda part: (order.get(part.stem, len(order)), part.stem))
    if parts:
        runs = pd.concat([pd.read_csv(part) for part in parts], ignore_index=True)
    else:
        runs = pd.DataFrame(columns=list(RUN_COLUMNS))
    runs = _with_integer_columns(runs[list(RUN_COLUMNS)])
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


#: ``runs.csv`` columns that hold whole numbers (kept whole where a crash row leaves them empty).
INTEGER_COLUMNS = ("run", "seed", "iterations", "segments", "nodes")


def _with_integer_columns(runs):
    return runs.astype({column: "Int64" for column in INTEGER_COLUMNS})


def _record_scene(out_dir, scene_name, rows, config):
    parts = out_dir / "parts"
    parts.mkdir(parents=True, exist_ok=True)
    table = _with_integer_columns(pd.DataFrame(rows, columns=list(RUN_COLUMNS)))
    write_text_atomic(parts / f"{scene_name}.csv", table.to_csv(index=False))
    write_text_atomic(parts / f"{scene_name}.json", json.dumps(config, sort_keys=True))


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
    jobs : int
        Worker processes that run scenes side by side (each scene's runs run in one worker, in order).
        Every run has its own seed (:func:`~sds_ompl.bench.runs.run_seed`), so the rows are the same for
        any ``jobs``, any scene order, ``resume`` and a Dask cluster.
    show_progress : bool
        A progress bar over all runs on the terminal.
    overwrite : bool
        Remove what the tool wrote in ``out_dir`` first.  Without ``resume`` or ``overwrite`` a folder that
        holds a campaign's results is refused (:class:`~sds_ompl.bench.folder.CampaignFolderError`).
    scheduler : str or None
        The address of a ``dask.distributed`` scheduler: each scene runs as a task on its workers (in a
        worker process started there), with the rows a local run gives.  Scene files, their meshes and
        ``out_dir`` must be on a filesystem every worker sees; the records come back to this process,
        which writes the logs, the tables and the database.  Needs the ``dist`` extra.
    plots : bool
        Write the PNG plots.
    log : callable
        Receives one line per finished or skipped scene, and one per run that hung or crashed.

    Returns
    -------
    runs, summary : pandas.DataFrame
    """
    out_dir = Path(out_dir)
    config = campaign.scene_config()
    scenes = [load_scene(path) for path in campaign.scenes]  # validate them all before running any
    names = [scene.name for scene in scenes]
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise CampaignError("SCENE", f"scenes given more than once (by name): {', '.join(repeated)}")
    client = _dask_client(scheduler) if scheduler is not None else None  # unreachable: refused before any file
    try:
        return _run_campaign(campaign, scenes, out_dir, config, resume, jobs, show_progress, overwrite, client,
                             plots, log)
    finally:
        if client is not None:
            client.close()


def _run_campaign(campaign, scenes, out_dir, config, resume, jobs, show_progress, overwrite, client, plots, log):
    prepare_folder(out_dir, {**config, "scenes": [scene.name for scene in scenes]}, resume=resume,
                   overwrite=overwrite)
    write_environment(out_dir, campaign.seed)
    pending = []
    for scene in scenes:
        if resume and _scene_done(out_dir, scene.name, config):
            log(f"{scene.name}: complete in {out_dir}, skipped (--resume)")
        else:
            pending.append(scene)
    order = [scene.name for scene in scenes]
    bar = _progress_bar(len(pending) * len(campaign.planners) * campaign.runs, show_progress)
    clock = time.perf_counter()

    def finish(result, started, duration):
        for note in result["notes"]:
            log(f"{result['scene']}: {note}")
        for planner, records in result["records"].items():
            failed = [record for record in records if record["measured"].get("error")]
            if failed and not any(f"{planner} run {failed[0]['run']}:" in note for note in result["notes"]):
                log(f"{result['scene']}: {planner}: {len(failed)} of {len(records)} runs crashed; "
                    f"run {failed[0]['run']}: {failed[0]['measured']['error']}")
        rows = _scene_rows(result["scene"], campaign, result["records"])
        _write_scene_log(out_dir, result, campaign, started, duration)
        _record_scene(out_dir, result["scene"], rows, config)
        _write_tables(out_dir, order)  # runs.csv is current after every scene
        log(f"{result['scene']}: {len(rows)} runs written ({time.perf_counter() - clock:.1f} s so far)")

    try:
        if client is not None:
            _run_on_dask(client, pending, campaign, out_dir, bar, finish)
        else:
            _run_locally(pending, campaign, out_dir, max(1, int(jobs)), bar, finish)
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


def _now():
    return datetime.datetime.now().strftime("%Y-%m-%d %H:%M:%S")


def _supervise(scene, campaign, out_dir, worker=None, on_record=None, stopping=None):
    """One scene in a worker process: (its result, when it started, seconds it took, the live worker)."""
    started, clock = _now(), time.perf_counter()
    result, worker = supervise_scene(
        str(Path(scene.source).resolve()), scene.name, asdict(campaign), str(Path(out_dir).resolve()),
        lambda planner, run: run_seed(campaign.seed, scene.name, planner, run), grace=campaign.grace,
        worker=worker, on_record=on_record, stopping=stopping,
    )
    return result, started, time.perf_counter() - clock, worker


def _run_locally(pending, campaign, out_dir, jobs, bar, finish):
    """Scenes on ``jobs`` threads, each driving one worker process; this thread writes every output."""
    scenes, finished, stopping = queue.Queue(), queue.Queue(), threading.Event()
    for scene in pending:
        scenes.put(scene)

    def drive():
        worker = None
        try:
            while not stopping.is_set():
                try:
                    scene = scenes.get_nowait()
                except queue.Empty:
                    break
                try:
                    result, started, duration, worker = _supervise(
                        scene, campaign, out_dir, worker, lambda record: finished.put(("run", None)), stopping)
                except KeyboardInterrupt:
                    break
                except Exception as error:  # the harness's own failure: the scene's runs are crashes
                    result, started, duration = _crashed_scene(scene, campaign, error), _now(), 0.0
                finished.put(("scene", (result, started, duration)))
        finally:
            if worker is not None:
                worker.close()
            finished.put(("thread", None))

    threads = [threading.Thread(target=drive, daemon=True) for _ in range(min(jobs, max(1, len(pending))))]
    for thread in threads:
        thread.start()
    running = len(threads)
    try:
        while running:
            try:
                kind, value = finished.get(timeout=0.2)  # a timeout keeps Ctrl-C responsive
            except queue.Empty:
                continue
            if kind == "run" and bar is not None:
                bar.update(1)
            elif kind == "scene":
                finish(*value)
            elif kind == "thread":
                running -= 1
    except KeyboardInterrupt:
        stopping.set()
        stop_all_workers()
        raise


def _crashed_scene(scene, campaign, error):
    why = f"{type(error).__name__}: {error}"
    records = {planner: [failed_record(planner, run, run_seed(campaign.seed, scene.name, planner, run), "crash", why)
                         for run in range(campaign.runs)]
               for planner in campaign.planners}
    return SceneResult(scene=scene.name, description=None, records=records,
                       notes=[f"the scene could not be run ({why}); its runs are crashes"])


def _dask_client(scheduler):
    try:
        from distributed import Client  # noqa: PLC0415 - the optional dist extra loads only for --scheduler
    except ImportError:
        raise ImportError(
            "running on a Dask cluster needs dask.distributed: pip install 'sds_ompl[dist]'"
        ) from None
    try:
        return Client(scheduler, timeout=DASK_CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError, TypeError) as error:
        raise CampaignError("--scheduler", f"cannot reach the Dask scheduler {scheduler!r}: "
                                           f"{type(error).__name__}: {error}") from None


_TASK_WORKERS = threading.local()


def _scene_task(scene_file, campaign_fields, out_dir):
    """A Dask task: one scene in a worker process on the Dask worker.

    The worker process stays for the Dask thread's next task (starting one costs about a second); it ends
    when the Dask worker does, as its stdin closes.
    """
    campaign = Campaign(**campaign_fields)
    scene = load_scene(scene_file)
    result, started, duration, _TASK_WORKERS.worker = _supervise(
        scene, campaign, out_dir, worker=getattr(_TASK_WORKERS, "worker", None))
    return dict(result), started, duration


def _run_on_dask(client, pending, campaign, out_dir, bar, finish):
    from distributed import as_completed  # noqa: PLC0415 - as in _dask_client

    folder = str(Path(out_dir).resolve())
    futures = {client.submit(_scene_task, str(Path(scene.source).resolve()), asdict(campaign), folder,
                             pure=False): scene for scene in pending}
    for future in as_completed(futures):
        scene = futures[future]
        try:
            result, started, duration = future.result()
            result = SceneResult(result)
        except Exception as error:
            result, started, duration = _crashed_scene(scene, campaign, error), _now(), 0.0
        if bar is not None:
            bar.update(len(campaign.planners) * campaign.runs)
        finish(result, started, duration)


def _progress_bar(total, show):
    if not show or total == 0:
        return None
    return tqdm(total=total, unit="run", desc="benchmark", file=sys.stderr, disable=not sys.stderr.isatty())
