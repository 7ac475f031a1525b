"""Planning in the RV-2F-D's joint space on the Section 4 scene: SDS (12 coordinate moves), SDS refining
RRT-Connect, and RRT-Connect, each from an IK solution of the start to one of the goal.

The joint space is the six joint ranges (rad); a configuration is valid when every link (the convex pieces that
hold the maker's meshes) clears the cylinder (``sds_ompl.robots.joint_space``).  The start configuration is the IK solution nearest the zero
pose, the goal the one nearest the start, both with the scene's tool and orientation.  Each planner gets
``--runs`` solves (thread-free ``timedPlannerTerminationCondition``, ``--time-limit`` s) after a warm-up;
the script prints the share of exact solutions, the median solve time, the median joint-path length (rad)
and the median smallest link clearance along the path, checked at 0.01 rad steps (mm): the table
``arm_joint_space``, and the start and goal configurations (deg) the table ``arm_joint_space_configurations``,
both saved (``.csv`` and ``.md``) in ``--out`` (default ``results/arm_joint_space``).
"""

import argparse
import time
from pathlib import Path

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.planners import SDS, SDSSearch, path_to_array
from sds_ompl.query import quiet_ompl, seed_ompl
from sds_ompl.robots import robot_for_scene
from sds_ompl.robots.check import link_clearances
from sds_ompl.robots.joint_space import arm_clearance_fn, joint_path_length, joint_space_setup
from sds_ompl.scene import load_scene
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"


def configuration(robot, scene, point, near):
    pose = np.eye(4)
    rotation = scene.robot["orientation"]
    pose[:3, :3], pose[:3, 3] = rotation, np.asarray(point) - rotation @ scene.robot["tool"]
    solutions = robot.ik(pose)
    return min(solutions, key=lambda q: np.max(np.abs(q - near)))


def dense_clearance(robot, world, path, step=0.01):
    samples = [path[0]]
    for first, second in zip(path[:-1], path[1:]):
        count = max(1, int(np.ceil(np.max(np.abs(second - first)) / step)))
        samples.extend(first + (second - first) * k / count for k in range(1, count + 1))
    return float(link_clearances(robot, world, np.array(samples)).min())


def median(values):
    return float(np.median(values)) if values else float("nan")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=11, help="solves per planner after a warm-up (default 11)")
    parser.add_argument("--time-limit", type=float, default=5.0, help="seconds per solve (default 5)")
    parser.add_argument("--seed", type=int, default=1, help="OMPL's seed (default 1)")
    parser.add_argument("--out", type=Path, default=Path("results/arm_joint_space"),
                        help="folder for the tables arm_joint_space and arm_joint_space_configurations (.csv, "
                             ".md; default results/arm_joint_space)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    make_out_folder(parser, args.out)
    quiet_ompl()
    seed_ompl(args.seed)
    scene = load_scene(REPO / "scenes" / "paper_rv2f_cylinder.yaml")
    robot = robot_for_scene(scene)
    start_q = configuration(robot, scene, scene.start, np.zeros(6))
    goal_q = configuration(robot, scene, scene.goal, start_q)
    world = scene.geometry
    configurations = ResultTable("arm_joint_space_configurations",
                                 ["configuration", *(f"q{joint} deg" for joint in range(1, 7))])
    for name, q in (("start", start_q), ("goal", goal_q)):
        configurations.add(name, *np.degrees(q).round(1).tolist())
    configurations.print()
    planners = {
        # no coarse level: on this joint space it doubles the joint path (4.3 against 2.2 rad, see SDS.coarse_nodes)
        "sds (12 moves)": lambda si: SDS(si, clearance_fn=arm_clearance_fn(robot, world), search=SDSSearch(coarse_nodes=())),
        "sds-rrtconnect": lambda si: SDS(si, clearance_fn=arm_clearance_fn(robot, world), seed_planner=og.RRTConnect(si)),
        "rrtconnect": lambda si: og.RRTConnect(si),
    }
    table = ResultTable("arm_joint_space", ["planner", "exact", "time ms, median", "joint path (rad), median",
                                            "min link clearance (mm), median"])
    for name, build in planners.items():
        setup, checker = joint_space_setup(robot, scene, start_q, goal_q)
        si = setup.getSpaceInformation()
        planner = build(si)
        setup.setPlanner(planner)
        setup.setup()
        times, lengths, clearances, exact = [], [], [], 0
        for run in range(args.runs + 1):
            setup.clear()
            started = time.perf_counter()
            status = setup.solve(ob.timedPlannerTerminationCondition(args.time_limit))
            elapsed = time.perf_counter() - started
            if run == 0:
                continue  # warm-up
            times.append(elapsed)
            if status.getStatus() == ob.PlannerStatus.EXACT_SOLUTION:
                exact += 1
                path = path_to_array(setup.getSolutionPath(), 6)
                lengths.append(joint_path_length(path))
                clearances.append(dense_clearance(robot, world, path))
        table.add(name, f"{exact}/{args.runs}", f"{1e3 * median(times):.1f}", f"{median(lengths):.3f}",
                  f"{median(clearances):.1f}")
    print()
    table.print()
    save_tables([table, configurations], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
