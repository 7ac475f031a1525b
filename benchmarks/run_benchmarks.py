"""The main job: the paper's scenes, every planner, CSV results under --out.

Until the full harness (``ompl.tools.Benchmark``, Planner Arena database,
plots) lands, this writes what exists:

* ``straight_line_energy.csv``: the straight line's energies (eqs. 1-7) on every shipped scene;
* ``paper_tables.csv`` and ``paper_tables.md``: Tables 1-2 beside the paper (see ``paper_tables.py``);
* ``plans.csv``: one row per (scene, planner, run) from ``sds_ompl.planning.plan``.
"""

import argparse
import sys
from pathlib import Path

import pandas as pd

import paper_tables
from sds_ompl.energy import EnergyParams, ObstacleEnergy
from sds_ompl.paths import straight_line
from sds_ompl.planning import plan, quiet_ompl, seed_ompl
from sds_ompl.scene import load_scene

REPO = Path(__file__).resolve().parents[1]
PAPER_SCENES = ["paper_single_cuboid", "paper_multi_obstacle", "paper_rv2f_cylinder"]
PLANNERS = ["sds", "sds-0.1", "sds-0.01", "sds-var", "sds-reduce", "rrt", "rrtconnect"]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"))
    parser.add_argument("--runs", type=int, default=5, help="runs per scene and planner (default 5)")
    parser.add_argument("--time-limit", type=float, default=5.0)
    parser.add_argument("--seed", type=int, default=1, help="OMPL's process-wide random seed (default 1)")
    args = parser.parse_args(argv)
    quiet_ompl()
    seed_ompl(args.seed)
    args.out.mkdir(parents=True, exist_ok=True)

    rows = []
    for path in sorted((REPO / "scenes").glob("*.yaml")):
        scene = load_scene(path)
        params = EnergyParams.for_scene(scene)
        energy = ObstacleEnergy.from_scene(scene, params).evaluate(straight_line(scene.start, scene.goal, params.nodes))
        rows.append({"scene": scene.name, "units": scene.units, "nodes": params.nodes, **energy._asdict()})
    pd.DataFrame(rows).to_csv(args.out / "straight_line_energy.csv", index=False)

    paper_tables.main(["--out", str(args.out), "--plots", str(args.out / "plots")])

    runs = []
    for name in PAPER_SCENES:
        scene = load_scene(REPO / "scenes" / f"{name}.yaml")
        for planner in PLANNERS:
            for run in range(args.runs):
                report = plan(scene, planner, time_limit=args.time_limit)
                report.pop("path")
                runs.append({"run": run, "seed": args.seed, **report})
    table = pd.DataFrame(runs)
    table.to_csv(args.out / "plans.csv", index=False)
    summary = table.groupby(["scene", "planner"], sort=False).agg(
        runs=("run", "count"), exact=("status", lambda s: (s == "exact").mean()),
        median_time_ms=("time_s", lambda s: 1e3 * s.median()), median_iterations=("iterations", "median"),
        median_length=("path_length", "median"),
    )
    print("\n" + summary.to_string(float_format=lambda v: f"{v:.3f}"))
    print(f"\nwrote {args.out}/straight_line_energy.csv, paper_tables.csv, paper_tables.md, plans.csv, plots/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
