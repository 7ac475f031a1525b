"""The ``sds-ompl`` command line.

Bad input (a scene, an option) ends with one line on stderr that names the
file and the field, and exit status 2; never a traceback.
"""

import argparse
import importlib
import json
import os
import re
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from .core.paths import straight_line
from .errors import InputError, MeshWarning, SceneError
from .files import COORDINATE_LIMIT, read_points_csv, write_bytes_atomic, write_points_csv, write_text_atomic
from .scene import load_scene, scene_from_dict, scene_schema
from .shutdown import exit_now

__all__ = ["main", "build_parser"]

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130
#: Something failed that no input check foresaw (a bug): one line says what, ``SDS_OMPL_TRACEBACK=1`` shows where.
EXIT_INTERNAL_ERROR = 1
#: ``plan`` found no exact solution (an approximate one, or none); ``arm check``: the arm cannot follow the path.
EXIT_NOT_EXACT = 3


#: The largest seed OMPL's ``RNG.setSeed`` takes (an unsigned 64-bit integer; it replaces 0 by 1 with a warning).
OMPL_SEED_MAX = 2**64 - 1
#: Limits of options beyond which a run cannot mean anything: a time limit past about 9e9 s overflows OMPL's
#: clock (the solve then stops at once), 1e8 nodes do not fit in memory, a step past 1e9 overflows the levels.
MAX_TIME_LIMIT = 1e6
MAX_NODES = 1_000_000
MAX_STEP = 1e9
MAX_RANDOM_OBSTACLES = 10_000
MAX_JOINT_ANGLE = 1e4  # rad or degrees: J6, the widest joint, turns two turns; ten thousand means a typo


def _program_name(text):
    from .robots.melfa import PROGRAM_NAME  # noqa: PLC0415 - the arm loads only for arm commands

    if not re.fullmatch(PROGRAM_NAME, text):
        raise argparse.ArgumentTypeError(f"--name must be 1 to 64 printable characters, no line break, got {text!r}")
    return text


def _scene_name(text):
    if not re.fullmatch(scene_schema()["properties"]["name"]["pattern"], text):  # the scene files' own rule
        raise argparse.ArgumentTypeError(f"--name must be letters, digits, _ . or -, got {text!r}")
    return text


def _number(kind, minimum=None, strict=False, label="value", maximum=None):
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            noun = {"int": "an integer", "float": "a number"}.get(kind.__name__, f"a {kind.__name__}")
            raise argparse.ArgumentTypeError(f"{label} must be {noun}, got {text!r}") from None
        if value != value or value in (float("inf"), float("-inf")):
            raise argparse.ArgumentTypeError(f"{label} must be finite, got {text!r}")
        if minimum is not None and (value <= minimum if strict else value < minimum):
            relation = ">" if strict else ">="
            raise argparse.ArgumentTypeError(f"{label} must be {relation} {minimum}, got {text}")
        if maximum is not None and value > maximum:
            raise argparse.ArgumentTypeError(
                f"{label} must be <= {maximum if isinstance(maximum, int) else format(maximum, 'g')}, got {text}")
        return value

    return parse


def _add_energy_options(parser):
    parser.add_argument("--nodes", type=_number(int, 3, label="--nodes", maximum=MAX_NODES), default=None,
                        help="path nodes of the straight line (default: the scene's, else 100)")
    parser.add_argument("--temperature", type=_number(float, 0, strict=True, label="--temperature"),
                        default=None, help="T of eqs. (3) and (5) (default 0.2)")
    parser.add_argument("--collision-weight", type=_number(float, 0, label="--collision-weight"),
                        default=None, help="w_c in E = L + w_c * C (default 0.25)")


def _energy_params(scene, args):
    return scene.energy_params(nodes=args.nodes, temperature=args.temperature, collision_weight=args.collision_weight)


def _cmd_scene_check(args):
    failed = 0
    for path in args.files:
        try:
            print(load_scene(path).summary())
        except SceneError as error:
            print(f"sds-ompl: error: {error}", file=sys.stderr)
            failed += 1
    return EXIT_BAD_INPUT if failed else 0


def _cmd_energy(args):
    scene = load_scene(args.file)
    params = _energy_params(scene, args)
    energy = scene.energy(params).evaluate(straight_line(scene.start, scene.goal, params.nodes))
    report = {
        "scene": scene.name,
        "units": scene.units,
        "nodes": params.nodes,
        "temperature": params.temperature,
        "collision_weight": params.collision_weight,
        "path_energy": energy.path_energy,
        "collision_energy": energy.collision_energy,
        "total_energy": energy.total_energy,
    }
    if args.json:
        print(json.dumps(report))
    else:
        print(
            f"{scene.name}: straight line with {params.nodes} nodes: path energy L = {energy.path_energy:.4f}, "
            f"collision energy C = {energy.collision_energy:.4f}, total E = L + {params.collision_weight:g} C = "
            f"{energy.total_energy:.4f}"
        )
    return 0


def _cmd_plan(args):
    from .bench.query import plan, quiet_ompl  # noqa: PLC0415 - OMPL loads only for the commands that need it

    [args.planner] = _planner_names(args.planner, "--planner", single=True)
    scene = load_scene(args.scene)
    quiet_ompl()
    sds_options = {}
    if args.planner.startswith("sds"):
        sds_options = {
            "step": args.step, "nodes": args.nodes,
            "variable_step": True if args.variable_step else None,
            "node_reduction": True if args.node_reduction else None,
        }
    elif args.variable_step or args.node_reduction or args.step is not None:
        raise InputError(
            args.scene, "", f"--step, --variable-step and --node-reduction are SDS options, not {args.planner}'s"
        )
    report = plan(scene, args.planner, time_limit=args.time_limit, seed=args.seed, **sds_options)
    if args.check_arm:
        if not report["path"]:
            report["arm"] = None
        else:
            report["arm"] = _arm_check(scene, report["path"], args.scene).as_dict()
    if args.out is not None:
        try:
            write_points_csv(args.out, report["path"])
        except OSError as error:
            raise InputError(args.out, "", f"cannot write the path: {error.strerror or error}") from None
    if args.json:
        print(json.dumps(report))
    else:
        iterations = "-" if report["iterations"] is None else report["iterations"]
        origin = report["returned"] + (" (fallback)" if report.get("fallback") else "")
        print(
            f"{scene.name}: {report['planner']}: {report['status']} in {report['time_s'] * 1e3:.2f} ms, "
            f"path from {origin}, {iterations} iterations, {report['nodes']} waypoints, length "
            f"{report['path_length']:.4f} {scene.units}, energy {report['initial_energy']:.4f} -> "
            f"{'-' if report['final_energy'] is None else format(report['final_energy'], '.4f')}"
        )
        if args.check_arm and report.get("arm"):
            arm = report["arm"]
            verdict = "can follow the path" if arm["feasible"] else f"cannot follow the path: {arm['reason']}"
            clearance = "none (no obstacles)" if arm["min_link_clearance"] is None else \
                f"{arm['min_link_clearance']:.2f} mm"
            print(f"arm: {verdict}; min link clearance {clearance}, traversal {arm['traversal_time_s']:.3f} s")
    return 0 if report["status"] == "exact" else EXIT_NOT_EXACT


def _arm_check(scene, points, source):
    from .robots.check import check_scene_path  # noqa: PLC0415 - the arm loads only for the arm commands

    if scene.robot is None:
        raise InputError(source, "robot", "the scene has no robot block (robot: {model: rv2f, ...})")
    return check_scene_path(scene, points)


def _cmd_arm_check(args):
    scene = load_scene(args.scene)
    check = _arm_check(scene, read_points_csv(args.path), args.scene)
    if args.trajectory is not None:
        try:
            write_text_atomic(args.trajectory, check.trajectory_csv())
        except OSError as error:
            raise InputError(args.trajectory, "", f"cannot write the trajectory: {error.strerror or error}") from None
    report = {"scene": scene.name, "path": str(args.path), "arm": check.as_dict()}
    if args.json:
        print(json.dumps(report))
    else:
        verdict = "feasible" if check.feasible else f"not feasible: {check.reason}"
        if not len(check.joints):  # no sample could be reached: nothing was measured
            print(f"{args.path}: {verdict}")
        else:
            print(f"{args.path}: {verdict}; min link clearance {check.min_link_clearance:.2f} mm, max joint step "
                  f"{check.max_joint_step_rad:.4f} rad, traversal {check.traversal_time_s:.3f} s rest to rest")
    return 0 if check.feasible else EXIT_NOT_EXACT


def _cmd_arm_melfa(args):
    from .robots.check import robot_for_scene  # noqa: PLC0415 - the arm loads only for the arm commands
    from .robots.melfa import melfa_program  # noqa: PLC0415 - as for the arm commands

    scene = load_scene(args.scene)
    check = _arm_check(scene, read_points_csv(args.path), args.scene)
    if not check.feasible:  # nothing is written for a path the arm cannot follow
        print(f"{args.path}: not feasible: {check.reason}; no program written", file=sys.stderr)
        return EXIT_NOT_EXACT
    program = melfa_program(robot_for_scene(scene), check, name=args.name)
    try:
        write_text_atomic(args.out, program)
    except OSError as error:
        raise InputError(args.out, "", f"cannot write the program: {error.strerror or error}") from None
    print(f"{args.out}: {sum(line.startswith('MVS') for line in program.splitlines())} positions, tool "
          f"{[round(float(value), 3) for value in check.tool]} mm, {check.traversal_time_s:.3f} s rest to rest")
    return 0


def _cmd_arm_fk(args):
    import numpy as np  # noqa: PLC0415 - as for the arm commands

    from .robots import RV2F  # noqa: PLC0415 - the arm loads only for the arm commands

    if len(args.q) != 6:
        raise InputError("Q", "", f"arm fk takes six joint angles, J1 to J6, got {len(args.q)}")
    arm = RV2F()
    q = np.radians(args.q) if args.degrees else np.array(args.q, dtype=float)
    pose = arm.fk(q)
    report = {"q": list(args.q), "unit": "deg" if args.degrees else "rad", "position_mm": pose[:3, 3].tolist(),
              "rotation": pose[:3, :3].tolist(), "within_limits": bool(arm.within_limits(q))}
    outside = [f"J{joint + 1}" for joint in np.flatnonzero(arm.outside_limits(q))]
    limits = "within the joint ranges" if not outside else f"outside the joint ranges: {', '.join(outside)}"
    print(json.dumps(report) if args.json else
          f"flange at {np.round(pose[:3, 3], 3).tolist()} mm; rotation {np.round(pose[:3, :3], 6).tolist()}; "
          f"{limits}")
    return 0


def _cmd_arm_ik(args):
    import numpy as np  # noqa: PLC0415 - as for the arm commands

    from .geometry.transforms import quaternion_to_matrix  # noqa: PLC0415 - as for the arm commands
    from .robots import POINTING_DOWN, RV2F  # noqa: PLC0415 - the arm loads only for the arm commands

    if args.quaternion is None:
        rotation = POINTING_DOWN
    else:
        if abs(np.linalg.norm(args.quaternion) - 1.0) > 1e-6:
            raise InputError("--quaternion", "", f"must be a unit quaternion (w, x, y, z), got {args.quaternion}")
        rotation = quaternion_to_matrix(args.quaternion)
    pose = np.eye(4)
    pose[:3, :3], pose[:3, 3] = rotation, np.array(args.position) - rotation @ np.array(args.tool)
    solutions = RV2F().ik(pose)
    if not solutions:
        reachable = bool(RV2F().ik(pose, within_limits=False))
        why = "no solution inside the joint ranges" if reachable else "out of the arm's reach"
        raise InputError("position", "", f"{list(args.position)} mm with that orientation: {why}")
    if args.json:
        unit = "deg" if args.degrees else "rad"
        shown = [(np.degrees(q) if args.degrees else q).tolist() for q in solutions]
        print(json.dumps({"position_mm": list(args.position), "unit": unit, "solutions": shown}))
    else:
        for q in solutions:
            print(" ".join(f"{angle:+.6f}" for angle in (np.degrees(q) if args.degrees else q)))
    return 0


def _cmd_clearance(args):
    from .geometry.clearance import path_clearance  # noqa: PLC0415 - numba kernels load only when needed

    scene = load_scene(args.scene)
    points = read_points_csv(args.path)
    report = {"scene": scene.name, "units": scene.units, **path_clearance(scene, points).as_dict()}
    if args.json:
        print(json.dumps(report))
    else:
        depth = report["max_penetration"]
        verdict = "collision-free" if report["collision_free"] else f"in collision, {depth:.6g} deep"
        print(
            f"{args.path}: {verdict}; min clearance {report['min_clearance']:.6g} {scene.units} on segment "
            f"{report['segment']} (obstacles[{report['obstacle']}])"
        )
    return 0


def _cmd_scene_random(args):
    from .scene.random_scenes import write_random_scene  # noqa: PLC0415 - only this command writes scenes

    try:
        write_random_scene(args.out, args.seed, args.obstacles, args.name)
    except OSError as error:
        raise InputError(args.out, "", f"cannot write the scene: {error.strerror or error}") from None
    print(load_scene(args.out).summary())
    return 0


def _cmd_scene_world(args):
    from .scene.mesh_worlds import mesh_world  # noqa: PLC0415 - only this command generates worlds

    _check_output_folder(args.out)
    try:
        scene_path = mesh_world(args.kind, args.seed, args.out)
    except OSError as error:
        raise InputError(args.out, "", f"cannot write the world: {error.strerror or error}") from None
    print(load_scene(scene_path).summary())
    return 0


def _cmd_scene_import(args):
    import yaml  # noqa: PLC0415

    from .scene.importers import import_moveit_scene, import_ompl_app  # noqa: PLC0415

    source, out = Path(args.file), Path(args.out)
    if not source.is_file():
        raise InputError(source, "", "cannot read the file: No such file or directory")
    folder = out.parent if str(out.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(out, "", f"cannot write the scene: no folder {folder}")
    meshes = {}
    if source.suffix.lower() == ".cfg":
        document = import_ompl_app(source, folder)
        for option, value in (("--start", args.start), ("--goal", args.goal)):
            if value is not None:
                document[option[2:]] = value
    elif source.suffix.lower() == ".scene":
        if args.start is None or args.goal is None:
            raise InputError(source, "", "a MoveIt scene has no start or goal: give --start X Y Z and --goal X Y Z")
        document, meshes = import_moveit_scene(source, args.start, args.goal, folder)
    else:
        raise InputError(source, "", f"unknown format {source.suffix or '(no suffix)'}: scene import reads OMPL.app "
                                     "problems (.cfg) and MoveIt planning scenes (.scene)")
    written = []
    try:
        for name, mesh in meshes.items():
            write_bytes_atomic(folder / name, mesh.export(file_type="stl"))
            written.append(folder / name)
        try:  # the scene must load before it is written; what is wrong is in the input file
            scene_from_dict(document, source=str(source), base_dir=folder)
        except SceneError as error:
            raise SceneError(source, f"the imported scene's {error.field}", error.message) from None
        write_text_atomic(out, yaml.safe_dump(document, sort_keys=False))
    except BaseException:
        for target in written:  # nothing half-done stays behind
            target.unlink(missing_ok=True)
        raise
    print(load_scene(out).summary())
    return 0


def _planner_names(text, option, single=False):
    """The registry names in a comma-separated option; bad names are an input error naming the option."""
    from .planners.registry import PLANNERS  # noqa: PLC0415 - OMPL loads only for the commands that need it

    names = [name.strip() for name in text.split(",")]
    if any(not name for name in names):
        raise InputError(option, "", f"an empty planner name in {text!r}; give names separated by single commas")
    unknown = [name for name in names if name not in PLANNERS]
    if unknown or not names or (single and len(names) != 1):
        raise InputError(
            option, "", f"unknown planner {', '.join(unknown) or text or '(none)'}; expected "
            f"{'one name' if single else 'names'} from: {', '.join(PLANNERS)}"
        )
    return names


def _check_output_folder(out):
    """Refuse an output folder that cannot be made, without making it."""
    target = Path(out)
    if target.exists() and not target.is_dir():
        raise InputError(out, "", "cannot create the output folder: a file of that name exists")
    existing = target.absolute()
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir() or not os.access(existing, os.W_OK | os.X_OK):
        raise InputError(out, "", f"cannot create the output folder: {existing} is not a writable folder")


def _cmd_bench(args):
    from .bench.folder import CampaignFolderError  # noqa: PLC0415 - as for plan
    from .bench.harness import DEFAULT_PLANNERS, Campaign, CampaignError, run_campaign  # noqa: PLC0415 - as for plan
    from .bench.query import quiet_ompl  # noqa: PLC0415 - as for plan

    for module in args.plugins:  # before the names are checked: a plugin may register planners
        try:
            importlib.import_module(module)
        except Exception as error:  # a missing module, a syntax error, a planner name taken ...
            raise InputError("--plugin", "", f"cannot import {module!r}: {type(error).__name__}: {error}") from None
    args.planners = DEFAULT_PLANNERS if args.planners is None else _planner_names(args.planners, "--planners")
    scenes = args.scenes or [str(path) for path in default_bench_scenes()]
    for scene in scenes:
        load_scene(scene)  # every scene is checked before anything runs
    quiet_ompl()
    try:
        campaign = Campaign(
            scenes=scenes, planners=args.planners, runs=args.runs, time_limit=args.time_limit, seed=args.seed,
            simplify=args.simplify, save_paths=args.save_paths, grace=args.grace, plugins=args.plugins,
        )
    except ValueError as error:
        raise InputError("--planners", "", str(error)) from None
    _check_output_folder(args.out)  # without making it: a refused campaign leaves no folder behind
    try:
        runs, summary = run_campaign(
            campaign, args.out, resume=args.resume, overwrite=args.overwrite, jobs=args.jobs, show_progress=True,
            log=lambda line: print(line, file=sys.stderr), scheduler=args.scheduler,
        )
    except CampaignFolderError as error:
        raise InputError(args.out, "", str(error).removeprefix(f"{args.out} ")) from None

    except ImportError as error:
        raise InputError("--scheduler", "", str(error)) from None
    except CampaignError as error:
        raise InputError(error.field, "", str(error)) from None
    columns = ["scene", "planner", "runs", "success_rate", "exact_collision_free_rate", "time_s_median",
               "iterations_median", "path_length_median", "min_clearance_median"]
    if len(summary):
        print(summary[columns].to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    print(f"wrote {args.out}/runs.csv, summary.csv, benchmark.db, logs/, paths/, plots/")
    return 0


def default_bench_scenes() -> list[Path]:
    """list of Path: the paper's scenes, from the repository's or the working folder's ``scenes/``."""
    for folder in (Path(__file__).resolve().parents[1] / "scenes", Path("scenes")):
        found = sorted(folder.glob("paper_*.yaml"))
        if found:
            return found
    raise InputError("scenes/", "", "no paper_*.yaml scenes found; name the scene files to benchmark")


class _OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, like the commands' own (``--help`` shows the usage)."""

    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """argparse.ArgumentParser: the whole command line."""
    parser = _OneLineParser(
        prog="sds-ompl",
        description="Six-Direction Search (Li et al., Sensors 2024) beside OMPL's planners: scene files, the "
                    "paper's energy, planning, exact clearance, benchmarks and the RV-2F-D arm.",
        epilog="Exit status: 0 done (plan: an exact solution), 2 bad input, 3 plan: no exact solution or "
               "arm check: the arm cannot follow the path.",
    )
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
                      help="SDS path nodes (default: the scene's, else 100)")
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
    arm_ik.add_argument("position", nargs=3, metavar="X",
                        type=_number(float, -COORDINATE_LIMIT, label="coordinate", maximum=COORDINATE_LIMIT))
    arm_ik.add_argument("--quaternion", nargs=4, type=_number(float, label="quaternion"), default=None,
                        metavar="W", help="tool2base orientation (default: pointing down)")
    arm_ik.add_argument("--tool", nargs=3, default=[0.0, 0.0, 0.0],
                        type=_number(float, -COORDINATE_LIMIT, label="tool", maximum=COORDINATE_LIMIT),
                        metavar="T", help="tool point in the flange frame, mm (default the flange)")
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
    bench.set_defaults(handler=_cmd_bench)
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
