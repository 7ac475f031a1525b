"""The compiled six-direction sweep with certified culling (:mod:`sds_ompl.core.culling`): same moves, less work.

Each node keeps an *anchor* (its position when its obstacle lists were
made) and, from :func:`~sds_ompl.core.culling.obstacle_spreads` over the cube
of half-width ``rho + delta`` round the anchor, two lists: the *first tier*
(spread bound above :attr:`CullTolerances.first_tier`) and the *kept*
obstacles (above :attr:`CullTolerances.kept`), with the summed bounds of what
each list leaves out, per axis.  A node is evaluated on its first tier; its
candidates' energy gains are then known within ``w_c`` times the left-out
bound of each candidate's axis.  When the best candidate (staying put
included) beats every other by more than both bounds and the margin, it is
the uncut sweep's choice too; otherwise the kept list is added, and if that
still does not separate them the node is evaluated on every obstacle.  A node
that drifts more than ``rho`` from its anchor is anchored again.

Only differences are computed, so a culled phase records the path energy
``L`` of each sweep exactly but not ``C`` or ``E`` (NaN in the history); the
final path's energies are evaluated when asked for.  The convergence test
``E`` decreasing by no more than the tolerance uses the certified bounds of
the sweep's decrease, and evaluates the moved nodes in full in the rare sweep
whose bounds straddle the tolerance.
"""

import math
from typing import NamedTuple

import numba
import numpy as np

from .culling import (
    CULL, FAR_GAP, CullTolerances, box_spreads, obstacle_spreads, sphere_spreads, upright_cylinder_spreads,
)
from .energy import cylinder_radial_neuron, sigmoid_scalar, sphere_output

__all__ = ["CulledNodes", "CullCounts", "CullSweep", "culled_nodes", "cull_sweep", "run_culled_sweeps"]


class CulledNodes(NamedTuple):
    """Per-node state of the culled sweep (model units), updated in place."""

    path: np.ndarray  # (N, 3)
    dirty: np.ndarray  # (N,) bool, as in the uncut sweep
    anchor: np.ndarray  # (N, 3); NaN: not anchored yet
    kept: np.ndarray  # (N, J) int64: the tiers' obstacles, tier after tier
    tier_ends: np.ndarray  # (N, 3) int64: where each tier ends in kept[i]
    left: np.ndarray  # (N, 3, 3): spread bounds, per axis, of every obstacle after tier t
    factors: np.ndarray  # (7, P + 2C): exp(-delta w_k[axis] / T) of each move, then ones
    counts: np.ndarray  # (7,) int64: see CullCounts
    scratch: np.ndarray  # (2, F + 1): a polytope's exponentials and neurons at the node
    spread: np.ndarray  # (3,)
    gaps: np.ndarray  # (3,)
    tier_buffers: np.ndarray  # (3, J) int64
    before: np.ndarray  # (N, 3): the path at the start of the sweep


class CullCounts(NamedTuple):
    """What the culled sweeps of a search did (``CulledNodes.counts``), every phase together."""

    evaluations: int  # node evaluations
    first_tier: int  # settled on the first tier
    second_tier: int  # settled once the second tier was added
    third_tier: int  # settled once the third tier was added
    full: int  # evaluated on every obstacle
    anchors: int  # anchor scans
    evaluated_obstacles: int  # obstacle evaluations (each: the node and its six candidates)


class CullSweep(NamedTuple):
    """What stays fixed over a culled phase (model units)."""

    step: float
    tolerance: float
    weight: float
    low: np.ndarray
    high: np.ndarray
    drift: float  # rho
    half_width: float  # rho + step
    tiers: np.ndarray  # (3,)
    margin: float
    far_gap: float
    move_factor: float  # exp(-step / T): an axis-aligned face's exponential after a step into it


def culled_nodes(model_path, network, step, carried=None):
    """Fresh :class:`CulledNodes` for a path (model units) and the move factors of ``step``.

    ``carried``: the nodes of an earlier phase with the same network, step and node count, whose anchors and
    obstacle lists stay valid (they depend on the anchors, not on the path).
    """
    n = len(model_path)
    if carried is not None and len(carried.path) == n:
        return carried._replace(path=model_path, dirty=np.ones(n, dtype=np.bool_), counts=np.zeros(7, dtype=np.int64))
    planes = len(network.neuron_planes)
    obstacles = len(network.offsets) - 1 + len(network.spheres) + len(network.cylinders)
    faces = int(np.max(np.diff(network.offsets), initial=0))
    factors = np.ones((7, planes))
    for d in range(6):
        signed = step if d % 2 == 0 else -step
        factors[d] = np.exp(-signed * network.neuron_planes[:, d // 2] * network.inverse_t)
    return CulledNodes(
        path=model_path, dirty=np.ones(n, dtype=np.bool_), anchor=np.full((n, 3), np.nan),
        kept=np.empty((n, obstacles), dtype=np.int64), tier_ends=np.zeros((n, 3), dtype=np.int64),
        left=np.zeros((n, 3, 3)), factors=factors, counts=np.zeros(7, dtype=np.int64),
        scratch=np.empty((2, faces + 1)), spread=np.empty(3), gaps=np.empty(3), tier_buffers=np.empty((3, obstacles), dtype=np.int64),
        before=np.empty((n, 3)),
    )


def cull_sweep(network, step, tolerance, weight, low, high, tolerances: CullTolerances = CULL) -> CullSweep:
    """The :class:`CullSweep` of a phase (model units)."""
    drift = tolerances.drift_steps * step
    return CullSweep(
        float(step), float(tolerance), float(weight), low, high, float(drift), float(drift + step),
        np.array(tolerances.tiers, dtype=float), float(tolerances.margin), float(FAR_GAP),
        float(math.exp(-step * network.inverse_t)),
    )


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _anchor(nodes, i, network, index, sweep):
    """Make node ``i``'s tiers and left-out bounds for the cube round its position."""
    x, y, z = nodes.path[i, 0], nodes.path[i, 1], nodes.path[i, 2]
    h, far, step, inverse_t = sweep.half_width, sweep.far_gap, sweep.step, network.inverse_t
    tiers, spread, buffers, gaps = sweep.tiers, nodes.spread, nodes.tier_buffers, nodes.gaps
    first_cylinder = index.kinds.shape[0] - network.cylinders.shape[0]
    first_sphere = first_cylinder - network.spheres.shape[0]
    size_0 = size_1 = size_2 = 0
    left = nodes.left
    for t in range(3):
        for a in range(3):
            left[i, t, a] = 0.0
    for j in range(nodes.kept.shape[1]):
        kind = index.kinds[j]
        if kind == 1 or kind == 3:
            gaps[0] = max(index.low[j, 0] - (x + h), (x - h) - index.high[j, 0])
            gaps[1] = max(index.low[j, 1] - (y + h), (y - h) - index.high[j, 1])
            gaps[2] = max(index.low[j, 2] - (z + h), (z - h) - index.high[j, 2])
            if kind == 1:
                largest = box_spreads(x, y, z, index.low, index.high, j, gaps, h, step, inverse_t, far, spread)
            else:
                largest = upright_cylinder_spreads(x, y, z, network.cylinders, j - first_cylinder, index.low,
                                                   index.high, j, gaps, h, step, inverse_t, far, spread)
        elif kind == 2:
            largest = sphere_spreads(x, y, z, network.spheres, j - first_sphere, network.exponent, h, step,
                                     inverse_t, spread)
        else:
            largest = obstacle_spreads(x, y, z, j, network, index.plane_norms, h, step, spread)
        if largest > tiers[0]:
            buffers[0, size_0] = j
            size_0 += 1
            continue
        if largest > tiers[1]:
            buffers[1, size_1] = j
            size_1 += 1
            tier = 1
        elif largest > tiers[2]:
            buffers[2, size_2] = j
            size_2 += 1
            tier = 2
        else:
            tier = 3
        for t in range(tier):  # an obstacle of tier 3 (dropped) is left out by every tier
            for a in range(3):
                left[i, t, a] += spread[a]
    for m in range(size_0):
        nodes.kept[i, m] = buffers[0, m]
    for m in range(size_1):
        nodes.kept[i, size_0 + m] = buffers[1, m]
    for m in range(size_2):
        nodes.kept[i, size_0 + size_1 + m] = buffers[2, m]
    nodes.tier_ends[i, 0] = size_0
    nodes.tier_ends[i, 1] = size_0 + size_1
    nodes.tier_ends[i, 2] = size_0 + size_1 + size_2
    nodes.anchor[i, 0], nodes.anchor[i, 1], nodes.anchor[i, 2] = x, y, z
    nodes.counts[5] += 1


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _add_box_changes(x, y, z, low, high, j, inverse_t, into, away, change):
    """``change[d] += o(candidate d) - o(x, y, z)`` of the axis-aligned box ``j`` (eqs. 3, 5): a move along an
    axis changes only that axis's two face neurons; ``into = exp(-delta / T)``, ``away = exp(delta / T)``."""
    ex_low, ex_high = math.exp(-(x - low[j, 0]) * inverse_t), math.exp(-(high[j, 0] - x) * inverse_t)
    ey_low, ey_high = math.exp(-(y - low[j, 1]) * inverse_t), math.exp(-(high[j, 1] - y) * inverse_t)
    ez_low, ez_high = math.exp(-(z - low[j, 2]) * inverse_t), math.exp(-(high[j, 2] - z) * inverse_t)
    ux = 1.0 / (1.0 + ex_low) + 1.0 / (1.0 + ex_high)
    uy = 1.0 / (1.0 + ey_low) + 1.0 / (1.0 + ey_high)
    uz = 1.0 / (1.0 + ez_low) + 1.0 / (1.0 + ez_high)
    here = sigmoid_scalar((ux + uy + uz - 5.5) * inverse_t)
    rest = uy + uz - 5.5
    change[0] += sigmoid_scalar((rest + 1.0 / (1.0 + ex_low * into) + 1.0 / (1.0 + ex_high * away)) * inverse_t) - here
    change[1] += sigmoid_scalar((rest + 1.0 / (1.0 + ex_low * away) + 1.0 / (1.0 + ex_high * into)) * inverse_t) - here
    rest = ux + uz - 5.5
    change[2] += sigmoid_scalar((rest + 1.0 / (1.0 + ey_low * into) + 1.0 / (1.0 + ey_high * away)) * inverse_t) - here
    change[3] += sigmoid_scalar((rest + 1.0 / (1.0 + ey_low * away) + 1.0 / (1.0 + ey_high * into)) * inverse_t) - here
    rest = ux + uy - 5.5
    change[4] += sigmoid_scalar((rest + 1.0 / (1.0 + ez_low * into) + 1.0 / (1.0 + ez_high * away)) * inverse_t) - here
    change[5] += sigmoid_scalar((rest + 1.0 / (1.0 + ez_low * away) + 1.0 / (1.0 + ez_high * into)) * inverse_t) - here


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _add_sphere_changes(x, y, z, spheres, s, inverse_t, exponent, step, change):
    """``change[d] += o(candidate d) - o(x, y, z)`` of sphere ``s`` (eqs. 4-5)."""
    here = sphere_output(x, y, z, spheres, s, inverse_t, exponent)
    change[0] += sphere_output(x + step, y, z, spheres, s, inverse_t, exponent) - here
    change[1] += sphere_output(x - step, y, z, spheres, s, inverse_t, exponent) - here
    change[2] += sphere_output(x, y + step, z, spheres, s, inverse_t, exponent) - here
    change[3] += sphere_output(x, y - step, z, spheres, s, inverse_t, exponent) - here
    change[4] += sphere_output(x, y, z + step, spheres, s, inverse_t, exponent) - here
    change[5] += sphere_output(x, y, z - step, spheres, s, inverse_t, exponent) - here


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _add_cylinder_changes(x, y, z, cylinders, c, planes, caps, factors, inverse_t, step, change):
    """``change[d] += o(candidate d) - o(x, y, z)`` of cylinder ``c``, whose cap planes are rows ``caps`` and
    ``caps + 1`` of ``planes``."""
    base, top = caps, caps + 1
    signed_base = planes[base, 0] * x + planes[base, 1] * y + planes[base, 2] * z + planes[base, 3]
    signed_top = planes[top, 0] * x + planes[top, 1] * y + planes[top, 2] * z + planes[top, 3]
    base_exponential, top_exponential = math.exp(-signed_base * inverse_t), math.exp(-signed_top * inverse_t)
    base_neuron, top_neuron = 1.0 / (1.0 + base_exponential), 1.0 / (1.0 + top_exponential)
    radial = cylinder_radial_neuron(x, y, z, cylinders, c, inverse_t)
    here = sigmoid_scalar((radial + base_neuron + top_neuron - 2.5) * inverse_t)
    for d in range(6):
        delta = step if d % 2 == 0 else -step
        axis = d // 2
        cx = x + delta if axis == 0 else x
        cy = y + delta if axis == 1 else y
        cz = z + delta if axis == 2 else z
        base_factor, top_factor = factors[d, base], factors[d, top]
        moved_base = base_neuron if base_factor == 1.0 else 1.0 / (1.0 + base_exponential * base_factor)
        moved_top = top_neuron if top_factor == 1.0 else 1.0 / (1.0 + top_exponential * top_factor)
        moved_radial = cylinder_radial_neuron(cx, cy, cz, cylinders, c, inverse_t) if axis != 2 else radial
        change[d] += sigmoid_scalar((moved_radial + moved_base + moved_top - 2.5) * inverse_t) - here


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _add_polytope_changes(x, y, z, first, last, planes, factors, inverse_t, scratch, change):
    """``change[d] += o(candidate d) - o(x, y, z)`` of the convex obstacle of planes ``first:last`` (eqs. 3, 5).

    Array arguments only: a call that passes the sweep's named tuples counts references to each of their
    arrays, which costs more than this obstacle's arithmetic.
    """
    neuron_sum = 0.0
    for k in range(first, last):
        signed = planes[k, 0] * x + planes[k, 1] * y + planes[k, 2] * z + planes[k, 3]
        exponential = math.exp(-signed * inverse_t)
        neuron = 1.0 / (1.0 + exponential)
        scratch[0, k - first] = exponential
        scratch[1, k - first] = neuron
        neuron_sum += neuron
    threshold = last - first - 0.5
    here = sigmoid_scalar((neuron_sum - threshold) * inverse_t)
    for d in range(6):
        moved_sum = 0.0
        for k in range(first, last):
            factor = factors[d, k]
            moved_sum += scratch[1, k - first] if factor == 1.0 else 1.0 / (1.0 + scratch[0, k - first] * factor)
        change[d] += sigmoid_scalar((moved_sum - threshold) * inverse_t) - here


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _point_energy(x, y, z, offsets, planes, spheres, cylinders, inverse_t, exponent):
    """Eq. (6) at one point over every obstacle, from scratch (model units)."""
    polytopes = offsets.shape[0] - 1
    q = 0.0
    for j in range(polytopes):
        neuron_sum = 0.0
        for k in range(offsets[j], offsets[j + 1]):
            neuron_sum += sigmoid_scalar((planes[k, 0] * x + planes[k, 1] * y + planes[k, 2] * z + planes[k, 3])
                                         * inverse_t)
        q += sigmoid_scalar((neuron_sum - (offsets[j + 1] - offsets[j] - 0.5)) * inverse_t)
    for s in range(spheres.shape[0]):
        q += sphere_output(x, y, z, spheres, s, inverse_t, exponent)
    caps = offsets[polytopes]
    for c in range(cylinders.shape[0]):
        base, top = caps + 2 * c, caps + 2 * c + 1
        neuron_sum = cylinder_radial_neuron(x, y, z, cylinders, c, inverse_t)
        neuron_sum += sigmoid_scalar((planes[base, 0] * x + planes[base, 1] * y + planes[base, 2] * z
                                      + planes[base, 3]) * inverse_t)
        neuron_sum += sigmoid_scalar((planes[top, 0] * x + planes[top, 1] * y + planes[top, 2] * z
                                      + planes[top, 3]) * inverse_t)
        q += sigmoid_scalar((neuron_sum - 2.5) * inverse_t)
    return q


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _segment_energy(x, y, z, path, i):
    ax, ay, az = path[i - 1, 0], path[i - 1, 1], path[i - 1, 2]
    bx, by, bz = path[i + 1, 0], path[i + 1, 1], path[i + 1, 2]
    return ((x - ax) * (x - ax) + (y - ay) * (y - ay) + (z - az) * (z - az)
            + (bx - x) * (bx - x) + (by - y) * (by - y) + (bz - z) * (bz - z))


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _certified_choice(gains, allowed, left, i, tier, weight, margin):
    """The move (-1: stay) whose gain beats every other option's by more than the bounds ``left[i, tier]`` of
    what was left out, or -2."""
    best, best_gain = -1, 0.0
    for d in range(6):
        if allowed[d] and gains[d] < best_gain:
            best, best_gain = d, gains[d]
    best_upper = best_gain + (weight * left[i, tier, best // 2] if best >= 0 else 0.0)
    if best >= 0 and not best_upper < -margin:
        return -2  # staying put might be as good
    for d in range(6):
        if allowed[d] and d != best and not gains[d] - weight * left[i, tier, d // 2] > best_upper + margin:
            return -2
    return best


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _path_energy(path):
    total = 0.0
    for i in range(path.shape[0] - 1):
        for axis in range(3):
            d = path[i + 1, axis] - path[i, axis]
            total += d * d
    return total


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _add_changes(x, y, z, j, network, index, nodes, sweep, change):
    """``change[d] += o_j(candidate d) - o_j(x, y, z)`` of obstacle ``j`` for the six moves (eq. 5)."""
    kind = index.kinds[j]
    polytopes = network.offsets.shape[0] - 1
    if kind == 1:
        _add_box_changes(x, y, z, index.low, index.high, j, network.inverse_t, sweep.move_factor,
                         1.0 / sweep.move_factor, change)
    elif j < polytopes:
        _add_polytope_changes(x, y, z, network.offsets[j], network.offsets[j + 1], network.neuron_planes,
                              nodes.factors, network.inverse_t, nodes.scratch, change)
    elif j < polytopes + network.spheres.shape[0]:
        _add_sphere_changes(x, y, z, network.spheres, j - polytopes, network.inverse_t, network.exponent,
                            sweep.step, change)
    else:
        c = j - polytopes - network.spheres.shape[0]
        _add_cylinder_changes(x, y, z, network.cylinders, c, network.neuron_planes, network.offsets[polytopes] + 2 * c,
                              nodes.factors, network.inverse_t, sweep.step, change)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _gains(x, y, z, path, i, here, weight, step, change, gains):
    for d in range(6):
        delta = step if d % 2 == 0 else -step
        axis = d // 2
        cx = x + delta if axis == 0 else x
        cy = y + delta if axis == 1 else y
        cz = z + delta if axis == 2 else z
        gains[d] = _segment_energy(cx, cy, cz, path, i) - here + weight * change[d]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _exact_choice(x, y, z, path, i, here, offsets, planes, spheres, cylinders, inverse_t, exponent, step, weight,
                  allowed):
    """(move or -1, its gain) over every obstacle, as the uncut sweep decides (the first of equal bests)."""
    q_here = _point_energy(x, y, z, offsets, planes, spheres, cylinders, inverse_t, exponent)
    choice, best_gain = -1, 0.0
    for d in range(6):
        if not allowed[d]:
            continue
        delta = step if d % 2 == 0 else -step
        axis = d // 2
        cx = x + delta if axis == 0 else x
        cy = y + delta if axis == 1 else y
        cz = z + delta if axis == 2 else z
        gain = (_segment_energy(cx, cy, cz, path, i) - here
                + weight * (_point_energy(cx, cy, cz, offsets, planes, spheres, cylinders, inverse_t, exponent)
                            - q_here))
        if gain < best_gain:
            choice, best_gain = d, gain
    return choice, best_gain


@numba.njit(cache=True, nogil=True, error_model="numpy")
def run_culled_sweeps(nodes, network, index, sweep, history, first, max_sweeps):
    """Up to ``max_sweeps`` culled sweeps, writing history rows from ``first`` (L exact, C and E NaN).

    Returns (sweeps that changed the path, converged flag).
    """
    path, dirty, counts = nodes.path, nodes.dirty, nodes.counts
    n = path.shape[0]
    step, weight, margin = sweep.step, sweep.weight, sweep.margin
    gains = np.empty(6)
    change = np.empty(6)
    allowed = np.empty(6, dtype=np.bool_)
    done = 0
    while done < max_sweeps:
        moved = 0
        decrease_low = decrease_high = 0.0
        nodes.before[:, :] = path
        for i in range(1, n - 1):
            if not dirty[i]:
                continue
            x, y, z = path[i, 0], path[i, 1], path[i, 2]
            if not (abs(x - nodes.anchor[i, 0]) <= sweep.drift and abs(y - nodes.anchor[i, 1]) <= sweep.drift
                    and abs(z - nodes.anchor[i, 2]) <= sweep.drift):
                _anchor(nodes, i, network, index, sweep)  # also when unanchored (NaN compares False)
            counts[0] += 1
            here = _segment_energy(x, y, z, path, i)
            for d in range(6):
                moved_to = path[i, d // 2] + (step if d % 2 == 0 else -step)
                allowed[d] = sweep.low[d // 2] <= moved_to <= sweep.high[d // 2]
                change[d] = 0.0
            choice, start = -2, 0
            for tier in range(3):
                end = nodes.tier_ends[i, tier]
                for m in range(start, end):
                    _add_changes(x, y, z, nodes.kept[i, m], network, index, nodes, sweep, change)
                counts[6] += end - start
                start = end
                _gains(x, y, z, path, i, here, weight, step, change, gains)
                choice = _certified_choice(gains, allowed, nodes.left, i, tier, weight, margin)
                if choice != -2:
                    counts[1 + tier] += 1
                    if choice >= 0:
                        decrease_low -= gains[choice] + weight * nodes.left[i, tier, choice // 2]
                        decrease_high -= gains[choice] - weight * nodes.left[i, tier, choice // 2]
                    break
            if choice == -2:
                counts[4] += 1
                counts[6] += nodes.kept.shape[1]
                choice, best_gain = _exact_choice(
                    x, y, z, path, i, here, network.offsets, network.neuron_planes, network.spheres,
                    network.cylinders, network.inverse_t, network.exponent, step, weight, allowed)
                if choice >= 0:
                    decrease_low -= best_gain
                    decrease_high -= best_gain
            if choice < 0:
                dirty[i] = False
                continue
            path[i, choice // 2] += step if choice % 2 == 0 else -step
            dirty[i - 1] = True
            dirty[i + 1] = True
            moved += 1
        if moved == 0:
            return done, True
        length_energy = _path_energy(path)
        row = first + done
        history.total[row] = np.nan
        history.path[row] = length_energy
        history.collision[row] = np.nan
        history.step[row] = step
        done += 1
        if decrease_high <= sweep.tolerance:
            return done, True
        if decrease_low <= sweep.tolerance:  # the bounds straddle the tolerance: the moved nodes in full
            collision_change = 0.0
            for i in range(1, n - 1):
                if path[i, 0] != nodes.before[i, 0] or path[i, 1] != nodes.before[i, 1] or (
                        path[i, 2] != nodes.before[i, 2]):
                    collision_change += _point_energy(
                        path[i, 0], path[i, 1], path[i, 2], network.offsets, network.neuron_planes, network.spheres,
                        network.cylinders, network.inverse_t, network.exponent)
                    collision_change -= _point_energy(
                        nodes.before[i, 0], nodes.before[i, 1], nodes.before[i, 2], network.offsets,
                        network.neuron_planes, network.spheres, network.cylinders, network.inverse_t, network.exponent)
            if _path_energy(nodes.before) - length_energy - weight * collision_change <= sweep.tolerance:
                return done, True
    return done, False
