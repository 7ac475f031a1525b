"""Time along a joint path that the arm can keep: the maker's velocity and acceleration limits, rest to rest.

The path is the arm check's samples ``q_0 .. q_n`` (rad), 2 mm apart along the tool path.  A polyline through
them has a corner at every sample, which an arm could follow exactly only by stopping at each, so the joint
path is the cubic spline through the samples over their joint-space arc length ``s``, and
`toppra <https://github.com/hungpham2511/toppra>`_ (time-optimal path parametrisation by reachability
analysis) finds the fastest ``s(t)``, rest to rest, whose joint velocities ``q'(s) s'`` and accelerations
``q''(s) s'^2 + q'(s) s''`` keep the limits at its grid points (:data:`GRID_PER_SEGMENT` a segment), with
``s''`` constant between them.  Between grid points the limits hold to within the grid's resolution;
:data:`LIMIT_MARGIN` of each limit is kept in reserve for that (the tests check finite differences of the
motion sampled every 0.5 ms, :meth:`TimedPath.sample`).  Each grid point's time follows from ``s'``
(``dt = 2 ds / (s'_i + s'_{i+1})``), and a sample's velocity is ``q'(s_k) s'_k``.  Should the parametrisation
fail, the motion stops at every sample, each segment at its most limiting joint's speed and acceleration:
slower, but a motion the arm can keep.  The limits are the
maker's (:data:`MAKER_LIMITS`, from its ``joint_limits.yaml``, shipped in ``sds_ompl/robots/maker`` with its
licence).
"""

from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import resources

import numpy as np
import yaml
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "JointLimits", "MAKER_LIMITS", "LIMIT_MARGIN", "GRID_PER_SEGMENT", "TimedPath", "timed_path", "rest_to_rest_time",
]


@dataclass(frozen=True)
class JointLimits:
    """Per joint J1 .. J6: ``max_velocity`` (rad/s) and ``max_acceleration`` (rad/s^2), each (6,) float."""

    max_velocity: np.ndarray
    max_acceleration: np.ndarray

    @classmethod
    def from_yaml(cls, text: str) -> "JointLimits":
        """The limits of a MoveIt ``joint_limits.yaml`` (joints in order of their names)."""
        joints = yaml.safe_load(text)["joint_limits"]
        names = sorted(joints)
        return cls(np.array([float(joints[name]["max_velocity"]) for name in names]),
                   np.array([float(joints[name]["max_acceleration"]) for name in names]))


#: The maker's limits of the RV-2FR (the RV-2F-D's joint chain): ``sds_ompl/robots/maker/joint_limits.yaml``.
MAKER_LIMITS = JointLimits.from_yaml(
    resources.files("sds_ompl.robots").joinpath("maker/joint_limits.yaml").read_text()
)

#: The share of each limit kept in reserve for the motion between the parametrisation's grid points.
LIMIT_MARGIN = 0.02
#: Grid points of the parametrisation per segment between samples: with 8 the motion's largest joint
#: acceleration, sampled every 0.5 ms, stayed within 0.99 of the limits on the Section 4 SDS path (with one
#: grid point a segment it reached 2.45 times the limit between them).
GRID_PER_SEGMENT = 8


@dataclass(frozen=True)
class TimedPath:
    """A joint path with its time: the motion ``q(s(t))`` and its samples' times and velocities.

    Attributes
    ----------
    times : (k,) float
        When the motion passes each sample (s).
    velocities : (k, 6) float
        Its joint velocities there (rad/s); zero at both ends.
    duration : float
    """

    times: np.ndarray
    velocities: np.ndarray
    duration: float
    grid: np.ndarray = field(repr=False)  # (m,) arc length of the grid points
    grid_times: np.ndarray = field(repr=False)  # (m,)
    speeds: np.ndarray = field(repr=False)  # (m,) ds/dt at the grid points
    path: Callable[..., ArrayLike] = field(repr=False)  # q(s): (m,) -> (m, 6), with path(s, 1) its derivative

    def sample(self, step: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(t (m,), q (m, 6)): the motion every ``step`` seconds, its end included (``s''`` is constant
        between grid points)."""
        if self.duration <= 0.0:
            return np.zeros(1), np.asarray(self.path(self.grid[:1]), dtype=float).reshape(1, -1)
        t = np.append(np.arange(0.0, self.duration, step), self.duration)
        index = np.clip(np.searchsorted(self.grid_times, t, side="right") - 1, 0, len(self.grid) - 2)
        ds = np.diff(self.grid)[index]
        acceleration = (self.speeds[index + 1] ** 2 - self.speeds[index] ** 2) / (2.0 * ds)
        elapsed = t - self.grid_times[index]
        s = self.grid[index] + self.speeds[index] * elapsed + 0.5 * acceleration * elapsed**2
        return t, np.asarray(self.path(np.clip(s, self.grid[0], self.grid[-1])), dtype=float)


def _arc(joints):
    """The samples with repeats dropped, their joint-space arc length (rad), and which samples were kept."""
    steps = np.linalg.norm(np.diff(joints, axis=0), axis=1)
    moving = np.concatenate([[True], steps > 0.0])
    return joints[moving], np.concatenate([[0.0], np.cumsum(steps[steps > 0.0])]), moving


class _Polyline:
    """q(s) of the polyline through the samples over their arc length, with its derivative (the fallback's)."""

    def __init__(self, arc, joints):
        self.arc, self.joints = arc, joints

    def __call__(self, s, order=0):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        if order == 0:
            return np.column_stack([np.interp(s, self.arc, column) for column in self.joints.T])
        slopes = np.diff(self.joints, axis=0) / np.diff(self.arc)[:, None]
        return slopes[np.clip(np.searchsorted(self.arc, s, side="right") - 1, 0, len(slopes) - 1)]


def _stop_and_go(kept, arc, velocity, acceleration):
    """Grid, grid times and speeds of a motion that stops at every sample: each segment at its own most
    limiting joint's speed and acceleration, scaled to the segment's arc length."""
    grid, times, speeds = [arc[0]], [0.0], [0.0]
    for k, step in enumerate(np.diff(kept, axis=0)):
        length = arc[k + 1] - arc[k]
        moving = step != 0.0
        top = np.min(velocity[moving] * length / np.abs(step[moving]))  # ds/dt at which a joint is at its limit
        rate = np.min(acceleration[moving] * length / np.abs(step[moving]))
        ramp = min(top * top / rate, length) / 2.0  # arc length of speeding up (and of slowing down)
        peak = np.sqrt(rate * 2.0 * ramp) if ramp < length / 2.0 else np.sqrt(rate * length)
        ramp_time = peak / rate
        cruise = (length - 2.0 * ramp) / peak if ramp < length / 2.0 else 0.0
        start = times[-1]
        grid += [arc[k] + ramp, arc[k + 1] - ramp, arc[k + 1]]
        times += [start + ramp_time, start + ramp_time + cruise, start + 2.0 * ramp_time + cruise]
        speeds += [peak, peak, 0.0]
    grid, times, speeds = np.array(grid), np.array(times), np.array(speeds)
    distinct = np.concatenate([[True], np.diff(grid) > 0.0])  # a triangle profile has no cruise
    return grid[distinct], times[distinct], speeds[distinct]


def timed_path(joints: ArrayLike, limits: JointLimits = MAKER_LIMITS) -> TimedPath:
    """The time of a joint path, rest to rest (see the module text).

    Parameters
    ----------
    joints : (k, 6) float
        Joint angles (rad) along the path; a repeated sample takes no time.
    limits : JointLimits

    Returns
    -------
    timed : TimedPath
    """
    joints = np.asarray(joints, dtype=float).reshape(-1, 6)
    if not np.all(np.isfinite(joints)):
        raise ValueError("joint angles must be finite numbers")
    if len(joints) < 2:
        still = np.zeros(len(joints))
        return TimedPath(still, np.zeros_like(joints), 0.0, np.zeros(2), np.zeros(2), np.zeros(2),
                         lambda s, order=0: np.repeat(joints[:1] if order == 0 else joints[:1] * 0, len(s), 0))
    kept, arc, moving = _arc(joints)
    if len(kept) < 2:
        return timed_path(joints[:1], limits)
    scale = 1.0 - LIMIT_MARGIN
    velocity = scale * np.asarray(limits.max_velocity, dtype=float)
    acceleration = scale * np.asarray(limits.max_acceleration, dtype=float)
    toppra = _toppra()
    path = toppra.SplineInterpolator(arc, kept)
    fractions = np.linspace(0.0, 1.0, GRID_PER_SEGMENT + 1)[:-1]
    grid = np.append((arc[:-1, None] + np.diff(arc)[:, None] * fractions).ravel(), arc[-1])
    instance = toppra.algorithm.TOPPRA(
        [toppra.constraint.JointVelocityConstraint(np.stack([-velocity, velocity], axis=1)),
         toppra.constraint.JointAccelerationConstraint(np.stack([-acceleration, acceleration], axis=1))],
        path, gridpoints=grid, parametrizer="ParametrizeConstAccel",
    )
    speeds = instance.compute_parameterization(0.0, 0.0)[1]  # (s double dot, s dot, ...) at the grid points
    if speeds is not None and np.all(np.isfinite(speeds)):
        speeds = np.maximum(np.asarray(speeds, dtype=float), 0.0)
        with np.errstate(divide="ignore"):
            grid_times = np.concatenate([[0.0], np.cumsum(2.0 * np.diff(grid) / (speeds[:-1] + speeds[1:]))])
        at_samples = np.arange(0, len(grid), GRID_PER_SEGMENT)
    if speeds is None or not np.all(np.isfinite(speeds)) or not np.all(np.isfinite(grid_times)):
        path = _Polyline(arc, kept)
        grid, grid_times, speeds = _stop_and_go(kept, arc, velocity, acceleration)
        at_samples = np.searchsorted(grid, arc)
    kept_times = grid_times[at_samples]
    kept_velocities = np.asarray(path(arc, 1), dtype=float) * speeds[at_samples, None]
    index = np.cumsum(moving) - 1  # a repeated sample shares its predecessor's time and velocity
    return TimedPath(kept_times[index], kept_velocities[index], float(grid_times[-1]), grid, grid_times, speeds,
                     path)


def _toppra():
    import toppra  # noqa: PLC0415 - loaded with the first timing: it imports matplotlib and a solver

    toppra.setup_logging("WARNING")
    return toppra


def rest_to_rest_time(displacement: ArrayLike, limits: JointLimits = MAKER_LIMITS) -> float:
    """float: the shortest time (s) any motion from rest to rest can take for these joint displacements (rad):
    each joint alone needs ``2 sqrt(d / a)`` (short moves) or ``d / v + v / a`` (moves that reach ``v``)."""
    distance = np.abs(np.asarray(displacement, dtype=float))
    velocity, acceleration = limits.max_velocity, limits.max_acceleration
    short = distance <= velocity**2 / acceleration
    times = np.where(short, 2.0 * np.sqrt(distance / acceleration), distance / velocity + velocity / acceleration)
    return float(times.max(initial=0.0))
