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

import functools
import json
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd

from ..files import write_text_atomic
from ..scene import load_scene
from .campaign import DEFAULT_PLANNERS, MEMORY_LIMIT_MB, Campaign, CampaignError
from .executors import _dask_client, _progress_bar, _run_locally, _run_on_dask
from .folder import prepare_folder, scene_file_record, write_environment
from .ompl_log import cpu_info, write_database, write_log
from .records import RUN_COLUMNS, _with_integer_columns, result_row, summarise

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
    report: bool | None = None,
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
    report : bool or None
        Write ``report.html`` (:func:`sds_ompl.viz.report.write_report`: the campaign in one page, with its
        interactive plots and 3-D views); ``None``: whenever ``plots`` is on.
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
                             plots, log, plots if report is None else report)
    finally:
        if client is not None:
            client.close()


def _run_campaign(campaign, scenes, out_dir, config, resume, jobs, show_progress, overwrite, client, plots, log,
                  report):
    scene_files = scene_file_record(out_dir, dict(zip([scene.name for scene in scenes], campaign.scenes,
                                                      strict=True)))
    prepare_folder(out_dir, {**config, "scenes": [scene.name for scene in scenes], "scene_files": scene_files},
                   resume=resume, overwrite=overwrite)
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
    if report and len(runs):
        from ..viz.report import write_report  # noqa: PLC0415 - plotly loads only when a report is written

        try:
            write_report(out_dir, scene_files=campaign.scenes)
        except Exception as error:
            log(f"report: not written ({type(error).__name__}: {error})")
    return runs, summary
