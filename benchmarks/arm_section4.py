"""The paper's Section 4 reproduced: which planners' tool paths the RV-2F-D can follow round the cylinder.

On ``scenes/paper_rv2f_cylinder.yaml`` every planner plans the tool path (the SDS schemes once, as they are
deterministic; IRRT, RRT and RRT-Connect ``--runs`` times, RRT-Connect also after OMPL's simplification),
and ``sds_ompl.robots.check_scene_path`` checks each path on the arm with the scene's robot block (a 100 mm
tool pointing down) and, for comparison, with the tool point at the flange.  It prints, per planner, the
share of paths the arm can follow, the median smallest link clearance (mm) and the median traversal time
(s), the table ``arm_section4_planners``, and writes into ``--out``: ``arm_section4.csv`` (every run),
``arm_section4_planners.csv`` and ``.md`` (the table), ``plots/paper_rv2f_cylinder_arm.png`` (the arm at six
poses along the SDS path), ``plots/paper_rv2f_cylinder_arm.gif`` (the arm following it),
``paper_rv2f_cylinder_sds.prg`` (the SDS path as MELFA-BASIC, generated and checked here, not run on a
controller) and ``paper_rv2f_cylinder_sds_trajectory.csv`` (``t,q1..q6``).
"""

import argparse
from pathlib import Path

import pandas as pd
from ompl import base as ob
from ompl import geometric as og

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.files import write_text_atomic
from sds_ompl.planners import path_to_array
from sds_ompl.query import prepared_setup, quiet_ompl, seed_ompl, status_name
from sds_ompl.robots import check_path, check_scene_path, robot_for_scene
from sds_ompl.robots.melfa import melfa_program
from sds_ompl.robots.pictures import animate_arm, draw_arm_poses
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"
DETERMINISTIC = ["sds", "sds-0.1", "sds-0.01", "sds-var", "sds-reduce", "sds-reduce-fixed"]
RANDOM = ["irrt", "rrt", "rrtconnect", "rrtconnect+simplify", "sds-rrtconnect"]


def tool_paths(scene, name, runs):
    """The exact tool paths of ``runs`` solves of a planner (``rrtconnect+simplify``: simplified)."""
    registry_name = "rrtconnect" if name == "rrtconnect+simplify" else name
    setup, checker, planner = prepared_setup(scene, registry_name)
    si = setup.getSpaceInformation()
    paths = []
    for run in range(runs):
        setup.clear()
        if hasattr(planner, "seed") and registry_name == "irrt":
            planner.seed = [2024, run]
        status = setup.solve(ob.timedPlannerTerminationCondition(10.0))
        if status_name(status) != "exact":
            paths.append(None)
            continue
        path = og.PathGeometric(setup.getSolutionPath())
        if name == "rrtconnect+simplify":
            og.PathSimplifier(si).simplify(path, 1.0)
        paths.append(path_to_array(path))
    return paths


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10, help="runs of each random planner (default 10)")
    parser.add_argument("--seed", type=int, default=1, help="OMPL's seed (default 1)")
    parser.add_argument("--out", type=Path, default=Path("results"), help="output folder (default results)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    make_out_folder(parser, args.out)
    quiet_ompl()
    seed_ompl(args.seed)
    scene = load_scene(REPO / "scenes" / "paper_rv2f_cylinder.yaml")
    robot = robot_for_scene(scene)
    rows = []
    for name in DETERMINISTIC + RANDOM:
        for run, path in enumerate(tool_paths(scene, name, 1 if name in DETERMINISTIC else args.runs)):
            row = {"planner": name, "run": run, "exact": path is not None}
            if path is not None:
                check = check_scene_path(scene, path)
                at_flange = check_path(robot, scene, path, orientation=scene.robot["orientation"])
                row.update(feasible=check.feasible, min_link_clearance=check.min_link_clearance,
                           traversal_time_s=check.traversal_time_s, reason=check.reason,
                           feasible_tool_at_flange=at_flange.feasible,
                           min_link_clearance_tool_at_flange=at_flange.min_link_clearance)
            rows.append(row)
    runs = pd.DataFrame(rows)
    write_text_atomic(args.out / "arm_section4.csv", runs.to_csv(index=False))
    # not "arm_section4": its NAME.csv would replace arm_section4.csv, the runs
    table = ResultTable("arm_section4_planners", [
        "planner", "exact paths", "arm can follow (100 mm tool)", "min link clearance mm", "traversal s",
        "arm can follow (tool at the flange)"])
    for name, group in runs.groupby("planner", sort=False):
        exact = group[group["exact"]]
        if not len(exact):  # nothing to follow: the path-dependent columns have no value
            table.add(name, f"0/{len(group)}", "-", "-", "-", "-")
            continue
        table.add(name, f"{len(exact)}/{len(group)}", f"{int(exact['feasible'].sum())}/{len(exact)}",
                  f"{exact['min_link_clearance'].median():.1f}", f"{exact['traversal_time_s'].median():.3f}",
                  f"{int(exact['feasible_tool_at_flange'].sum())}/{len(exact)}")
    table.print()
    sds_path = tool_paths(scene, "sds", 1)[0]
    check = check_scene_path(scene, sds_path)
    plots = args.out / "plots"
    plots.mkdir(parents=True, exist_ok=True)
    draw_arm_poses(robot, scene, check, plots / "paper_rv2f_cylinder_arm.png",
                   title="Section 4: the RV-2F-D along the SDS path (100 mm tool)")
    animate_arm(robot, scene, check, plots / "paper_rv2f_cylinder_arm.gif")
    write_text_atomic(args.out / "paper_rv2f_cylinder_sds.prg",
                      melfa_program(robot, check, tool=scene.robot["tool"], name="SDS, paper_rv2f_cylinder"))
    write_text_atomic(args.out / "paper_rv2f_cylinder_sds_trajectory.csv", check.trajectory_csv())
    save_tables([table], args.out, args.publish)
    print(f"\nwrote {args.out}/arm_section4.csv, arm_section4_planners.csv and .md, plots/paper_rv2f_cylinder_arm.png "
          "and .gif, paper_rv2f_cylinder_sds.prg, paper_rv2f_cylinder_sds_trajectory.csv")
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
