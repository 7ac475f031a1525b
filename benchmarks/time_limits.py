"""How far past its termination condition a solve returns: SDS in a user's own OMPL code, and on the paper's scenes.

OMPL's contract is that ``solve(ptc)`` returns soon after ``ptc`` fires; the
goal here is a median within 1 ms and a worst case within 5 ms.  Every solve
uses the thread-free ``ob.timedPlannerTerminationCondition(limit)`` and is
timed with ``time.perf_counter()`` around ``SimpleSetup.solve``, after one
warm-up solve that is not counted; the overshoot is that time minus the
limit (negative when the planner finished first).

1. *User worlds* (:mod:`sds_ompl.bench.user_worlds`: ``2d``, ``3d``, ``7d``),
   with the user's own Python validity checker and OMPL's default motion
   validator, ``SDS(si, ...)`` exactly as the README builds it (RRT-Connect as
   its fallback) and each energy source: ``obstacles=`` the world's shapes
   (the compiled network in 3-D, the vectorised one elsewhere),
   ``clearance_fn=`` a NumPy signed distance, and the checker's own
   ``clearance()``; a fast checker (its NumPy cost, about 30 us a call) and a
   slow one (0.2 ms more a call, a busy wait); limits 0.5, 2 and 20 ms.
   ``fired`` counts the solves that the limit ended (not exact, or the
   search stopped by the condition).
2. *The paper's scenes* with the scenes' exact checker: SDS with a step of 1 %
   of the default (so that it never converges first) and IRRT.
3. *At 10x and 100x the paper's obstacle count*: ``SDS(si, scene)`` on the constant-density scenes of
   ``benchmarks/sds_scaling.py`` (120 and 1,200 obstacles, culled network), with a Python checker over the
   scene's exact geometry (fast, and slowed by 0.2 ms a call) and OMPL's default motion validator.
4. *A long path*: the default ``sds`` with 100,000 nodes on the paper's
   single cuboid under a 1 s limit (``sds-ompl plan --nodes 100000
   --time-limit 1``).

Timings live here, not in the tests (``tests/test_user_pipelines.py`` holds the
contract with a generous 50 ms bound).

The printed tables are saved as NAME.csv and NAME.md to ``--out`` (default
``results/time_limits``; ``--publish``: also to ``docs/results``):
``time_limits_user_worlds`` (1.), ``time_limits_paper_scenes`` (2.),
``time_limits_dense`` (3.), ``time_limits_long_path`` (4.),
``time_limits_summary`` (section 1 by energy and checker) and
``time_limits_goals``.
"""

import argparse
import sys
from pathlib import Path

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.bench.user_worlds import ENERGY_SOURCES, busy_wait, energy_options, user_setup, user_world
from sds_ompl.planners import IRRT, SDS, SDSEnergy, SDSSearch
from sds_ompl.planners.problem import scene_space, set_state
from sds_ompl.planners.validity import CollisionWorld
from sds_ompl.query import prepared_setup, quiet_ompl, timed_solves
from sds_ompl.scene import constant_density_scene_document, load_scene, scene_from_dict
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"
LIMITS = (0.0005, 0.002, 0.02)
SLOW_CALL_SECONDS = 2e-4
WORLDS = ("2d", "3d", "7d")
MEDIAN_GOAL, WORST_GOAL = 1e-3, 5e-3


def user_overshoots(world_name, source, call_seconds, limit, repeats):
    """(overshoots in seconds, solves the limit ended) of SDS(si, ...) in a user world."""
    world = user_world(world_name)
    setup, checker = user_setup(world, call_seconds)
    planner = SDS(setup.getSpaceInformation(), **energy_options(world, source))
    setup.setPlanner(planner)
    fired = []

    def count_fired(run, status):
        if run:  # the warm-up solve is not counted
            stopped = any(result.status == "terminated" for result in (planner.last_run.results if planner.last_run else []))
            fired.append(status.getStatus() != ob.PlannerStatus.EXACT_SOLUTION or stopped)

    times = timed_solves(setup, repeats, limit, after_each=count_fired)
    return [elapsed - limit for elapsed in times], sum(fired)


class SceneChecker(ob.StateValidityChecker):
    """A Python checker over a scene's exact geometry, slowed by ``call_seconds`` a call."""

    def __init__(self, si, world, call_seconds):
        super().__init__(si)
        self.world, self.call_seconds = world, call_seconds

    def isValid(self, state):
        busy_wait(self.call_seconds)
        return bool(self.world.point_valid((state[0], state[1], state[2])))


def dense_overshoots(obstacles, call_seconds, limit, repeats):
    """Overshoots (s) of SDS(si, scene) on a constant-density scene with a Python checker."""
    scene = scene_from_dict(constant_density_scene_document(0, obstacles))
    setup = og.SimpleSetup(scene_space(scene))
    si = setup.getSpaceInformation()
    checker = SceneChecker(si, CollisionWorld(scene, 0.0), call_seconds)
    setup.setStateValidityChecker(checker)
    setup.setStartAndGoalStates(set_state(si.allocState(), scene.start), set_state(si.allocState(), scene.goal))
    setup.setPlanner(SDS(si, scene))
    setup.setup()
    return [elapsed - limit for elapsed in timed_solves(setup, repeats, limit)]


def scene_overshoot(make_planner, scene, limit, repeats):
    setup, checker, _ = prepared_setup(scene, make_planner)
    return np.asarray(timed_solves(setup, repeats, limit)) - limit


def done(*case):
    """Say on stderr that a case is measured (the tables are printed at the end of their section)."""
    print(", ".join(str(part) for part in case) + ": done", file=sys.stderr, flush=True)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=11, help="timed solves per case (default 11)")
    parser.add_argument("--out", type=Path, default=Path("results/time_limits"),
                        help="folder for the tables (default results/time_limits)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error(f"--repeats must be >= 1, got {args.repeats}")
    make_out_folder(parser, args.out)
    quiet_ompl()
    every, by_source = [], {}
    users = ResultTable("time_limits_user_worlds",
                        ["world", "energy", "checker", "limit ms", "median", "worst", "fired"])
    for world_name in WORLDS:
        for source in ENERGY_SOURCES:
            for checker_name, call_seconds in (("fast", 0.0), ("slow", SLOW_CALL_SECONDS)):
                for limit in LIMITS:
                    overshoots, fired = user_overshoots(world_name, source, call_seconds, limit, args.repeats)
                    every.append((np.median(overshoots), np.max(overshoots)))
                    by_source.setdefault((source, checker_name), []).append(every[-1])
                    users.add(world_name, source, checker_name, f"{1e3 * limit:g}",
                              f"{1e3 * np.median(overshoots):+.3f}", f"{1e3 * np.max(overshoots):+.3f}",
                              f"{fired}/{len(overshoots)}")
                    done(world_name, source, checker_name, f"{1e3 * limit:g} ms")
    print("1. SDS(si, ...) in user worlds (Python checker, OMPL's motion validator); overshoot in ms\n")
    users.print()
    papers = ResultTable("time_limits_paper_scenes", ["scene", "planner", "limit ms", "median", "worst"])
    for path in sorted((REPO / "scenes").glob("paper_*.yaml")):
        scene = load_scene(path)
        planners = {
            "sds": lambda si, scene=scene: SDS(si, scene, search=SDSSearch(model_step=0.001, max_iterations=10**7)),
            "irrt": lambda si: IRRT(si, seed=1, goal_bias=0.0, subtarget_bias=0.0),
        }
        for name, make_planner in planners.items():
            for limit in LIMITS:
                overshoots = scene_overshoot(make_planner, scene, limit, args.repeats)
                every.append((np.median(overshoots), np.max(overshoots)))
                papers.add(scene.name, name, f"{1e3 * limit:g}", f"{1e3 * np.median(overshoots):+.3f}",
                           f"{1e3 * np.max(overshoots):+.3f}")
                done(scene.name, name, f"{1e3 * limit:g} ms")
    print("\n2. The paper's scenes (exact checker); overshoot in ms\n")
    papers.print()
    dense = ResultTable("time_limits_dense", ["obstacles", "checker", "limit ms", "median", "worst"])
    for obstacles in (120, 1200):
        for checker_name, call_seconds in (("fast", 0.0), ("slow", SLOW_CALL_SECONDS)):
            for limit in (0.002, 0.02):
                overshoots = dense_overshoots(obstacles, call_seconds, limit, args.repeats)
                every.append((np.median(overshoots), np.max(overshoots)))
                dense.add(obstacles, checker_name, f"{1e3 * limit:g}", f"{1e3 * np.median(overshoots):+.3f}",
                          f"{1e3 * np.max(overshoots):+.3f}")
                done(f"{obstacles} obstacles", checker_name, f"{1e3 * limit:g} ms")
    print("\n3. SDS(si, scene) at 120 and 1,200 obstacles, Python checker, OMPL's motion validator; overshoot in ms\n")
    dense.print()
    print("\n4. A long path: sds with 100,000 nodes on the single cuboid, 1 s limit (building OMPL's PathGeometric "
          "state by state costs about 2 us a state)\n")
    scene = load_scene(REPO / "scenes" / "paper_single_cuboid.yaml")
    long_path = scene_overshoot(lambda si: SDS(si, scene, energy=SDSEnergy(nodes=100_000)), scene, 1.0, min(args.repeats, 3))
    longest = ResultTable("time_limits_long_path",
                          ["nodes", "limit s", "solves", "median overshoot ms", "worst overshoot ms"])
    longest.add(100_000, 1, len(long_path), f"{1e3 * np.median(long_path):+.1f}", f"{1e3 * np.max(long_path):+.1f}")
    longest.print()
    print("\nSummary of section 1 (2-D, 3-D and 7-D, limits 0.5, 2 and 20 ms), overshoot in ms\n")
    summary = ResultTable("time_limits_summary", ["energy", "checker", "largest median", "worst solve"])
    for (source, checker_name), cases in by_source.items():
        medians, worsts = np.array(cases).T
        summary.add(source, checker_name, f"{1e3 * medians.max():+.3f}", f"{1e3 * worsts.max():+.3f}")
    summary.print()
    medians, worsts = np.array(every).T
    goals = ResultTable("time_limits_goals", ["goal", "target", "result", "met"])
    goals.add("median overshoot, sections 1-3", f"the largest median <= {1e3 * MEDIAN_GOAL:g} ms",
              f"{1e3 * medians.max():+.3f} ms", "met" if medians.max() <= MEDIAN_GOAL else "NOT met")
    goals.add("worst solve, sections 1-3", f"<= {1e3 * WORST_GOAL:g} ms", f"{1e3 * worsts.max():+.3f} ms",
              "met" if worsts.max() <= WORST_GOAL else "NOT met")
    print()
    goals.print()
    save_tables([users, papers, dense, longest, summary, goals], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
