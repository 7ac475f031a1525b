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
(:func:`sigmoid_upper`), so a bound costs no exponential (measured: a box's
bound in 27 ns with the table, 137 ns with ``math.exp``).  A far box is not
negligible in value (inside one of its face slabs its output stays
``sigmoid(-0.5 / T)`` at any distance) but is in spread, unless the node is
near one of its planes; :mod:`sds_ompl.core.culled_sweep` evaluates the
obstacles whose spread is large, sums the others' bounds, and keeps a move
only when the gap between the node's best and second-best candidates exceeds
what the dropped obstacles could change, else evaluates more (at worst every
obstacle).  So the culled sweep takes the moves the uncut sweep takes.

An obstacle whose axis-aligned bounding box is far enough from the cube
(:func:`is_remote`: :data:`REMOTE_GAP` along every axis for a box, along any
for a sphere, radially and along z for an upright cylinder) is *remote*: one
constant bound per kind (:func:`remote_spreads`) serves all of them, so a
node's anchor costs a few comparisons per remote obstacle.  Boxes, spheres
and upright cylinders have closed-form bounds; any other convex obstacle is
bounded face by face (:func:`obstacle_spreads`).

Framework-free (numpy and numba); the obstacles come as the compiled sweep's
network (:mod:`sds_ompl.core.network`).
"""

import math
from typing import NamedTuple

import numba
import numpy as np

from .energy import BOX_NEURONS, CYLINDER_NEURONS, SPHERE_NEURONS, output_threshold

__all__ = [
    "CullTolerances",
    "CULL",
    "FAR_GAP",
    "REMOTE_GAP",
    "remote_spreads",
    "is_remote",
    "spread_bounds",
    "SIGMOID_UPPER_TABLE",
    "sigmoid_upper",
    "ObstacleIndex",
    "obstacle_index",
    "obstacle_spreads",
    "box_spreads",
    "sphere_spreads",
    "upright_cylinder_spreads",
    "box_bounds",
    "sphere_bounds",
    "upright_cylinder_bounds",
]


class CullTolerances(NamedTuple):
    """The culled sweep's thresholds (model units), in one place.

    Attributes
    ----------
    tiers : tuple of float
        Decreasing bounds of ``w_c`` times an obstacle's spread (energy
        units): a node evaluates the obstacles above the first, and while its
        move is not certified, those above the next; the bounds of the
        obstacles below the last are only summed.  The first, 1e-2, was
        added above 2.5e-3 (``benchmarks/sds_scaling.py``'s scenes, first
        search: 0.93-0.97x at 48 to 480 obstacles, same paths).
    drift_steps : float
        ``rho`` in steps: a node re-anchors when it has moved more than this
        many steps from its anchor along any axis.
    margin : float
        A certified choice must win by this much beyond the dropped bounds:
        the uncut sweep's energies carry rounding errors of about 1e-14.
    """

    tiers: tuple = (1e-2, 2.5e-3, 2.5e-4, 2.5e-5, 2.5e-7, 2.5e-11)
    drift_steps: float = 1.5
    margin: float = 1e-9


#: The tolerances the default ``sds`` uses.
CULL = CullTolerances()
#: Gap (model units) from which a face pair's bound is read from the gap alone (see :func:`box_spreads`).
FAR_GAP = 1.0
#: Gap (model units) from which an obstacle is remote along every axis: one bound per kind serves them all
#: (:func:`remote_spreads`), so that the anchor's scan spends a few comparisons on each.
REMOTE_GAP = 3.0

_TABLE_STEPS = 4  # table entries per unit of the sigmoid's argument
_TABLE_SIZE = 1024
#: ``SIGMOID_UPPER_TABLE[k] = sigmoid(-k / 4)``, rounded up by 1e-14 so that rounding cannot make it a lower bound.
SIGMOID_UPPER_TABLE = np.minimum(1.0 / (1.0 + np.exp(np.arange(_TABLE_SIZE) / _TABLE_STEPS)) * (1.0 + 1e-14), 1.0)

_KIND_OTHER, _KIND_BOX, _KIND_SPHERE, _KIND_CYLINDER = 0, 1, 2, 3


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def sigmoid_upper(x):
    """An upper bound of ``sigmoid(x)`` from :data:`SIGMOID_UPPER_TABLE` (within 1e-14 at multiples of 1/4)."""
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
        1 axis-aligned box, 2 sphere, 3 cylinder along z, 0 any other convex obstacle.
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
def _face_pair(position, low, high, half_width, gap, far, inverse_t):
    """(upper bound of the two neurons' sum, of their two curvatures) of an axis-aligned box's (or a cylinder's
    caps') faces on one axis, over the cube of half-width ``half_width`` round ``position``.

    ``gap`` is the cube's distance to ``[low, high]`` along the axis; at ``far`` or more, one neuron is
    below ``sigmoid(-gap / T)`` and both curvatures too (the other face is farther still), which one table
    read bounds.
    """
    if gap >= far:
        epsilon = sigmoid_upper(-gap * inverse_t)
        return 1.0 + epsilon, 2.0 * epsilon
    above, below = position - low, high - position  # signed distances inside the faces w = +e_a and w = -e_a
    neurons = sigmoid_upper((above + half_width) * inverse_t) + sigmoid_upper((below + half_width) * inverse_t)
    curvature = (_curvature_upper(above - half_width, above + half_width, inverse_t)
                 + _curvature_upper(below - half_width, below + half_width, inverse_t))
    return neurons, curvature


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _output_bounds(neuron_sum_high, threshold, change_x, change_y, change_z, inverse_t):
    """Eq. (5)'s output bound from its input's upper bound and the input's change per axis:
    (largest, x, y, z)."""
    output_high = sigmoid_upper((neuron_sum_high - threshold) * inverse_t)
    slope = min(output_high, 0.25) * inverse_t
    spread_x = min(output_high, slope * change_x)
    spread_y = min(output_high, slope * change_y)
    spread_z = min(output_high, slope * change_z)
    return max(spread_x, max(spread_y, spread_z)), spread_x, spread_y, spread_z


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _written(bounds, out):
    """Write (largest, x, y, z) into ``out`` (3,); returns the largest."""
    out[0], out[1], out[2] = bounds[1], bounds[2], bounds[3]
    return bounds[0]


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def box_bounds(x, y, z, low_x, low_y, low_z, high_x, high_y, high_z, gap_x, gap_y, gap_z, half_width, step,
               inverse_t, far):
    """:func:`obstacle_spreads` of the axis-aligned box ``[low, high]`` in closed form, from scalars (the anchor's
    loop: an array handed to an inlined helper costs a reference count): (largest, x, y, z).

    ``gap_*``: the cube's distance to the box along each axis.
    """
    neurons_x, curvature_x = _face_pair(x, low_x, high_x, half_width, gap_x, far, inverse_t)
    neurons_y, curvature_y = _face_pair(y, low_y, high_y, half_width, gap_y, far, inverse_t)
    neurons_z, curvature_z = _face_pair(z, low_z, high_z, half_width, gap_z, far, inverse_t)
    per_curvature = step * inverse_t
    return _output_bounds(neurons_x + neurons_y + neurons_z, output_threshold(BOX_NEURONS), per_curvature * curvature_x,
                          per_curvature * curvature_y, per_curvature * curvature_z, inverse_t)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def box_spreads(x, y, z, low, high, j, gaps, half_width, step, inverse_t, far, out):
    """:func:`box_bounds` of box ``j`` of ``low``, ``high`` (J, 3) with ``gaps`` (3,), written into ``out``
    (3,); returns the largest."""
    return _written(box_bounds(x, y, z, low[j, 0], low[j, 1], low[j, 2], high[j, 0], high[j, 1], high[j, 2],
                               gaps[0], gaps[1], gaps[2], half_width, step, inverse_t, far), out)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _radial_bounds(x, y, centre_x, centre_y, radius, gap_x, gap_y, half_width, per_curvature, inverse_t, far):
    """(upper bound, change bound) of an upright cylinder's radial neuron over the cube.

    At ``far`` or more from the bounding box along x or y, the radial distance exceeds ``r`` by that much over
    the whole cube; else it is bounded from ``rho`` at the centre (1-Lipschitz).
    """
    side_gap = max(gap_x, gap_y)
    if side_gap >= far:
        radial_high = sigmoid_upper(-side_gap * inverse_t)
        return radial_high, per_curvature * radial_high
    dx, dy = x - centre_x, y - centre_y
    reach = half_width * math.sqrt(2.0)  # the radial distance changes with x and y only
    radius_gap = radius - math.sqrt(dx * dx + dy * dy)
    return (sigmoid_upper((radius_gap + reach) * inverse_t),
            per_curvature * _curvature_upper(radius_gap - reach, radius_gap + reach, inverse_t))


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def upright_cylinder_bounds(x, y, z, centre_x, centre_y, radius, low_z, high_z, gap_x, gap_y, gap_z, half_width,
                            step, inverse_t, far):
    """:func:`obstacle_spreads` of a cylinder whose axis is +-z (base centre ``centre_*``, caps at ``low_z``
    and ``high_z``, bounded as a box's faces on z), from scalars: (largest, x, y, z)."""
    per_curvature = step * inverse_t
    radial_high, radial_change = _radial_bounds(x, y, centre_x, centre_y, radius, gap_x, gap_y, half_width,
                                                per_curvature, inverse_t, far)
    caps, caps_curvature = _face_pair(z, low_z, high_z, half_width, gap_z, far, inverse_t)
    return _output_bounds(radial_high + caps, output_threshold(CYLINDER_NEURONS), radial_change, radial_change,
                          per_curvature * caps_curvature, inverse_t)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def upright_cylinder_spreads(x, y, z, cylinders, c, low, high, j, gaps, half_width, step, inverse_t, far, out):
    """:func:`upright_cylinder_bounds` of cylinder ``c`` (network row; ``j`` its obstacle row), written into
    ``out`` (3,); returns the largest."""
    return _written(upright_cylinder_bounds(x, y, z, cylinders[c, 0], cylinders[c, 1], cylinders[c, 6], low[j, 2],
                                            high[j, 2], gaps[0], gaps[1], gaps[2], half_width, step, inverse_t, far),
                    out)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def sphere_bounds(x, y, z, centre_x, centre_y, centre_z, radius, exponent, half_width, step, inverse_t):
    """:func:`obstacle_spreads` of a sphere (eq. 4's quadratic neuron), from scalars: (largest, x, y, z)."""
    power = radius * radius * radius if exponent == 3 else radius * radius
    dx, dy, dz = abs(x - centre_x), abs(y - centre_y), abs(z - centre_z)
    gx, gy, gz = max(dx - half_width, 0.0), max(dy - half_width, 0.0), max(dz - half_width, 0.0)
    # the neuron's change over a move: |2 delta (p_a - c_a) + delta**2| with |p_a - c_a| <= d_a + h
    return _output_bounds(power - (gx * gx + gy * gy + gz * gz), 0.5,
                          2.0 * step * (dx + half_width) + step * step, 2.0 * step * (dy + half_width) + step * step,
                          2.0 * step * (dz + half_width) + step * step, inverse_t)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def sphere_spreads(x, y, z, spheres, s, exponent, half_width, step, inverse_t, out):
    """:func:`sphere_bounds` of sphere ``s``, written into ``out`` (3,); returns the largest."""
    return _written(sphere_bounds(x, y, z, spheres[s, 0], spheres[s, 1], spheres[s, 2], spheres[s, 3], exponent,
                                  half_width, step, inverse_t), out)


def spread_bounds(network, index: ObstacleIndex, center, half_width: float, step: float) -> np.ndarray:
    """(J, 3) float: the bound ``beta_a(j)`` of every obstacle for the cube of half-width ``half_width`` round
    ``center`` (3,) and axis moves of ``step`` (model units), as the culled sweep's anchors compute it (remote
    obstacles get their own bound, not :func:`remote_spreads`'s shared one).

    ``network`` is :func:`sds_ompl.core.network.build_network`'s; ``index`` its :func:`obstacle_index`.
    """
    x, y, z = (float(value) for value in center)
    bounds, out, gaps = np.empty((len(index.kinds), 3)), np.empty(3), np.empty(3)
    first_sphere = len(network.offsets) - 1
    first_cylinder = first_sphere + len(network.spheres)
    for j, kind in enumerate(index.kinds):
        gaps[:] = np.maximum(index.low[j] - (np.array([x, y, z]) + half_width),
                             (np.array([x, y, z]) - half_width) - index.high[j])
        if kind == _KIND_BOX:
            box_spreads(x, y, z, index.low, index.high, j, gaps, half_width, step, network.inverse_t, FAR_GAP, out)
        elif kind == _KIND_CYLINDER:
            upright_cylinder_spreads(x, y, z, network.cylinders, j - first_cylinder, index.low, index.high, j, gaps,
                                     half_width, step, network.inverse_t, FAR_GAP, out)
        elif kind == _KIND_SPHERE:
            sphere_spreads(x, y, z, network.spheres, j - first_sphere, network.exponent, half_width, step,
                           network.inverse_t, out)
        else:
            obstacle_spreads(x, y, z, j, network, index.plane_norms, half_width, step, out)
        bounds[j] = out
    return bounds


def remote_spreads(half_width, step, inverse_t, exponent, gap=REMOTE_GAP) -> np.ndarray:
    """(4,) float: per kind of :class:`ObstacleIndex`, the largest spread of a *remote* obstacle (``inf`` where
    no such bound is made: kind 0, and spheres with the exponent 3, whose ``r**3`` can outgrow the gap).

    Remote, by the gaps ``g_x, g_y, g_z`` between the cube and the obstacle's bounding box: a box with all
    three at least ``gap`` (three face neurons at most ``sigmoid(-gap / T)``); a sphere with any one (then
    ``r**2 - |p - c|**2 <= -gap**2``); an upright cylinder with ``g_z`` and the larger of ``g_x`` and ``g_y``
    (the radial neuron and a cap below ``sigmoid(-gap / T)``).  The face-pair and radial bounds fall as the
    gaps grow, so the bound at ``gap`` holds for any larger gaps.
    """
    out, gaps = np.empty(3), np.full(3, float(gap))
    unit = np.array([[0.0, 0.0, 0.0]]), np.array([[1.0, 1.0, 1.0]])  # the far face pairs read only the gaps
    bounds = np.full(4, np.inf)
    bounds[_KIND_BOX] = box_spreads(0.0, 0.0, 0.0, *unit, 0, gaps, half_width, step, inverse_t, gap, out)
    cylinder = np.array([[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0]])
    bounds[_KIND_CYLINDER] = upright_cylinder_spreads(0.0, 0.0, 0.0, cylinder, 0, *unit, 0, gaps, half_width, step,
                                                      inverse_t, gap, out)
    if exponent == 2:
        bounds[_KIND_SPHERE] = 1.0 / (1.0 + math.exp((gap * gap + 0.5) * inverse_t))
    return bounds


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def is_remote(kind, gap_x, gap_y, gap_z, gap):
    """bool: whether an obstacle of ``kind`` with these bounding-box gaps is remote (:func:`remote_spreads`)."""
    if kind == _KIND_BOX:
        return min(gap_x, min(gap_y, gap_z)) >= gap
    if kind == _KIND_SPHERE:
        return max(gap_x, max(gap_y, gap_z)) >= gap
    if kind == _KIND_CYLINDER:
        return max(gap_x, gap_y) >= gap and gap_z >= gap
    return False


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _plane_bound(x, y, z, planes, norms, k, half_width, step, inverse_t):
    """(upper bound of plane neuron ``k`` over the cube, of its change per unit of ``|w_a|`` over a move)."""
    signed = planes[k, 0] * x + planes[k, 1] * y + planes[k, 2] * z + planes[k, 3]
    reach = half_width * norms[k]
    low, high = signed - reach, signed + reach
    return sigmoid_upper(high * inverse_t), step * inverse_t * _curvature_upper(low, high, inverse_t)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _polytope_spreads(x, y, z, first, last, planes, norms, half_width, step, inverse_t, out):
    neuron_high = 0.0
    change_x = change_y = change_z = 0.0
    for k in range(first, last):
        neuron, slope = _plane_bound(x, y, z, planes, norms, k, half_width, step, inverse_t)
        neuron_high += neuron
        change_x += abs(planes[k, 0]) * slope
        change_y += abs(planes[k, 1]) * slope
        change_z += abs(planes[k, 2]) * slope
    output_high = sigmoid_upper((neuron_high - output_threshold(last - first)) * inverse_t)
    output_slope = min(output_high, 0.25) * inverse_t
    out[0] = min(output_high, output_slope * change_x)
    out[1] = min(output_high, output_slope * change_y)
    out[2] = min(output_high, output_slope * change_z)


@numba.njit(cache=True, nogil=True, error_model="numpy")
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
        gap_squared = gx * gx + gy * gy + gz * gz
        output_high = sigmoid_upper((power - gap_squared - output_threshold(SPHERE_NEURONS)) * inverse_t)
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
            neuron, slope = _plane_bound(x, y, z, planes, norms, k, half_width, step, inverse_t)
            neuron_high += neuron
            change_x += abs(planes[k, 0]) * slope
            change_y += abs(planes[k, 1]) * slope
            change_z += abs(planes[k, 2]) * slope
        output_high = sigmoid_upper((neuron_high - output_threshold(CYLINDER_NEURONS)) * inverse_t)
        output_slope = min(output_high, 0.25) * inverse_t
        out[0] = min(output_high, output_slope * change_x)
        out[1] = min(output_high, output_slope * change_y)
        out[2] = min(output_high, output_slope * change_z)
    return max(out[0], max(out[1], out[2]))
