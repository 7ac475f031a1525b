"""Where a campaign's scenes run: worker processes side by side on this machine, or tasks on a Dask cluster;
each scene's worker is watched (:mod:`sds_ompl.bench.supervisor`)."""

import datetime
import queue
import sys
import threading
import time
from dataclasses import asdict
from pathlib import Path

from tqdm import tqdm

from ..scene import load_scene
from .campaign import Campaign, CampaignError
from .runs import run_seed
from .supervisor import SceneResult, failed_record, stop_all_workers, supervise_scene

__all__: list[str] = []  # run_campaign's executors

#: Seconds to wait for a Dask scheduler to answer.
DASK_CONNECT_TIMEOUT = 10.0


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


#: Seconds between two progress lines where stderr is not a terminal (a piped or logged campaign).
PLAIN_PROGRESS_EVERY = 10.0


class PlainProgress:
    """Progress as whole lines, at most one every ``every`` seconds and one at the end, where a bar cannot
    redraw itself (stderr piped to a file or another program): ``benchmark: 140 of 560 runs (25 %), 62 s``.

    Parameters
    ----------
    total : int
        Runs in the campaign.
    stream : file-like
    every : float
        Seconds between lines.
    clock : callable
        ``time.monotonic`` by default; a test passes its own.
    """

    def __init__(self, total, stream, every=PLAIN_PROGRESS_EVERY, clock=time.monotonic):
        self.total, self.stream, self.every, self.clock = total, stream, every, clock
        self.done = self.reported = 0
        self.started = self.last_line = clock()

    def update(self, runs=1):
        self.done += runs
        if self.clock() - self.last_line >= self.every:
            self._line()

    def close(self):
        if self.done > self.reported:
            self._line()

    def _line(self):
        self.last_line, self.reported = self.clock(), self.done
        share = 100 * self.done / self.total if self.total else 100
        print(f"benchmark: {self.done} of {self.total} runs ({share:.0f} %), {self.last_line - self.started:.0f} s",
              file=self.stream, flush=True)


def _progress_bar(total, show):
    if not show or total == 0:
        return None
    if not sys.stderr.isatty():
        return PlainProgress(total, sys.stderr)
    return tqdm(total=total, unit="run", desc="benchmark", file=sys.stderr)
