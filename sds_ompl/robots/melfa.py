"""A checked tool path as a MELFA-BASIC V program text, for the maker's simulator.

The program was generated and checked by this package, never run on a controller.  It sets the tool the
path was checked with (``TOOL``, from the check itself), moves to the first sample in joint interpolation (a
joint position, which needs no structure flags), then through the position list in linear interpolation
(``MVS``) at one speed (``SPD``, mm/s) that no segment's joints exceed at the maker's velocity limits (the
controller's own ramps do the accelerating; the check's timing, :mod:`sds_ompl.robots.timing`, gives the
rest-to-rest time under both limits).  Positions are ``(X, Y, Z, A, B, C)`` in mm and degrees, ``A, B, C``
the fixed-axis rotations about x, y, z (``Rz(C) Ry(B) Rx(A)``), unwrapped along the path so that an angle
near 180 degrees does not flip to -180 between positions; the structure flag
``FL1`` is this package's reading of RIGHT/LEFT (J1 facing the wrist centre or turned away), ABOVE/BELOW
(the elbow above or below the line from J2 to the wrist centre) and NONFLIP/FLIP (J5 positive or not), bits
4, 2 and 1; ``FL2`` is 0.  Check the flags in the simulator before running the program on an arm.
"""

import re

import numpy as np

from ..wording import vector_text
from .check import ArmCheck
from .rv2f import RV2F

__all__ = ["melfa_program", "rotation_to_abc", "cruise_speed", "PROGRAM_NAME"]


def rotation_to_abc(rotation) -> tuple[float, float, float]:
    """(A, B, C) in degrees with ``rotation = Rz(C) Ry(B) Rx(A)``."""
    rotation = np.asarray(rotation, dtype=float)
    b = np.arctan2(-rotation[2, 0], np.hypot(rotation[0, 0], rotation[1, 0]))
    if abs(np.cos(b)) < 1e-9:  # gimbal lock: only A - C (or A + C) is fixed
        a, c = np.arctan2(rotation[0, 1], rotation[1, 1]) * np.sign(-rotation[2, 0]), 0.0
    else:
        a, c = np.arctan2(rotation[2, 1], rotation[2, 2]), np.arctan2(rotation[1, 0], rotation[0, 0])
    return float(np.degrees(a)), float(np.degrees(b)), float(np.degrees(c))


def _structure_flag(robot, q):
    frames = robot.link_frames(q)
    wrist = frames[4, :3, 3]
    facing = np.array([np.cos(q[0]), np.sin(q[0])]) @ wrist[:2] >= 0.0
    shoulder, elbow = frames[1, :3, 3], frames[2, :3, 3]
    line = wrist - shoulder
    side = np.cross(line, elbow - shoulder) @ frames[1, :3, 1]  # elbow's side of the J2-wrist line, along J2
    above = side <= 0.0
    nonflip = q[4] > 0.0
    return 4 * int(facing) + 2 * int(above) + int(nonflip)


def cruise_speed(robot: RV2F, check: ArmCheck) -> float:
    """float: the highest constant tool speed (mm/s) along the checked samples at which no joint exceeds its
    maximum speed on any segment."""
    tool_steps = np.linalg.norm(np.diff(check.points, axis=0), axis=1)
    joint_steps = np.abs(np.diff(check.joints, axis=0))
    with np.errstate(divide="ignore", invalid="ignore"):
        # a segment's joints keep their limits at tool speed s when s * joint_step / tool_step <= max_speed
        per_segment = np.where(joint_steps > 0, robot.max_speed * tool_steps[:, None] / joint_steps, np.inf)
    moving = tool_steps > 0
    return float(per_segment[moving].min()) if moving.any() else 0.0


#: What a program name may be: it goes into a comment line, which a line break would end.
PROGRAM_NAME = r"[ -~]{1,64}"


def melfa_program(robot: RV2F, check: ArmCheck, tool=None, name: str = "SDS", every: int = 5) -> str:
    """MELFA-BASIC V text that follows a feasible checked path (see the module text).

    Parameters
    ----------
    robot : RV2F
    check : ArmCheck
        A feasible :func:`~sds_ompl.robots.check_path` result; its tool is the program's.
    tool : (3,) float or None
        The tool point in the flange frame (mm), only to assert that it is the one the path was checked
        with: another tool would move along a path that was not checked for it.
    name : str
        Used in the comments: printable characters only, no line break (:data:`PROGRAM_NAME`).
    every : int
        Keep every ``every``-th sample (and the last) as a position.

    Raises
    ------
    ValueError
        When the check is not feasible, ``tool`` is not the check's, or ``name`` would break the comment.
    """
    if not re.fullmatch(PROGRAM_NAME, name):
        raise ValueError(f"the program name must be 1 to 64 printable characters, no line break, got {name!r}")
    if not check.feasible:
        raise ValueError(f"the path is not feasible for the arm ({check.reason}); no program is written")
    checked_tool = np.asarray(check.tool, dtype=float)
    if tool is not None and not np.allclose(np.asarray(tool, dtype=float), checked_tool, rtol=0.0, atol=1e-9):
        raise ValueError(f"the path was checked with the tool {vector_text(checked_tool)} mm, not "
                         f"{vector_text(np.asarray(tool, dtype=float))}: check it with the tool the program will carry")
    keep = sorted(set(range(0, len(check.joints), max(1, int(every)))) | {len(check.joints) - 1})
    length = float(check.arc[-1])
    speed = cruise_speed(robot, check)
    angles = np.array([rotation_to_abc(robot.fk(check.joints[index])[:3, :3]) for index in keep])
    angles = np.degrees(np.unwrap(np.radians(angles), axis=0))  # no flip between +180 and -180
    lines = [
        f"' {name}: generated by sds_ompl and checked against its RV-2F-D model, not run on a controller.",
        f"' {len(keep)} positions along {length:.1f} mm; at most {speed:.0f} mm/s keeps every joint under its "
        f"maximum speed; {check.traversal_time_s:.3f} s rest to rest under the velocity and acceleration limits.",
        "' Check the structure flags in the simulator first (see sds_ompl.robots.melfa).",
        "TOOL (" + ",".join(f"{value:+.3f}" for value in (*checked_tool, 0.0, 0.0, 0.0)) + ")",
        "J1 = (" + ",".join(f"{angle:+.3f}" for angle in np.degrees(check.joints[0])) + ")",
        "MOV J1",
        f"SPD {max(1, int(np.floor(speed)))}",
    ]
    lines.extend(f"MVS P{number}" for number in range(1, len(keep) + 1))
    lines.append("END")
    for number, (index, (a, b, c)) in enumerate(zip(keep, angles), start=1):
        point = check.points[index]
        flag = _structure_flag(robot, check.joints[index])
        lines.append(f"P{number} = ({point[0]:+.3f},{point[1]:+.3f},{point[2]:+.3f},{a:+.3f},{b:+.3f},{c:+.3f})"
                     f"({flag},0)")
    return "\n".join(lines) + "\n"
