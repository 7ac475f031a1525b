"""A benchmark worker process: ``python -m sds_ompl.bench.worker``, driven by :mod:`sds_ompl.bench.supervisor`.

It reads one job per line on stdin (JSON: ``scene_file``, ``campaign`` (the :class:`Campaign` fields),
``out_dir`` and ``runs``, a list of ``[planner, run]``) and answers with JSON lines on its stdout:
``ready`` (with the setup's description), then for each run ``start``, ``solved`` and ``record``, and
``done``; ``failed`` with an ``error`` when the scene cannot be set up.  Anything else that writes to
file descriptor 1 (OMPL's messages, a library's print) goes to stderr, so the protocol stays clean.
A plain subprocess, not ``multiprocessing``: Dask's workers are daemonic and may not start children.
"""

import json
import os
import sys
import traceback
from pathlib import Path

from ..scene import load_scene
from ..shutdown import exit_now
from .query import quiet_ompl
from .runs import SceneRunner, run_seed

__all__ = ["main"]


def _import_plugins(modules):
    import importlib  # noqa: PLC0415 - only workers of campaigns that name plugin modules need it

    for module in modules:
        importlib.import_module(module)


def _run_job(job, emit):
    campaign = job["campaign"]
    _import_plugins(campaign.get("plugins", ()))
    scene = load_scene(job["scene_file"])
    runner = SceneRunner(scene, campaign["time_limit"], simplify=campaign["simplify"])
    emit({"event": "ready", "scene": scene.name, **runner.describe(campaign["planners"])})
    out_dir = Path(job["out_dir"])
    for planner, run in job["runs"]:
        keep = campaign["save_paths"] or run == 0  # run 0 is always kept: the 3D plot shows it
        save_path = out_dir / "paths" / scene.name / planner / f"{run}.csv" if keep else None
        seed = run_seed(campaign["seed"], scene.name, planner, run)
        record = runner.run(planner, run, seed, save_path,
                            notify=lambda stage, planner=planner, run=run: emit(
                                {"event": stage, "planner": planner, "run": run}))
        emit({"event": "record", **record})
    emit({"event": "done"})


def main() -> int:
    """Serve jobs until stdin closes."""
    protocol = os.fdopen(os.dup(1), "w", buffering=1)
    os.dup2(2, 1)
    sys.stdout = sys.stderr

    def emit(message):
        protocol.write(json.dumps(message, default=str) + "\n")
        protocol.flush()

    quiet_ompl()
    for line in sys.stdin:
        if not line.strip():
            continue
        job = json.loads(line)
        try:
            _run_job(job, emit)
        except Exception as error:
            traceback.print_exc()
            emit({"event": "failed", "error": f"{type(error).__name__}: {error}"})
    return 0


if __name__ == "__main__":
    exit_now(main())
