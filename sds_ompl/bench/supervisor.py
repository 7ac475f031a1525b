"""Runs a scene's runs in a worker process and watches it: a hung planner is a timeout, a dead worker a crash.

The worker (:mod:`sds_ompl.bench.worker`) marks each solve and each measurement in a shared-memory
heartbeat and sends each run's record when it is measured.  A solve that has not ended ``grace`` seconds
after its time limit is taken as hung: the worker is killed, the run becomes a ``timeout`` record, and a
fresh worker goes on with the scene's next run.
A worker that dies (a segmentation fault in a planner, say) makes the run in progress a ``crash`` record,
and the scene goes on the same way.  Every run carries its own seed, so a restart changes no other run.
"""

import contextlib
import json
import mmap
import os
import queue
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Mapping
from typing import Any, Literal

from ..query import STATUS_CODES

__all__ = [
    "DEFAULT_GRACE", "SETUP_TIMEOUT", "MEASURE_TIMEOUT", "WorkerProcess", "SceneResult", "supervise_scene",
    "stop_all_workers", "failed_record",
    "write_heartbeat", "read_heartbeat", "IDLE", "SOLVING", "MEASURING", "HEARTBEAT_SIZE",
]

#: Seconds a solve may run past its time limit before its worker is killed and the run becomes a timeout.
DEFAULT_GRACE = 5.0
#: Seconds a fresh worker may take to load the scene (and compile the kernels when numba's cache is cold).
SETUP_TIMEOUT = 600.0
#: Seconds the measurement of one run (clearance, simplification, the arm check) may take.
MEASURE_TIMEOUT = 600.0

#: Seconds between looks at a quiet worker's heartbeat.
POLL_INTERVAL = 0.1

# The heartbeat: a few bytes of shared memory the worker writes at each phase, so the watch costs the solves
# nothing (a pipe message at each start made the next solves about 8 % slower, by waking this process).
IDLE, SOLVING, MEASURING = 0, 1, 2
_HEARTBEAT = struct.Struct("<qqd")
HEARTBEAT_SIZE = _HEARTBEAT.size


def write_heartbeat(memory: mmap.mmap, phase: int, index: int) -> None:
    """Record that the run ``index`` of the job entered ``phase`` now (the worker's side)."""
    _HEARTBEAT.pack_into(memory, 0, phase, index, time.monotonic())


def read_heartbeat(memory: mmap.mmap) -> tuple[int, int, float]:
    """(phase, index, since): the last :func:`write_heartbeat`."""
    return _HEARTBEAT.unpack_from(memory, 0)
_LIVE_WORKERS: set["WorkerProcess"] = set()
_LIVE_LOCK = threading.Lock()


def stop_all_workers() -> None:
    """Kill every worker this process started that is still running (on Ctrl-C)."""
    with _LIVE_LOCK:
        workers = list(_LIVE_WORKERS)
    for worker in workers:
        worker.stop()


class WorkerProcess:
    """A ``python -m sds_ompl.bench.worker`` process with a thread that queues its messages.

    It starts in a session of its own, so a Ctrl-C at the terminal reaches only the campaign's process,
    which stops its workers.
    """

    def __init__(self):
        self._stderr = tempfile.TemporaryFile(mode="w+")  # noqa: SIM115 - open as long as the worker lives
        self._heartbeat_file = tempfile.NamedTemporaryFile(prefix="sds-ompl-heartbeat-")  # noqa: SIM115 - as above
        self._heartbeat_file.write(bytes(HEARTBEAT_SIZE))
        self._heartbeat_file.flush()
        self._heartbeat = mmap.mmap(self._heartbeat_file.fileno(), HEARTBEAT_SIZE)
        self.process = subprocess.Popen(
            [sys.executable, "-m", "sds_ompl.bench.worker", self._heartbeat_file.name], stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self._stderr, text=True, bufsize=1, start_new_session=True,
        )
        self._messages = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()
        with _LIVE_LOCK:
            _LIVE_WORKERS.add(self)

    def _read(self):
        with self.process.stdout:
            for line in self.process.stdout:
                try:
                    self._messages.put(json.loads(line))
                except ValueError:
                    continue
        self._messages.put(None)

    def heartbeat(self) -> tuple[int, int, float]:
        """(phase, index of the run in the current job, ``time.monotonic()`` when the phase began)."""
        return read_heartbeat(self._heartbeat)

    def send(self, job: Mapping[str, Any]) -> None:
        """Give the worker a job (see :mod:`sds_ompl.bench.worker`)."""
        self.process.stdin.write(json.dumps(job) + "\n")
        self.process.stdin.flush()

    def next_message(self, timeout: float) -> dict[str, Any] | None:
        """The worker's next message; ``None`` when it has ended.  Raises ``queue.Empty`` after ``timeout`` s."""
        return self._messages.get(timeout=max(0.0, timeout))

    def alive(self) -> bool:
        return self.process.poll() is None

    def stop(self) -> None:
        """Kill the worker (and anything it started) and wait for it."""
        if self.process.poll() is None:
            try:
                os.killpg(self.process.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                self.process.kill()
        self.process.wait()
        with contextlib.suppress(OSError):
            self.process.stdin.close()
        with _LIVE_LOCK:
            _LIVE_WORKERS.discard(self)

    def close(self) -> None:
        """End the worker: close its stdin and wait briefly, then kill it."""
        if self.process.poll() is None:
            try:
                self.process.stdin.close()
                self.process.wait(timeout=10)
            except (OSError, subprocess.TimeoutExpired):
                pass
        self.stop()

    def __del__(self):
        with contextlib.suppress(Exception):
            self._stderr.close()
            self._heartbeat.close()
            self._heartbeat_file.close()

    def error_tail(self) -> str:
        """str: the last line the worker wrote to stderr."""
        try:
            self._stderr.seek(0)
            lines = [line.strip() for line in self._stderr.read().splitlines() if line.strip()]
        except (OSError, ValueError):
            return ""
        return lines[-1] if lines else ""

    def describe_end(self) -> str:
        """str: how the worker ended, for a note (its output closes a moment before its exit is seen)."""
        with contextlib.suppress(subprocess.TimeoutExpired):
            self.process.wait(timeout=5)
        code = self.process.poll()
        if code is None:
            return "it stopped answering"
        reason = f"signal {-code}" if code < 0 else f"status {code}"
        tail = self.error_tail()
        return f"it ended with {reason}" + (f" ({tail})" if tail else "")


class SceneResult(dict):
    """A scene's outcome: ``scene``, ``description`` (the worker's ``ready`` message) and ``records``
    (by planner, in run order), with ``notes`` (what went wrong, one line each)."""


def failed_record(planner: str, run: int, seed: int, status: str, error: str,
                  elapsed: float | None = None) -> dict[str, Any]:
    """The record of a run that gave no result: ``status`` ``timeout`` or ``crash``, with why (and how long)."""
    properties = {"status ENUM": str(STATUS_CODES[status]), "solved BOOLEAN": "0"}
    if elapsed is not None:
        properties["time REAL"] = repr(float(elapsed))
    return {"planner": planner, "run": run, "seed": seed, "properties": properties,
            "measured": {"status": status, "error": error}}


def supervise_scene(
    scene_file: str,
    scene_name: str,
    campaign: Mapping[str, Any],
    out_dir: str,
    seed_of: Callable[[str, int], int],
    grace: float = DEFAULT_GRACE,
    worker: WorkerProcess | None = None,
    on_record: Callable[[dict[str, Any]], Any] | None = None,
    stopping: threading.Event | None = None,
) -> tuple[SceneResult, WorkerProcess | None]:
    """Run every run of one scene in ``worker`` (or fresh ones), turning hangs and deaths into records.

    Parameters
    ----------
    scene_file, scene_name : str
    campaign : dict
        :class:`~sds_ompl.bench.harness.Campaign`'s fields.
    out_dir : str
    seed_of : callable
        ``(planner, run) -> seed``, for the records of runs that did not finish.
    grace : float
        Seconds past the time limit before a solve counts as hung.
    worker : WorkerProcess or None
        A live worker to use; a fresh one is started when it is missing or dies.
    on_record : callable or None
        Called with each record as it arrives.
    stopping : threading.Event or None
        Once set, no fresh worker is started (``KeyboardInterrupt`` instead).

    Returns
    -------
    result : SceneResult
    worker : WorkerProcess or None
        The live worker, for the next scene.
    """
    pending = [(planner, run) for planner in campaign["planners"] for run in range(int(campaign["runs"]))]
    description = None
    records, notes = {}, []
    solve_deadline = float(campaign["time_limit"]) + grace

    def finish(record):
        records[(record["planner"], record["run"])] = record
        pending.remove((record["planner"], record["run"]))
        if on_record is not None:
            on_record(record)

    def crash_pending(why):
        for planner, run in list(pending):
            finish(failed_record(planner, run, seed_of(planner, run), "crash", why, elapsed=0.0))

    while pending:
        if stopping is not None and stopping.is_set():
            raise KeyboardInterrupt
        if worker is None or not worker.alive():
            worker = WorkerProcess()
        job_runs = [tuple(item) for item in pending]
        worker.send({"scene_file": scene_file, "campaign": dict(campaign), "out_dir": out_dir, "runs": job_runs})
        sent, recorded_here = time.monotonic(), 0
        while True:
            try:
                message: dict[str, Any] | Literal["quiet"] | None = worker.next_message(POLL_INTERVAL)
            except queue.Empty:
                message = "quiet"
            phase, index, since = worker.heartbeat()
            now = time.monotonic()
            if message == "quiet":
                hung = ((phase == SOLVING and now - since > solve_deadline)
                        or (phase == MEASURING and now - since > MEASURE_TIMEOUT)
                        or (description is None and phase == IDLE and now - sent > SETUP_TIMEOUT))
                if not hung:
                    continue
            if message == "quiet" or message is None:
                ended = worker.describe_end() if message is None else None
                worker.stop()
                worker = None
                current = job_runs[index] if phase in (SOLVING, MEASURING) else None
                if current is None and recorded_here:
                    current = pending[0]  # between runs, building the next planner: that run is the crash
                if current is None or (current not in pending):
                    why = ended or f"it did not answer within {SETUP_TIMEOUT:g} s"
                    notes.append(f"the scene's worker failed before a run: {why}; its runs are crashes")
                    crash_pending(why)
                    break
                planner, run = current
                elapsed = now - since if phase in (SOLVING, MEASURING) else 0.0
                if message == "quiet" and phase == SOLVING:
                    notes.append(f"{planner} run {run}: still solving {elapsed:.1f} s after its start "
                                 f"(limit {campaign['time_limit']:g} s + {grace:g} s grace): stopped, a timeout")
                    finish(failed_record(planner, run, seed_of(planner, run), "timeout",
                                         "hung past the time limit and the grace period", elapsed))
                else:
                    why = ended or f"its measurement took more than {MEASURE_TIMEOUT:g} s"
                    notes.append(f"{planner} run {run}: the worker failed ({why}): a crash")
                    finish(failed_record(planner, run, seed_of(planner, run), "crash", why, elapsed))
                break
            event = message["event"]
            if event == "ready":
                description = description or {key: value for key, value in message.items() if key != "event"}
            elif event == "record":
                finish({key: value for key, value in message.items() if key != "event"})
                recorded_here += 1
            elif event == "failed":
                notes.append(f"the scene failed in its worker: {message['error']}; its remaining runs are crashes")
                crash_pending(message["error"])
                break
            elif event == "done":
                break
    ordered = {planner: [records[(planner, run)] for run in range(int(campaign["runs"]))]
               for planner in campaign["planners"]}
    return SceneResult(scene=scene_name, description=description, records=ordered, notes=notes), worker
