"""A benchmark worker process: ``python -m sds_ompl.bench.worker``, driven by :mod:`sds_ompl.bench.supervisor`.

It reads one job per line on stdin (JSON: ``scene_file``, ``campaign`` (the :class:`Campaign` fields),
``out_dir`` and ``runs``, a list of ``[planner, run]``) and answers with JSON lines on its stdout:
``ready`` (with the setup's description), a ``record`` for each run, and ``done``; ``failed`` with an
``error`` when the scene cannot be set up.  Each solve and each measurement is marked in the heartbeat
(shared memory in the file named on the command line, :func:`~sds_ompl.bench.supervisor.write_heartbeat`):
a planner's runs are all solved first, then measured (:meth:`SceneRunner.measure` says why).  Anything
else that writes to file descriptor 1 (OMPL's messages, a library's print) goes to stderr, so the
protocol stays clean.  A plain subprocess, not ``multiprocessing``: Dask's workers are daemonic and
may not start children.
"""

import importlib
import itertools
import json
import mmap
import os
import sys
import traceback
from pathlib import Path

from ..query import quiet_ompl
from ..scene import load_scene
from ..shutdown import exit_now
from .runs import SceneRunner, run_seed
from .supervisor import HEARTBEAT_SIZE, IDLE, MEASURING, SOLVING, write_heartbeat

__all__ = ["main"]


def _run_job(job, emit, beat):
    campaign = job["campaign"]
    for module in campaign.get("plugins", ()):
        importlib.import_module(module)  # it may register the planners the campaign names
    scene = load_scene(job["scene_file"])
    runner = SceneRunner(scene, campaign["time_limit"], simplify=campaign["simplify"], seed=campaign["seed"])
    emit({"event": "ready", "scene": scene.name, **runner.describe(campaign["planners"])})
    out_dir = Path(job["out_dir"])
    for planner, runs in itertools.groupby(enumerate(job["runs"]), key=lambda item: item[1][0]):
        # every solve of a planner first, then their measurements (SceneRunner.measure says why)
        solved = []
        for index, (_, run) in runs:
            seed = run_seed(campaign["seed"], scene.name, planner, run)
            solved.append((index, runner.solve(planner, run, seed, notify=lambda stage, index=index: beat(
                SOLVING if stage == "start" else IDLE, index))))
        for index, result in solved:
            run = result["run"]
            beat(MEASURING, index)
            keep = campaign["save_paths"] or run == 0  # run 0 is always kept: the 3D plot shows it
            save_path = out_dir / "paths" / scene.name / planner / f"{run}.csv" if keep else None
            record = runner.measure(result, save_path)
            beat(IDLE, index)
            emit({"event": "record", **record})
    emit({"event": "done"})


def main(heartbeat_file: str) -> int:
    """Serve jobs until stdin closes, marking phases in the heartbeat file's shared memory."""
    with open(heartbeat_file, "r+b") as stream:
        heartbeat = mmap.mmap(stream.fileno(), HEARTBEAT_SIZE)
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
        write_heartbeat(heartbeat, IDLE, 0)  # nothing of an earlier job's phase carries over
        try:
            _run_job(job, emit, lambda phase, index: write_heartbeat(heartbeat, phase, index))
        except Exception as error:
            traceback.print_exc()
            emit({"event": "failed", "error": f"{type(error).__name__}: {error}"})
    return 0


if __name__ == "__main__":
    exit_now(main(sys.argv[1]))
