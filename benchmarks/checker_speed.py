"""RRT-Connect with the shared exact checker against a plain analytic checker, in one run.

The shared checker (``sds_ompl.planners.scene_setup``) answers ``isValid`` and
``checkMotion`` with compiled closed-form tests (exact over whole segments).
The baseline is what one writes by hand: a Python ``isValid`` with inline
point-in-box, sphere and cylinder tests, and OMPL's default motion validator,
which samples each motion at 1 % of the workspace extent.  Issue 4 asks for
the shared checker to stay within 2x of the baseline's RRT-Connect time.
Medians over --runs solves after a warm-up, both measured in the same process.

Saves (``.csv`` and ``.md``, in ``--out``, default ``results/checker_speed``) the tables ``checker_speed``
(a row per scene) and ``checker_speed_goals`` (the issue's 2x target).
"""

import argparse
import math
from pathlib import Path

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.planners import scene_setup, scene_space
from sds_ompl.query import quiet_ompl, timed_solves, warm_up
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"


class PlainAnalyticChecker(ob.StateValidityChecker):
    """Point tests written inline in Python, for axis-aligned boxes, spheres and vertical cylinders."""

    def __init__(self, si, scene):
        super().__init__(si)
        self.boxes = [(tuple(o.center - o.size / 2), tuple(o.center + o.size / 2)) for o in scene.obstacles if o.kind == "box"]
        self.spheres = [(tuple(o.center), o.radius) for o in scene.obstacles if o.kind == "sphere"]
        self.cylinders = [(tuple(o.base), o.radius, o.height) for o in scene.obstacles if o.kind == "cylinder"]

    def isValid(self, state):
        x, y, z = state[0], state[1], state[2]
        for (lx, ly, lz), (hx, hy, hz) in self.boxes:
            if lx <= x <= hx and ly <= y <= hy and lz <= z <= hz:
                return False
        for (cx, cy, cz), r in self.spheres:
            if (x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2 <= r * r:
                return False
        for (bx, by, bz), r, h in self.cylinders:  # noqa: SIM110 - the plain loops of a typical user checker
            if bz <= z <= bz + h and math.hypot(x - bx, y - by) <= r:
                return False
        return True


def plain_setup(scene):
    setup = og.SimpleSetup(scene_space(scene))
    checker = PlainAnalyticChecker(setup.getSpaceInformation(), scene)
    setup.setStateValidityChecker(checker)
    space = setup.getStateSpace()
    start, goal = space.allocState(), space.allocState()
    for axis in range(3):
        start[axis], goal[axis] = float(scene.start[axis]), float(scene.goal[axis])
    setup.setStartAndGoalStates(start, goal)
    return setup, checker


def median_rrtconnect_time(setup, runs):
    setup.setPlanner(og.RRTConnect(setup.getSpaceInformation()))
    setup.setup()
    return float(np.median(timed_solves(setup, runs)))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=101, help="timed solves per checker and scene (default 101)")
    parser.add_argument("--out", type=Path, default=Path("results/checker_speed"),
                        help="folder for the tables checker_speed and checker_speed_goals (.csv, .md; default "
                             "results/checker_speed)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    make_out_folder(parser, args.out)
    quiet_ompl()
    table = ResultTable("checker_speed", ["scene", "plain analytic ms, median", "shared exact ms, median",
                                          "ratio shared / plain"])
    worst = 0.0
    for name in ("paper_single_cuboid", "paper_multi_obstacle", "paper_rv2f_cylinder"):
        scene = load_scene(REPO / "scenes" / f"{name}.yaml")
        shared, checker = scene_setup(scene)
        warm_up(scene, checker)
        plain, _ = plain_setup(scene)
        baseline = median_rrtconnect_time(plain, args.runs)
        ours = median_rrtconnect_time(shared, args.runs)
        worst = max(worst, ours / baseline)
        table.add(name, f"{1e3 * baseline:.3f}", f"{1e3 * ours:.3f}", f"{ours / baseline:.2f}")
    goals = ResultTable("checker_speed_goals", ["goal", "target", "result", "met"])
    goals.add("RRT-Connect time with the shared exact checker", "at most 2.00x the plain checker's on every scene",
              f"largest ratio {worst:.2f}", "met" if worst <= 2.0 else "NOT met")
    table.print()
    print()
    goals.print()
    save_tables([table, goals], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
