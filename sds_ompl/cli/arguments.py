"""The command line's exit statuses, limits and argument validators: what counts as bad input, said in one line."""

import argparse
import os
import re
from pathlib import Path

from ..errors import InputError
from ..scene import scene_schema

__all__: list[str] = []  # the command line's own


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
    from ..robots.melfa import PROGRAM_NAME  # noqa: PLC0415 - the arm loads only for arm commands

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


def _planner_names(text, option, single=False):
    """The registry names in a comma-separated option (OMPL's spellings too: ``RRTConnect``); bad names are an
    input error naming the option and suggesting the closest names."""
    from ..planners.registry import resolve_planner_name  # noqa: PLC0415 - OMPL loads only for the commands that need it

    names = [name.strip() for name in text.split(",")]
    if any(not name for name in names):
        raise InputError(option, "", f"an empty planner name in {text!r}; give names separated by single commas")
    if single and len(names) != 1:
        raise InputError(option, "", f"expected one planner name, got {len(names)}: {text}")
    resolved = []
    for name in names:
        try:
            resolved.append(resolve_planner_name(name))
        except ValueError as error:
            raise InputError(option, "", str(error)) from None
    return resolved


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


class _OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, like the commands' own (``--help`` shows the usage)."""

    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see {self.prog} --help)\n")
