"""Certified culling of the paper's obstacle network: a node evaluates only the obstacles that can change its move.

The move a node makes (eq. 8) depends only on *differences* between its
candidates' energies, never on their values.  For each obstacle ``j`` and a
region around a node (an *anchor* cube of half-width ``h = rho + delta``,
which holds every position the node takes while it stays within ``rho`` of
the anchor, and each of its moves of ``delta``), :func:`obstacle_spreads`
bounds the *spread* ``beta_a(j)``: how much the obstacle's output (eq. 5) can
change along one axis move ``a`` anywhere in that region.  The bound follows
the network layer by layer:

* each first-layer neuron's value lies between its sigmoid at the least and
  the greatest signed distance over the cube, so ``o_j <= o_hi`` (eq. 5 of
  the neurons' upper bounds);
* a move by ``delta`` along axis ``a`` changes a plane neuron by at most
  ``delta |w_a| / T * max u (1 - u)``, and ``u (1 - u) <= sigmoid(-|s| / T)``
  with ``|s|`` the least distance to the plane over the cube; a sphere's
  quadratic neuron by at most ``2 delta (|x_a - c_a| + h) + delta**2``; a
  cylinder's radial neuron as a plane's (the radial distance is 1-Lipschitz);
* the output then changes by at most ``min(o_hi, 1/4) / T`` times the change
  of its input sum, and never by more than ``o_hi``.

The sigmoids in these bounds are read from a table of upper bounds
(:func:`sigmoid_upper`), so a bound costs no exponential.  A far box is not
negligible in value (inside one of its face slabs its output stays
``sigmoid(-0.5 / T)`` at any distance) but is in spread, unless the node is
near one of its planes; :mod:`sds_ompl.core.culled_sweep` evaluates the
obstacles whose spread is large, sums the others' bounds, and keeps a move
only when the gap between the node's best and second-best candidates exceeds
what the dropped obstacles could change, else evaluates more (at worst every
obstacle).  So the culled sweep takes the moves the uncut sweep takes.

An obstacle whose axis-aligned bounding box is at least :data:`REMOTE_GAP`
away from the cube along all three axes (axis-aligned boxes, spheres with
the exponent 2 and cylinders along z: the shapes for which that gap bounds
every neuron) is *remote*: one constant bound per kind serves all of them,
so a node's anchor costs a few comparisons per remote obstacle.

Framework-free (numpy and numba); the obstacles come as the compiled sweep's
network (:func:`sds_ompl.core.search` builds it).
"""

import math
from typing import NamedTuple

import numba
import numpy as np

__all__ = [
    "CullTolerances",
    "CULL",
    "REMOTE_GAP",
    "SIGMOID_UPPER_TABLE",
    "sigmoid_upper",
    "ObstacleIndex",
    "obstacle_index",
    "obstacle_spreads",
    "box_spreads",
    "remote_spread",
]


class CullTolerances(NamedTuple):
    """The culled sweep's thresholds (model units), in one place.

    Attributes
    ----------
    tiers : (3,) float
        Decreasing spread bounds: a node evaluates the obstacles above the
        first, and while its move is not certified, those above the next;
        the bounds of the obstacles below the last are only summed.
    drift_steps : float
        ``rho`` in steps: a node re-anchors when it has moved more than this
        many steps from its anchor along any axis.
    margin : float
        A certified choice must win by this much beyond the dropped bounds:
        the uncut sweep's energies carry rounding errors of about 1e-14.
    """

    tiers: tuple = (1e-2, 1e-4, 1e-10)
    drift_steps: float = 2.0
    margin: float = 1e-9


#: The tolerances the default ``sds`` uses.
CULL = CullTolerances()
#: Gap (model units) beyond which an obstacle's bounding box makes it remote (see the module text).
REMOTE_GAP = 1.5

_TABLE_STEPS = 4  # table entries per unit of the sigmoid's argument
_TABLE_SIZE = 1024
#: ``SIGMOID_UPPER_TABLE[k] = sigmoid(-k / 4)``.
SIGMOID_UPPER_TABLE = 1.0 / (1.0 + np.exp(np.arange(_TABLE_SIZE) / _TABLE_STEPS))

_KIND_OTHER, _KIND_BOX, _KIND_SPHERE, _KIND_CYLINDER = 0, 1, 2, 3


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def sigmoid_upper(x):
    """An upper bound of ``sigmoid(x)`` from :data:`SIGMOID_UPPER_TABLE` (exact at multiples of 1/4, <= 1)."""
    if x >= 0.0:
        return 1.0
    k = -x * _TABLE_STEPS
    if k >= _TABLE_SIZE - 1:
        return SIGMOID_UPPER_TABLE[_TABLE_SIZE - 1]
    return SIGMOID_UPPER_TABLE[int(k)]  # int() floors a positive k, so -int(k) / 4 >= x


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _curvature_upper(low, high, inverse_t):
    """Upper bound of ``u (1 - u)`` for ``u = sigmoid(s / T)`` over ``s`` in ``[low, high]``."""
    if low <= 0.0 <= high:
        return 0.25
    nearest = min(abs(low), abs(high))
    return min(0.25, sigmoid_upper(-nearest * inverse_t))


class ObstacleIndex(NamedTuple):
    """Per obstacle of a network (polytopes, then spheres, then cylinders): what the anchor's scan reads.

    Attributes
    ----------
    kinds : (J,) int64
        1 axis-aligned box, 2 sphere (exponent 2), 3 cylinder along z, 0 any other (always bounded in full).
    low, high : (J, 3) float
        Axis-aligned bounding boxes (model units); unused for kind 0.
    plane_norms : (P + 2C,) float
        ``|w_x| + |w_y| + |w_z|`` of every plane neuron, so that ``h`` times it bounds the plane's change
        over a cube of half-width ``h``.
    """

    kinds: np.ndarray
    low: np.ndarray
    high: np.ndarray
    plane_norms: np.ndarray


def obstacle_index(network) -> ObstacleIndex:
    """The :class:`ObstacleIndex` of a compiled sweep's network (see :mod:`sds_ompl.core.search`)."""
    planes, offsets = network.neuron_planes, network.offsets
    polytopes, spheres, cylinders = len(offsets) - 1, len(network.spheres), len(network.cylinders)
    count = polytopes + spheres + cylinders
    kinds = np.zeros(count, dtype=np.int64)
    low, high = np.zeros((count, 3)), np.zeros((count, 3))
    for j in range(polytopes):
        faces = planes[offsets[j]:offsets[j + 1]]
        normals = faces[:, :3]
        axis_aligned = len(faces) == 6 and np.all(np.isin(np.abs(normals), (0.0, 1.0)))
        axis_aligned = axis_aligned and np.all(np.abs(normals).sum(axis=1) == 1.0)
        if not axis_aligned:
            continue
        # an inward face w . p + sigma >= 0 with w = +e_a bounds p_a from below at -sigma, with w = -e_a from above
        lows, highs = np.full(3, -np.inf), np.full(3, np.inf)
        for normal, sigma in zip(normals, faces[:, 3]):
            axis = int(np.flatnonzero(normal)[0])
            if normal[axis] > 0:
                lows[axis] = max(lows[axis], -sigma)
            else:
                highs[axis] = min(highs[axis], sigma)
        if np.all(np.isfinite(lows)) and np.all(np.isfinite(highs)):
            kinds[j], low[j], high[j] = _KIND_BOX, lows, highs
    if network.exponent == 2:
        for s in range(spheres):
            centre, radius, j = network.spheres[s, :3], network.spheres[s, 3], polytopes + s
            kinds[j], low[j], high[j] = _KIND_SPHERE, centre - radius, centre + radius
    for c in range(cylinders):
        base, axis, radius, height = (network.cylinders[c, :3], network.cylinders[c, 3:6], network.cylinders[c, 6],
                                      network.cylinders[c, 7])
        if abs(axis[2]) != 1.0:
            continue
        top = base + axis * height
        j = polytopes + spheres + c
        kinds[j] = _KIND_CYLINDER
        low[j] = [base[0] - radius, base[1] - radius, min(base[2], top[2])]
        high[j] = [base[0] + radius, base[1] + radius, max(base[2], top[2])]
    return ObstacleIndex(kinds, low, high, np.abs(planes[:, :3]).sum(axis=1))


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def remote_spread(kind, gap, step, inverse_t):
    """The spread bound of a remote obstacle of ``kind`` whose bounding box is ``gap`` or more from the cube
    along every axis (see the module text).

    Every neuron of such an obstacle is at least ``gap`` from its threshold over the whole cube, and at least
    two (box: three) of them are on their low side.
    """
    epsilon = sigmoid_upper(-gap * inverse_t)  # bounds both u (1 - u) and an outside neuron's value
    change = 2.0 * step * inverse_t * epsilon  # two plane neurons of the moved axis, each far from its threshold
    if kind == _KIND_BOX:
        high = sigmoid_upper((3.0 * epsilon - 2.5) * inverse_t)  # three faces at most 1, three at most epsilon
        return min(high, min(high, 0.25) * inverse_t * change)
    if kind == _KIND_SPHERE:
        # |p_a - c_a| >= r + gap on all three axes: r**2 - |p - c|**2 <= -3 gap**2
        return sigmoid_upper((-3.0 * gap * gap - 0.5) * inverse_t)
    high = sigmoid_upper((2.0 * epsilon - 1.5) * inverse_t)  # a cylinder: one cap at most 1, two neurons epsilon
    return min(high, min(high, 0.25) * inverse_t * change)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _face_pair(position, low, high, half_width, inverse_t):
    """(upper bound of the two neurons' sum, of their two curvatures) of an axis-aligned box's faces on one axis."""
    above, below = position - low, high - position  # signed distances inside the faces w = +e_a and w = -e_a
    neurons = sigmoid_upper((above + half_width) * inverse_t) + sigmoid_upper((below + half_width) * inverse_t)
    curvature = (_curvature_upper(above - half_width, above + half_width, inverse_t)
                 + _curvature_upper(below - half_width, below + half_width, inverse_t))
    return neurons, curvature


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def box_spreads(x, y, z, low, high, j, half_width, step, inverse_t, negligible, out):
    """:func:`obstacle_spreads` of the axis-aligned box ``[low[j], high[j]]`` in closed form; returns the largest.

    When the output's upper bound is below ``negligible`` it is the bound on every axis (no slope is needed).
    Rows are indexed here, not sliced by the caller: a slice is an array object whose reference counting
    costs more than this arithmetic.
    """
    neurons_x, curvature_x = _face_pair(x, low[j, 0], high[j, 0], half_width, inverse_t)
    neurons_y, curvature_y = _face_pair(y, low[j, 1], high[j, 1], half_width, inverse_t)
    neurons_z, curvature_z = _face_pair(z, low[j, 2], high[j, 2], half_width, inverse_t)
    output_high = sigmoid_upper((neurons_x + neurons_y + neurons_z - 5.5) * inverse_t)
    if output_high <= negligible:
        out[0] = out[1] = out[2] = output_high
        return output_high
    slope = min(output_high, 0.25) * inverse_t * step * inverse_t
    out[0] = min(output_high, slope * curvature_x)
    out[1] = min(output_high, slope * curvature_y)
    out[2] = min(output_high, slope * curvature_z)
    return max(out[0], max(out[1], out[2]))


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _polytope_spreads(x, y, z, first, last, planes, norms, half_width, step, inverse_t, out):
    neuron_high = 0.0
    change_x = change_y = change_z = 0.0
    for k in range(first, last):
        signed = planes[k, 0] * x + planes[k, 1] * y + planes[k, 2] * z + planes[k, 3]
        reach = half_width * norms[k]
        low, high = signed - reach, signed + reach
        neuron_high += sigmoid_upper(high * inverse_t)
        slope = step * inverse_t * _curvature_upper(low, high, inverse_t)
        change_x += abs(planes[k, 0]) * slope
        change_y += abs(planes[k, 1]) * slope
        change_z += abs(planes[k, 2]) * slope
    output_high = sigmoid_upper((neuron_high - (last - first - 0.5)) * inverse_t)
    output_slope = min(output_high, 0.25) * inverse_t
    out[0] = min(output_high, output_slope * change_x)
    out[1] = min(output_high, output_slope * change_y)
    out[2] = min(output_high, output_slope * change_z)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def obstacle_spreads(x, y, z, j, network, norms, half_width, step, out):
    """Write ``beta_a(j)``, ``a = x, y, z``, into ``out`` (3,) for the cube of half-width ``half_width`` at
    ``(x, y, z)`` and axis moves of ``step`` (model units); returns the largest.

    ``j`` counts polytopes, then spheres, then cylinders, as :class:`ObstacleIndex` does.
    """
    offsets, inverse_t = network.offsets, network.inverse_t
    polytopes = offsets.shape[0] - 1
    spheres = network.spheres.shape[0]
    if j < polytopes:
        _polytope_spreads(x, y, z, offsets[j], offsets[j + 1], network.neuron_planes, norms, half_width, step,
                          inverse_t, out)
    elif j < polytopes + spheres:
        s = j - polytopes
        cx, cy, cz, radius = network.spheres[s, 0], network.spheres[s, 1], network.spheres[s, 2], network.spheres[s, 3]
        power = radius * radius * radius if network.exponent == 3 else radius * radius
        gx, gy, gz = max(abs(x - cx) - half_width, 0.0), max(abs(y - cy) - half_width, 0.0), max(
            abs(z - cz) - half_width, 0.0)
        output_high = sigmoid_upper((power - (gx * gx + gy * gy + gz * gz) - 0.5) * inverse_t)
        output_slope = min(output_high, 0.25) * inverse_t
        out[0] = min(output_high, output_slope * (2.0 * step * (abs(x - cx) + half_width) + step * step))
        out[1] = min(output_high, output_slope * (2.0 * step * (abs(y - cy) + half_width) + step * step))
        out[2] = min(output_high, output_slope * (2.0 * step * (abs(z - cz) + half_width) + step * step))
    else:
        c = j - polytopes - spheres
        cylinders = network.cylinders
        dx, dy, dz = x - cylinders[c, 0], y - cylinders[c, 1], z - cylinders[c, 2]
        axial = dx * cylinders[c, 3] + dy * cylinders[c, 4] + dz * cylinders[c, 5]
        rx, ry, rz = dx - axial * cylinders[c, 3], dy - axial * cylinders[c, 4], dz - axial * cylinders[c, 5]
        rho = math.sqrt(rx * rx + ry * ry + rz * rz)
        reach = half_width * math.sqrt(3.0)  # the radial distance is 1-Lipschitz over the cube
        low, high = cylinders[c, 6] - rho - reach, cylinders[c, 6] - rho + reach
        neuron_high = sigmoid_upper(high * inverse_t)
        radial_change = step * inverse_t * _curvature_upper(low, high, inverse_t)
        change_x = change_y = change_z = radial_change
        caps = offsets[polytopes] + 2 * c
        planes = network.neuron_planes
        for k in range(caps, caps + 2):
            signed = planes[k, 0] * x + planes[k, 1] * y + planes[k, 2] * z + planes[k, 3]
            cap_reach = half_width * norms[k]
            cap_low, cap_high = signed - cap_reach, signed + cap_reach
            neuron_high += sigmoid_upper(cap_high * inverse_t)
            slope = step * inverse_t * _curvature_upper(cap_low, cap_high, inverse_t)
            change_x += abs(planes[k, 0]) * slope
            change_y += abs(planes[k, 1]) * slope
            change_z += abs(planes[k, 2]) * slope
        output_high = sigmoid_upper((neuron_high - 2.5) * inverse_t)
        output_slope = min(output_high, 0.25) * inverse_t
        out[0] = min(output_high, output_slope * change_x)
        out[1] = min(output_high, output_slope * change_y)
        out[2] = min(output_high, output_slope * change_z)
    return max(out[0], max(out[1], out[2]))
