"""The culled sweep's per-node kernels: anchoring a node (its obstacles' spread bounds sorted into tiers), the
obstacles' energy changes over the six moves, and the certified and the exact choice of a move.

:func:`sds_ompl.core.culled_sweep.run_culled_sweeps` calls them node by node; they are compiled with numba and
inlined where marked.
"""

import math

import numba

from .culling import (
    FAR_GAP,
    box_spreads,
    is_remote,
    obstacle_spreads,
    sphere_spreads,
    upright_cylinder_spreads,
)
from .energy import axis_move, cylinder_radial_neuron, sigmoid_scalar, sphere_output
from .energy import node_segments_energy as _segment_energy

__all__: list[str] = []  # kernels of run_culled_sweeps


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _anchor(nodes, i, network, index, sweep):
    """Make node ``i``'s tiers and left-out bounds for the cube round its position, and for each obstacle of a
    tier the axes whose moves it changes by more than the last tier (``nodes.kept_axes``, bit ``a`` for axis
    ``a``): the moves along the others are not evaluated."""
    x, y, z = nodes.path[i, 0], nodes.path[i, 1], nodes.path[i, 2]
    h, step, inverse_t = sweep.half_width, sweep.step, network.inverse_t
    first_sphere = network.offsets.shape[0] - 1  # polytopes, then spheres, then cylinders
    tiers, spread, buffers, gaps = sweep.tiers, nodes.spread, nodes.tier_buffers, nodes.gaps
    kinds, low, high, norms = index.kinds, index.low, index.high, index.plane_norms
    spheres, cylinders, exponent = network.spheres, network.cylinders, network.exponent
    remote_gap, remote = sweep.remote_gap, sweep.remote
    count = tiers.shape[0]
    last_tier = tiers[count - 1]
    axis_buffers = nodes.axis_buffers
    sizes, sums = nodes.tier_sizes, nodes.tier_sums
    remote_bound = 0.0
    left = nodes.left
    for t in range(count + 1):
        sizes[t] = 0
        sums[t, 0] = sums[t, 1] = sums[t, 2] = 0.0
    for j in range(kinds.shape[0]):
        kind = kinds[j]
        if kind == 0:
            largest = obstacle_spreads(x, y, z, j, network, norms, h, step, spread)
        else:
            gaps[0] = max(low[j, 0] - (x + h), (x - h) - high[j, 0])
            gaps[1] = max(low[j, 1] - (y + h), (y - h) - high[j, 1])
            gaps[2] = max(low[j, 2] - (z + h), (z - h) - high[j, 2])
            if remote[kind] < math.inf and is_remote(kind, gaps[0], gaps[1], gaps[2], remote_gap):
                remote_bound += remote[kind]
                continue
            # the kinds' closed forms dispatched here, not through a shared inlined helper: that cost the anchor
            # 1.6x (measured), and spread_bounds repeats this dispatch in Python for the tests
            if kind == 1:
                largest = box_spreads(x, y, z, low, high, j, gaps, h, step, inverse_t, FAR_GAP, spread)
            elif kind == 3:
                largest = upright_cylinder_spreads(x, y, z, cylinders, j - first_sphere - spheres.shape[0], low,
                                                   high, j, gaps, h, step, inverse_t, FAR_GAP, spread)
            else:
                largest = sphere_spreads(x, y, z, spheres, j - first_sphere, exponent, h, step, inverse_t, spread)
        tier = 0  # count: no tier, left out by every tier
        while tier < count and not largest > tiers[tier]:
            tier += 1
        if tier < count:
            buffers[tier, sizes[tier]] = j
            # an axis whose spread is below the last tier is not evaluated: its bound joins what every tier leaves
            # out (and stays in this tier's sum too, which only earlier tiers read)
            axes = 0
            for a in range(3):
                if spread[a] > last_tier:
                    axes |= 1 << a
                else:
                    sums[count, a] += spread[a]
            axis_buffers[tier, sizes[tier]] = axes
        sizes[tier] += 1
        sums[tier, 0] += spread[0]
        sums[tier, 1] += spread[1]
        sums[tier, 2] += spread[2]
    # what tier t leaves out: the later tiers, the obstacles of no tier and the remote ones
    left_x = left_y = left_z = remote_bound
    for t in range(count - 1, -1, -1):
        left_x += sums[t + 1, 0]
        left_y += sums[t + 1, 1]
        left_z += sums[t + 1, 2]
        left[i, t, 0], left[i, t, 1], left[i, t, 2] = left_x, left_y, left_z
    end = 0
    for t in range(count):
        for m in range(sizes[t]):
            nodes.kept[i, end + m] = buffers[t, m]
            nodes.kept_axes[i, end + m] = axis_buffers[t, m]
        end += sizes[t]
        nodes.tier_ends[i, t] = end
    nodes.anchor[i, 0], nodes.anchor[i, 1], nodes.anchor[i, 2] = x, y, z
    nodes.tiers_done[i] = 0
    nodes.counts[4] += 1


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _box_moved(rest, low_exponential, high_exponential, inverse_t):
    """A box's output after a move along one axis: ``rest`` is the other axes' neurons less the threshold, the
    exponentials those of the moved axis's two faces at the candidate."""
    return sigmoid_scalar((rest + 1.0 / (1.0 + low_exponential) + 1.0 / (1.0 + high_exponential)) * inverse_t)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _add_box_changes(x, y, z, low, high, j, axes, inverse_t, into, away, change):
    """``change[d] += o(candidate d) - o(x, y, z)`` of the axis-aligned box ``j`` (eqs. 3, 5) for the moves along
    the axes of the bit mask ``axes``: a move along an axis changes only that axis's two face neurons;
    ``into = exp(-delta / T)``, ``away = exp(delta / T)``."""
    ex_low, ex_high = math.exp(-(x - low[j, 0]) * inverse_t), math.exp(-(high[j, 0] - x) * inverse_t)
    ey_low, ey_high = math.exp(-(y - low[j, 1]) * inverse_t), math.exp(-(high[j, 1] - y) * inverse_t)
    ez_low, ez_high = math.exp(-(z - low[j, 2]) * inverse_t), math.exp(-(high[j, 2] - z) * inverse_t)
    ux = 1.0 / (1.0 + ex_low) + 1.0 / (1.0 + ex_high)
    uy = 1.0 / (1.0 + ey_low) + 1.0 / (1.0 + ey_high)
    uz = 1.0 / (1.0 + ez_low) + 1.0 / (1.0 + ez_high)
    here = sigmoid_scalar((ux + uy + uz - 5.5) * inverse_t)
    if axes & 1:
        change[0] += _box_moved(uy + uz - 5.5, ex_low * into, ex_high * away, inverse_t) - here
        change[1] += _box_moved(uy + uz - 5.5, ex_low * away, ex_high * into, inverse_t) - here
    if axes & 2:
        change[2] += _box_moved(ux + uz - 5.5, ey_low * into, ey_high * away, inverse_t) - here
        change[3] += _box_moved(ux + uz - 5.5, ey_low * away, ey_high * into, inverse_t) - here
    if axes & 4:
        change[4] += _box_moved(ux + uy - 5.5, ez_low * into, ez_high * away, inverse_t) - here
        change[5] += _box_moved(ux + uy - 5.5, ez_low * away, ez_high * into, inverse_t) - here


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _add_sphere_changes(x, y, z, spheres, s, axes, inverse_t, exponent, step, change):
    """``change[d] += o(candidate d) - o(x, y, z)`` of sphere ``s`` (eqs. 4-5), moves along the axes ``axes``."""
    here = sphere_output(x, y, z, spheres, s, inverse_t, exponent)
    if axes & 1:
        change[0] += sphere_output(x + step, y, z, spheres, s, inverse_t, exponent) - here
        change[1] += sphere_output(x - step, y, z, spheres, s, inverse_t, exponent) - here
    if axes & 2:
        change[2] += sphere_output(x, y + step, z, spheres, s, inverse_t, exponent) - here
        change[3] += sphere_output(x, y - step, z, spheres, s, inverse_t, exponent) - here
    if axes & 4:
        change[4] += sphere_output(x, y, z + step, spheres, s, inverse_t, exponent) - here
        change[5] += sphere_output(x, y, z - step, spheres, s, inverse_t, exponent) - here


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _add_cylinder_changes(x, y, z, cylinders, c, axes, planes, caps, factors, inverse_t, step, change):
    """``change[d] += o(candidate d) - o(x, y, z)`` of cylinder ``c``, whose cap planes are rows ``caps`` and
    ``caps + 1`` of ``planes``, moves along the axes ``axes``."""
    base, top = caps, caps + 1
    signed_base = planes[base, 0] * x + planes[base, 1] * y + planes[base, 2] * z + planes[base, 3]
    signed_top = planes[top, 0] * x + planes[top, 1] * y + planes[top, 2] * z + planes[top, 3]
    base_exponential, top_exponential = math.exp(-signed_base * inverse_t), math.exp(-signed_top * inverse_t)
    base_neuron, top_neuron = 1.0 / (1.0 + base_exponential), 1.0 / (1.0 + top_exponential)
    radial = cylinder_radial_neuron(x, y, z, cylinders, c, inverse_t)
    here = sigmoid_scalar((radial + base_neuron + top_neuron - 2.5) * inverse_t)
    for d in range(6):
        if not axes & (1 << (d // 2)):
            continue
        cx, cy, cz = axis_move(x, y, z, d, step)
        base_factor, top_factor = factors[d, base], factors[d, top]
        moved_base = base_neuron if base_factor == 1.0 else 1.0 / (1.0 + base_exponential * base_factor)
        moved_top = top_neuron if top_factor == 1.0 else 1.0 / (1.0 + top_exponential * top_factor)
        moved_radial = cylinder_radial_neuron(cx, cy, cz, cylinders, c, inverse_t) if d < 4 else radial
        change[d] += sigmoid_scalar((moved_radial + moved_base + moved_top - 2.5) * inverse_t) - here


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _add_polytope_changes(x, y, z, first, last, axes, planes, factors, inverse_t, scratch, change):
    """``change[d] += o(candidate d) - o(x, y, z)`` of the convex obstacle of planes ``first:last`` (eqs. 3, 5),
    moves along the axes ``axes``.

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
        if not axes & (1 << (d // 2)):
            continue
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


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _add_changes(x, y, z, j, axes, kinds, low, high, offsets, planes, spheres, cylinders, factors, scratch,
                 inverse_t, exponent, step, into, away, change):
    """``change[d] += o_j(candidate d) - o_j(x, y, z)`` of obstacle ``j`` for the moves along the axes of the bit
    mask ``axes`` (eq. 5).

    Arrays come one by one, taken out of the sweep's named tuples once per call of the sweep: each read of an
    array from a named tuple counts a reference, which costs more than an obstacle's arithmetic.
    """
    polytopes = offsets.shape[0] - 1
    if kinds[j] == 1:
        _add_box_changes(x, y, z, low, high, j, axes, inverse_t, into, away, change)
    elif j < polytopes:
        _add_polytope_changes(x, y, z, offsets[j], offsets[j + 1], axes, planes, factors, inverse_t, scratch, change)
    elif j < polytopes + spheres.shape[0]:
        _add_sphere_changes(x, y, z, spheres, j - polytopes, axes, inverse_t, exponent, step, change)
    else:
        c = j - polytopes - spheres.shape[0]
        _add_cylinder_changes(x, y, z, cylinders, c, axes, planes, offsets[polytopes] + 2 * c, factors, inverse_t,
                              step, change)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _gains(x, y, z, path, i, here, weight, step, change, gains):
    for d in range(6):
        cx, cy, cz = axis_move(x, y, z, d, step)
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
        cx, cy, cz = axis_move(x, y, z, d, step)
        gain = (_segment_energy(cx, cy, cz, path, i) - here
                + weight * (_point_energy(cx, cy, cz, offsets, planes, spheres, cylinders, inverse_t, exponent)
                            - q_here))
        if gain < best_gain:
            choice, best_gain = d, gain
    return choice, best_gain
