"""The ``sds-ompl`` command line.

Bad input (a scene, an option) ends with one line on stderr that names the
file and the field, and exit status 2; never a traceback.
"""

import argparse
import os
import sys
import warnings
from collections.abc import Sequence
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import NoReturn

from ..errors import InputError, MeshWarning
from ..files import COORDINATE_LIMIT
from ..shutdown import exit_now
from .arguments import (
    EXIT_BAD_INPUT,
    EXIT_INTERNAL_ERROR,
    EXIT_INTERRUPTED,
    MAX_JOINT_ANGLE,
    MAX_NODES,
    MAX_RANDOM_OBSTACLES,
    MAX_STEP,
    MAX_TIME_LIMIT,
    OMPL_SEED_MAX,
    _add_energy_options,
    _number,
    _OneLineParser,
    _program_name,
    _scene_name,
)
from .commands import (
    _cmd_arm_check,
    _cmd_arm_fk,
    _cmd_arm_ik,
    _cmd_arm_melfa,
    _cmd_bench,
    _cmd_clearance,
    _cmd_energy,
    _cmd_plan,
    _cmd_report,
    _cmd_scene_check,
    _cmd_scene_import,
    _cmd_scene_random,
    _cmd_scene_world,
    _cmd_view,
)

__all__ = ["main", "build_parser", "console_main"]


def _version_line() -> str:
    """str: ``sds-ompl X (ompl Y, python Z)``, from the installed distributions' metadata (OMPL itself loads only
    for the commands that plan)."""
    def installed(distribution):
        try:
            return version(distribution)
        except PackageNotFoundError:
            return "not installed"

    return (f"sds-ompl {installed('sds_ompl')} (ompl {installed('ompl')}, python "
            f"{'.'.join(map(str, sys.version_info[:3]))})")


def build_parser() -> argparse.ArgumentParser:
    """argparse.ArgumentParser: the whole command line."""
    parser = _OneLineParser(
        prog="sds-ompl",
        description="Six-Direction Search (Li et al., Sensors 2024) beside OMPL's planners: scene files, the "
                    "paper's energy, planning, exact clearance, benchmarks and the RV-2F-D arm.",
        epilog="Exit status: 0 done (plan: an exact solution), 2 bad input, 3 plan: no exact solution, clearance: "
               "the path collides, or arm check: the arm cannot follow the path.",
    )
    parser.add_argument("--version", action="version", version=_version_line(),
                        help="print the versions of sds_ompl and of the OMPL it plans with, and exit")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    scene = commands.add_parser("scene", help="scene files")
    scene_commands = scene.add_subparsers(dest="scene_command", required=True, metavar="SUBCOMMAND")
    check = scene_commands.add_parser("check", help="validate scene files and print a summary line each")
    check.add_argument("files", nargs="+", metavar="FILE")
    check.set_defaults(handler=_cmd_scene_check)
    random = scene_commands.add_parser("random", help="write a seeded random cluttered scene")
    random.add_argument("--seed", type=_number(int, 0, label="--seed"), required=True,
                        help="seed of the obstacles' random draw")
    random.add_argument("--obstacles", type=_number(int, 0, label="--obstacles", maximum=MAX_RANDOM_OBSTACLES),
                        default=12,
                        help="how many obstacles, a third each boxes, spheres and cylinders (default 12)")
    random.add_argument("--name", type=_scene_name, default=None,
                        help="scene name: letters, digits, _ . - (default random_OBSTACLES_SEED)")
    random.add_argument("--out", required=True, metavar="FILE.yaml", help="the scene file to write")
    random.set_defaults(handler=_cmd_scene_random)
    world = scene_commands.add_parser("world", help="write a generated mesh world (an STL soup and its scene)")
    world.add_argument("kind", choices=("maze", "office", "forest", "apartment"),
                       help="maze: thin walls; office: rooms with door gaps; forest: 120 closed non-convex "
                            "bodies; apartment: the office furnished, about 40,000 triangles")
    world.add_argument("--seed", type=_number(int, 0, label="--seed"), default=0, help="the draw's seed (default 0)")
    world.add_argument("--out", required=True, metavar="FOLDER", help="folder for KIND_SEED.stl and .yaml")
    world.set_defaults(handler=_cmd_scene_world)
    imported = scene_commands.add_parser(
        "import", help="write a scene from an OMPL.app problem (.cfg) or a MoveIt planning scene (.scene)")
    imported.add_argument("file", metavar="FILE", help="PROBLEM.cfg (its world beside it) or SCENE.scene")
    imported.add_argument("--out", required=True, metavar="SCENE.yaml", help="the scene file to write")
    imported.add_argument("--start", type=_number(float, label="--start"), nargs=3, metavar=("X", "Y", "Z"),
                          help="start point (required for .scene; replaces a .cfg's)")
    imported.add_argument("--goal", type=_number(float, label="--goal"), nargs=3, metavar=("X", "Y", "Z"),
                          help="goal point (required for .scene; replaces a .cfg's)")
    imported.set_defaults(handler=_cmd_scene_import)

    energy = commands.add_parser("energy", help="energy of the straight start-goal line (eqs. 1-7)")
    energy.add_argument("file", metavar="FILE")
    energy.add_argument("--json", action="store_true", help="print one JSON object")
    _add_energy_options(energy)
    energy.set_defaults(handler=_cmd_energy)

    plan = commands.add_parser("plan", help="plan once on a scene with SDS or an OMPL planner")
    plan.add_argument("scene", metavar="SCENE")
    plan.add_argument("--planner", default="sds", metavar="NAME",
                      help="sds (default), sds-smooth, sds-0.1, sds-0.01, sds-var, sds-reduce, sds-reduce-fixed, "
                           "sds-PLANNER (SDS refining PLANNER's path), and every OMPL geometric planner by its "
                           "lower-case name: rrt, rrtconnect, rrtstar, ...")
    plan.add_argument("--step", type=_number(float, 0, strict=True, label="--step", maximum=MAX_STEP), default=None,
                      help="SDS step in scene units (default 0.1 times the scene's length_scale)")
    plan.add_argument("--variable-step", action="store_true", help="SDS: variable step, eq. (9)")
    plan.add_argument("--node-reduction", action="store_true", help="SDS: path node reduction, Algorithm 1")
    plan.add_argument("--nodes", type=_number(int, 3, label="--nodes", maximum=MAX_NODES), default=None,
                      help="SDS path nodes, and for every planner the straight line's nodes in the energy line "
                           "(default: the scene's, else 100)")
    plan.add_argument("--time-limit", type=_number(float, 0, strict=True, label="--time-limit",
                                                   maximum=MAX_TIME_LIMIT), default=5.0,
                      help="seconds (default 5)")
    plan.add_argument("--seed", type=_number(int, 1, label="--seed", maximum=OMPL_SEED_MAX), default=None,
                      help=f"OMPL random seed, 1 to {OMPL_SEED_MAX}")
    plan.add_argument("--out", default=None, metavar="PATH.csv", help="write the waypoints as CSV (x,y,z)")
    plan.add_argument("--json", action="store_true", help="print one JSON object")
    plan.add_argument("--check-arm", action="store_true",
                      help="check that the scene's robot can follow the path (adds an arm object)")
    plan.set_defaults(handler=_cmd_plan)

    clearance = commands.add_parser("clearance", help="exact clearance of a path (CSV x,y,z) in a scene")
    clearance.add_argument("scene", metavar="SCENE")
    clearance.add_argument("path", metavar="PATH.csv")
    clearance.add_argument("--json", action="store_true", help="print one JSON object")
    clearance.set_defaults(handler=_cmd_clearance)

    arm = commands.add_parser("arm", help="the RV-2F-D arm: check a tool path, forward and inverse kinematics")
    arm_commands = arm.add_subparsers(dest="arm_command", required=True, metavar="SUBCOMMAND")
    arm_check = arm_commands.add_parser("check", help="can the scene's robot follow a tool path (CSV x,y,z, mm)?")
    arm_check.add_argument("scene", metavar="SCENE")
    arm_check.add_argument("path", metavar="PATH.csv")
    arm_check.add_argument("--trajectory", default=None, metavar="OUT.csv",
                           help="write t,q1..q6,v1..v6 (s, rad, rad/s), timed rest to rest under the joint limits")
    arm_check.add_argument("--json", action="store_true", help="print one JSON object")
    arm_check.set_defaults(handler=_cmd_arm_check)
    arm_melfa = arm_commands.add_parser(
        "melfa", help="check a tool path (CSV x,y,z, mm); if the arm can follow it, write a MELFA-BASIC V program")
    arm_melfa.add_argument("scene", metavar="SCENE")
    arm_melfa.add_argument("path", metavar="PATH.csv")
    arm_melfa.add_argument("--out", required=True, metavar="FILE.prg", help="the program to write")
    arm_melfa.add_argument("--name", default="SDS", type=_program_name,
                           help="the program's name in its comments (default SDS; printable, no line break)")
    arm_melfa.set_defaults(handler=_cmd_arm_melfa)
    arm_fk = arm_commands.add_parser("fk", help="flange pose of six joint angles")
    arm_fk.add_argument("q", nargs="+", metavar="Q", help="six joint angles, J1 to J6",
                        type=_number(float, -MAX_JOINT_ANGLE, label="joint angle", maximum=MAX_JOINT_ANGLE))
    arm_fk.add_argument("--degrees", action="store_true", help="angles in degrees (default radians)")
    arm_fk.add_argument("--json", action="store_true", help="print one JSON object")
    arm_fk.set_defaults(handler=_cmd_arm_fk)
    arm_ik = arm_commands.add_parser("ik", help="every joint solution for a tool position (mm), inside the ranges")
    # (a tuple metavar, X Y Z, breaks --help for a positional in Python 3.11's argparse)
    arm_ik.add_argument("position", nargs=3, metavar="MM",
                        type=_number(float, -COORDINATE_LIMIT, label="coordinate", maximum=COORDINATE_LIMIT),
                        help="the tool point's x, y and z in the base frame, mm")
    arm_ik.add_argument("--quaternion", nargs=4, type=_number(float, label="quaternion"), default=None,
                        metavar=("W", "X", "Y", "Z"),
                        help="tool2base orientation, a unit quaternion (default: the tool pointing down)")
    arm_ik.add_argument("--tool", nargs=3, default=[0.0, 0.0, 0.0],
                        type=_number(float, -COORDINATE_LIMIT, label="tool", maximum=COORDINATE_LIMIT),
                        metavar=("X", "Y", "Z"), help="tool point in the flange frame, mm (default the flange)")
    arm_ik.add_argument("--degrees", action="store_true", help="print degrees (default radians)")
    arm_ik.add_argument("--json", action="store_true", help="print one JSON object")
    arm_ik.set_defaults(handler=_cmd_arm_ik)

    bench = commands.add_parser("bench", help="benchmark planners on scenes (OMPL's log and Planner Arena database)")
    bench.add_argument("scenes", nargs="*", metavar="SCENE", help="scene files (default: scenes/paper_*.yaml)")
    bench.add_argument("--planners", default=None,
                       help="comma-separated registry names "
                            "(default sds,sds-var,sds-reduce,sds-0.01,rrt,rrtconnect,irrt)")
    bench.add_argument("--runs", type=_number(int, 1, label="--runs"), default=20, help="runs per planner (default 20)")
    bench.add_argument("--time-limit", type=_number(float, 0, strict=True, label="--time-limit",
                                                    maximum=MAX_TIME_LIMIT), default=10.0,
                       help="seconds per run (default 10)")
    bench.add_argument("--seed", type=_number(int, 0, label="--seed"), default=1,
                       help="campaign seed: each run's OMPL seed derives from it, the scene, planner and run "
                            "(default 1)")
    bench.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                       help="output folder (default results)")
    bench.add_argument("--simplify", action=argparse.BooleanOptionalAction, default=True,
                       help="also report each path after OMPL's PathSimplifier (default on)")
    bench.add_argument("--jobs", type=_number(int, 1, label="--jobs"), default=1,
                       help="worker processes running scenes side by side (default 1; rows do not depend on it)")
    bench.add_argument("--grace", type=_number(float, 0, label="--grace", maximum=MAX_TIME_LIMIT), default=5.0,
                       metavar="SECONDS",
                       help="a solve still running this long after its time limit is stopped and recorded as a "
                            "timeout (default 5)")
    bench.add_argument("--plugin", dest="plugins", action="append", default=[], metavar="MODULE",
                       help="import MODULE in every worker first (it may register planners); repeatable")
    bench.add_argument("--save-paths", action="store_true", help="write every run's path as CSV")
    bench.add_argument("--resume", action="store_true",
                       help="continue the same campaign in DIR: skip scenes already complete there")
    bench.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="run the scenes on a dask.distributed cluster (tcp://host:8786; the dist extra)")
    bench.add_argument("--overwrite", action="store_true",
                       help="replace the campaign in DIR (removes what the tool wrote there, nothing else)")
    bench.add_argument("--no-report", action="store_true",
                       help="do not write report.html (the campaign in one page, interactive; plotly)")
    bench.set_defaults(handler=_cmd_bench)

    view = commands.add_parser("view", help="a scene and its paths in 3-D, one self-contained HTML file")
    view.add_argument("scene", metavar="SCENE")
    view.add_argument("paths", nargs="*", metavar="PATH.csv", help="paths (x,y,z), each labelled by its file name")
    view.add_argument("--arm", action="store_true", help="the scene's robot follows the first path (a slider)")
    view.add_argument("--out", required=True, metavar="FILE.html", help="the page to write")
    view.set_defaults(handler=_cmd_view)

    report = commands.add_parser("report", help="a campaign folder in one HTML page: tables, plots, 3-D views")
    report.add_argument("results", metavar="RESULTS", help="a campaign folder (sds-ompl bench --out)")
    report.add_argument("--out", default=None, metavar="FILE.html", help="the page (default RESULTS/report.html)")
    report.add_argument("--scenes", nargs="+", default=None, metavar="SCENE",
                        help="the campaign's scene files, for its 3-D views (default: those campaign.json "
                             "records, else looked for by name in RESULTS, RESULTS/scenes and ./scenes)")
    report.set_defaults(handler=_cmd_report)
    return parser


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    """Print a warning as the command's own one line (not Python's file:line form)."""
    print(f"sds-ompl: warning: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", MeshWarning)
            warnings.showwarning = _one_line_warning
            return args.handler(args)
    except InputError as error:
        print(f"sds-ompl: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        if args.handler is _cmd_bench:
            print("sds-ompl: interrupted; every finished scene is on disk (bench --resume continues)",
                  file=sys.stderr)
        else:  # every file the other commands write goes through a temporary file and a rename
            print("sds-ompl: interrupted; no file was left half-written", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        return 0
    except Exception as error:  # the one place that turns a bug into one line rather than a traceback
        if os.environ.get("SDS_OMPL_TRACEBACK"):
            raise
        print(f"sds-ompl: internal error: {type(error).__name__}: {error} (SDS_OMPL_TRACEBACK=1 shows where; "
              "please report it)", file=sys.stderr)
        return EXIT_INTERNAL_ERROR


def console_main() -> NoReturn:
    """Entry point of the ``sds-ompl`` script.

    Ends the process without the interpreter's teardown, after flushing:
    OMPL's bindings otherwise print "nanobind: leaked N instances" lines
    at exit for objects still referenced from C++, which are harmless but
    would bury the command's own output.
    """
    exit_now(main())


if __name__ == "__main__":
    console_main()
