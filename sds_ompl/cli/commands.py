"""The subcommands of ``sds-ompl``: each takes the parsed arguments and returns the exit status."""

import importlib
import json
import sys
from pathlib import Path

from ..core.paths import straight_line
from ..errors import InputError, SceneError
from ..files import read_waypoints, write_bytes_atomic, write_points_csv, write_text_atomic
from ..scene import load_scene, scene_from_dict
from ..wording import counted, vector_text
from .arguments import EXIT_BAD_INPUT, EXIT_NOT_EXACT, _check_output_folder, _energy_params, _planner_names

__all__: list[str] = []  # the command line's own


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
    from ..query import plan, quiet_ompl  # noqa: PLC0415 - OMPL loads only for the commands that need it

    [args.planner] = _planner_names(args.planner, "--planner", single=True)
    scene = load_scene(args.scene)
    quiet_ompl()
    sds_options = {"nodes": args.nodes}  # for every planner the node count of the energy line's straight line
    if args.planner.startswith("sds"):
        sds_options.update({
            "step": args.step,
            "variable_step": True if args.variable_step else None,
            "node_reduction": True if args.node_reduction else None,
        })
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
        if report["returned_path_energy"] is None:
            returned = "no path returned" + ("; the fallback planner found none" if report["fallback"] else "")
        else:
            returned = f"returned path {report['returned_path_energy']:.4f} ({_path_origin(report)})"
        print(
            f"{scene.name}: {report['planner']}: {report['status']} in {report['time_s'] * 1e3:.2f} ms, "
            f"{iterations} iterations, {report['nodes']} waypoints, length {report['path_length']:.4f} "
            f"{scene.units}, energy: straight line {report['straight_line_energy']:.4f}, {returned}"
            + (f"; the planner failed: {report['error']}" if report["error"] else "")
        )
        if args.check_arm and report.get("arm"):
            arm = report["arm"]
            verdict = "can follow the path" if arm["feasible"] else f"cannot follow the path: {arm['reason']}"
            clearance = "none (no obstacles)" if arm["min_link_clearance"] is None else \
                f"{arm['min_link_clearance']:.2f} mm"
            print(f"arm: {verdict}; min link clearance {clearance}, traversal {arm['traversal_time_s']:.3f} s")
    return 0 if report["status"] == "exact" else EXIT_NOT_EXACT


#: What ``plan``'s one-line output calls the path of each ``returned`` (with the fallback's path, and without).
_ORIGINS = {
    ("search", False): "SDS's own search", ("prefix", False): "the valid prefix of SDS's search",
    ("refined", True): "refined fallback path", ("seed", True): "fallback path as it came",
    ("refined", False): "refined seed path", ("seed", False): "seed planner's path as it came",
    ("start", False): "the start alone, in the goal",
}


def _path_origin(report):
    """str: which path ``plan`` returned (it returned one), for its one-line output."""
    returned, fallback = report["returned"], report["fallback"]
    if returned == "path":
        return f"{report['planner']}'s path"
    if (returned, fallback) in _ORIGINS:
        return _ORIGINS[returned, fallback]
    # the fallback ran but found nothing: SDS's own answer stands
    return f"{_ORIGINS[returned, False]}; the fallback planner found no path"


def _arm_check(scene, points, source):
    from ..robots.check import check_scene_path  # noqa: PLC0415 - the arm loads only for the arm commands

    if scene.robot is None:
        raise InputError(source, "robot", "the scene has no robot block (robot: {model: rv2f, ...})")
    return check_scene_path(scene, points)


def _cmd_arm_check(args):
    scene = load_scene(args.scene)
    check = _arm_check(scene, read_waypoints(args.path), args.scene)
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
    from ..robots.check import robot_for_scene  # noqa: PLC0415 - the arm loads only for the arm commands
    from ..robots.melfa import melfa_program  # noqa: PLC0415 - as for the arm commands

    scene = load_scene(args.scene)
    check = _arm_check(scene, read_waypoints(args.path), args.scene)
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

    from ..robots import RV2F  # noqa: PLC0415 - the arm loads only for the arm commands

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
          f"flange at {vector_text(np.round(pose[:3, 3], 3) + 0.0)} mm; rotation "
          f"[{', '.join(vector_text(row) for row in np.round(pose[:3, :3], 6) + 0.0)}]; "
          f"{limits}")
    return 0


def _cmd_arm_ik(args):
    import numpy as np  # noqa: PLC0415 - as for the arm commands

    from ..geometry.transforms import check_unit_quaternion, quaternion_to_matrix  # noqa: PLC0415 - as for arm
    from ..robots import POINTING_DOWN, RV2F  # noqa: PLC0415 - the arm loads only for the arm commands

    if args.quaternion is None:
        rotation = POINTING_DOWN
    else:
        try:
            rotation = quaternion_to_matrix(check_unit_quaternion(args.quaternion))
        except ValueError as error:
            raise InputError("--quaternion", "", f"{error} (got {args.quaternion})") from None
    pose = np.eye(4)
    pose[:3, :3], pose[:3, 3] = rotation, np.array(args.position) - rotation @ np.array(args.tool)
    solutions = RV2F().ik(pose)
    if not solutions:
        reachable = bool(RV2F().ik(pose, within_limits=False))
        why = "no solution inside the joint ranges" if reachable else "out of the arm's reach"
        orientation = ("that orientation" if args.quaternion is not None else
                       "the default orientation, the tool pointing down (--quaternion W X Y Z gives another)")
        raise InputError("position", "", f"{vector_text(args.position)} mm with {orientation}: {why}")
    unit = "deg" if args.degrees else "rad"
    if args.json:
        shown = [(np.degrees(q) if args.degrees else q).tolist() for q in solutions]
        print(json.dumps({"position_mm": list(args.position), "unit": unit, "solutions": shown}))
    else:
        tool = f" with the tool {vector_text(args.tool)} mm" if any(args.tool) else ""
        print(f"{counted(len(solutions), 'solution')} for the tool point {vector_text(args.position)} mm{tool}, "
              f"joint angles J1 to J6 in {unit}:")
        print(" ".join(f"{f'J{joint}':>11}" for joint in range(1, 7)))
        for q in solutions:
            angles = np.round(np.degrees(q) if args.degrees else q, 6) + 0.0  # + 0.0: no -0.000000 beside +0.000000
            print(" ".join(f"{angle:+11.6f}" for angle in angles))
    return 0


def _cmd_clearance(args):
    import numpy as np  # noqa: PLC0415 - as for the arm commands

    from ..geometry.clearance import path_clearance  # noqa: PLC0415 - numba kernels load only when needed

    scene = load_scene(args.scene)
    points = read_waypoints(args.path)
    waypoints = np.asarray(points, dtype=float)
    outside = np.flatnonzero(np.any((waypoints < scene.low) | (waypoints > scene.high), axis=1))
    report = {"scene": scene.name, "units": scene.units, **path_clearance(scene, points).as_dict(),
              "outside_bounds": len(outside)}
    if len(outside):  # clearance is measured all the same; a planner in this scene could not have gone there
        print(f"sds-ompl: warning: {args.path}: {counted(len(outside), 'waypoint')} outside the scene's bounds "
              f"{vector_text(scene.low)} .. {vector_text(scene.high)}; the first is waypoint {outside[0]}, at "
              f"{vector_text(waypoints[outside[0]])}", file=sys.stderr)
    if args.json:
        print(json.dumps(report))
    else:
        depth = report["max_penetration"]
        verdict = "collision-free" if report["collision_free"] else f"in collision, {depth:.6g} deep"
        print(
            f"{args.path}: {verdict}; min clearance {report['min_clearance']:.6g} {scene.units} on segment "
            f"{report['segment']} (obstacles[{report['obstacle']}])"
        )
    return 0 if report["collision_free"] else EXIT_NOT_EXACT


def _cmd_view(args):
    from ..viz.html import view_scene  # noqa: PLC0415 - plotly loads only for the commands that draw

    try:
        out = view_scene(args.scene, args.paths, arm=args.arm, out=args.out)
    except OSError as error:  # the reads say which input failed (InputError); this is the page's write
        raise InputError(args.out, "", f"cannot write the page: {error.strerror or error}") from None
    print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB; opens offline in a browser)")
    return 0


def _cmd_report(args):
    from ..viz.report import write_report  # noqa: PLC0415 - plotly loads only for the commands that draw

    out = Path(args.out) if args.out is not None else Path(args.results) / "report.html"
    try:
        written = write_report(args.results, out, scene_files=args.scenes or None,
                               warn=lambda line: print(f"sds-ompl: warning: {line}", file=sys.stderr))
    except OSError as error:  # as for view
        raise InputError(str(out), "", f"cannot write the page: {error.strerror or error}") from None
    print(f"wrote {written} ({written.stat().st_size / 1e6:.1f} MB; opens offline in a browser)")
    return 0


def _cmd_scene_random(args):
    from ..scene.random_scenes import write_random_scene  # noqa: PLC0415 - only this command writes scenes

    try:
        write_random_scene(args.out, args.seed, args.obstacles, args.name)
    except OSError as error:
        raise InputError(args.out, "", f"cannot write the scene: {error.strerror or error}") from None
    print(load_scene(args.out).summary())
    return 0


def _cmd_scene_world(args):
    from ..scene.mesh_worlds import mesh_world  # noqa: PLC0415 - only this command generates worlds

    _check_output_folder(args.out)
    try:
        scene_path = mesh_world(args.kind, args.seed, args.out)
    except OSError as error:
        raise InputError(args.out, "", f"cannot write the world: {error.strerror or error}") from None
    print(load_scene(scene_path).summary())
    return 0


def _cmd_scene_import(args):
    import yaml  # noqa: PLC0415

    from ..scene.importers import import_moveit_scene, import_ompl_app  # noqa: PLC0415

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


def _cmd_bench(args):
    from ..bench.folder import CampaignFolderError  # noqa: PLC0415 - as for plan
    from ..bench.harness import DEFAULT_PLANNERS, Campaign, CampaignError, run_campaign  # noqa: PLC0415 - as for plan
    from ..query import quiet_ompl  # noqa: PLC0415 - as for plan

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
            log=lambda line: print(line, file=sys.stderr), scheduler=args.scheduler, report=not args.no_report,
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
    print(f"wrote {args.out}/runs.csv, summary.csv, benchmark.db, logs/, paths/, plots/"
          + ("" if args.no_report else ", report.html"))
    return 0


def default_bench_scenes() -> list[Path]:
    """list of Path: the paper's scenes: the repository's ``scenes/`` in a clone, the working folder's, else the
    copies an installed package carries (``sds_ompl/scene/paper/``, held equal to ``scenes/paper_*.yaml``)."""
    package = Path(__file__).resolve().parents[1]
    for folder in (package.parent / "scenes", Path("scenes"), package / "scene" / "paper"):
        found = sorted(folder.glob("paper_*.yaml"))
        if found:
            return found
    raise InputError("scenes/", "", "no paper_*.yaml scenes found; name the scene files to benchmark")
