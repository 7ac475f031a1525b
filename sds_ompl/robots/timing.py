"""Time along a joint path that the arm can keep: the maker's velocity and acceleration limits, rest to rest.

The path is the arm check's samples ``q_0 .. q_n`` (rad).  Sample ``k`` is reached at ``t_k``; segment ``k``
(from ``q_k`` to ``q_{k+1}``) takes ``tau_k`` and is driven at its mean velocity ``u_k = (q_{k+1} - q_k) /
tau_k``, which stands at the segment's mid-time.  The limits hold in that discrete model, the finite
differences a test (or a controller's trajectory check) takes of the timed samples:

* velocity: ``|u_k| <= v_max`` joint by joint;
* acceleration: ``|u_k - u_{k-1}| <= a_max (tau_{k-1} + tau_k) / 2`` between neighbouring segments, and from
  and to rest at the ends: ``|u_0| <= a_max tau_0 / 2``, ``|u_{n-1}| <= a_max tau_{n-1} / 2``.

:func:`time_samples` picks the durations as a time-optimal parametrisation does, by passes along the path:
the velocity limit caps each segment's rate ``sigma_k = 1 / tau_k``; a forward pass lets each rate rise from
the one before only as far as the acceleration limit allows (from rest at the start), a backward pass does
the same from the end (to rest), each segment takes the smaller of the two, and a last backward pass
lowers rates where the two curves meet until every pair of neighbours meets the limit.  Where the
largest admissible rate is not unique (the acceleration limit can admit a band of rates, then forbid some,
then admit more), the first band is taken: never faster than the limits allow, possibly slower than the
optimum.  The limits are the maker's (:data:`MAKER_LIMITS`, from its ``joint_limits.yaml``, shipped in
``sds_ompl/robots/maker`` with its licence).
"""

from dataclasses import dataclass
from importlib import resources

import numba
import numpy as np
import yaml
from numpy.typing import ArrayLike, NDArray

__all__ = ["JointLimits", "MAKER_LIMITS", "LIMIT_MARGIN", "time_samples", "rest_to_rest_time", "segment_velocities"]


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

#: The share of each limit left unused: the discrete model's velocities stand at mid-segment, and on straight
#: joint moves it covered a rest-to-rest move up to 0.02 % faster than a continuous motion within the limits can.
LIMIT_MARGIN = 1e-3
_BISECTIONS = 40
_GRID = 0.98  # the walk's ratio between successive trial rates


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _pair_ok(before, after, rate_before, rate_after, max_acceleration):
    """The acceleration limit between two neighbouring segments (displacements ``before``, ``after``)."""
    allowed = 0.5 * (1.0 / rate_before + 1.0 / rate_after)
    for joint in range(before.shape[0]):
        if abs(after[joint] * rate_after - before[joint] * rate_before) > max_acceleration[joint] * allowed:
            return False
    return True


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _admissible(before, after, fixed_rate, rate, max_acceleration, fixed_first):
    if fixed_first:
        return _pair_ok(before, after, fixed_rate, rate, max_acceleration)
    return _pair_ok(before, after, rate, fixed_rate, max_acceleration)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _largest_rate(fixed, free, fixed_rate, free_rate, max_acceleration, fixed_first):
    """``free_rate``, or the largest rate below it that meets the limit with the fixed neighbour, to within
    :data:`_GRID` and a bisection: the admissible rates can form several bands (a rate near the neighbour's
    keeps the velocity, a small one gives any change time): the rate that keeps the neighbour's velocity is
    tried first, else a grid walks down from ``free_rate`` to the first admissible rate, and a bisection
    then closes on the top of that band."""
    before, after = (fixed, free) if fixed_first else (free, fixed)
    if _admissible(before, after, fixed_rate, free_rate, max_acceleration, fixed_first):
        return free_rate
    # the rate whose velocity is nearest the neighbour's (least squares): its band can be narrower than the
    # grid's step at high rates, so it is tried first
    matching = fixed_rate * np.dot(free, fixed) / np.dot(free, free)
    if 0.0 < matching < free_rate and _admissible(before, after, fixed_rate, matching, max_acceleration, fixed_first):
        low, high = matching, free_rate
    else:
        high = free_rate
        low = free_rate * _GRID
        while not _admissible(before, after, fixed_rate, low, max_acceleration, fixed_first):
            high = low
            low *= _GRID  # small enough, any change is admissible: the walk ends
    for _ in range(_BISECTIONS):
        middle = 0.5 * (low + high)
        if _admissible(before, after, fixed_rate, middle, max_acceleration, fixed_first):
            low = middle
        else:
            high = middle
    return low


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _rates(steps, max_velocity, max_acceleration):
    count, joints = steps.shape
    cap = np.empty(count)  # the velocity limit's rates
    start = end = np.inf  # from rest within the first half segment, to rest within the last
    for k in range(count):
        rate = np.inf
        for joint in range(joints):
            magnitude = abs(steps[k, joint])
            if magnitude > 0.0:
                rate = min(rate, max_velocity[joint] / magnitude)
                if k == 0:
                    start = min(start, np.sqrt(0.5 * max_acceleration[joint] / magnitude))
                if k == count - 1:
                    end = min(end, np.sqrt(0.5 * max_acceleration[joint] / magnitude))
        cap[k] = rate
    forward, backward = cap.copy(), cap.copy()
    forward[0] = min(forward[0], start)
    for k in range(1, count):  # speeding up from rest at the start
        forward[k] = _largest_rate(steps[k - 1], steps[k], forward[k - 1], forward[k], max_acceleration, True)
    backward[count - 1] = min(backward[count - 1], end)
    for k in range(count - 2, -1, -1):  # slowing down to rest at the end
        backward[k] = _largest_rate(steps[k + 1], steps[k], backward[k + 1], backward[k], max_acceleration, False)
    rates = np.minimum(forward, backward)
    for k in range(count - 2, -1, -1):  # where the two meet: every pair of neighbours within the limit
        rates[k] = _largest_rate(steps[k + 1], steps[k], rates[k + 1], rates[k], max_acceleration, False)
    return rates


def time_samples(joints: ArrayLike, limits: JointLimits = MAKER_LIMITS) -> NDArray[np.float64]:
    """(k,) float: the time (s) of each sample of a joint path, rest to rest (see the module text).

    Parameters
    ----------
    joints : (k, 6) float
        Joint angles (rad) along the path; repeated samples take no time.
    limits : JointLimits
    """
    joints = np.asarray(joints, dtype=float)
    if len(joints) < 2:
        return np.zeros(len(joints))
    steps = np.diff(joints, axis=0)
    moving = np.any(steps != 0.0, axis=1)
    durations = np.zeros(len(steps))
    if moving.any():
        kept = 1.0 - LIMIT_MARGIN
        rates = _rates(np.ascontiguousarray(steps[moving]), kept * np.asarray(limits.max_velocity, dtype=float),
                       kept * np.asarray(limits.max_acceleration, dtype=float))
        durations[moving] = 1.0 / rates
    return np.concatenate([[0.0], np.cumsum(durations)])


def segment_velocities(joints: ArrayLike, times: ArrayLike) -> NDArray[np.float64]:
    """(k, 6) float: each sample's joint velocity (rad/s), the mean of its two segments' (0 at the ends: rest)."""
    joints, times = np.asarray(joints, dtype=float), np.asarray(times, dtype=float)
    velocities = np.zeros_like(joints)
    if len(joints) > 2:
        durations = np.diff(times)
        with np.errstate(invalid="ignore", divide="ignore"):
            mean = np.where(durations[:, None] > 0, np.diff(joints, axis=0) / durations[:, None], 0.0)
        velocities[1:-1] = 0.5 * (mean[:-1] + mean[1:])
    return velocities


def rest_to_rest_time(displacement: ArrayLike, limits: JointLimits = MAKER_LIMITS) -> float:
    """float: the shortest time (s) any motion from rest to rest can take for these joint displacements (rad):
    each joint alone needs ``2 sqrt(d / a)`` (short moves) or ``d / v + v / a`` (moves that reach ``v``)."""
    distance = np.abs(np.asarray(displacement, dtype=float))
    velocity, acceleration = limits.max_velocity, limits.max_acceleration
    short = distance <= velocity**2 / acceleration
    times = np.where(short, 2.0 * np.sqrt(distance / acceleration), distance / velocity + velocity / acceleration)
    return float(times.max(initial=0.0))
