"""One campaign three ways: one worker, ``--jobs 2`` and a two-worker Dask ``LocalCluster``; wall time and rows.

Default: the 20 random scenes and the two mesh scenes, ``sds``, ``rrtconnect`` and ``irrt``, 3 runs each,
without simplification.  Each way runs in a fresh temporary folder; the script prints the wall time of
``run_campaign`` and whether the rows (everything but the times and memory) equal the one-worker run's.
The Dask way needs the ``dist`` extra and is skipped without it.  Rows are equal for planners that stop at
their first solution; an anytime planner (``rrtstar``, ``aorrtc``, ...) plans until its time limit, so what it
reaches depends on the machine's speed and load, and its rows differ between any two campaigns.

A row per way: the table ``campaign_workers``, saved (``.csv`` and ``.md``) in ``--out`` (default
``results/campaign_workers``).
"""

import argparse
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

from sds_ompl.bench import Campaign, run_campaign
from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"
COMPARED = ["scene", "planner", "run", "seed", "status", "iterations", "path_length", "min_clearance", "nodes"]


def same_rows(first, second):
    """bool: equal cell by cell (empty cells equal), whatever the column types."""
    try:
        pd.testing.assert_frame_equal(first.reset_index(drop=True), second.reset_index(drop=True), check_dtype=False)
    except AssertionError:
        return False
    return True


def timed_campaign(campaign, **options):
    with tempfile.TemporaryDirectory() as folder:
        started = time.perf_counter()
        runs, _ = run_campaign(campaign, folder, show_progress=False, plots=False, log=lambda line: None, **options)
        return time.perf_counter() - started, runs[COMPARED]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenes", nargs="*", help="scene files (default: scenes/random/*.yaml scenes/mesh_*.yaml)")
    parser.add_argument("--planners", default="sds,rrtconnect,irrt", help="comma-separated (default sds,rrtconnect,irrt)")
    parser.add_argument("--runs", type=int, default=3, help="runs per planner and scene (default 3)")
    parser.add_argument("--time-limit", type=float, default=10.0, help="seconds per run (default 10)")
    parser.add_argument("--out", type=Path, default=Path("results/campaign_workers"),
                        help="folder for the table campaign_workers.csv and .md (default results/campaign_workers)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    make_out_folder(parser, args.out)
    scenes = args.scenes or [str(path) for path in [*sorted((REPO / "scenes" / "random").glob("*.yaml")),
                                                    *sorted((REPO / "scenes").glob("mesh_*.yaml"))]]
    campaign = Campaign(scenes=scenes, planners=args.planners.split(","), runs=args.runs,
                        time_limit=args.time_limit, simplify=False)
    print(f"{len(scenes)} scenes, {args.planners}, {args.runs} runs each")
    table = ResultTable("campaign_workers", ["way", "wall time s", "speed-up over one worker",
                                             "rows equal to one worker's"])
    one_time, one_rows = timed_campaign(campaign, jobs=1)
    table.add("one worker", f"{one_time:.1f}", "-", "-")
    print("one worker: done", file=sys.stderr, flush=True)
    two_time, two_rows = timed_campaign(campaign, jobs=2)
    table.add("--jobs 2", f"{two_time:.1f}", f"{one_time / two_time:.2f}x", same_rows(two_rows, one_rows))
    print("--jobs 2: done", file=sys.stderr, flush=True)
    try:
        from distributed import LocalCluster
    except ImportError:
        LocalCluster = None
    if LocalCluster is not None:
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
            dask_time, dask_rows = timed_campaign(campaign, scheduler=cluster.scheduler_address)
        table.add("Dask LocalCluster, 2", f"{dask_time:.1f}", f"{one_time / dask_time:.2f}x",
                  same_rows(dask_rows, one_rows))
    print()
    table.print()
    if LocalCluster is None:
        print("Dask: skipped (pip install '.[dist]')")
    save_tables([table], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())
