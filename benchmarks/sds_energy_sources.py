"""What SDS costs with each source of its collision energy, on the paper's single cuboid.

The same problem (``scenes/paper_single_cuboid.yaml``, the scene's exact checker and motion validator) is
solved by the default ``sds`` (fixed step 0.1, refining) with its energy from

* the scene's obstacles: the paper's network, compiled (numba);
* the scene's obstacles as shapes, evaluated by the vectorised network (numpy), red-black node order;
* a vectorised ``clearance_fn`` written in numpy (the cuboid's signed distance), as a user without a
  scene file would pass it;
* the validity checker's ``clearance()``, one Python call per point (the fallback).

Each is timed as the median of ``--repeats`` ``SimpleSetup.solve`` calls with the thread-free
``timedPlannerTerminationCondition`` after a warm-up, and printed beside the compiled network's time in the
same run as a ratio, with the sweeps and whether the path is exact. Saves the table as
``sds_energy_sources.csv`` and ``sds_energy_sources.md`` to ``--out`` (default ``results/sds_energy_sources``;
``--publish``: also to ``docs/results``).
"""

import argparse
from pathlib import Path

import numpy as np

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.planners import SDS, SDSSearch
from sds_ompl.query import prepared_setup, quiet_ompl, timed_solves
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"


def cuboid_clearance(low, high):
    """A user's vectorised signed distance to one axis-aligned box, ``(k, 3) -> (k,)``."""
    centre, half = (low + high) / 2, (high - low) / 2

    def clearance(points):
        excess = np.abs(points - centre) - half
        return np.linalg.norm(np.maximum(excess, 0.0), axis=1) + np.minimum(excess.max(axis=1), 0.0)

    return clearance


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=11, help="timed solves per energy source (default 11)")
    parser.add_argument("--out", type=Path, default=Path("results/sds_energy_sources"),
                        help="folder for the table (default results/sds_energy_sources)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    make_out_folder(parser, args.out)
    quiet_ompl()
    scene = load_scene(REPO / "scenes" / "paper_single_cuboid.yaml")
    box = scene.obstacles[0]
    low, high = box.center - box.size / 2, box.center + box.size / 2
    sources = {
        "scene network, compiled": lambda si: SDS(si, scene),
        "shapes, vectorised network": lambda si: SDS(si, list(scene.obstacles), search=SDSSearch(node_order="red-black")),
        "clearance_fn (numpy)": lambda si: SDS(si, clearance_fn=cuboid_clearance(low, high)),
        "checker clearance()": lambda si: SDS(si),
    }
    rows, baseline = [], None
    for name, build in sources.items():
        setup, checker, planner = prepared_setup(scene, build)
        repeats = args.repeats if name != "checker clearance()" else max(1, args.repeats // 4)
        seconds = float(np.median(timed_solves(setup, repeats, time_limit=60.0)))
        baseline = seconds if baseline is None else baseline
        rows.append((name, seconds, planner.iterations, setup.haveExactSolutionPath()))
    table = ResultTable("sds_energy_sources", ["energy source", "median ms", "x compiled", "sweeps", "exact"])
    for name, seconds, sweeps, exact in rows:
        table.add(name, f"{1e3 * seconds:.2f}", f"{seconds / baseline:.1f}", sweeps, exact)
    table.print()
    save_tables([table], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
