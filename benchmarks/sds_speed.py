"""How fast SDS solves, and how its time grows with nodes and obstacles.

Prints (and writes as CSV under --out):

1. the median time of ``SimpleSetup.solve`` per SDS scheme and paper scene,
   beside RRT-Connect with the same validity checker measured in the same run
   (the 1 ms target is for fixed step 0.1 on the single cuboid);
2. the time of one full sweep against the node count (50 to 2000);
3. the time of one full sweep against the obstacle count (1 to 200 random boxes).

A sweep's cost should grow linearly in both; the number of sweeps depends on
the problem, so whole solves are not compared across sizes.  The log-log slope of
each series is printed: 1.0 is linear.  Timings are medians over --repeats
runs after one warm-up run that is not counted.

The printed tables are saved under --out too, as NAME.csv and NAME.md
(``--publish``: also to ``docs/results``): ``sds_speed`` (1.),
``sds_speed_goals`` (the 1 ms target), ``sds_speed_sweep_nodes`` (2.),
``sds_speed_sweep_boxes`` (3.) and ``sds_speed_sweep_cost`` (the fits of both).
"""

import argparse
import time
from pathlib import Path

import numpy as np
import pandas as pd
from ompl import geometric as og

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.core.energy import EnergyParams
from sds_ompl.core.paths import straight_line
from sds_ompl.core.search import SearchOptions, six_direction_search
from sds_ompl.geometry.obstacle_geometry import ObstacleGeometry
from sds_ompl.geometry.shapes import Box
from sds_ompl.planners import scene_setup
from sds_ompl.query import prepared_setup, quiet_ompl, timed_solves
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"
#: The paper's plain schemes (no repairs, no coarse levels), then the default planner's search.
#: The registry's schemes (the paper's plain ones: no fallback, no repairs, no coarse levels, uncut; and the
#: default ``sds``), so that each column is the planner ``sds-ompl plan --planner NAME`` runs.
SCHEMES = {
    "fixed 0.1": "sds-0.1",
    "fixed 0.01": "sds-0.01",
    "variable": "sds-var",
    "reduction": "sds-reduce",
    "reduction, fixed 0.1": "sds-reduce-fixed",
    "sds (coarse to fine, repairs)": "sds",
}


def median_solve_time(setup, repeats):
    """Median seconds of ``SimpleSetup.solve``, warm-up excluded (see ``timed_solves``)."""
    return float(np.median(timed_solves(setup, repeats)))


def scheme_table(repeats):
    rows = []
    for name in ("paper_single_cuboid", "paper_multi_obstacle", "paper_rv2f_cylinder"):
        scene = load_scene(REPO / "scenes" / f"{name}.yaml")
        for scheme, registry_name in SCHEMES.items():
            setup, checker, planner = prepared_setup(scene, registry_name)
            seconds = median_solve_time(setup, repeats)
            rows.append({"scene": name, "planner": f"SDS {scheme}", "median_ms": 1e3 * seconds,
                         "iterations": planner.iterations, "exact": setup.haveExactSolutionPath()})
        setup, checker = scene_setup(scene)
        setup.setPlanner(og.RRTConnect(setup.getSpaceInformation()))
        setup.setup()
        seconds = median_solve_time(setup, repeats)
        rows.append({"scene": name, "planner": "RRTConnect (same checker)", "median_ms": 1e3 * seconds,
                     "iterations": None, "exact": setup.haveExactSolutionPath()})
    return pd.DataFrame(rows)


def first_sweep_time(packed, params, line, repeats, cull=False):
    """Median seconds of a search of one sweep: the energies of every node, then one sweep in which
    every interior node tries all six moves (later sweeps skip the nodes whose neighbourhood is unchanged,
    so the first sweep is the full cost); with ``cull``, the culled sweep's (each node's anchor, then its
    tiers of obstacles)."""
    options = SearchOptions(step=0.01, max_iterations=1, cull=cull)
    six_direction_search(line, packed, params, options)
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        six_direction_search(line, packed, params, options)
        times.append(time.perf_counter() - started)
    return float(np.median(times))


def slope(x, y):
    """Log-log slope of y against x (1.0 is linear growth)."""
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def describe_growth(x, y):
    """(a, b, worst, upper): the fit y = a + b x, its largest relative residual, and the log-log slope of the
    upper half.

    A fixed cost per solve (Python set-up, about 0.07 ms) flattens the log-log slope of small sizes, so the
    linear fit with a constant is the test of linearity; the upper-half slope shows the marginal growth.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    b, a = np.polyfit(x, y, 1)
    worst = float(np.max(np.abs(a + b * x - y) / y))
    upper = x >= np.median(x)
    return a, b, worst, slope(x[upper], y[upper])


def node_table(repeats):
    scene = load_scene(REPO / "scenes" / "paper_single_cuboid.yaml")
    packed = scene.geometry.energy_obstacles()
    rows = []
    for nodes in (50, 100, 200, 500, 1000, 2000):
        params = EnergyParams(nodes=nodes)
        line = straight_line(scene.start, scene.goal, nodes)
        rows.append({"nodes": nodes, "ms_first_sweep": 1e3 * first_sweep_time(packed, params, line, repeats)})
    return pd.DataFrame(rows)


def random_boxes(count, rng):
    """Axis-aligned boxes of side 0.3 to 1.5 scattered in [0, 10]^3 (overlaps allowed)."""
    centers = rng.uniform(1.0, 9.0, (count, 3))
    sizes = rng.uniform(0.3, 1.5, (count, 3))
    return [Box(center=c, size=s) for c, s in zip(centers, sizes)]


def obstacle_table(repeats, seed=2024):
    rng = np.random.default_rng(seed)
    params = EnergyParams()
    line = straight_line((0, 0, 0), (10, 10, 10), params.nodes)
    rows = []
    for count in (1, 5, 10, 20, 50, 100, 200):
        packed = ObstacleGeometry(random_boxes(count, rng)).energy_obstacles()
        rows.append({"obstacles": count, "ms_first_sweep": 1e3 * first_sweep_time(packed, params, line, repeats)})
    return pd.DataFrame(rows)


def series_table(name, series, column):
    """ResultTable ``name``: the first sweep's time (ms) against ``column`` of ``series``."""
    table = ResultTable(name, [column, "first sweep ms"])
    for size, ms in zip(series[column], series["ms_first_sweep"]):
        table.add(size, f"{ms:.4f}")
    return table


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21, help="timed runs per measurement (default 21)")
    parser.add_argument("--out", type=Path, default=Path("results"), help="folder for the CSV files")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    quiet_ompl()
    make_out_folder(parser, args.out)

    schemes = scheme_table(args.repeats)
    schemes.to_csv(args.out / "sds_speed_schemes.csv", index=False)
    solves = ResultTable("sds_speed", ["scene", "planner", "median ms", "sweeps", "exact"])
    for row in schemes.itertuples():
        solves.add(row.scene, row.planner, f"{row.median_ms:.3f}",
                   "-" if pd.isna(row.iterations) else int(row.iterations), row.exact)
    print("Median SimpleSetup.solve time (ms), warm-up excluded:\n")
    solves.print()
    target = schemes.query("scene == 'paper_single_cuboid' and planner == 'SDS fixed 0.1'")["median_ms"].iloc[0]
    goals = ResultTable("sds_speed_goals", ["goal", "target", "result", "met"])
    goals.add("fixed step 0.1 in 1 ms", "SDS fixed 0.1 on paper_single_cuboid <= 1 ms",
              f"{target:.3f} ms" + ("" if target <= 1.0 else f", missed by {target - 1.0:.3f} ms"),
              "met" if target <= 1.0 else "NOT met")
    print()
    goals.print()

    # The fits of both series: ms = fixed + per unit x size (the per-unit cost shown in us).
    cost = ResultTable("sds_speed_sweep_cost", [
        "one full sweep against", "sizes", "fixed ms", "us per node or box", "largest residual %",
        "log-log slope of the upper half (1.00 is linear)"])
    nodes = node_table(args.repeats)
    nodes.to_csv(args.out / "sds_speed_nodes.csv", index=False)
    node_sweeps = series_table("sds_speed_sweep_nodes", nodes, "nodes")
    print("\nTime of one full sweep against nodes (fixed step 0.01):\n")
    node_sweeps.print()

    obstacles = obstacle_table(args.repeats)
    obstacles.to_csv(args.out / "sds_speed_obstacles.csv", index=False)
    box_sweeps = series_table("sds_speed_sweep_boxes", obstacles, "obstacles")
    print("\nTime of one full sweep against random boxes (100 nodes, fixed step 0.01):\n")
    box_sweeps.print()

    for label, series, column in (("nodes (fixed step 0.01)", nodes, "nodes"),
                                  ("random boxes (100 nodes, fixed step 0.01)", obstacles, "obstacles")):
        a, b, worst, upper = describe_growth(series[column], series["ms_first_sweep"])
        cost.add(label, f"{series[column].min()}-{series[column].max()}", f"{a:.4f}", f"{b * 1e3:.4f}",
                 f"{100 * worst:.1f}", f"{upper:.2f}")
    print("\nThe fit of each: ms = fixed + per node (or box) x nodes (or boxes), its largest relative residual, "
          "and the log-log slope of the upper half:\n")
    cost.print()
    save_tables([solves, goals, node_sweeps, box_sweeps, cost], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
