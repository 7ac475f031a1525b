"""The main job: evaluate the paper's scenes and write CSV results.

Until the planner benchmark lands this writes what exists: the straight-line
energies (eqs. 1-7) of every shipped scene, ``results/straight_line_energy.csv``.
"""

import argparse
import sys
from pathlib import Path

import pandas as pd

from sds_ompl.energy import EnergyParams, ObstacleEnergy
from sds_ompl.paths import straight_line
from sds_ompl.scene import load_scene

REPO = Path(__file__).resolve().parents[1]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenes", nargs="*", type=Path, default=sorted((REPO / "scenes").glob("*.yaml")))
    parser.add_argument("--out", type=Path, default=Path("results"))
    args = parser.parse_args(argv)
    rows = []
    for path in args.scenes:
        scene = load_scene(path)
        params = EnergyParams.for_scene(scene)
        energy = ObstacleEnergy.from_scene(scene, params).evaluate(straight_line(scene.start, scene.goal, params.nodes))
        rows.append({"scene": scene.name, "units": scene.units, "nodes": params.nodes, **energy._asdict()})
    table = pd.DataFrame(rows)
    args.out.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out / "straight_line_energy.csv", index=False)
    print(table.to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
