"""SDS as a refiner of RRT-Connect's path against raw and OMPL-simplified RRT-Connect, on the random and mesh scenes.

On every scene of ``scenes/random/*.yaml`` (20 seeded cluttered scenes) and on ``scenes/mesh_arch.yaml`` and
``scenes/mesh_corner_trap.yaml`` (22 scenes), each with the scene's shared exact validity checker and motion
validator (``sds_ompl.planners.scene_setup``), it runs four planners:

* ``rrtconnect``: OMPL's RRT-Connect, its raw path;
* ``rrtconnect+simplify``: RRT-Connect followed by OMPL's ``PathSimplifier.simplify(path, 1.0)`` on a copy of
  the solution path (the simplification's time is part of the row's time);
* ``sds-rrtconnect``: SDS refining RRT-Connect's raw path (the default; the seed planner's time is part of
  SDS's solve);
* ``sds-rrtconnect, simplified seed``: the same with the seed shortcut first by OMPL's simplifier
  (``simplify_seed=True``; the simplifier's time is part of the solve);
* ``sds``: plain SDS from the straight line, for reference.

Each planner gets ``--runs`` runs per scene (default 5) after one warm-up run that is not counted, in a
fresh ``SimpleSetup`` per scene and planner, with ``setup.clear()`` before every solve; on a scene the
planners take turns run by run (the order reversed every other run). Time is
``time.perf_counter()`` around ``setup.solve(ob.timedPlannerTerminationCondition(limit))`` (the thread-free
termination condition; ``--time-limit``, default 2 s), plus, for the simplified row, around the copy and the
simplification; the compiled kernels are loaded before anything is timed. OMPL is seeded once per process
(``--seed``, default 1), so the runs of all scenes share one random sequence.

Per run: the status (``exact`` only when the planner's solution passes the exact motion validator), the
time, the path length, the exact minimum clearance over whole segments
(``sds_ompl.geometry.clearance.path_clearance``), ``collision_free`` and OMPL's ``PathGeometric.smoothness()``.
It writes ``runs.csv`` (every run) and ``summary.csv`` (per scene and planner) to ``--out`` (default
``results/refiner_suite``) and prints a markdown table with one row per planner: scenes solved (all runs of
the scene exact), the success rate over all runs, and the medians over the exact runs of all scenes of the
time, length, minimum clearance and smoothness; then, as a table of goals, whether ``sds-rrtconnect`` succeeds
on every scene where ``rrtconnect`` does, and the ratio of its median minimum clearance to the simplified
RRT-Connect's. The two tables are saved as ``sds_refiner_suite.csv`` / ``.md`` and ``sds_refiner_suite_goals.csv``
/ ``.md`` to ``--out`` too (``--publish``: also to ``docs/results``).
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
from ompl import base as ob
from ompl import geometric as og

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.core.paths import path_length
from sds_ompl.geometry.clearance import path_clearance
from sds_ompl.planners import SDS, path_to_array
from sds_ompl.query import prepared_setup, quiet_ompl, seed_ompl, status_name
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"

#: Row name -> (registry name, simplify after the solve, SDS options).
PLANNERS = {
    "rrtconnect": ("rrtconnect", False, {}),
    "rrtconnect+simplify": ("rrtconnect", True, {}),
    "sds-rrtconnect": ("sds-rrtconnect", False, {}),
    "sds-rrtconnect, simplified seed": ("sds-rrtconnect", False, {"simplify_seed": True}),
    "sds": ("sds", False, {}),
    "sds-smooth": ("sds-smooth", False, {}),
}
SIMPLIFY_SECONDS = 1.0


def scene_files():
    """list of Path: the 20 random scenes and the two mesh scenes."""
    files = sorted((REPO / "scenes" / "random").glob("*.yaml"))
    return files + [REPO / "scenes" / "mesh_arch.yaml", REPO / "scenes" / "mesh_corner_trap.yaml"]


def planner_runs(scene, row_name, runs, time_limit):
    """The measured runs of one planner on one scene, one row at a time (a warm-up run first, not counted)."""
    registry_name, simplify, options = PLANNERS[row_name]
    setup, checker, planner = prepared_setup(scene, registry_name, **options)
    si = setup.getSpaceInformation()
    simplifier = og.PathSimplifier(si) if simplify else None
    for run in range(runs + 1):
        setup.clear()
        path = None
        started = time.perf_counter()
        status = setup.solve(ob.timedPlannerTerminationCondition(float(time_limit)))
        if simplifier is not None and setup.haveSolutionPath():
            path = og.PathGeometric(setup.getSolutionPath())
            simplifier.simplify(path, SIMPLIFY_SECONDS)
        elapsed = time.perf_counter() - started
        if run == 0:
            continue  # warm-up
        name = "crash" if getattr(planner, "last_error", None) else status_name(status)
        row = {
            "scene": scene.name, "planner": row_name, "run": run, "status": name, "exact": name == "exact",
            "time_s": elapsed, "path_length": np.nan, "nodes": 0, "min_clearance": np.nan,
            "collision_free": None, "smoothness": np.nan,
            "returned": planner.last_run.returned if isinstance(planner, SDS) and planner.last_run else "",
        }
        if path is None and setup.haveSolutionPath():
            path = og.PathGeometric(setup.getSolutionPath())
        if path is not None:
            points = path_to_array(path)
            clearance = path_clearance(scene, points)
            row.update(
                path_length=path_length(points), nodes=len(points),
                min_clearance=float(clearance.min_clearance), collision_free=bool(clearance.collision_free),
                smoothness=float(path.smoothness()),
            )
        yield row


def run_suite(files, planners, runs, time_limit):
    """pandas.DataFrame: the runs of every planner (row names of ``PLANNERS``) on every scene file.

    On a scene the planners take turns, run by run, the order reversed every other run, so that a slow spell
    of a shared machine falls on every planner of a ratio alike.
    """
    rows = []
    for file in files:
        scene = load_scene(file)
        streams = [planner_runs(scene, planner, runs, time_limit) for planner in planners]
        for run in range(runs):
            for stream in streams if run % 2 == 0 else streams[::-1]:
                rows.append(next(stream))
        print(f"{scene.name}: done", file=sys.stderr, flush=True)
    return pd.DataFrame(rows)


def median(values):
    values = pd.Series(values).dropna()
    return float(values.median()) if len(values) else np.nan


def summarise_scenes(runs):
    """pandas.DataFrame: one row per scene and planner."""
    rows = []
    for (scene, planner), group in runs.groupby(["scene", "planner"], sort=False):
        exact = group[group["exact"]]
        rows.append({
            "scene": scene, "planner": planner, "runs": len(group), "exact_runs": int(group["exact"].sum()),
            "solved": bool(group["exact"].all()),
            "statuses": ",".join(sorted(set(group["status"]))),
            "time_ms_median": 1e3 * median(exact["time_s"]),
            "path_length_median": median(exact["path_length"]),
            "min_clearance_median": median(exact["min_clearance"]),
            "smoothness_median": median(exact["smoothness"]),
            "collision_free_exact": bool(exact["collision_free"].all()) if len(exact) else None,
        })
    return pd.DataFrame(rows)


def summarise_planners(runs, per_scene):
    """pandas.DataFrame: one row per planner over all scenes."""
    rows = []
    for planner in PLANNERS:
        group = runs[runs["planner"] == planner]
        exact = group[group["exact"]]
        scenes = per_scene[per_scene["planner"] == planner]
        rows.append({
            "planner": planner, "scenes_solved": int(scenes["solved"].sum()), "scenes": len(scenes),
            "success_rate": float(group["exact"].mean()) if len(group) else np.nan,
            "time_ms_median": 1e3 * median(exact["time_s"]),
            "path_length_median": median(exact["path_length"]),
            "min_clearance_median": median(exact["min_clearance"]),
            "smoothness_median": median(exact["smoothness"]),
        })
    return pd.DataFrame(rows)


def number(value, form):
    return "-" if value is None or pd.isna(value) else format(value, form)


def format_table(overall):
    """ResultTable: one row per planner over all scenes."""
    table = ResultTable("sds_refiner_suite", [
        "planner", "scenes solved", "success rate", "time ms, median", "length, median", "min clearance, median",
        "smoothness, median"])
    for row in overall.itertuples():
        table.add(row.planner, f"{row.scenes_solved}/{row.scenes}", number(row.success_rate, '.1%'),
                  number(row.time_ms_median, '.3f'), number(row.path_length_median, '.3f'),
                  number(row.min_clearance_median, '.4f'), number(row.smoothness_median, '.4f'))
    return table


def comparison(overall, per_scene):
    """ResultTable: does sds-rrtconnect solve every scene rrtconnect solves, and its clearance against simplified
    RRT-Connect's (no target: reported)."""
    goals = ResultTable("sds_refiner_suite_goals", ["goal", "target", "result", "met"])
    solved = per_scene.pivot(index="scene", columns="planner", values="solved")
    missed = [scene for scene in solved.index
              if solved.at[scene, "rrtconnect"] and not solved.at[scene, "sds-rrtconnect"]]
    scenes = int(solved["rrtconnect"].sum())
    goals.add("success", "sds-rrtconnect exact (all runs) on every scene where rrtconnect is",
              f"misses {len(missed)} of the {scenes} scenes rrtconnect solves"
              + (f": {', '.join(missed)}" if missed else ""),
              "NOT met" if missed else "met")
    clearance = overall.set_index("planner")["min_clearance_median"]
    refined, simplified = clearance["sds-rrtconnect"], clearance["rrtconnect+simplify"]
    ratio = refined / simplified if simplified and not pd.isna(simplified) else np.nan
    goals.add("clearance", "-",
              f"median min clearance, sds-rrtconnect / rrtconnect+simplify: {number(refined, '.4f')} / "
              f"{number(simplified, '.4f')} = {number(ratio, '.2f')}", "-")
    return goals


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="counted runs per scene and planner (default 5)")
    parser.add_argument("--time-limit", type=float, default=2.0, help="seconds per solve (default 2)")
    parser.add_argument("--seed", type=int, default=1, help="OMPL's seed, once per process (default 1)")
    parser.add_argument("--out", type=Path, default=Path("results/refiner_suite"),
                        help="folder for runs.csv, summary.csv and the tables (default results/refiner_suite)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error(f"--runs must be >= 1, got {args.runs}")
    if not args.time_limit > 0:
        parser.error(f"--time-limit must be > 0, got {args.time_limit}")
    make_out_folder(parser, args.out)
    quiet_ompl()
    seed_ompl(args.seed)
    runs = run_suite(scene_files(), PLANNERS, args.runs, args.time_limit)
    per_scene = summarise_scenes(runs)
    overall = summarise_planners(runs, per_scene)
    runs.to_csv(args.out / "runs.csv", index=False)
    per_scene.to_csv(args.out / "summary.csv", index=False)
    print(f"{len(per_scene['scene'].unique())} scenes, {args.runs} runs each after a warm-up, "
          f"time limit {args.time_limit:g} s, seed {args.seed}\n")
    table, goals = format_table(overall), comparison(overall, per_scene)
    table.print()
    print()
    goals.print()
    not_exact = runs[~runs["exact"]]
    if len(not_exact):
        print("\nRuns that were not exact (scene, planner: statuses):")
        for (scene, planner), group in not_exact.groupby(["scene", "planner"], sort=False):
            counts = group["status"].value_counts()
            print(f"- {scene}, {planner}: " + ", ".join(f"{count} {status}" for status, count in counts.items()))
    save_tables([table, goals], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
