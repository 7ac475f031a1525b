"""The default ``sds`` against what OMPL users already run: five goals, each as a ratio against its peer.

Goals 1-3 run, on ``paper_single_cuboid``, ``paper_multi_obstacle`` and the 20 scenes of
``scenes/random/*.yaml``, three planners with each scene's shared exact checker: ``sds`` (the default),
``rrtconnect`` (raw) and ``rrtconnect+simplify`` (RRT-Connect, then OMPL's ``PathSimplifier.simplify``, whose
time is part of the row). Each gets ``--runs`` counted runs per scene after a warm-up, timed with
``time.perf_counter()`` around ``SimpleSetup.solve`` with the thread-free termination condition (the runs are
those of ``benchmarks/sds_refiner_suite.py``). Per scene and over the suite:

1. time: median ``sds`` solve time / median ``rrtconnect+simplify`` time (goal: at most 1);
2. success: ``sds`` exact on every run wherever ``rrtconnect`` is (goal: no scene missed);
3. quality: median minimum clearance over whole segments (goal: ``sds`` at least 2x the simplified path's),
   path length (goal: within 5 %) and OMPL's smoothness (goal: within 2x).

4. scaling: the cost of one full first sweep (fixed step 0.01, 100 nodes, every interior node tries its six
   moves) on random boxes at the same density around a fixed straight path: 20, 50, 100 and 200 boxes in a
   cube whose volume grows with the count, so the boxes near the path stay about as many (goal: 200 boxes cost
   at most 2x what 20 cost). Beside it, the median per node of the boxes whose energy differs between the
   node's candidate positions by more than 1e-12 and 1e-6 (numpy, on the model): the boxes that any cull
   keeping the chosen moves would have to keep.
5. the kernel: fixed step 0.1 on the single cuboid, from the straight line: the points whose collision
   energy is evaluated per solve (counted on the plain engine; the script prints both engines' sweep counts,
   and ``tests/test_search.py`` checks that the two take the same moves on the multi-obstacle scene), the sigmoid evaluations (7 per point for a box: six faces and the output neuron, eqs. 1-3),
   the compiled search's median time and its time per point and per sigmoid, beside two plain-numpy lower
   bounds over a large array: the time per element of ``np.exp``, and of ``1 / (1 + e f)``, which is what
   the compiled sweep computes per moved neuron (it caches ``e = exp(-s / T)`` per node and neuron and
   multiplies by a per-move factor ``f``).

Writes ``goals.csv`` (goals 1-3, a row per scene and the suite row), ``scaling.csv`` (goal 4), ``kernel.csv``
(goal 5) and ``suite_runs.csv`` (every run) to ``--out`` (default ``results/sds_vs_peers``). A cell without a
ratio is one where sds has no exact run (``-``) or the peer's value is 0 (two straight paths: smoothness 0).
The printed tables are saved there too as NAME.csv and NAME.md (``--publish``: also to ``docs/results``):
``sds_vs_peers`` (goals 1-3 per scene), ``sds_vs_peers_goals`` (the five goals), ``sds_vs_peers_scaling`` (goal
4) and ``sds_vs_peers_kernel`` (goal 5); with ``--sds NAME`` other than ``sds`` the names start
``sds_vs_peers_NAME`` instead, so that the runs of two planners do not overwrite each other.
"""

import argparse
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
from sds_refiner_suite import run_suite, summarise_scenes
from sds_speed import first_sweep_time, random_boxes

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.core.energy import EnergyParams, ObstacleEnergy
from sds_ompl.core.paths import straight_line
from sds_ompl.core.search import SIX_DIRECTIONS, SearchOptions, six_direction_search
from sds_ompl.geometry.obstacle_geometry import ObstacleGeometry
from sds_ompl.geometry.shapes import Box
from sds_ompl.query import quiet_ompl, seed_ompl
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"
PEERS = ["sds", "rrtconnect", "rrtconnect+simplify"]
SCALING_COUNTS = (20, 50, 100, 200)
SCALING_STEP = 0.01  # the first sweep's step in sds_speed.first_sweep_time
#: Spreads above which an obstacle counts as one that can change a node's move (goal 4's explanation).
MATTER_THRESHOLDS = (1e-12, 1e-6)
#: Sigmoid neurons a point passes per axis-aligned 3-D box: one per face, one output (eqs. 1-3).
SIGMOIDS_PER_BOX = 7


def suite_files():
    files = [REPO / "scenes" / "paper_single_cuboid.yaml", REPO / "scenes" / "paper_multi_obstacle.yaml"]
    return files + sorted((REPO / "scenes" / "random").glob("*.yaml"))


def ratio(value, peer):
    return float(value / peer) if peer and not pd.isna(peer) and not pd.isna(value) else np.nan


def quality_goals(per_scene, sds_name="sds"):
    """pandas.DataFrame: per scene (and ``suite median``), goals 1-3 as ratios of sds to its peer."""
    table = per_scene.set_index(["scene", "planner"])
    rows = []
    for scene in per_scene["scene"].unique():
        sds, raw, simplified = (table.loc[(scene, name)] for name in [sds_name, *PEERS[1:]])
        rows.append({
            "scene": scene,
            "sds_time_ms": sds["time_ms_median"], "simplified_time_ms": simplified["time_ms_median"],
            "sds_solved": bool(sds["solved"]), "rrtconnect_solved": bool(raw["solved"]),
            "sds_clearance": sds["min_clearance_median"], "simplified_clearance": simplified["min_clearance_median"],
            "sds_length": sds["path_length_median"], "simplified_length": simplified["path_length_median"],
            "sds_smoothness": sds["smoothness_median"], "simplified_smoothness": simplified["smoothness_median"],
        })
    goals = pd.DataFrame(rows)
    random_rows = goals[goals["scene"].str.startswith("random")]
    # The suite row compares medians over the scenes: a ratio per scene is undefined where the simplified path is
    # one straight segment (smoothness 0).
    suite = {"scene": "random suite, median"}
    for column in goals.columns[1:]:
        if column.endswith("_solved"):
            suite[column] = int(random_rows[column].sum())
        else:
            suite[column] = float(random_rows[column].median())
    goals = pd.concat([goals, pd.DataFrame([suite])], ignore_index=True)
    for measure in ("time_ms", "clearance", "length", "smoothness"):
        goals[f"{measure.removesuffix('_ms')}_ratio"] = [
            ratio(value, peer) for value, peer in zip(goals[f"sds_{measure}"], goals[f"simplified_{measure}"])]
    return goals


def move_spread(model, nodes, step):
    """(nodes, obstacles) float: how far each obstacle's energy at a node differs between its seven candidates.

    An obstacle whose spread is below the gap between a node's best two candidates cannot change the move
    it makes; one above it can. Evaluated on the model (numpy), not on the compiled sweep.
    """
    staying = model.obstacle_energies(nodes)
    moved = np.stack([model.obstacle_energies(nodes + step * direction) for direction in SIX_DIRECTIONS])
    return np.abs(np.concatenate([moved, staying[None]]) - staying[None]).max(axis=0)


def scaling_goal(repeats, seed=2024):
    """pandas.DataFrame: first-sweep cost against box count at constant density around the path."""
    rng = np.random.default_rng(seed)
    params = EnergyParams()
    line = straight_line((0, 0, 0), (10, 10, 10), params.nodes)
    rows = []
    for count in SCALING_COUNTS:
        # random_boxes fills [1, 9]^3; scaling about the centre by (count / 20)^(1/3) keeps count / volume fixed
        grow = (count / SCALING_COUNTS[0]) ** (1.0 / 3.0)
        boxes = [Box(center=5.0 + grow * (box.center - 5.0), size=box.size) for box in random_boxes(count, rng)]
        packed = ObstacleGeometry(boxes).energy_obstacles()
        row = {"obstacles": count, "ms_first_sweep": 1e3 * first_sweep_time(packed, params, line, repeats),
               "ms_first_sweep_culled": 1e3 * first_sweep_time(packed, params, line, repeats, cull=True)}
        spread = move_spread(ObstacleEnergy(packed, params), line[1:-1], SCALING_STEP)
        for threshold in MATTER_THRESHOLDS:
            row[f"boxes_over_{threshold:g}"] = float(np.median((spread > threshold).sum(axis=1)))
        rows.append(row)
    table = pd.DataFrame(rows)
    table["cost_vs_20"] = table["ms_first_sweep"] / table["ms_first_sweep"].iloc[0]
    table["culled_cost_vs_20"] = table["ms_first_sweep_culled"] / table["ms_first_sweep_culled"].iloc[0]
    return table


def kernel_goal(repeats):
    """dict: evaluations per solve of fixed step 0.1 on the single cuboid, and their cost against np.exp."""
    scene = load_scene(REPO / "scenes" / "paper_single_cuboid.yaml")
    model = scene.energy()
    options = SearchOptions(step=0.1)
    line = straight_line(scene.start, scene.goal, model.params.nodes)
    evaluated = [0]

    def counted_energy(points):
        evaluated[0] += len(points)
        return model.collision_energy(points)

    plain = six_direction_search(line, counted_energy, model.params, replace(options, node_order="sequential"))
    six_direction_search(line, model.packed, model.params, options)  # compiled before timing
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        compiled = six_direction_search(line, model.packed, model.params, options)
        times.append(time.perf_counter() - started)
    seconds = float(np.median(times))
    points = evaluated[0]
    sigmoids = points * SIGMOIDS_PER_BOX * len(scene.obstacles)
    block = np.random.default_rng(0).uniform(-5.0, 5.0, 1_000_000)
    scratch = np.empty_like(block)  # written into, so that no allocation or page fault is timed
    np.exp(block, out=scratch)
    exp_times = []
    for _ in range(repeats):
        started = time.perf_counter()
        np.exp(block, out=scratch)
        exp_times.append(time.perf_counter() - started)
    exp_ns = 1e9 * float(np.median(exp_times)) / block.size
    # What the compiled sweep does per moved neuron: it caches e_k = exp(-s_k / T) per node and multiplies by a
    # per-move factor, so a sigmoid is 1 / (1 + e_k f_k), with no exp.
    cached, factor = np.exp(block), np.exp(-0.5 * block)
    cached_times = []
    for _ in range(repeats + 1):
        started = time.perf_counter()
        np.multiply(cached, factor, out=scratch)
        scratch += 1.0
        np.reciprocal(scratch, out=scratch)
        cached_times.append(time.perf_counter() - started)
    cached_times = cached_times[1:]  # warm-up
    cached_ns = 1e9 * float(np.median(cached_times)) / block.size
    per_sigmoid_ns = 1e9 * seconds / sigmoids
    return {
        "iterations_compiled": compiled.iterations, "iterations_plain": plain.iterations,
        "points_evaluated": points, "sigmoids": sigmoids, "solve_ms": 1e3 * seconds,
        "ns_per_point": 1e9 * seconds / points, "ns_per_sigmoid": per_sigmoid_ns,
        "numpy_exp_ns": exp_ns, "sigmoid_vs_exp": per_sigmoid_ns / exp_ns,
        "numpy_cached_sigmoid_ns": cached_ns, "sigmoid_vs_cached": per_sigmoid_ns / cached_ns,
    }


def verdict(met):
    return "met" if met else "NOT met"


def table_name(sds_name):
    """str: the stem of the script's result tables for the planner ``sds_name`` (``sds``: no suffix)."""
    return "sds_vs_peers" if sds_name == "sds" else f"sds_vs_peers_{sds_name}"


def report(goals, scaling, kernel, runs, sds_name="sds"):
    """The script's four tables (goals 1-3 per scene, the five goals, goal 4's sweeps, goal 5's kernel), printed;
    returns them."""
    name = table_name(sds_name)
    suite = goals.iloc[-1]
    named = goals.iloc[:-1]
    scenes_table = ResultTable(name, [
        "scene", "time ms: sds / simplified RRT-C (ratio <= 1)", "solved: sds / RRT-C", "min clearance (ratio >= 2)",
        "length (ratio <= 1.05)", "smoothness (ratio <= 2)"])

    def pair(row, measure, form):
        sds, peer = getattr(row, f"sds_{measure}"), getattr(row, f"simplified_{measure}")
        share = getattr(row, f"{measure.removesuffix('_ms')}_ratio")
        text = "-" if pd.isna(sds) else format(sds, form)
        return f"{text} / {format(peer, form)}" + ("" if pd.isna(share) else f" ({share:.2f})")

    for row in goals.itertuples():
        if row.Index == len(goals) - 1:  # the suite row counts scenes
            scenes = len(goals) - 3  # less the two paper scenes and this row
            solved = f"{row.sds_solved} of {scenes} / {row.rrtconnect_solved} of {scenes}"
        else:
            solved = f"{'Y' if row.sds_solved else 'N'} / {'Y' if row.rrtconnect_solved else 'N'}"
        scenes_table.add(row.scene, pair(row, 'time_ms', '.2f'), solved, pair(row, 'clearance', '.3f'),
                         pair(row, 'length', '.2f'), pair(row, 'smoothness', '.3f'))

    five = ResultTable(f"{name}_goals", ["goal", "target", "result", "met"])
    time_met = bool((named["time_ratio"] <= 1.0).all()) and suite["time_ratio"] <= 1.0
    solved_times = named["time_ratio"].dropna()
    five.add("1. time", "median sds time <= 1x the simplified RRT-C's, on every scene and over the suite",
             f"suite median {suite['time_ratio']:.2f}x, scenes {solved_times.min():.2f}x to "
             f"{solved_times.max():.2f}x where sds solves", verdict(time_met))
    missed = [row.scene for row in named.itertuples() if row.rrtconnect_solved and not row.sds_solved]
    five.add("2. success", "sds exact on every run wherever RRT-Connect is",
             f"sds misses {len(missed)} of {int(named['rrtconnect_solved'].sum())} scenes RRT-Connect solves"
             + (f" ({', '.join(missed)})" if missed else ""), verdict(not missed))
    five.add("3. quality, clearance", "suite median minimum clearance >= 2x the simplified path's",
             f"{suite['clearance_ratio']:.2f}x", verdict(suite["clearance_ratio"] >= 2.0))
    five.add("3. quality, length", "suite median length <= 1.05x the simplified path's",
             f"{suite['length_ratio']:.3f}x", verdict(suite["length_ratio"] <= 1.05))
    five.add("3. quality, smoothness", "suite median smoothness <= 2x the simplified path's",
             f"{suite['smoothness_ratio']:.1f}x", verdict(suite["smoothness_ratio"] <= 2.0))
    growth = float(scaling["culled_cost_vs_20"].iloc[-1])
    five.add("4. scaling", "one first sweep of the culled engine (the default sds's) at 200 boxes <= 2x its cost "
             "at 20",
             ", ".join(f"{row.ms_first_sweep_culled:.3f} ms at {row.obstacles}" for row in scaling.itertuples())
             + f" boxes: {growth:.1f}x from 20 to 200; uncut "
             + ", ".join(f"{row.ms_first_sweep:.3f}" for row in scaling.itertuples())
             + f" ms ({float(scaling['cost_vs_20'].iloc[-1]):.1f}x)", verdict(growth <= 2.0))
    five.add("5. kernel", "- (measured against numpy's np.exp and 1 / (1 + e f))",
             f"{kernel['ns_per_sigmoid']:.2f} ns a sigmoid: {kernel['sigmoid_vs_exp']:.2f}x np.exp's "
             f"{kernel['numpy_exp_ns']:.2f} ns an element, {kernel['sigmoid_vs_cached']:.2f}x the cached form's "
             f"{kernel['numpy_cached_sigmoid_ns']:.2f} ns", "-")

    sweeps = ResultTable(f"{name}_scaling", [
        "boxes", "first sweep ms, culled", "first sweep ms, uncut", "culled cost vs 20 boxes",
        "uncut cost vs 20 boxes", "boxes differing by > 1e-12 (median per node)",
        "boxes differing by > 1e-6 (median per node)"])
    for row in scaling.to_dict("records"):
        sweeps.add(row["obstacles"], f"{row['ms_first_sweep_culled']:.3f}", f"{row['ms_first_sweep']:.3f}",
                   f"{row['culled_cost_vs_20']:.1f}x", f"{row['cost_vs_20']:.1f}x",
                   f"{row['boxes_over_1e-12']:.0f} of {row['obstacles']}",
                   f"{row['boxes_over_1e-06']:.0f} of {row['obstacles']}")

    evaluations = ResultTable(f"{name}_kernel", [
        "sweeps", "sweeps, plain engine", "points evaluated", "sigmoids", "solve ms", "ns a point", "ns a sigmoid",
        "np.exp ns an element", "sigmoid / np.exp", "numpy 1 / (1 + e f) ns an element",
        "sigmoid / cached form"])
    evaluations.add(kernel["iterations_compiled"], kernel["iterations_plain"], kernel["points_evaluated"],
                    kernel["sigmoids"], f"{kernel['solve_ms']:.3f}", f"{kernel['ns_per_point']:.1f}",
                    f"{kernel['ns_per_sigmoid']:.2f}", f"{kernel['numpy_exp_ns']:.2f}",
                    f"{kernel['sigmoid_vs_exp']:.2f}x", f"{kernel['numpy_cached_sigmoid_ns']:.2f}",
                    f"{kernel['sigmoid_vs_cached']:.2f}x")

    print(f"Goals 1-3 for {sds_name}: medians over the exact runs of {runs} per scene after a warm-up; ratio = sds / "
          "rrtconnect+simplify; the suite row: medians over the random scenes; no ratio: sds has no exact run (-) "
          "or the peer's value is 0\n")
    scenes_table.print()
    print()
    five.print()
    print("\nGoal 4, one first sweep (fixed step 0.01, 100 nodes) on random boxes at constant density. Why it still "
          "grows: the paper's box energy is not local (a box far away in one axis still varies along the other two: "
          "sigmoid(-0.5/T) = 0.076 inside each face slab at any distance); the last two columns count the boxes "
          "whose energy at a node differs between its moves by more than 1e-12 and 1e-6. The culled sweep bounds "
          "every box's spread and evaluates only those that could change a move, but each node's anchor still "
          "bounds every box near one of its face slabs.\n")
    sweeps.print()
    print("\nGoal 5, the kernel: fixed step 0.1 on the single cuboid, from the straight line (sweeps of the compiled "
          "and the plain engine; points whose energy is evaluated per solve; 7 sigmoids a point for a box); the "
          "compiled search's median time against numpy's np.exp and its 1 / (1 + e f), the cached form the kernel "
          "computes, per element of a large array:\n")
    evaluations.print()
    return scenes_table, five, sweeps, evaluations


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="counted runs per scene and planner (default 5)")
    parser.add_argument("--repeats", type=int, default=21, help="timed repeats for goals 4 and 5 (default 21)")
    parser.add_argument("--time-limit", type=float, default=2.0, help="seconds per solve (default 2)")
    parser.add_argument("--seed", type=int, default=1, help="OMPL's seed, once per process (default 1)")
    parser.add_argument("--sds", default="sds", choices=["sds", "sds-smooth"],
                        help="the SDS planner measured against the peers (default sds; sds-smooth: its path "
                             "shortcut without lowering its clearance)")
    parser.add_argument("--out", type=Path, default=Path("results/sds_vs_peers"),
                        help="folder for goals.csv, scaling.csv, kernel.csv and suite_runs.csv "
                             "(default results/sds_vs_peers)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    if args.runs < 1 or args.repeats < 1:
        parser.error(f"--runs and --repeats must be >= 1, got {args.runs} and {args.repeats}")
    if not args.time_limit > 0:
        parser.error(f"--time-limit must be > 0, got {args.time_limit}")
    make_out_folder(parser, args.out)
    quiet_ompl()
    seed_ompl(args.seed)
    runs = run_suite(suite_files(), [args.sds, *PEERS[1:]], args.runs, args.time_limit)
    goals = quality_goals(summarise_scenes(runs), args.sds)
    scaling = scaling_goal(args.repeats)
    kernel = kernel_goal(args.repeats)
    runs.to_csv(args.out / "suite_runs.csv", index=False)
    goals.to_csv(args.out / "goals.csv", index=False)
    scaling.to_csv(args.out / "scaling.csv", index=False)
    pd.DataFrame([kernel]).to_csv(args.out / "kernel.csv", index=False)
    save_tables(report(goals, scaling, kernel, args.runs, args.sds), args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
