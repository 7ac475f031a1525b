"""How promptly the package's Python planners return when their termination condition fires.

For SDS (a step of 1 % of the default, so that it never converges first) and
IRRT on each of the paper's scenes, each limit gets ``--repeats`` solves with
``ob.timedPlannerTerminationCondition(limit)`` after a warm-up; the script
prints the median and largest wall time of ``SimpleSetup.solve`` and how far
past the limit they are.  SDS polls the condition every 64 sweeps, IRRT once
per sample.  Timings live here, not in the tests.
"""

import argparse
from pathlib import Path

import numpy as np

from sds_ompl.bench.query import prepared_setup, quiet_ompl, timed_solves
from sds_ompl.planners import IRRT, SDS
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]


def overshoot(make_planner, scene, limit, repeats):
    """(median, max) seconds of ``solve`` under a ``limit``-second termination condition."""
    setup, checker, _ = prepared_setup(scene, make_planner)
    times = timed_solves(setup, repeats, limit)
    return float(np.median(times)), float(np.max(times))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21, help="timed solves per limit (default 21)")
    args = parser.parse_args(argv)
    quiet_ompl()
    print(f"{'scene':<22} {'planner':<6} {'limit ms':>9} {'median ms':>10} {'max ms':>8} {'median over':>12}")
    for path in sorted((REPO / "scenes").glob("paper_*.yaml")):
        scene = load_scene(path)
        planners = {
            "sds": lambda si, scene=scene: SDS(si, scene, model_step=0.001, max_iterations=10**7),
            "irrt": lambda si: IRRT(si, seed=1, goal_bias=0.0, subtarget_bias=0.0),
        }
        for name, make_planner in planners.items():
            for limit in (0.0005, 0.001, 0.002, 0.02):
                median, largest = overshoot(make_planner, scene, limit, args.repeats)
                print(f"{scene.name:<22} {name:<6} {1e3 * limit:>9.1f} {1e3 * median:>10.3f} {1e3 * largest:>8.3f} "
                      f"{1e3 * (median - limit):>+11.3f}")
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
