"""The paper's Tables 1, 2 and 3 beside this project's numbers on the same scenes.

Section 3.1's single cuboid, 100 nodes, from the straight line (13.180 in the
paper).  For each scheme (fixed step 0.1 and 0.01, variable step, path node
reduction) it reports iterations, final total energy, the median solve time
inside ``SimpleSetup.solve`` (warm-up excluded), whether the path avoids the
obstacle (by the exact validity checker and motion validator), its
clearance, and Table 1's iterations to half the initial energy.  The
paper's own values sit beside each.  Two energy calibrations are run, both of
which give the straight line 13.180: the default T = 0.2, w_c = 0.25, and
T = 0.15, w_c = 0.2324, the temperature whose results come closest to the
paper's tables in a sweep of T from 0.13 to 0.21.

Table 3 runs SDS, RRT and IRRT (and RRT-Connect, for reference) on
Section 3.4's multi-obstacle scene: medians over ``--runs`` runs of the
iterations (sweeps for SDS, tree vertices for the trees) and of the
``SimpleSetup.solve`` time, beside the paper's 205 / 359 / 329 iterations and
0.112 / 4.30 / 0.469 s, and what the paper only claims in words: the minimum
clearance (exact, over whole segments) and the path length.

``--plots DIR`` writes figures like the paper's Figures 5-12: the path with
the obstacle in 3D and the total energy against the iteration.

Writes into ``--out`` (default ``results``): ``paper_tables.csv`` and
``paper_table3.csv`` (every column), ``paper_tables.md`` (both tables) and the
tables ``paper_tables_straight_line`` (the straight line's energy),
``paper_tables_table12`` (Tables 1 and 2) and ``paper_tables_table3``
(Table 3), each as ``.csv`` and ``.md``.
"""

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.core.energy import EnergyParams
from sds_ompl.core.paths import path_length, straight_line
from sds_ompl.planners.irrt import IRRT
from sds_ompl.planners.registry import make_planner
from sds_ompl.query import measure_run, prepared_setup, quiet_ompl, seed_ompl, status_name, timed_solves
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"

#: Section 3, Tables 1 and 2 (MATLAB, hardware not stated).
PAPER = {
    "fixed 0.1": {"iterations": 72, "total_energy": 4.921, "time_s": 0.049669, "avoids": "Y", "premature": "Y",
                  "half_iterations": 35, "half_energy": 7.055},
    "fixed 0.01": {"iterations": 674, "total_energy": 3.822, "time_s": 0.197290, "avoids": "Y", "premature": "N",
                   "half_iterations": 244, "half_energy": 7.013},
    "variable": {"iterations": 150, "total_energy": 4.401, "time_s": 0.064872, "avoids": "Y", "premature": "Y",
                 "half_iterations": 41, "half_energy": 7.036},
    "reduction": {"iterations": 80, "total_energy": 3.927, "time_s": 0.064124, "avoids": "Y", "premature": "N",
                  "half_iterations": None, "half_energy": None},
}
#: The paper's one node-reduction row, compared with both readings of it.
PAPER["reduction, fixed 0.1"] = PAPER["reduction"]
#: Each row's scheme: the registry's plain scheme (no fallback, no repairs, no coarse levels, uncut), so that
#: the tables and ``sds-ompl plan --planner NAME`` are the same planner.
SCHEMES = {
    "fixed 0.1": "sds-0.1",
    "fixed 0.01": "sds-0.01",
    "variable": "sds-var",
    "reduction": "sds-reduce",
    "reduction, fixed 0.1": "sds-reduce-fixed",
}
CALIBRATIONS = {
    "T=0.2, w_c=0.25 (default)": dict(temperature=0.2, collision_weight=0.25),
    "T=0.15, w_c=0.2324": dict(temperature=0.15, collision_weight=0.2324),
}


def run_scheme(scene, scheme, calibration, repeats):
    """Solve with one plain scheme (no refinement, no coarse levels); returns the row and the planner's last result."""
    setup, checker, planner = prepared_setup(
        scene, lambda si: make_planner(SCHEMES[scheme], si, scene, **calibration))
    times = timed_solves(setup, repeats, time_limit=60.0)
    result = planner.last_run.result
    # Where the search converged, not the valid prefix an approximate solution returns: the paper's figures
    # and its "avoids" column are about the whole converged path.
    path = result.path
    clearances = [checker.world.point_clearance(point) for point in path]
    half_iterations, half_energy = result.iterations_to_fraction(0.5)
    row = {
        "scheme": scheme,
        "iterations": result.iterations,
        "total_energy": result.final_energy,
        "time_s": float(np.median(times)),
        "avoids": "Y" if setup.haveExactSolutionPath() else "N",
        "min_node_clearance": float(np.min(clearances)),
        "path_length": path_length(path),
        "half_iterations": half_iterations if not scheme.startswith("reduction") else None,
        "half_energy": half_energy if not scheme.startswith("reduction") else None,
        "initial_energy": result.initial_energy,
    }
    return row, planner, path


def build_tables(scene, repeats):
    rows, runs = [], {}
    for calibration_name, calibration in CALIBRATIONS.items():
        for scheme in SCHEMES:
            row, planner, path = run_scheme(scene, scheme, calibration, repeats)
            paper = PAPER[scheme]
            rows.append({"calibration": calibration_name, **row, **{f"paper_{k}": v for k, v in paper.items()}})
            runs[(calibration_name, scheme)] = (planner.last_run.energy_history, path)
    return pd.DataFrame(rows), runs


def result_table12(table):
    """ResultTable ``paper_tables_table12``: Tables 1 and 2, a row per calibration and scheme."""
    result = ResultTable("paper_tables_table12", [
        "calibration", "scheme", "iterations (paper)", "final E (paper)", "time ms (paper)", "avoids (paper)",
        "min node clearance", "half-E iteration (paper)"])
    for row in table.itertuples():
        half = "-" if row.half_iterations is None or pd.isna(row.half_iterations) else (
            f"{int(row.half_iterations)} at {row.half_energy:.3f} ({int(row.paper_half_iterations)} at {row.paper_half_energy})"
        )
        result.add(row.calibration, row.scheme, f"{row.iterations} ({row.paper_iterations})",
                   f"{row.total_energy:.3f} ({row.paper_total_energy})",
                   f"{1e3 * row.time_s:.2f} ({1e3 * row.paper_time_s:.1f})", f"{row.avoids} ({row.paper_avoids})",
                   f"{row.min_node_clearance:+.3f}", half)
    return result


#: Table 3 (Section 3.4): iterations and time (s).
PAPER_TABLE3 = {"SDS": (205, 0.112469), "RRT": (359, 4.301346), "IRRT": (329, 0.469415)}
TABLE3_PLANNERS = {
    "sds": "SDS", "sds-0.1": "SDS", "sds-var": "SDS", "sds-reduce": "SDS", "sds-0.01": "SDS",
    "rrt": "RRT", "irrt": "IRRT", "rrtconnect": None,
}


#: Where Table 3's runs come from, said beside it: a reader comparing it with the campaign's summary.csv finds other
#: RRT and IRRT figures for the same scene, and should know why.
TABLE3_RUNS_NOTE = (
    "These medians come from this script's own runs: after one warm-up solve, `--runs` solves in one process, OMPL "
    "seeded once with `--seed` and IRRT seeded per run. The benchmark campaign (`runs.csv`, `summary.csv`, "
    "`report.html`) runs the same scene in its own worker processes with a seed of its own for every run, so the "
    "random planners' (RRT's, RRT-Connect's, IRRT's) times, clearances and lengths differ between the two; SDS's "
    "search draws nothing at random and gives the same paths in both.")


def table3_row(scene, name, paper_name, runs, time_limit):
    """One planner's Table 3 row: medians over ``runs`` timed solves after a warm-up."""
    setup, checker, planner = prepared_setup(scene, name)
    iterations, clearances, lengths, exact = [], [], [], []

    def reseed(run):
        if isinstance(planner, IRRT):  # IRRT draws from its own generator: one seed per run
            planner.seed = [2024, run]

    def record(run, status):
        if run == 0:
            return  # warm-up
        measured = measure_run(scene, setup, planner)
        iterations.append(measured["iterations"])
        exact.append(status_name(status) == "exact" and "status" not in measured)
        if exact[-1]:
            clearances.append(measured["min_clearance"])
            lengths.append(measured["path_length"])

    times = timed_solves(setup, runs, time_limit, before_each=reseed, after_each=record)
    paper = PAPER_TABLE3.get(paper_name) if paper_name else None
    return {
        "planner": name, "paper_planner": paper_name or "-", "runs": runs, "exact_rate": sum(exact) / runs,
        "iterations_median": float(np.median(iterations)), "paper_iterations": paper[0] if paper else None,
        "time_ms_median": 1e3 * float(np.median(times)), "paper_time_ms": 1e3 * paper[1] if paper else None,
        "min_clearance_median": float(np.median(clearances)) if clearances else None,
        "path_length_median": float(np.median(lengths)) if lengths else None,
    }


def table3(runs, time_limit=10.0):
    """Table 3: one row per planner on the multi-obstacle scene."""
    scene = load_scene(REPO / "scenes" / "paper_multi_obstacle.yaml")
    return pd.DataFrame(
        [table3_row(scene, name, paper_name, runs, time_limit) for name, paper_name in TABLE3_PLANNERS.items()]
    )


def result_table3(table):
    """ResultTable ``paper_tables_table3``: Table 3, a row per planner."""
    result = ResultTable("paper_tables_table3", [
        "planner", "paper's", "exact runs", "iterations, median (paper)", "time ms, median (paper)",
        "min clearance, median", "length, median"])
    for row in table.itertuples():
        paper_iterations = "-" if pd.isna(row.paper_iterations) else int(row.paper_iterations)
        paper_time = "-" if pd.isna(row.paper_time_ms) else f"{row.paper_time_ms:.1f}"
        clearance = "-" if row.min_clearance_median is None or pd.isna(row.min_clearance_median) else f"{row.min_clearance_median:.3f}"
        length = "-" if row.path_length_median is None or pd.isna(row.path_length_median) else f"{row.path_length_median:.2f}"
        result.add(row.planner, row.paper_planner, f"{row.exact_rate:.0%}",
                   f"{row.iterations_median:g} ({paper_iterations})", f"{row.time_ms_median:.2f} ({paper_time})",
                   clearance, length)
    return result


def _holds(condition):
    return "holds" if condition else "does NOT hold"


def result_claims(table, third):
    """ResultTable ``paper_tables_claims``: each claim of Sections 3.1-3.4, the paper's figures, this project's
    (the default calibration; Table 3's medians) and whether the claim holds here."""
    rows = {row.scheme: row for row in table[table.calibration.str.contains("default")].itertuples()}
    fixed, fine, variable = rows["fixed 0.1"], rows["fixed 0.01"], rows["variable"]
    claims = ResultTable("paper_tables_claims", ["claim", "paper", "here", "verdict"])
    claims.add("a smaller step gives a lower energy but needs many more iterations",
               "0.1: 72 sweeps to 4.921; 0.01: 674 to 3.822",
               f"0.1: {fixed.iterations} sweeps to {fixed.total_energy:.3f}; 0.01: {fine.iterations} to "
               f"{fine.total_energy:.3f}",
               _holds(fine.total_energy < fixed.total_energy and fine.iterations > 2 * fixed.iterations))
    claims.add("variable step needs far fewer iterations than step 0.01 (under half)", "150 against 674",
               f"{variable.iterations} against {fine.iterations}", _holds(variable.iterations < 0.5 * fine.iterations))
    claims.add("variable step's energy lies between the two fixed steps'", "3.822 < 4.401 < 4.921",
               f"{fine.total_energy:.3f}, {variable.total_energy:.3f}, {fixed.total_energy:.3f}",
               _holds(fine.total_energy <= variable.total_energy <= fixed.total_energy))
    claims.add("half the initial energy is reached fastest by the large and the variable step (Table 1)",
               "35 and 41 sweeps against 244",
               f"{fixed.half_iterations:g} and {variable.half_iterations:g} against {fine.half_iterations:g}",
               _holds(max(fixed.half_iterations, variable.half_iterations) < fine.half_iterations))
    for reading in ("reduction", "reduction, fixed 0.1"):
        row = rows[reading]
        claims.add(f"node reduction ({reading}) reaches a lower energy than variable step", "3.927 against 4.401",
                   f"{row.total_energy:.3f} against {variable.total_energy:.3f}",
                   _holds(row.total_energy < variable.total_energy))
        claims.add(f"node reduction ({reading}) needs fewer iterations than variable step",
                   "80 against 150 (47 % fewer)",
                   f"{row.iterations} against {variable.iterations} "
                   f"({100 * (1 - row.iterations / variable.iterations):.0f} % fewer)",
                   _holds(row.iterations < variable.iterations))
        claims.add(f"node reduction ({reading}) avoids the obstacle", "Y",
                   f"{row.avoids} (min node clearance {row.min_node_clearance:+.3f})", _holds(row.avoids == "Y"))
    claims.add("fixed step 0.1 avoids the obstacle", "Y",
               f"{fixed.avoids} (min node clearance {fixed.min_node_clearance:+.3f})", _holds(fixed.avoids == "Y"))
    planners = {row.planner: row for row in third.itertuples()}
    sds, rrt, irrt = planners["sds"], planners["rrt"], planners["irrt"]
    plain = [planners[name] for name in ("sds-0.1", "sds-var", "sds-reduce", "sds-0.01")]
    claims.add("SDS needs fewer iterations than RRT and IRRT (Table 3; sweeps against tree vertices)",
               "205 against 359 and 329",
               f"sds {sds.iterations_median:g}, the plain schemes {min(r.iterations_median for r in plain):g}-"
               f"{max(r.iterations_median for r in plain):g}, against {rrt.iterations_median:g} and "
               f"{irrt.iterations_median:g}",
               "sds: " + _holds(sds.iterations_median < min(rrt.iterations_median, irrt.iterations_median))
               + "; plain schemes: " + _holds(max(r.iterations_median for r in plain)
                                              < min(rrt.iterations_median, irrt.iterations_median)))
    claims.add("SDS is faster than RRT and IRRT (Table 3)", "112.5 ms against 4301.3 and 469.4",
               f"sds {sds.time_ms_median:.2f} ms against {rrt.time_ms_median:.2f} (OMPL's C++ RRT) and "
               f"{irrt.time_ms_median:.2f} (IRRT in Python)",
               f"against RRT: {_holds(sds.time_ms_median < rrt.time_ms_median)}; against IRRT: "
               f"{_holds(sds.time_ms_median < irrt.time_ms_median)}")

    def clearance(row):
        return -np.inf if row.min_clearance_median is None or pd.isna(row.min_clearance_median) else row.min_clearance_median

    claims.add("SDS keeps farther from the obstacles than RRT and IRRT (in words only)", "-",
               f"median minimum clearance: sds {clearance(sds):.3f}, RRT {clearance(rrt):.3f}, IRRT "
               f"{clearance(irrt):.3f}",
               f"against RRT: {_holds(clearance(sds) > clearance(rrt))}; against IRRT: "
               f"{_holds(clearance(sds) > clearance(irrt))}")
    return claims


def cuboid_edges(box):
    corners = box.vertices()
    edges = []
    for i in range(8):
        for j in range(i + 1, 8):
            if np.count_nonzero(np.abs(corners[i] - corners[j]) > 1e-9) == 1:
                edges.append((corners[i], corners[j]))
    return edges


def write_plots(scene, runs, folder):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    box = scene.obstacles[0]
    line = straight_line(scene.start, scene.goal, 100)
    written = []
    for (calibration, scheme), (history, path) in runs.items():
        if "default" not in calibration:
            continue
        figure = plt.figure(figsize=(10, 4.5))
        axes3d = figure.add_subplot(1, 2, 1, projection="3d")
        for first, second in cuboid_edges(box):
            axes3d.plot(*zip(first, second), color="0.4", linewidth=1)
        axes3d.plot(*line.T, color="red", linewidth=1, label="straight line")
        axes3d.plot(*path.T, color="blue", linewidth=2, label=f"SDS {scheme}")
        axes3d.set(xlabel="x", ylabel="y", zlabel="z", xlim=(0, 10), ylim=(0, 10), zlim=(0, 10))
        axes3d.legend(loc="upper left", fontsize=8)
        axes = figure.add_subplot(1, 2, 2)
        axes.plot(np.arange(len(history)), history, color="blue")
        axes.axhline(0.5 * history[0], color="0.6", linestyle="--", linewidth=1, label="half of the initial energy")
        axes.set(xlabel="iteration (sweep)", ylabel="total energy E = L + w_c C",
                 title=f"{scheme}: {history[0]:.3f} -> {history[-1]:.3f} in {len(history) - 1} sweeps")
        axes.legend(fontsize=8)
        figure.tight_layout()
        target = folder / f"single_cuboid_{scheme.replace(',', '').replace(' ', '_')}.png"
        figure.savefig(target, dpi=110)
        plt.close(figure)
        written.append(target)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=11, help="timed runs per scheme (default 11)")
    parser.add_argument("--out", type=Path, default=Path("results"),
                        help="folder for paper_tables.csv, paper_table3.csv, paper_tables.md and the tables "
                             "paper_tables_straight_line, paper_tables_table12, paper_tables_table3 (.csv, .md; "
                             "default results)")
    parser.add_argument("--plots", type=Path, default=None, metavar="DIR", help="write PNG figures here")
    parser.add_argument("--runs", type=int, default=20, help="Table 3 runs per planner (default 20)")
    parser.add_argument("--seed", type=int, default=1, help="OMPL's seed for Table 3's RRT (default 1)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    make_out_folder(parser, args.out)
    quiet_ompl()
    seed_ompl(args.seed)
    scene = load_scene(REPO / "scenes" / "paper_single_cuboid.yaml")
    straight = scene.energy(EnergyParams()).evaluate(straight_line(scene.start, scene.goal, 100))
    straight_table = ResultTable("paper_tables_straight_line",
                                 ["scene", "path", "total energy E", "total energy E, paper"])
    straight_table.add(scene.name, "straight line, 100 nodes", f"{straight.total_energy:.4f}", "13.180")
    table, runs = build_tables(scene, args.repeats)
    table.to_csv(args.out / "paper_tables.csv", index=False)
    table12 = result_table12(table)
    markdown = table12.markdown().rstrip("\n")
    third = table3(args.runs)
    third.to_csv(args.out / "paper_table3.csv", index=False)
    third_table = result_table3(third)
    third_markdown = third_table.markdown().rstrip("\n")
    (args.out / "paper_tables.md").write_text(
        "## Tables 1 and 2: the single cuboid, this project's values (the paper's in brackets)\n\n" + markdown
        + "\n\n## Table 3: the multi-obstacle scene, medians (the paper's in brackets)\n\n" + TABLE3_RUNS_NOTE
        + "\n\n" + third_markdown + "\n")
    print(f"Straight line: E = {straight.total_energy:.4f} (paper 13.180)\n")
    table12.print()
    print("\nTable 3 (paper_multi_obstacle):\n")
    third_table.print()
    if args.plots is not None:
        for path in write_plots(scene, runs, args.plots):
            print("wrote", path)
    claims = result_claims(table, third)
    print("\nThe paper's claims, here:\n")
    claims.print()
    save_tables([straight_table, table12, third_table, claims], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
