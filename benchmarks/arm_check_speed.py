"""How fast the arm is checked on the maker's link geometry: configurations a second.

On ``scenes/paper_rv2f_cylinder.yaml``: the whole path check (``check_scene_path``: IK, the links and tool
against the cylinder, self-collision, timing) of the SDS tool path, and the distance calls on their own over
``--configurations`` random configurations inside the joint ranges:

- ``link_clearances``: every link's exact distance to the obstacles (7 a configuration);
- ``link_clearances(near_first=True)``: as the check measures them (exact where a link's hull could touch
  the obstacle, and for the minimum; hull distances elsewhere);
- ``nearest_link_clearance``: the smallest link distance of each configuration (the joint-space validity
  checker and energy);
- ``self_clearances`` exact, and ``near_first`` as the check measures them.

Each is timed ``--repeats`` times after a warm-up; the script prints the medians and saves them as the table
``arm_check_speed`` (``.csv`` and ``.md``) in ``--out`` (default ``results/arm_check_speed``).
"""

import argparse
import time
from pathlib import Path

import numpy as np

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.query import plan, quiet_ompl
from sds_ompl.robots import RV2F, check_scene_path, link_clearances
from sds_ompl.robots.check import nearest_link_clearance
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"


def median_seconds(work, repeats):
    work()  # warm-up: loads the pieces, builds the obstacles' coal shapes
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        work()
        times.append(time.perf_counter() - started)
    return float(np.median(times))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configurations", type=int, default=200, help="random configurations (default 200)")
    parser.add_argument("--repeats", type=int, default=5, help="timed repeats after a warm-up (default 5)")
    parser.add_argument("--out", type=Path, default=Path("results/arm_check_speed"),
                        help="folder for the table arm_check_speed.csv and .md (default results/arm_check_speed)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    make_out_folder(parser, args.out)
    quiet_ompl()
    scene = load_scene(REPO / "scenes" / "paper_rv2f_cylinder.yaml")
    robot = RV2F()
    path = plan(scene, "sds")["path"]
    samples = len(check_scene_path(scene, path).arc)
    q = np.random.default_rng(0).uniform(robot.lower, robot.upper, (args.configurations, 6))
    cases = [
        (f"check_scene_path, the SDS path ({samples} samples)", samples, lambda: check_scene_path(scene, path)),
        ("link_clearances, exact", len(q), lambda: link_clearances(robot, scene, q)),
        ("link_clearances, near_first", len(q), lambda: link_clearances(robot, scene, q, near_first=True)),
        ("nearest_link_clearance", len(q), lambda: nearest_link_clearance(robot, scene, q)),
        ("self_clearances, exact", len(q), lambda: robot.self_clearances(q)),
        ("self_clearances, near_first", len(q), lambda: robot.self_clearances(q, near_first=True)),
    ]
    table = ResultTable("arm_check_speed", ["call", "configurations", "median s", "configurations a second"])
    for name, count, work in cases:
        seconds = median_seconds(work, args.repeats)
        table.add(name, count, f"{seconds:.3f}", f"{count / seconds:,.0f}")
    table.print()
    save_tables([table], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())
