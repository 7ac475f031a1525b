"""The benchmark harness's times against the planner's own compute time, on the paper's scenes.

For RRT-Connect and the default ``sds`` on each ``scenes/paper_*.yaml``, with the scene's exact checker:

* *compute time*: ``time.perf_counter()`` around ``SimpleSetup.solve`` with the thread-free
  ``timedPlannerTerminationCondition``, the median of ``--runs`` solves after a warm-up;
* *harness time*: the ``time_s`` that ``sds-ompl bench`` records (OMPL's ``ompl.tools.Benchmark``), the median
  of ``--runs`` runs of a one-scene campaign in a temporary folder.

It prints both medians and their ratio, scene by scene.  Goal: within 10 % or 20 us, whichever is larger.
"""

import argparse
import tempfile
from pathlib import Path

import numpy as np

from sds_ompl.bench import Campaign, run_campaign
from sds_ompl.bench.query import quiet_ompl, seed_ompl, timed_solves, warm_up
from sds_ompl.planners import make_planner, scene_setup
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]


def compute_time(scene, name, runs, time_limit):
    setup, checker = scene_setup(scene)
    setup.setPlanner(make_planner(name, setup.getSpaceInformation(), scene))
    setup.setup()
    warm_up(scene, checker)
    return float(np.median(timed_solves(setup, runs, time_limit)))


def harness_time(path, name, runs, time_limit, seed):
    with tempfile.TemporaryDirectory() as folder:
        campaign = Campaign(scenes=[str(path)], planners=[name], runs=runs, time_limit=time_limit, seed=seed,
                            simplify=False)
        result, _ = run_campaign(campaign, folder, show_progress=False, plots=False, log=lambda line: None)
    return float(result["time_s"].median())


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=21, help="runs per planner and scene (default 21)")
    parser.add_argument("--time-limit", type=float, default=10.0, help="seconds per run (default 10)")
    parser.add_argument("--seed", type=int, default=1, help="OMPL's seed (default 1)")
    args = parser.parse_args(argv)
    quiet_ompl()
    seed_ompl(args.seed)
    print(f"{'scene':<22} {'planner':<11} {'compute ms':>11} {'harness ms':>11} {'ratio':>7} {'within goal':>12}")
    for path in sorted((REPO / "scenes").glob("paper_*.yaml")):
        scene = load_scene(path)
        for name in ("rrtconnect", "sds"):
            direct = compute_time(scene, name, args.runs, args.time_limit)
            recorded = harness_time(path, name, args.runs, args.time_limit, args.seed)
            within = abs(recorded - direct) <= max(0.1 * direct, 20e-6)
            print(f"{scene.name:<22} {name:<11} {1e3 * direct:>11.3f} {1e3 * recorded:>11.3f} "
                  f"{recorded / direct:>7.2f} {'yes' if within else 'no':>12}")
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
