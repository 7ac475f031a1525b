"""Can the arm follow a tool path?  Inverse kinematics along it, joint ranges, joint steps, link clearance, time.

The path is the tool point's path in the robot's base frame (mm).  It is sampled every ``resolution`` mm;
at each sample the flange must hold the tool point there with a fixed orientation.  One IK branch is chosen
at the start (the solution nearest the zero pose, or nearest ``start_q``) and followed: each sample takes the
solution nearest the previous joint angles, so a branch flip shows as a large joint step, which fails the
check.  Each of the maker's seven links is measured against every obstacle as the convex pieces that hold its
mesh (:mod:`sds_ompl.robots.link_model`; coal's GJK and EPA), the tool as a capsule with the exact closed forms
of :mod:`sds_ompl.geometry.clearance`; the link pairs that the maker's SRDF does not call never-colliding, and
the tool against the links it can reach, are measured against each other the same way.  The samples are
timed rest to rest under the maker's joint velocity and acceleration limits (:mod:`sds_ompl.robots.timing`).
The result keeps the tool, its radius and the orientation it was checked with, so that a program written
from it (:func:`sds_ompl.robots.melfa.melfa_program`) carries the same tool.
"""

import csv
import io
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core.paths import check_points
from ..geometry.clearance import ClearanceWorld, segment_distances
from ..geometry.obstacle_geometry import ObstacleGeometry
from ..geometry.transforms import check_unit_quaternion, quaternion_to_matrix
from ..wording import vector_text
from .rv2f import POINTING_DOWN, RV2F
from .timing import timed_path

__all__ = [
    "ArmCheck", "check_path", "check_scene_path", "robot_for_scene", "densify", "link_clearances",
    "nearest_link_clearance", "MAX_JOINT_STEP", "ROBOTS",
]

#: Largest joint change (rad) between neighbouring samples that counts as following one branch.
MAX_JOINT_STEP = 0.2


@dataclass
class ArmCheck:
    """The result of :func:`check_path`.

    Attributes
    ----------
    feasible : bool
        Reachable, inside the ranges, no branch flip, no link (or tool) collision and no self-collision along
        the whole path.
    reachable : bool
        Every sample has an IK solution (ranges aside).
    within_limits : bool
        Every sample has one inside the joint ranges.
    max_joint_step_rad : float
        Largest change of any joint between neighbouring samples.
    min_link_clearance : float
        Smallest distance (mm) between any link (or the tool) and any obstacle (negative:
        penetration).
    link_collision : bool
    min_self_clearance : float
        Smallest gap (mm) between two links that the maker's SRDF does not call never-colliding, or the
        tool and a link it can reach (:meth:`sds_ompl.robots.rv2f.RV2F.self_collision_pairs`; negative:
        they overlap).
    self_collision : bool
    traversal_time_s : float
        Time of the samples' motion, rest to rest, under the joints' velocity and acceleration limits
        (:func:`sds_ompl.robots.timing.timed_path` with ``robot.limits``).
    first_failure_at : float or None
        Arc length (mm) along the path of the first failing sample.
    reason : str
        Why it is not feasible (empty when it is).
    arc, points, joints, times, velocities : arrays
        Per sample: arc length (k,), tool point (k, 3), joint angles (k, 6), time (k,), joint velocity
        (k, 6); samples after a reach or range failure are left out.
    tool : (3,) float
        The tool point in the flange frame (mm) the path was checked with.
    orientation : (3, 3) float
        The ``tool2base`` rotation held along the path.
    tool_radius : float
        The radius (mm) of the tool's capsule.
    """

    feasible: bool
    reachable: bool
    within_limits: bool
    max_joint_step_rad: float
    min_link_clearance: float
    link_collision: bool
    min_self_clearance: float
    self_collision: bool
    traversal_time_s: float
    first_failure_at: float | None
    reason: str
    arc: NDArray[np.float64] = field(repr=False)
    points: NDArray[np.float64] = field(repr=False)
    joints: NDArray[np.float64] = field(repr=False)
    times: NDArray[np.float64] = field(repr=False)
    velocities: NDArray[np.float64] = field(repr=False, default_factory=lambda: np.zeros((0, 6)))
    tool: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    orientation: NDArray[np.float64] = field(default_factory=lambda: POINTING_DOWN.copy())
    tool_radius: float = 0.0


    def as_dict(self) -> dict:
        """dict: the JSON fields (the ``arm`` object of ``sds-ompl plan --check-arm --json``)."""
        return {
            "feasible": bool(self.feasible), "reachable": bool(self.reachable),
            "within_limits": bool(self.within_limits), "max_joint_step_rad": float(self.max_joint_step_rad),
            # None without obstacles (an infinite distance is not JSON)
            "min_link_clearance": float(self.min_link_clearance) if np.isfinite(self.min_link_clearance) else None,
            "link_collision": bool(self.link_collision),
            "min_self_clearance": float(self.min_self_clearance) if np.isfinite(self.min_self_clearance) else None,
            "self_collision": bool(self.self_collision),
            "traversal_time_s": float(self.traversal_time_s) if np.isfinite(self.traversal_time_s) else None,
            "first_failure_at": None if self.first_failure_at is None else float(self.first_failure_at),
            "reason": self.reason, "samples": int(len(self.arc)),
            "tool": [float(value) for value in self.tool], "tool_radius": float(self.tool_radius),
            "orientation": np.asarray(self.orientation, dtype=float).tolist(),
        }

    def trajectory_csv(self) -> str:
        """str: the joint trajectory as CSV with header ``t,q1,...,q6,v1,...,v6`` (s, rad, rad/s)."""
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(["t", *(f"q{k}" for k in range(1, 7)), *(f"v{k}" for k in range(1, 7))])
        writer.writerows([[repr(float(t)), *map(repr, map(float, q)), *map(repr, map(float, v))]
                          for t, q, v in zip(self.times, self.joints, self.velocities)])
        return buffer.getvalue()


def densify(path: ArrayLike, resolution: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Samples of a polyline at most ``resolution`` apart, every waypoint included.

    Returns
    -------
    points : (k, 3) float
    arc : (k,) float
        Arc length of each sample from the start.
    """
    path = check_points(path)
    if not resolution > 0:
        raise ValueError(f"resolution must be > 0, got {resolution}")
    points, arc, travelled = [path[0]], [0.0], 0.0
    for first, second in zip(path[:-1], path[1:]):
        length = float(np.linalg.norm(second - first))
        count = max(1, int(np.ceil(length / resolution)))
        for step in range(1, count + 1):
            points.append(first + (second - first) * step / count)
            arc.append(travelled + length * step / count)
        travelled += length
    return np.array(points), np.array(arc)


def _obstacle_geometry(obstacles) -> ObstacleGeometry:
    """The obstacle geometry of a scene, an ObstacleGeometry or a sequence of shapes."""
    if isinstance(obstacles, ClearanceWorld):
        raise TypeError("the arm's links need the obstacles' shapes: pass the scene or its ObstacleGeometry "
                        "(scene.geometry), not a ClearanceWorld")
    geometry = getattr(obstacles, "geometry", None)
    if geometry is None:
        geometry = obstacles if isinstance(obstacles, ObstacleGeometry) else ObstacleGeometry(obstacles)
    return geometry


def link_clearances(
    robot: RV2F, obstacles, q: ArrayLike, tool: ArrayLike | None = None, tool_radius: float = 0.0,
    near_first: bool = False,
) -> NDArray[np.float64]:
    """Distance (mm) from each of the maker's links (and the tool's capsule) to the nearest obstacle.

    Parameters
    ----------
    robot : RV2F
    obstacles : Scene, ObstacleGeometry or sequence of shapes
    q : (..., 6) float
    tool : (3,) float or None
        The tool point in the flange frame (mm); with it, a capsule from the flange to the tool point, of
        ``tool_radius``, is measured too (so the tool point itself is).
    tool_radius : float
    near_first : bool
        Measure the links exactly only where a link may touch an obstacle, and for the smallest distance;
        the other entries are lower bounds (the distance from the link's hull; see
        :func:`sds_ompl.robots.link_model.evaluate_near_first`).  The path check uses it.

    Returns
    -------
    clearances : (..., 7) or (..., 8) float
        One column per link of ``robot.link_names`` (then the tool); each is the distance from the link's
        convex pieces, which hold its mesh, so never more than the real link's; negative: the deepest
        penetration.
    """
    geometry = _obstacle_geometry(obstacles)
    q = np.asarray(q, dtype=float)
    flat = q.reshape(-1, 6)
    poses = robot.link_poses(flat)
    distances = robot.geometry.obstacle_distances(poses, geometry.coal, near_first=near_first)
    if tool is not None:
        flange = poses[:, -1]
        tip = np.einsum("kij,j->ki", flange[:, :3, :3], np.asarray(tool, dtype=float)) + flange[:, :3, 3]
        tool_distances = segment_distances(geometry.clearance, flange[:, :3, 3], tip) - tool_radius
        distances = np.column_stack([distances, tool_distances])
    return distances.reshape(*q.shape[:-1], distances.shape[-1])


def nearest_link_clearance(robot: RV2F, obstacles, q: ArrayLike) -> NDArray[np.float64]:
    """(...,) float: the smallest of :func:`link_clearances` (mm) of each configuration ``q`` (..., 6), measured
    exactly only for the links whose hull could be nearest (the joint-space checker and energy use it)."""
    geometry = _obstacle_geometry(obstacles)
    q = np.asarray(q, dtype=float)
    nearest = robot.geometry.nearest_obstacle_distance(robot.link_poses(q.reshape(-1, 6)), geometry.coal)
    return nearest.reshape(q.shape[:-1])


def _rotation(orientation: ArrayLike) -> NDArray[np.float64]:
    """A ``(3, 3)`` rotation from a matrix or a unit quaternion (w, x, y, z); refuses anything else."""
    orientation = np.asarray(orientation, dtype=float)
    if orientation.shape == (4,):
        try:
            orientation = quaternion_to_matrix(check_unit_quaternion(orientation))
        except ValueError as error:
            raise ValueError(f"orientation {error}") from None
    if orientation.shape != (3, 3) or not np.allclose(orientation @ orientation.T, np.eye(3), atol=1e-9) or \
            np.linalg.det(orientation) < 0:
        raise ValueError("orientation must be a (3, 3) rotation matrix or a unit quaternion (w, x, y, z)")
    return orientation


def _jump_reason(robot, pose, previous, joint, step, arc, max_joint_step):
    """Why the nearest solution jumps: the branch followed leaves a joint's range, or the branches meet."""
    unlimited = robot.ik(pose, within_limits=False)
    turn = 2 * np.pi
    for solution in unlimited:
        difference = (solution - previous + np.pi) % turn - np.pi  # each joint's nearest way round
        if np.max(np.abs(difference)) <= max_joint_step:
            beyond = previous + difference
            outside = np.flatnonzero((beyond < robot.lower) | (beyond > robot.upper))
            if len(outside):
                names = ", ".join(f"J{k + 1}" for k in outside)
                return (f"the branch followed leaves the range of {names} at arc length {arc:.1f} "
                        f"(the nearest solution inside the ranges is {step:.3f} rad away, J{joint + 1})")
    return f"J{joint + 1} jumps {step:.3f} rad between neighbouring samples (a branch flip) at arc length {arc:.1f}"


def check_path(
    robot: RV2F,
    scene_or_obstacles,
    path: ArrayLike,
    orientation: ArrayLike = POINTING_DOWN,
    tool: ArrayLike = (0.0, 0.0, 0.0),
    resolution: float = 2.0,
    max_joint_step: float = MAX_JOINT_STEP,
    start_q: ArrayLike | None = None,
    tool_radius: float = 0.0,
) -> ArmCheck:
    """Check that ``robot`` can follow a tool path among a scene's obstacles (see the module text).

    Parameters
    ----------
    robot : RV2F
    scene_or_obstacles : Scene, ObstacleGeometry or sequence of shapes
        In the robot's base frame, mm.
    path : (m, 3) float
        The tool point's waypoints (mm).
    orientation : (3, 3) or (4,) float
        ``tool2base`` rotation held along the path, as a matrix or a unit quaternion (w, x, y, z)
        (default: pointing down).
    tool : (3,) float
        The tool point in the flange frame (mm); the flange itself by default.  The tool is measured
        against the obstacles as a capsule of ``tool_radius`` from the flange to the tool point (so the
        tool point itself is checked).
    resolution : float
        Largest distance (mm) between samples.
    max_joint_step : float
        Largest joint change (rad) between samples before it counts as a branch flip.
    start_q : (6,) float or None
        Joint angles to start nearest to; default the zero pose.
    tool_radius : float
        Radius (mm) of the tool's capsule (default 0: a line).

    Returns
    -------
    check : ArmCheck

    Notes
    -----
    Only the links and the tool are checked against the obstacles: the scene's bounds and the floor are
    not obstacles.  Failures are located at the first failing sample, so to ``resolution``.
    """
    orientation, tool = _rotation(orientation), np.asarray(tool, dtype=float)
    if check_points(path).shape[0] < 1:
        raise ValueError("the path has no waypoints")
    points, arc = densify(path, resolution)
    world = _obstacle_geometry(scene_or_obstacles)
    reference = np.zeros(6) if start_q is None else np.asarray(start_q, dtype=float)
    solved: list[NDArray[np.float64]] = []
    reason, failure, reachable, within = "", None, True, True
    max_step = 0.0
    for index, point in enumerate(points):
        pose = np.eye(4)
        pose[:3, :3], pose[:3, 3] = orientation, point - orientation @ tool
        solutions = robot.ik(pose)
        if not solutions:
            if robot.ik(pose, within_limits=False):
                within = False
                reason = f"no inverse kinematics solution inside the joint ranges at {vector_text(point)}"
            else:
                reachable, within = False, False
                reason = f"the tool point {vector_text(point)} is out of the arm's reach"
            failure = float(arc[index])
            break
        previous = solved[-1] if solved else reference
        steps = [np.max(np.abs(solution - previous)) for solution in solutions]
        chosen = solutions[int(np.argmin(steps))]
        if solved:
            step = float(np.max(np.abs(chosen - previous)))
            max_step = max(max_step, step)
            if step > max_joint_step and failure is None:
                joint = int(np.argmax(np.abs(chosen - previous)))
                reason = _jump_reason(robot, pose, previous, joint, step, arc[index], max_joint_step)
                failure = float(arc[index])
        solved.append(chosen)
    joints = np.array(solved).reshape(-1, 6)
    kept = len(joints)
    clearances = link_clearances(robot, world, joints, tool, tool_radius, near_first=True) if kept else \
        np.zeros((0, 8))
    per_sample = clearances.min(axis=1) if clearances.size else np.full(kept, np.inf)
    min_clearance = float(per_sample.min()) if kept else float("nan")
    colliding = np.flatnonzero(per_sample <= 0.0)
    if len(colliding):
        first = int(colliding[0])
        if failure is None or arc[first] < failure:
            link = (*robot.link_names, "tool")[int(np.argmin(clearances[first]))]
            reason = f"the {link} collides with an obstacle ({per_sample[first]:.2f} mm) at arc length {arc[first]:.1f}"
            failure = float(arc[first])
    pairs = robot.self_collision_pairs(tool=bool(np.linalg.norm(tool) > 0))
    gaps = robot.self_clearances(joints, tool, tool_radius, near_first=True) if kept else np.zeros((0, len(pairs)))
    self_colliding = np.flatnonzero(gaps.min(axis=1) <= 0.0) if kept else np.zeros(0, dtype=int)
    if len(self_colliding):
        first = int(self_colliding[0])
        if failure is None or arc[first] < failure:
            one, other = pairs[int(np.argmin(gaps[first]))]
            reason = (f"self-collision: the {other} meets the {one} "
                      f"({gaps[first].min():.2f} mm) at arc length {arc[first]:.1f}")
            failure = float(arc[first])
    timed = timed_path(joints, robot.limits)
    return ArmCheck(
        feasible=failure is None, reachable=reachable, within_limits=within, max_joint_step_rad=max_step,
        min_link_clearance=min_clearance, link_collision=bool(len(colliding)),
        min_self_clearance=float(gaps.min()) if kept else float("nan"), self_collision=bool(len(self_colliding)),
        traversal_time_s=timed.duration if kept else float("nan"), first_failure_at=failure, reason=reason,
        arc=arc[:kept], points=points[:kept], joints=joints, times=timed.times, velocities=timed.velocities,
        tool=tool, orientation=orientation, tool_radius=float(tool_radius),
    )


ROBOTS = {"rv2f": RV2F}


def robot_for_scene(scene) -> RV2F:
    """The arm a scene's ``robot`` block names.

    Raises
    ------
    ValueError
        When the scene has no robot block.
    """
    block = getattr(scene, "robot", None)
    if block is None:
        raise ValueError(f"{scene.source}: the scene has no robot block")
    return ROBOTS[block["model"]]()


def check_scene_path(scene, path: ArrayLike, resolution: float = 2.0) -> ArmCheck:
    """:func:`check_path` with the arm, tool and orientation of a scene's ``robot`` block."""
    robot = robot_for_scene(scene)
    block = scene.robot
    return check_path(robot, scene, path, orientation=block["orientation"], tool=block["tool"], resolution=resolution,
                      tool_radius=block.get("tool_radius", 0.0))
