"""The ``sds-ompl`` command line.

Bad input (a scene, an option) ends with one line on stderr that names the
file and the field, and exit status 2; never a traceback.
"""

import argparse
import json
import sys

from .energy import EnergyParams, ObstacleEnergy
from .errors import SceneError
from .paths import straight_line
from .scene import load_scene

__all__ = ["main", "build_parser"]

EXIT_BAD_INPUT = 2


def _number(kind, minimum=None, strict=False, label="value"):
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{label} must be a {kind.__name__}, got {text!r}") from None
        if value != value or value in (float("inf"), float("-inf")):
            raise argparse.ArgumentTypeError(f"{label} must be finite, got {text!r}")
        if minimum is not None and (value <= minimum if strict else value < minimum):
            relation = ">" if strict else ">="
            raise argparse.ArgumentTypeError(f"{label} must be {relation} {minimum}, got {text}")
        return value

    return parse


def _add_energy_options(parser):
    parser.add_argument("--nodes", type=_number(int, 3, label="--nodes"), default=None,
                        help="path nodes of the straight line (default: the scene's, else 100)")
    parser.add_argument("--temperature", type=_number(float, 0, strict=True, label="--temperature"),
                        default=None, help="T of eqs. (3) and (5) (default 0.2)")
    parser.add_argument("--collision-weight", type=_number(float, 0, label="--collision-weight"),
                        default=None, help="w_c in E = L + w_c * C (default 0.25)")


def _energy_params(scene, args):
    return EnergyParams.for_scene(
        scene, nodes=args.nodes, temperature=args.temperature, collision_weight=args.collision_weight
    )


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
    energy = ObstacleEnergy.from_scene(scene, params).evaluate(straight_line(scene.start, scene.goal, params.nodes))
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


def build_parser():
    """argparse.ArgumentParser: the whole command line."""
    parser = argparse.ArgumentParser(prog="sds-ompl", description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    scene = commands.add_parser("scene", help="scene files")
    scene_commands = scene.add_subparsers(dest="scene_command", required=True, metavar="SUBCOMMAND")
    check = scene_commands.add_parser("check", help="validate scene files and print a summary line each")
    check.add_argument("files", nargs="+", metavar="FILE")
    check.set_defaults(handler=_cmd_scene_check)

    energy = commands.add_parser("energy", help="energy of the straight start-goal line (eqs. 1-7)")
    energy.add_argument("file", metavar="FILE")
    energy.add_argument("--json", action="store_true", help="print one JSON object")
    _add_energy_options(energy)
    energy.set_defaults(handler=_cmd_energy)
    return parser


def main(argv=None):
    """Run the command line; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        return args.handler(args)
    except SceneError as error:
        print(f"sds-ompl: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
