"""The benchmark harness's times against the planner's own compute time, on the paper's scenes.

For RRT-Connect and the default ``sds`` on each ``scenes/paper_*.yaml``, with the scene's exact checker:

* *compute time*: ``time.perf_counter()`` around ``SimpleSetup.solve`` with the thread-free
  ``timedPlannerTerminationCondition``, the median of ``--runs`` solves of one planner after a warm-up, in a
  fresh process (``--compute-only``);
* *harness time*: the ``time_s`` that ``sds-ompl bench`` records (its own run loop in a worker process, each run
  on a fresh planner with its own seed), the median of ``--runs`` runs of a one-scene campaign in a temporary
  folder.

Both are measured in each of ``--rounds`` rounds, one after the other, so that a shared machine's slow spells
fall on both; it prints the medians over the rounds and the median of the rounds' ratios, scene by scene.  Goal: within 10 % or 20 us, whichever is larger.
(``ompl.tools.Benchmark``, which the harness used before, recorded 5-36 times the compute time for RRT-Connect:
its ``solve(ptc, 0.1)`` joins a termination-condition thread that sleeps in 1 ms steps.)

Saves the table as ``harness_timing.csv`` and ``harness_timing.md`` to ``--out`` (default
``results/harness_timing``; ``--publish``: also to ``docs/results``).
"""

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from sds_ompl.bench import Campaign, run_campaign
from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.query import prepared_setup, quiet_ompl, seed_ompl, timed_solves
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"


def compute_time(path, name, runs, time_limit):
    """The median compute time, measured in a fresh process, as the harness measures in its fresh worker."""
    command = [sys.executable, __file__, "--compute-only", str(path), name, str(runs), str(time_limit)]
    finished = subprocess.run(command, capture_output=True, text=True, check=True)
    return float(json.loads(finished.stdout.strip().splitlines()[-1])["median_s"])


def compute_time_here(scene, name, runs, time_limit):
    setup, checker, _ = prepared_setup(scene, name)  # the checker must outlive the setup
    return float(np.median(timed_solves(setup, runs, time_limit)))


def harness_time(path, name, runs, time_limit, seed):
    with tempfile.TemporaryDirectory() as folder:
        campaign = Campaign(scenes=[str(path)], planners=[name], runs=runs, time_limit=time_limit, seed=seed,
                            simplify=False)
        result, _ = run_campaign(campaign, folder, show_progress=False, plots=False, log=lambda line: None)
    return float(result["time_s"].median())


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=21, help="runs per planner, scene and round (default 21)")
    parser.add_argument("--rounds", type=int, default=3,
                        help="rounds, each measuring both ways, so that a shared machine's slow spells hit both "
                             "(default 3)")
    parser.add_argument("--time-limit", type=float, default=10.0, help="seconds per run (default 10)")
    parser.add_argument("--seed", type=int, default=1, help="campaign seed (default 1)")
    parser.add_argument("--out", type=Path, default=Path("results/harness_timing"),
                        help="folder for the table (default results/harness_timing)")
    add_publish_option(parser, DOCS_RESULTS)
    parser.add_argument("--compute-only", nargs=4, metavar=("SCENE", "PLANNER", "RUNS", "TIME_LIMIT"),
                        help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    quiet_ompl()
    if args.compute_only:
        scene_file, name, runs, time_limit = args.compute_only
        median = compute_time_here(load_scene(scene_file), name, int(runs), float(time_limit))
        print(json.dumps({"median_s": median}))
        return 0
    make_out_folder(parser, args.out)
    seed_ompl(args.seed)
    table = ResultTable("harness_timing", ["scene", "planner", "compute ms", "harness ms", "ratio", "within goal"])
    for path in sorted((REPO / "scenes").glob("paper_*.yaml")):
        scene = load_scene(path)
        for name in ("rrtconnect", "sds"):
            direct, recorded = [], []
            for _ in range(args.rounds):
                direct.append(compute_time(path, name, args.runs, args.time_limit))
                recorded.append(harness_time(path, name, args.runs, args.time_limit, args.seed))
            direct_median, recorded_median = float(np.median(direct)), float(np.median(recorded))
            ratio = float(np.median(np.divide(recorded, direct)))
            within = abs(recorded_median - direct_median) <= max(0.1 * direct_median, 20e-6)
            table.add(scene.name, name, f"{1e3 * direct_median:.3f}", f"{1e3 * recorded_median:.3f}", f"{ratio:.2f}",
                      "yes" if within else "no")
            print(f"{scene.name}, {name}: done", file=sys.stderr, flush=True)
    print(f"medians over {args.rounds} rounds of {args.runs} runs each; ratio: the median of the rounds' ratios\n")
    table.print()
    save_tables([table], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
