"""What SDS costs in a user's own OMPL code, in units of RRT-Connect + simplification with the same checker.

Worlds: :mod:`sds_ompl.bench.user_worlds` (``2d``: two discs and a box; ``3d``: three balls and three boxes;
``7d``: a box centred on the straight line, which SDS's descent cannot leave, so it falls back on
RRT-Connect; ``7d-offset``: that box moved off the line, which still cuts it; ``wall``: a wall with one
hole), each with the user's own Python validity checker
(``isValid`` and ``clearance`` in NumPy, about 0.1 ms a call here) and OMPL's default motion validator.

Planners, each timed as the median of ``--repeats`` ``SimpleSetup.solve`` calls (thread-free
``timedPlannerTerminationCondition(--time-limit)``) after a warm-up solve that is not counted:

* ``rrtconnect+simplify``: OMPL's RRT-Connect, then ``PathSimplifier.simplify`` of a copy of its path (1 s
  at most), timed together: the unit;
* ``SDS(si, ...)`` as the README builds it (RRT-Connect as its fallback), with each energy source:
  ``obstacles=`` the world's shapes, ``clearance_fn=`` a NumPy signed distance (``user_worlds.signed_distances``),
  and the checker's own ``clearance()``.

Per world and planner it prints the median time, the ratio to the unit, the exact runs, how often SDS's own
search gave the path (the rest: its fallback), its median checker calls, and where SDS's time went
(``SDS.last_run.time_split``).  The goal (issue 18): with ``clearance_fn`` or ``clearance()``, at most 3x the
unit in 2-D, 3-D and 7-D.  The tables are saved as ``user_checker_cost.csv`` / ``.md`` and
``user_checker_cost_goals.csv`` / ``.md`` to ``--out`` (default ``results/user_checker_cost``; ``--publish``:
also to ``docs/results``).
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.bench.user_worlds import ENERGY_SOURCES, energy_options, user_setup, user_world
from sds_ompl.planners import SDS
from sds_ompl.query import quiet_ompl
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"
WORLDS = ("2d", "3d", "7d", "7d-offset", "wall")
GOAL_RATIO = 3.0
PEER = "rrtconnect+simplify"


def measure(world, planner_name, repeats, time_limit):
    """Per counted solve: (seconds, exact, own search, checker calls, time split or None)."""
    setup, checker = user_setup(world)
    si = setup.getSpaceInformation()
    simplifier = og.PathSimplifier(si) if planner_name == PEER else None
    planner = og.RRTConnect(si) if planner_name == PEER else SDS(si, **energy_options(world, planner_name))
    setup.setPlanner(planner)
    rows = []
    for run in range(repeats + 1):
        setup.clear()
        calls = checker.calls
        started = time.perf_counter()
        status = setup.solve(ob.timedPlannerTerminationCondition(time_limit))
        if simplifier is not None and setup.haveSolutionPath():
            simplifier.simplify(og.PathGeometric(setup.getSolutionPath()), 1.0)
        elapsed = time.perf_counter() - started
        if run == 0:
            continue
        exact = status.getStatus() == ob.PlannerStatus.EXACT_SOLUTION
        own = simplifier is None and exact and not planner.last_run.used_fallback
        split = None if simplifier is not None else dict(planner.last_run.time_split)
        rows.append((elapsed, exact, own, checker.calls - calls, split))
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="timed solves per world and planner (default 5)")
    parser.add_argument("--time-limit", type=float, default=30.0, help="seconds per solve (default 30)")
    parser.add_argument("--out", type=Path, default=Path("results/user_checker_cost"),
                        help="folder for the tables (default results/user_checker_cost)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    if args.repeats < 1 or not args.time_limit > 0:
        parser.error("--repeats must be >= 1 and --time-limit > 0")
    make_out_folder(parser, args.out)
    quiet_ompl()
    table = ResultTable("user_checker_cost", [
        "world", "planner", "time ms", "ratio", "exact", "own search", "checker calls",
        "search / repairs / checks / fallback ms"])
    ratios = {}
    for world_name in WORLDS:
        world = user_world(world_name)
        unit = None
        for planner_name in (PEER, *ENERGY_SOURCES):
            rows = measure(world, planner_name, args.repeats, args.time_limit)
            seconds = float(np.median([row[0] for row in rows]))
            unit = seconds if planner_name == PEER else unit
            ratio = seconds / unit
            ratios[world_name, planner_name] = ratio
            exact = sum(row[1] for row in rows)
            own = "-" if planner_name == PEER else f"{sum(row[2] for row in rows)}/{len(rows)}"
            split = "-" if planner_name == PEER else " / ".join(
                f"{1e3 * np.median([row[4][part] for row in rows]):.1f}"
                for part in ("search", "repairs", "checks", "fallback"))
            table.add(world_name, "SDS " + planner_name if planner_name != PEER else PEER, f"{1e3 * seconds:.1f}",
                      f"{ratio:.2f}x", f"{exact}/{len(rows)}", own, int(np.median([row[3] for row in rows])), split)
            print(f"{world_name}, {planner_name}: done", file=sys.stderr, flush=True)
    table.print()
    print()
    goals = ResultTable("user_checker_cost_goals", ["goal", "target", "result", "met"])
    for source in ("clearance_fn", "checker"):
        worlds = ("2d", "3d", "7d", "7d-offset")
        worst = max(ratios[world, source] for world in worlds)
        listed = ", ".join(f"{world} {ratios[world, source]:.2f}x" for world in worlds)
        goals.add(f"SDS with {source}", f"at most {GOAL_RATIO:g}x {PEER} in 2-D, 3-D and 7-D", listed,
                  "met" if worst <= GOAL_RATIO else "NOT met")
    goals.print()
    save_tables([table, goals], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
