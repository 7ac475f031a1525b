"""The Mitsubishi RV-2F-D arm as data: joint chain, ranges, speeds, link capsules; forward and inverse kinematics.

The joint chain, ranges and maximum speeds are the maker's ROS 2 description (``rv2fr_macro.xacro``): every
joint origin has zero rotation, the zero pose points the arm straight up, and lengths are in millimetres:

======  ===========================  ====  ===============  ===============
joint   origin from the previous     axis  range (deg)      max speed (deg/s)
======  ===========================  ====  ===============  ===============
J1      (0, 0, 0)                    z     -240 .. 240      300
J2      (0, 0, 295)                  y     -120 .. 120      150
J3      (0, 0, 230)                  y     0 .. 160         300
J4      (-50, 0, 0)                  z     -200 .. 200      450
J5      (0, 0, 270)                  y     -120 .. 120      450
J6      (0, 0, 70), the flange       z     -360 .. 360      720
======  ===========================  ====  ===============  ===============

J4, J5 and J6 meet in the J5 origin (a spherical wrist), so the inverse kinematics is closed form: the wrist
centre fixes J1 (two shoulder branches) and J2, J3 (two elbow branches); the wrist's rotation is a z-y-z
Euler triple (two wrist branches); J1, J4 and J6 have ranges wider than a turn, so each branch can appear
once more shifted by a full turn.

The links' outline is the maker's: its seven STL meshes (``maker/meshes``, Apache 2.0, see ``maker/SOURCE.md``),
as convex pieces that hold every point of them (:mod:`sds_ompl.robots.link_model`).  Each mesh is in its
link's frame: the base in the base frame, the shoulder in J1's, the upper arm in J2's, and so on to the hand
flange in J6's (:meth:`RV2F.link_poses`).
"""

import itertools
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .link_model import MAKER_MESH_LINKS, ArmGeometry, tool_piece
from .timing import MAKER_LIMITS

__all__ = ["Joint", "RV2F", "POINTING_DOWN", "rotation_y", "rotation_z", "NEVER_COLLIDING", "SELF_COLLISION_PAIRS",
           "TOOL_COLLISION_LINKS", "MAKER_MESH_LINKS"]

_TURN = 2 * np.pi
#: The maker's URDF, its mesh paths made relative to it (``maker/SOURCE.md``).
URDF_FILE = "maker/rv2fr.urdf"

#: The flange pointing straight down: its z axis along the base's -z (a half turn about the base x axis).
POINTING_DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])


@dataclass(frozen=True)
class Joint:
    """One revolute joint of the chain.

    Attributes
    ----------
    name : str
    origin : (3,) float
        From the previous joint's frame (mm), no rotation.
    axis : {"y", "z"}
    lower, upper : float
        Range (rad).
    max_speed : float
        rad/s.
    """

    name: str
    origin: tuple
    axis: str
    lower: float
    upper: float
    max_speed: float


def _degrees(*values):
    return tuple(float(np.radians(value)) for value in values)


_JOINTS = (
    Joint("J1", (0.0, 0.0, 0.0), "z", *_degrees(-240, 240, 300)),
    Joint("J2", (0.0, 0.0, 295.0), "y", *_degrees(-120, 120, 150)),
    Joint("J3", (0.0, 0.0, 230.0), "y", *_degrees(0, 160, 300)),
    Joint("J4", (-50.0, 0.0, 0.0), "z", *_degrees(-200, 200, 450)),
    Joint("J5", (0.0, 0.0, 270.0), "y", *_degrees(-120, 120, 450)),
    Joint("J6", (0.0, 0.0, 70.0), "z", *_degrees(-360, 360, 720)),
)

def _never_colliding(srdf_text):
    """The SRDF's ``disable_collisions`` pairs, as frozensets of link names without the ``rv2fr_`` prefix."""
    root = ElementTree.fromstring(srdf_text)
    return {frozenset(element.get(side).removeprefix("rv2fr_") for side in ("link1", "link2"))
            for element in root.iter("disable_collisions")}


def _self_collision_pairs(never):
    """Index pairs of :data:`MAKER_MESH_LINKS` that the SRDF does not call never-colliding."""
    return tuple((i, j) for i, j in itertools.combinations(range(len(MAKER_MESH_LINKS)), 2)
                 if frozenset((MAKER_MESH_LINKS[i], MAKER_MESH_LINKS[j])) not in never)


#: Pairs of the maker's links that its SRDF says never collide (``sds_ompl/robots/maker/rv2fr.srdf``).
NEVER_COLLIDING = _never_colliding(resources.files(__package__).joinpath("maker/rv2fr.srdf").read_text())
#: Index pairs of the links (:data:`MAKER_MESH_LINKS`) checked against each other (:meth:`RV2F.self_clearances`).
SELF_COLLISION_PAIRS = _self_collision_pairs(NEVER_COLLIDING)
#: The links a tool on the flange is checked against: all but the wrist and the flange it is mounted on.
TOOL_COLLISION_LINKS = tuple(index for index, name in enumerate(MAKER_MESH_LINKS)
                             if name not in ("wrist", "hand_flange"))


def rotation_z(angles: ArrayLike) -> NDArray[np.float64]:
    """(..., 3, 3) float: rotations about z by ``angles`` (rad)."""
    angles = np.asarray(angles, dtype=float)
    c, s = np.cos(angles), np.sin(angles)
    zero, one = np.zeros_like(angles), np.ones_like(angles)
    return np.stack([np.stack([c, -s, zero], -1), np.stack([s, c, zero], -1), np.stack([zero, zero, one], -1)], -2)


def rotation_y(angles: ArrayLike) -> NDArray[np.float64]:
    """(..., 3, 3) float: rotations about y by ``angles`` (rad)."""
    angles = np.asarray(angles, dtype=float)
    c, s = np.cos(angles), np.sin(angles)
    zero, one = np.zeros_like(angles), np.ones_like(angles)
    return np.stack([np.stack([c, zero, s], -1), np.stack([zero, one, zero], -1), np.stack([-s, zero, c], -1)], -2)


_ROTATIONS = {"y": rotation_y, "z": rotation_z}


class RV2F:
    """The RV-2F-D arm (see the module text for the data and where it comes from).

    Attributes
    ----------
    joints : tuple of Joint
    lower, upper, max_speed : (6,) float
    limits : sds_ompl.robots.timing.JointLimits
        The maker's velocity (``max_speed`` again) and acceleration limits, from its ``joint_limits.yaml``.
    link_names : tuple of str
        The maker's seven links, base to flange (:data:`MAKER_MESH_LINKS`).
    geometry : sds_ompl.robots.link_model.ArmGeometry
        Their convex pieces (loaded on first use).
    """

    name = "rv2f"
    link_names = MAKER_MESH_LINKS

    def __init__(self) -> None:
        self.joints = _JOINTS
        self.lower = np.array([joint.lower for joint in _JOINTS])
        self.upper = np.array([joint.upper for joint in _JOINTS])
        self.max_speed = np.array([joint.max_speed for joint in _JOINTS])
        self.limits = MAKER_LIMITS
        self._bounds = ((self.lower - 1e-9).tolist(), (self.upper + 1e-9).tolist())

    @property
    def geometry(self) -> ArmGeometry:
        return ArmGeometry.shipped()

    # -- kinematics --------------------------------------------------------------------------------------

    def link_frames(self, q: ArrayLike) -> NDArray[np.float64]:
        """Joint frames in the base frame.

        Parameters
        ----------
        q : (..., 6) float
            Joint angles (rad).

        Returns
        -------
        frames : (..., 6, 4, 4) float
            ``joint2base`` of J1 .. J6 (J6's frame is the flange), each after its own rotation.
        """
        q = np.asarray(q, dtype=float)
        if q.shape[-1] != 6:
            raise ValueError(f"q must have 6 joint angles in its last axis, got shape {q.shape}")
        frame = np.broadcast_to(np.eye(4), (*q.shape[:-1], 4, 4)).copy()
        frames = []
        for index, joint in enumerate(self.joints):
            step = np.broadcast_to(np.eye(4), frame.shape).copy()
            step[..., :3, :3] = _ROTATIONS[joint.axis](q[..., index])
            step[..., :3, 3] = joint.origin
            frame = frame @ step
            frames.append(frame)
        return np.stack(frames, axis=-3)

    def fk(self, q: ArrayLike) -> NDArray[np.float64]:
        """(..., 4, 4) float: ``flange2base`` for joint angles ``q`` (..., 6) (rad); lengths in mm."""
        return self.link_frames(q)[..., -1, :, :]

    def outside_limits(self, q: ArrayLike, tolerance: float = 1e-9) -> NDArray[np.bool_]:
        """(..., 6) bool: which joint angles lie outside their ranges (rad)."""
        q = np.asarray(q, dtype=float)
        return (q < self.lower - tolerance) | (q > self.upper + tolerance)

    def within_limits(self, q: ArrayLike, tolerance: float = 1e-9) -> NDArray[np.bool_]:
        """(...,) bool: every joint angle inside its range (rad)."""
        return ~np.any(self.outside_limits(q, tolerance), axis=-1)

    def ik(self, pose: ArrayLike, within_limits: bool = True) -> list:
        """Every closed-form solution for a flange pose.

        Parameters
        ----------
        pose : (4, 4) float
            ``flange2base`` (mm).
        within_limits : bool
            Keep only solutions inside the joint ranges (with each branch's full-turn copies that fit).

        Returns
        -------
        solutions : list of (6,) float
            Empty when the pose is out of reach.
        """
        pose = np.asarray(pose, dtype=float)
        if pose.shape != (4, 4) or not np.all(np.isfinite(pose)):
            raise ValueError(f"pose must be a finite (4, 4) flange2base transform, got shape {pose.shape}")
        rotation, position = pose[:3, :3], pose[:3, 3]
        if not np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-9) or np.linalg.det(rotation) < 0:
            raise ValueError("the pose's rotation part is not a rotation matrix")
        wrist = position - self.joints[5].origin[2] * rotation[:, 2]
        shoulder_height = self.joints[1].origin[2]
        upper, (offset, _, forearm) = self.joints[2].origin[2], np.add(self.joints[3].origin, self.joints[4].origin)
        reach = np.hypot(offset, forearm)
        phi = np.arctan2(-offset, forearm)  # u_z = -offset sin q3 + forearm cos q3 = reach cos(q3 - phi)
        radial = np.hypot(wrist[0], wrist[1])
        base_angle = np.arctan2(wrist[1], wrist[0]) if radial > 1e-12 else 0.0
        solutions = []
        for q1, x in ((base_angle, radial), (base_angle + np.pi, -radial)):
            dx, dz = x, wrist[2] - shoulder_height
            cosine = (dx * dx + dz * dz - upper * upper - reach * reach) / (2.0 * upper * reach)
            if abs(cosine) > 1.0 + 1e-12:
                continue
            spread = np.arccos(np.clip(cosine, -1.0, 1.0))
            for q3 in {phi + spread, phi - spread}:
                ux = offset * np.cos(q3) + forearm * np.sin(q3)
                uz = -offset * np.sin(q3) + forearm * np.cos(q3)
                q2 = np.arctan2(dx, dz) - np.arctan2(ux, upper + uz)
                arm = _rz(q1) @ _ry(q2 + q3)
                for q4, q5, q6 in _zyz(arm.T @ rotation):
                    solutions.append(_wrap(np.array([q1, q2, q3, q4, q5, q6])))
        if within_limits:
            solutions = [copy for solution in solutions for copy in self._turn_copies(solution)]
        return _unique(solutions)

    def _turn_copies(self, q):
        """``q`` and its copies shifted by full turns on each joint, all inside the ranges."""
        choices = []
        for angle, low, high in zip(q.tolist(), self._bounds[0], self._bounds[1]):
            options = [angle + turns * _TURN for turns in (-2, -1, 0, 1, 2) if low <= angle + turns * _TURN <= high]
            if not options:
                return []
            choices.append(options)
        return [np.array(copy) for copy in itertools.product(*choices)]

    # -- geometry ----------------------------------------------------------------------------------------

    def link_poses(self, q: ArrayLike) -> NDArray[np.float64]:
        """(..., 7, 4, 4) float: ``link2base`` of the maker's seven links (:attr:`link_names`) for joint angles
        ``q`` (..., 6): the base's identity, then J1 .. J6's frames (mm)."""
        frames = self.link_frames(q)
        base = np.broadcast_to(np.eye(4), (*frames.shape[:-3], 1, 4, 4))
        return np.concatenate([base, frames], axis=-3)

    def self_clearances(self, q: ArrayLike, tool: ArrayLike | None = None, tool_radius: float = 0.0,
                        near_first: bool = False) -> NDArray[np.float64]:
        """The gap (mm) between the links of each pair of :data:`SELF_COLLISION_PAIRS` (negative: they overlap).

        Parameters
        ----------
        q : (..., 6) float
        tool : (3,) float or None
            With a tool point (flange frame, mm) of nonzero length, the tool's capsule of ``tool_radius``
            is measured against each link of :data:`TOOL_COLLISION_LINKS` as well.
        near_first : bool
            Measure exactly only every possible overlap and the smallest gap; the other entries are lower
            bounds (:func:`sds_ompl.robots.link_model.evaluate_near_first`).

        Returns
        -------
        gaps : (..., P) float
            One column per pair of :meth:`self_collision_pairs`, in its order.
        """
        q = np.asarray(q, dtype=float)
        poses = self.link_poses(q.reshape(-1, 6))
        geometry, pairs = self.geometry, list(SELF_COLLISION_PAIRS)
        if tool is not None and np.linalg.norm(tool) > 0:
            geometry = geometry.with_link(tool_piece(tool, tool_radius))
            poses = np.concatenate([poses, poses[:, -1:]], axis=1)
            pairs += [(index, len(MAKER_MESH_LINKS)) for index in TOOL_COLLISION_LINKS]
        gaps = geometry.pair_distances(poses, pairs, near_first=near_first)
        return gaps.reshape(*q.shape[:-1], len(pairs))

    @staticmethod
    def self_collision_pairs(tool: bool = False) -> list[tuple[str, str]]:
        """list of (str, str): the link pairs :meth:`self_clearances` measures, by name (``"tool"``: the tool)."""
        pairs = [(MAKER_MESH_LINKS[i], MAKER_MESH_LINKS[j]) for i, j in SELF_COLLISION_PAIRS]
        return pairs + ([(MAKER_MESH_LINKS[index], "tool") for index in TOOL_COLLISION_LINKS] if tool else [])

    @staticmethod
    def urdf_path() -> Path:
        """Path: the maker's URDF as the package ships it (``maker/rv2fr.urdf``), its meshes beside it in
        ``meshes/``; pinocchio finds them with ``package_dirs=[urdf_path().parent]``."""
        return Path(str(resources.files(__package__).joinpath(URDF_FILE)))

    @staticmethod
    def urdf() -> str:
        """str: the maker's URDF document (:meth:`urdf_path`), metres and radians, for ROS tools."""
        return resources.files(__package__).joinpath(URDF_FILE).read_text()


def _rz(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _ry(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _zyz(rotation):
    """The two (q4, q5, q6) with ``Rz(q4) Ry(q5) Rz(q6) = rotation`` (one, with q4 = 0, at the singularity)."""
    sine = np.hypot(rotation[0, 2], rotation[1, 2])
    if sine < 1e-9:  # q5 = 0 or pi: only q4 + q6 (or q4 - q6) is fixed
        if rotation[2, 2] > 0:
            return [(0.0, 0.0, np.arctan2(rotation[1, 0], rotation[0, 0]))]
        return [(0.0, np.pi, np.arctan2(-rotation[1, 0], -rotation[0, 0]))]
    q5 = np.arctan2(sine, rotation[2, 2])
    first = (np.arctan2(rotation[1, 2], rotation[0, 2]), q5, np.arctan2(rotation[2, 1], -rotation[2, 0]))
    second = (np.arctan2(-rotation[1, 2], -rotation[0, 2]), -q5, np.arctan2(-rotation[2, 1], rotation[2, 0]))
    return [first, second]


def _wrap(q):
    return (q + np.pi) % (2 * np.pi) - np.pi


def _unique(solutions, tolerance=1e-9):
    kept = []
    for solution in solutions:
        if not any(np.max(np.abs(solution - other)) < tolerance for other in kept):
            kept.append(solution)
    return kept
