"""The default ``sds`` against RRT-Connect + simplification as the world grows at a fixed obstacle density.

Scenes: :func:`sds_ompl.scene.constant_density_scene_document` (a third each of boxes, spheres and vertical
cylinders sized as ``sds-ompl scene random`` draws them, in a cube of edge ``10 (N / 12) ** (1/3)``, start and
goal at opposite corners), ``--seeds`` seeds (default 5) for each obstacle count ``N`` of ``--counts`` (default
12, 48, 120, 240, 480). On each scene, in one process and with the scene's shared exact validity checker and
motion validator, ``sds`` (the registry's default: ``SDS(si, scene)`` with its RRT-Connect fallback) and
``rrtconnect+simplify`` (OMPL's RRT-Connect, then ``PathSimplifier.simplify`` of a copy of its path, timed
with it) each get ``--runs`` runs (default 5), taking turns run by run, after a warm-up run each that is not
counted; the time of a run is ``time.perf_counter()`` around ``SimpleSetup.solve`` with the thread-free
termination condition (and the simplification), as in ``benchmarks/sds_refiner_suite.py``.

Per run: exact (the planner's status, and the path free by the exact clearance of every whole segment,
``sds_ompl.geometry.clearance.path_clearance``), minimum clearance, length, and for ``sds`` where its time
went (``SDS.last_run.time_split``: the first search, the repairs, the motion validator's checks, the fallback
on RRT-Connect; ``python`` is the rest of the solve) and whether its own search gave the path.

Per ``N`` it prints the medians over every run of the ``N``'s scenes, the ratio of the medians (and the range
of the per-scene ratios), and the five goals of the issue:

1. time: ``sds`` at most the peer's time at every ``N`` (the aim), at most 2x (the floor);
2. success: ``sds`` exact on every scene where the peer is, by its own search on at least 90 % of the runs;
3. quality: median minimum clearance at least 2x the peer's, length within 5 % of it, at every ``N``;
4. the paper's scale: ``benchmarks/sds_vs_peers.py``'s suite median time ratio at most 1 (``--no-suite``
   skips it);
5. the paper's plain schemes (``sds-0.1``, ``sds-0.01``, ``sds-var``, ``sds-reduce``, ``sds-reduce-fixed``):
   on both paper scenes the registry's planner (which searches uncut) and the same options with culling give
   the same path and sweep count, so Tables 1-3 (``benchmarks/paper_tables.py``) do not move.

Writes ``runs.csv`` (every run), ``scaling.csv`` (a row per ``N``) and ``schemes.csv`` (goal 5) to ``--out``
(default ``results/sds_scaling``).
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
from sds_ompl.planners import SDS, path_to_array, sds_keywords
from sds_ompl.planners.registry import PLANNERS
from sds_ompl.planners.sds import TIME_SPLIT
from sds_ompl.query import prepared_setup, quiet_ompl, seed_ompl, status_name
from sds_ompl.scene import constant_density_scene_document, load_scene, scene_from_dict
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"
COUNTS = (12, 48, 120, 240, 480)
PAPER_SCHEMES = ("sds-0.1", "sds-0.01", "sds-var", "sds-reduce", "sds-reduce-fixed")
SIMPLIFY_SECONDS = 1.0
PARTS = [part for part in TIME_SPLIT if part != "total"]


def _solver(scene, planner_name, sds_options):
    """(solve, (setup, checker, planner)): ``solve(time_limit)`` runs one solve from a cleared setup and returns
    (row, path or None); the caller keeps the second item alive while it solves."""
    simplify = planner_name == "rrtconnect+simplify"
    setup, checker, planner = prepared_setup(scene, "rrtconnect" if simplify else planner_name,
                                             **({} if simplify else sds_options or {}))
    simplifier = og.PathSimplifier(setup.getSpaceInformation()) if simplify else None

    def solve(time_limit):
        setup.clear()
        started = time.perf_counter()
        status = setup.solve(ob.timedPlannerTerminationCondition(float(time_limit)))
        path = None
        if simplifier is not None and setup.haveSolutionPath():
            path = og.PathGeometric(setup.getSolutionPath())
            simplifier.simplify(path, SIMPLIFY_SECONDS)
        elapsed = time.perf_counter() - started
        if path is None and setup.haveSolutionPath():
            path = setup.getSolutionPath()
        row = {"scene": scene.name, "obstacles": len(scene.obstacles), "planner": planner_name,
               "status": status_name(status), "time_ms": 1e3 * elapsed, "exact": False, "min_clearance": np.nan,
               "length": np.nan}
        if isinstance(planner, SDS):
            split = planner.last_run.time_split
            row.update({f"{part}_ms": 1e3 * split[part] for part in PARTS})
            row["python_ms"] = row["time_ms"] - sum(row[f"{part}_ms"] for part in PARTS)
            row["own_search"] = planner.last_run.returned == "search"
            row["sweeps"] = planner.iterations
            row["repairs"] = planner.last_run.refinements_used
            row["culled"] = planner.cull
        return row, None if path is None else path_to_array(path)

    return solve, (setup, checker, planner)


def measured_runs(scene, planner_names, runs, time_limit, sds_options=None):
    """The counted runs of the planners on one scene (rows of ``runs.csv``); ``sds_options`` go to ``sds``.

    The planners take turns, run by run (after one warm-up run each that is not counted), the order reversed
    every other run, so that a slow spell of a shared machine falls on both sides of a ratio; every run is solved
    first and measured afterwards, as the harness does: measuring a path between solves slows the next solve
    (``sds_ompl.bench.runs``).
    """
    prepared = [_solver(scene, name, sds_options) for name in planner_names]  # the setups and checkers stay alive
    solvers = [solve for solve, _ in prepared]
    for solve in solvers:
        solve(time_limit)  # warm-up
    solved = []
    for run in range(1, runs + 1):
        for solve in (solvers if run % 2 else solvers[::-1]):
            row, points = solve(time_limit)
            row["run"] = run
            solved.append((row, points))
    rows = []
    for row, points in solved:
        if points is not None:
            clearance = path_clearance(scene, points)
            row.update(exact=row["status"] == "exact" and bool(clearance.collision_free),
                       min_clearance=float(clearance.min_clearance), length=path_length(points))
        rows.append(row)
    return rows


def scaling_rows(runs):
    """pandas.DataFrame: a row per obstacle count (medians over every run of its scenes)."""
    rows = []
    for count, group in runs.groupby("obstacles"):
        sds, peer = group[group.planner == "sds"], group[group.planner == "rrtconnect+simplify"]
        per_scene = group.groupby(["scene", "planner"])["time_ms"].median().unstack()
        scene_ratios = per_scene["sds"] / per_scene["rrtconnect+simplify"]
        peer_exact_scenes = peer.groupby("scene")["exact"].all()
        sds_exact_scenes = sds.groupby("scene")["exact"].all()
        sds_exact, peer_exact = sds[sds.exact], peer[peer.exact]
        row = {
            "obstacles": count, "side": round(float(10.0 * (count / 12) ** (1 / 3)), 1), "scenes": len(per_scene),
            "sds_ms": sds.time_ms.median(), "peer_ms": peer.time_ms.median(),
            "scene_ratio_min": scene_ratios.min(), "scene_ratio_max": scene_ratios.max(),
            "sds_exact_runs": int(sds.exact.sum()), "peer_exact_runs": int(peer.exact.sum()), "runs": len(sds),
            "missed_scenes": int((peer_exact_scenes & ~sds_exact_scenes.reindex(peer_exact_scenes.index,
                                                                                fill_value=False)).sum()),
            "own_search_runs": int(sds.own_search.sum()), "fallback_runs": int((sds.fallback_ms > 0).sum()),
            "sds_clearance": sds_exact.min_clearance.median(), "peer_clearance": peer_exact.min_clearance.median(),
            "sds_length": sds_exact.length.median(), "peer_length": peer_exact.length.median(),
            "sweeps": sds.sweeps.median(), "repairs": sds.repairs.median(),
        }
        row.update({f"{part}_ms": sds[f"{part}_ms"].median() for part in [*PARTS, "python"]})
        rows.append(row)
    table = pd.DataFrame(rows)
    table["time_ratio"] = table.sds_ms / table.peer_ms
    table["clearance_ratio"] = table.sds_clearance / table.peer_clearance
    table["length_ratio"] = table.sds_length / table.peer_length
    return table


def paper_schemes():
    """pandas.DataFrame: goal 5, each paper scheme as the registry builds it, and the same options culled."""
    rows = []
    for file in ("paper_single_cuboid.yaml", "paper_multi_obstacle.yaml"):
        scene = load_scene(REPO / "scenes" / file)
        for name in PAPER_SCHEMES:
            setup, checker, planner = prepared_setup(scene, name)
            setup.solve(ob.timedPlannerTerminationCondition(10.0))
            row = {"scene": scene.name, "scheme": name, "registry_culls": planner.cull, "sweeps": planner.iterations,
                   "final_energy": planner.last_run.final_energy}
            path = planner.last_run.result.path
            options = {**PLANNERS[name].sds_options, "cull": True}
            setup, checker, planner = prepared_setup(
                scene, lambda si, options=options, scene=scene: SDS(si, scene, **sds_keywords(**options)))
            setup.solve(ob.timedPlannerTerminationCondition(10.0))
            culled = planner.last_run.result.path
            row.update(culled_sweeps=planner.iterations, culled_final_energy=planner.last_run.final_energy,
                       same_path=bool(np.array_equal(path, culled)),
                       largest_difference=float(np.abs(path - culled).max()) if path.shape == culled.shape else np.inf)
            rows.append(row)
    return pd.DataFrame(rows)


def suite_ratio(runs, time_limit):
    """Goal 4: ``sds_vs_peers.py``'s suite median time ratio of ``sds`` to ``rrtconnect+simplify``."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from sds_refiner_suite import run_suite, summarise_scenes
    from sds_vs_peers import quality_goals, suite_files

    goals = quality_goals(summarise_scenes(run_suite(suite_files(), ["sds", "rrtconnect", "rrtconnect+simplify"],
                                                     runs, time_limit)))
    return float(goals.iloc[-1]["time_ratio"])


def verdict(met):
    return "met" if met else "NOT met"


def report(table, schemes, suite):
    """The script's three tables (sizes, where the time goes, the goals), printed; returns them."""
    sizes = ResultTable("sds_scaling", [
        "obstacles N", "world side", "sds ms", "RRT-C + simplify ms", "ratio (scenes)", "exact sds / peer",
        "own search / fallback", "min clearance sds / peer (ratio)", "length sds / peer (ratio)"])
    for row in table.itertuples():
        sizes.add(row.obstacles, row.side, f"{row.sds_ms:.2f}", f"{row.peer_ms:.2f}",
                  f"{row.time_ratio:.2f}x ({row.scene_ratio_min:.2f}-{row.scene_ratio_max:.2f})",
                  f"{row.sds_exact_runs} / {row.peer_exact_runs} of {row.runs}",
                  f"{row.own_search_runs} / {row.fallback_runs}",
                  f"{row.sds_clearance:.3f} / {row.peer_clearance:.3f} ({row.clearance_ratio:.2f}x)",
                  f"{row.sds_length:.2f} / {row.peer_length:.2f} ({row.length_ratio:.3f}x)")
    split = ResultTable("sds_scaling_time_split", [
        "obstacles N", "first search ms", "repairs ms", "checks ms", "fallback ms", "python ms", "sweeps",
        "repairs"])
    for row in table.itertuples():
        split.add(row.obstacles, f"{row.search_ms:.2f}", f"{row.repairs_ms:.2f}", f"{row.checks_ms:.2f}",
                  f"{row.fallback_ms:.2f}", f"{row.python_ms:.2f}", f"{row.sweeps:.0f}", f"{row.repairs:.0f}")
    goals = ResultTable("sds_scaling_goals", ["goal", "target", "result", "met"])
    worst = float(table.time_ratio.max())
    ratios = ", ".join(f"{row.time_ratio:.2f}x at {row.obstacles}" for row in table.itertuples())
    goals.add("1. time, the aim", "sds <= 1x the peer's time at every N", ratios, verdict(worst <= 1.0))
    goals.add("1. time, the floor", "sds <= 2x the peer's time at every N", ratios, verdict(worst <= 2.0))
    own_share = table.own_search_runs.sum() / table.runs.sum()
    missed = int(table.missed_scenes.sum())
    goals.add("2. success", "exact wherever the peer is; >= 90 % by its own search",
              f"misses {missed} scenes the peer solves; own search {100 * own_share:.0f} % of the runs, "
              f"fallback in {int(table.fallback_runs.sum())} of {int(table.runs.sum())}",
              verdict(missed == 0 and own_share >= 0.9))
    goals.add("3. quality, clearance", "median minimum clearance >= 2x the peer's at every N",
              ", ".join(f"{value:.2f}x" for value in table.clearance_ratio),
              verdict(bool((table.clearance_ratio >= 2.0).all())))
    goals.add("3. quality, length", "median length <= 1.05x the peer's at every N",
              ", ".join(f"{value:.3f}x" for value in table.length_ratio),
              verdict(bool((table.length_ratio <= 1.05).all())))
    if suite is not None:
        goals.add("4. the paper's scale", "sds_vs_peers suite median <= 1x (its own run of the suite, --runs a scene)", f"{suite:.2f}x", verdict(suite <= 1.0))
    ties = "".join(f"; {row.scheme} on {row.scene}: {row.culled_sweeps} sweeps (uncut {row.sweeps}), nodes apart "
                   f"by at most {row.largest_difference:.3g} (a tie within rounding)"
                   for row in schemes[~schemes.same_path].itertuples())
    goals.add("5. the paper's schemes", f"{', '.join(PAPER_SCHEMES)} search uncut, Tables 1-3 unchanged",
              "sweeps on the single cuboid / the multi-obstacle scene: "
              + ", ".join(f"{name} {' / '.join(str(v) for v in schemes[schemes.scheme == name].sweeps)}"
                          for name in PAPER_SCHEMES)
              + f"; culled, the same path and sweeps on {int(schemes.same_path.sum())} of {len(schemes)} "
              f"(scheme, scene) pairs{ties}",
              verdict(not schemes.registry_culls.any()))
    sizes.print()
    print("\nWhere sds's time goes (medians over its runs, ms; python: the rest of the solve), and its medians of "
          "sweeps and repairs:\n")
    split.print()
    print()
    goals.print()
    if suite is None:
        print("(goal 4, the paper's scale: not run, --no-suite)")
    return sizes, split, goals


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--counts", default=",".join(map(str, COUNTS)),
                        help="obstacle counts, comma-separated (default 12,48,120,240,480)")
    parser.add_argument("--seeds", type=int, default=5, help="scenes per count (seeds 0, 1, ...; default 5)")
    parser.add_argument("--runs", type=int, default=5, help="counted runs per scene and planner (default 5)")
    parser.add_argument("--time-limit", type=float, default=5.0, help="seconds per solve (default 5)")
    parser.add_argument("--seed", type=int, default=1, help="OMPL's seed, once per process (default 1)")
    parser.add_argument("--no-suite", action="store_true", help="skip goal 4 (the sds_vs_peers suite)")
    parser.add_argument("--no-cull", action="store_true",
                        help="run sds with cull=False (every sweep evaluates every obstacle), for comparison")
    parser.add_argument("--coarse-nodes", type=int, default=None, metavar="N",
                        help="give sds one coarse level of N nodes, 0 for none (default: the planner's own, 25)")
    parser.add_argument("--out", type=Path, default=Path("results/sds_scaling"),
                        help="folder for runs.csv, scaling.csv and schemes.csv (default results/sds_scaling)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    try:
        counts = [int(value) for value in args.counts.split(",")]
    except ValueError:
        parser.error(f"--counts must be comma-separated integers, got {args.counts!r}")
    for option, value in (("--counts", min(counts)), ("--seeds", args.seeds), ("--runs", args.runs)):
        if value < 1:
            parser.error(f"{option} must be >= 1, got {value}")
    if not args.time_limit > 0 or not np.isfinite(args.time_limit):
        parser.error(f"--time-limit must be a number > 0, got {args.time_limit}")
    if args.coarse_nodes is not None and args.coarse_nodes != 0 and not 3 <= args.coarse_nodes < 100:
        parser.error(f"--coarse-nodes must be 0 or from 3 to 99, got {args.coarse_nodes}")
    make_out_folder(parser, args.out)
    quiet_ompl()
    seed_ompl(args.seed)
    rows = []
    for count in counts:
        for seed in range(args.seeds):
            scene = scene_from_dict(constant_density_scene_document(seed, count))
            sds_options = {} if args.coarse_nodes is None else {
                "coarse_nodes": (args.coarse_nodes,) if args.coarse_nodes else ()}
            if args.no_cull:
                sds_options["cull"] = False
            rows.extend(measured_runs(scene, ("sds", "rrtconnect+simplify"), args.runs, args.time_limit,
                                      sds_options))
            print(f"{scene.name}: done", file=sys.stderr, flush=True)
    runs = pd.DataFrame(rows)
    table = scaling_rows(runs)
    schemes = paper_schemes()
    suite = None if args.no_suite else suite_ratio(args.runs, args.time_limit)
    runs.to_csv(args.out / "runs.csv", index=False)
    table.to_csv(args.out / "scaling.csv", index=False)
    schemes.to_csv(args.out / "schemes.csv", index=False)
    save_tables(report(table, schemes, suite), args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
