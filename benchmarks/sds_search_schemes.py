"""How the default ``sds`` search was chosen: coarse-to-fine levels and repair policies, search core alone.

On the 22 scenes of ``benchmarks/sds_vs_peers.py`` (the two paper scenes and ``scenes/random/*.yaml``), each
variant runs ``sds_ompl.core.repair.search_with_repairs`` from the straight line (100 nodes, fixed step
0.1, up to 4 repairs, the scene's bounds) with the scene's exact segment check (``CollisionWorld``), no OMPL
around it: so the times are the search's and the repairs' own, not a planner's (``sds_vs_peers.py`` times
the planner). Each variant gets ``--repeats`` timed runs per scene after one untimed run; the variants of a
scene run one after another, so they share the machine's state of the moment.

Per variant, over the scenes: the median, mean and largest of the per-scene median times, the scenes whose
final path is valid, the median sweeps (all searches together), the median paper energy ``E`` of the final
path (the energy model, with the paper's weight) and the median exact minimum clearance over the valid
paths. Writes ``search_schemes.csv`` (every scene and variant) and the printed table as ``sds_search_schemes.csv``
and ``sds_search_schemes.md`` to ``--out`` (default ``results``; ``--publish``: the table also to ``docs/results``).
"""

import argparse
import time
from pathlib import Path

import numpy as np
import pandas as pd
from sds_vs_peers import suite_files

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.core.paths import straight_line
from sds_ompl.core.repair import search_with_repairs
from sds_ompl.core.search import SearchOptions
from sds_ompl.geometry.clearance import path_clearance
from sds_ompl.planners.validity import CollisionWorld
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"
#: name: (coarse levels, repair)
VARIANTS = {
    "single level, halve the step": ((), "step"),
    "single level, weight x4": ((), "weight"),
    "25 then 100, halve the step": ((25,), "step"),
    "25 then 100, weight x4 (sds)": ((25,), "weight"),
    "20 then 100, weight x4": ((20,), "weight"),
    "13, 50, 100, weight x4": ((13, 50), "weight"),
    "7, 25, 100, weight x4": ((7, 25), "weight"),
}


def run_variant(scene, model, world, coarse, repair, repeats):
    """dict: the median time of ``repeats`` runs (after one untimed) and the final path's measures."""
    line = straight_line(scene.start, scene.goal, model.params.nodes)
    options = SearchOptions(step=0.1, coarse_nodes=coarse)

    def search():
        return search_with_repairs(line, model.packed, model.params, options, world.segments_valid, 4,
                                   bounds=(scene.low, scene.high), repair=repair)

    refined = search()
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        search()
        times.append(time.perf_counter() - started)
    valid = not refined.invalid_segments
    return {
        "ms": 1e3 * float(np.median(times)), "valid": valid, "sweeps": refined.iterations,
        "energy": model.evaluate(refined.last.path).total_energy,
        "clearance": path_clearance(scene, refined.last.path).min_clearance if valid else np.nan,
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7, help="timed runs per scene and variant (default 7)")
    parser.add_argument("--out", type=Path, default=Path("results"),
                        help="folder for search_schemes.csv and the table (default results)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error(f"--repeats must be >= 1, got {args.repeats}")
    make_out_folder(parser, args.out)
    rows = []
    for file in suite_files():
        scene = load_scene(file)
        model, world = scene.energy(), CollisionWorld(scene)
        for name, (coarse, repair) in VARIANTS.items():
            rows.append({"scene": scene.name, "variant": name,
                         **run_variant(scene, model, world, coarse, repair, args.repeats)})
    runs = pd.DataFrame(rows)
    runs.to_csv(args.out / "search_schemes.csv", index=False)
    table = ResultTable("sds_search_schemes", [
        "variant", "time ms: median / mean / largest", "valid", "sweeps (median)", "E (median)",
        "min clearance (median)"])
    for name in VARIANTS:
        part = runs[runs["variant"] == name]
        table.add(name, f"{part['ms'].median():.3f} / {part['ms'].mean():.3f} / {part['ms'].max():.2f}",
                  f"{int(part['valid'].sum())} of {len(part)}", f"{part['sweeps'].median():.1f}",
                  f"{part['energy'].median():.3f}", f"{part['clearance'].median():.3f}")
    print(f"Search and repairs alone, {len(runs['scene'].unique())} scenes, medians of {args.repeats} runs each\n")
    table.print()
    save_tables([table], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())
