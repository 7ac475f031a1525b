"""The culled sweep's per-node kernels: anchoring a node (its obstacles' spread bounds sorted into tiers), the
obstacles' energy changes over the six moves, and the certified and the exact choice of a move.

:func:`sds_ompl.core.culled_sweep.run_culled_sweeps` calls them node by node; they are compiled with numba and
inlined where marked.
"""

import math

import numba

from .cull_counts import ANCHORS
from .culling import (
    FAR_GAP,
    box_bounds,
    is_remote,
    obstacle_spreads,
    sphere_bounds,
    upright_cylinder_bounds,
)
from .energy import (
    BOX_NEURONS,
    CYLINDER_NEURONS,
    axis_move,
    cylinder_radial_neuron,
    output_threshold,
    radial_neuron,
    sigmoid_scalar,
    sphere_output,
    sphere_value,
)
from .energy import node_segments_energy as _segment_energy

__all__: list[str] = []  # kernels of run_culled_sweeps


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _anchor(nodes, i, network, index, sweep, candidates, candidate_count, base_x, base_y, base_z):
    """Make node ``i``'s tiers and left-out bounds for the cube round its position, and for each obstacle of a
    tier the axes whose moves it changes by more than the last tier (``nodes.kept_axes``, bit ``a`` for axis
    ``a``): the moves along the others are not evaluated.

    With ``candidate_count < 0`` every obstacle is bounded.  Otherwise only ``candidates[:candidate_count]``
    are, and ``base_*`` bound, per axis, the spreads of every other obstacle over this node's cube and step (a
    coarser level's left-out bounds over a cube that holds this one, see :func:`parent_row`).
    """
    x, y, z = nodes.path[i, 0], nodes.path[i, 1], nodes.path[i, 2]
    h, step, inverse_t = sweep.half_width, sweep.step, network.inverse_t
    first_sphere = network.offsets.shape[0] - 1  # polytopes, then spheres, then cylinders
    tiers, spread, buffers = sweep.tiers, nodes.spread, nodes.tier_buffers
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
    sums[count, 0], sums[count, 1], sums[count, 2] = base_x, base_y, base_z
    scanned = kinds.shape[0] if candidate_count < 0 else candidate_count
    for m in range(scanned):
        j = m if candidate_count < 0 else candidates[m]
        kind = kinds[j]
        if kind == 0:
            largest = obstacle_spreads(x, y, z, j, network, norms, h, step, spread)
            spread_x, spread_y, spread_z = spread[0], spread[1], spread[2]
        else:
            # scalars throughout (see culling.box_bounds); the kinds' closed forms dispatched here, not through a
            # shared inlined helper: that cost the anchor 1.6x (measured)
            low_x, low_y, low_z, high_x, high_y, high_z = low[j, 0], low[j, 1], low[j, 2], high[j, 0], high[j, 1], \
                high[j, 2]
            gap_x = max(low_x - (x + h), (x - h) - high_x)
            gap_y = max(low_y - (y + h), (y - h) - high_y)
            gap_z = max(low_z - (z + h), (z - h) - high_z)
            if remote[kind] < math.inf and is_remote(kind, gap_x, gap_y, gap_z, remote_gap):
                remote_bound += remote[kind]
                continue
            if kind == 1:
                largest, spread_x, spread_y, spread_z = box_bounds(
                    x, y, z, low_x, low_y, low_z, high_x, high_y, high_z, gap_x, gap_y, gap_z, h, step, inverse_t,
                    FAR_GAP)
            elif kind == 3:
                c = j - first_sphere - spheres.shape[0]
                largest, spread_x, spread_y, spread_z = upright_cylinder_bounds(
                    x, y, z, cylinders[c, 0], cylinders[c, 1], cylinders[c, 6], low_z, high_z, gap_x, gap_y, gap_z, h,
                    step, inverse_t, FAR_GAP)
            else:
                s = j - first_sphere
                largest, spread_x, spread_y, spread_z = sphere_bounds(
                    x, y, z, spheres[s, 0], spheres[s, 1], spheres[s, 2], spheres[s, 3], exponent, h, step,
                    inverse_t)
        tier = 0  # count: no tier, left out by every tier
        while tier < count and not largest > tiers[tier]:
            tier += 1
        if tier < count:
            buffers[tier, sizes[tier]] = j
            # an axis whose spread is below the last tier is not evaluated: its bound joins what every tier leaves
            # out (and stays in this tier's sum too, which only earlier tiers read)
            axes = 0
            if spread_x > last_tier:
                axes |= 1
            else:
                sums[count, 0] += spread_x
            if spread_y > last_tier:
                axes |= 2
            else:
                sums[count, 1] += spread_y
            if spread_z > last_tier:
                axes |= 4
            else:
                sums[count, 2] += spread_z
            axis_buffers[tier, sizes[tier]] = axes
        sizes[tier] += 1
        sums[tier, 0] += spread_x
        sums[tier, 1] += spread_y
        sums[tier, 2] += spread_z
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
    nodes.counts[ANCHORS] += 1


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def parent_row(x, y, z, i, n, parent_anchor, parent_half_width, half_width):
    """The coarser level's node whose anchor cube holds the cube of half-width ``half_width`` round
    ``(x, y, z)`` (node ``i`` of ``n``), or -1.

    A coarse-to-fine search resamples the coarse path, so node ``i`` lies near coarse node ``i (M - 1) / (n -
    1)``: the two on either side of it and their neighbours are tried.  The coarse node's tiers hold every
    obstacle whose spread over its cube exceeds its last tier; a spread bound over a cube and a step bounds it
    over any cube inside and any smaller step, so those obstacles are the only ones the finer node must bound.
    """
    coarse = parent_anchor.shape[0]
    if coarse < 2:
        return -1
    reach = parent_half_width - half_width
    centre = int(i * (coarse - 1) / (n - 1))
    for offset in (0, 1, -1, 2):
        k = centre + offset
        if k < 0 or k >= coarse:
            continue
        # NaN (an end node, never anchored) compares False
        if (abs(x - parent_anchor[k, 0]) < reach and abs(y - parent_anchor[k, 1]) < reach
                and abs(z - parent_anchor[k, 2]) < reach):
            return k
    return -1


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _box_moved(rest, low_exponential, high_exponential, inverse_t):
    """A box's output after a move along one axis: ``rest`` is the other axes' neurons less the threshold, the
    exponentials those of the moved axis's two faces at the candidate."""
    return sigmoid_scalar((rest + 1.0 / (1.0 + low_exponential) + 1.0 / (1.0 + high_exponential)) * inverse_t)


# The kernels below take and return scalars: an array passed to an inlined helper is reference-counted on every
# call, and in the loop over a node's obstacles those counts took about a sixth of the compiled code's time (perf,
# 480 obstacles).


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _box_changes(x, y, z, low_x, low_y, low_z, high_x, high_y, high_z, axes, inverse_t, into, away):
    """``o(candidate d) - o(x, y, z)``, ``d = 0..5``, of the axis-aligned box ``[low, high]`` (eqs. 3, 5), 0 for
    the moves off the axes of the bit mask ``axes``: a move along an axis changes only that axis's two face
    neurons; ``into = exp(-delta / T)``, ``away = exp(delta / T)``."""
    ex_low, ex_high = math.exp(-(x - low_x) * inverse_t), math.exp(-(high_x - x) * inverse_t)
    ey_low, ey_high = math.exp(-(y - low_y) * inverse_t), math.exp(-(high_y - y) * inverse_t)
    ez_low, ez_high = math.exp(-(z - low_z) * inverse_t), math.exp(-(high_z - z) * inverse_t)
    ux = 1.0 / (1.0 + ex_low) + 1.0 / (1.0 + ex_high)
    uy = 1.0 / (1.0 + ey_low) + 1.0 / (1.0 + ey_high)
    uz = 1.0 / (1.0 + ez_low) + 1.0 / (1.0 + ez_high)
    here = sigmoid_scalar((ux + uy + uz - output_threshold(BOX_NEURONS)) * inverse_t)
    c0 = c1 = c2 = c3 = c4 = c5 = 0.0
    if axes & 1:
        c0 = _box_moved(uy + uz - output_threshold(BOX_NEURONS), ex_low * into, ex_high * away, inverse_t) - here
        c1 = _box_moved(uy + uz - output_threshold(BOX_NEURONS), ex_low * away, ex_high * into, inverse_t) - here
    if axes & 2:
        c2 = _box_moved(ux + uz - output_threshold(BOX_NEURONS), ey_low * into, ey_high * away, inverse_t) - here
        c3 = _box_moved(ux + uz - output_threshold(BOX_NEURONS), ey_low * away, ey_high * into, inverse_t) - here
    if axes & 4:
        c4 = _box_moved(ux + uy - output_threshold(BOX_NEURONS), ez_low * into, ez_high * away, inverse_t) - here
        c5 = _box_moved(ux + uy - output_threshold(BOX_NEURONS), ez_low * away, ez_high * into, inverse_t) - here
    return c0, c1, c2, c3, c4, c5


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _sphere_changes(x, y, z, centre_x, centre_y, centre_z, radius, axes, inverse_t, exponent, step):
    """``o(candidate d) - o(x, y, z)`` of a sphere (eqs. 4-5), 0 for the moves off the axes ``axes``."""
    power = radius * radius * radius if exponent == 3 else radius * radius
    dx, dy, dz = x - centre_x, y - centre_y, z - centre_z
    here = sphere_value(dx, dy, dz, power, inverse_t)
    c0 = c1 = c2 = c3 = c4 = c5 = 0.0
    if axes & 1:
        c0 = sphere_value((x + step) - centre_x, dy, dz, power, inverse_t) - here
        c1 = sphere_value((x - step) - centre_x, dy, dz, power, inverse_t) - here
    if axes & 2:
        c2 = sphere_value(dx, (y + step) - centre_y, dz, power, inverse_t) - here
        c3 = sphere_value(dx, (y - step) - centre_y, dz, power, inverse_t) - here
    if axes & 4:
        c4 = sphere_value(dx, dy, (z + step) - centre_z, power, inverse_t) - here
        c5 = sphere_value(dx, dy, (z - step) - centre_z, power, inverse_t) - here
    return c0, c1, c2, c3, c4, c5


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _cylinder_moved(cx, cy, cz, shape, base_args, base_factor, top_factor, radial_unchanged, inverse_t):
    """A cylinder's output change at the candidate ``(cx, cy, cz)``: its caps' exponentials scaled by the move's
    factors, its radial neuron again unless ``radial_unchanged``."""
    base_exponential, top_exponential, base_neuron, top_neuron, radial, here = base_args
    base_x, base_y, base_z, axis_x, axis_y, axis_z, radius = shape
    moved_base = base_neuron if base_factor == 1.0 else 1.0 / (1.0 + base_exponential * base_factor)
    moved_top = top_neuron if top_factor == 1.0 else 1.0 / (1.0 + top_exponential * top_factor)
    moved_radial = radial if radial_unchanged else radial_neuron(cx - base_x, cy - base_y, cz - base_z, axis_x,
                                                                  axis_y, axis_z, radius, inverse_t)
    moved_sum = moved_radial + moved_base + moved_top
    return sigmoid_scalar((moved_sum - output_threshold(CYLINDER_NEURONS)) * inverse_t) - here


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _cylinder_changes(x, y, z, base_x, base_y, base_z, axis_x, axis_y, axis_z, radius, base_plane, top_plane,
                      base_factors, top_factors, axes, inverse_t, step):
    """``o(candidate d) - o(x, y, z)`` of a cylinder (eqs. 3-5), 0 for the moves off the axes ``axes``.

    ``base_plane``, ``top_plane``: its caps' planes ``(w_x, w_y, w_z, sigma)``; ``*_factors``: each move's
    ``exp(-delta w_a / T)`` of the two caps (6-tuples).  A move along z leaves the radial neuron of an
    upright cylinder as it is.
    """
    signed_base = base_plane[0] * x + base_plane[1] * y + base_plane[2] * z + base_plane[3]
    signed_top = top_plane[0] * x + top_plane[1] * y + top_plane[2] * z + top_plane[3]
    base_exponential, top_exponential = math.exp(-signed_base * inverse_t), math.exp(-signed_top * inverse_t)
    base_neuron, top_neuron = 1.0 / (1.0 + base_exponential), 1.0 / (1.0 + top_exponential)
    dx, dy, dz = x - base_x, y - base_y, z - base_z
    radial = radial_neuron(dx, dy, dz, axis_x, axis_y, axis_z, radius, inverse_t)
    here = sigmoid_scalar((radial + base_neuron + top_neuron - output_threshold(CYLINDER_NEURONS)) * inverse_t)
    upright = axis_x == 0.0 and axis_y == 0.0
    base_args = (base_exponential, top_exponential, base_neuron, top_neuron, radial, here)
    shape = (base_x, base_y, base_z, axis_x, axis_y, axis_z, radius)
    c0 = c1 = c2 = c3 = c4 = c5 = 0.0
    if axes & 1:
        c0 = _cylinder_moved(x + step, y, z, shape, base_args, base_factors[0], top_factors[0], False, inverse_t)
        c1 = _cylinder_moved(x - step, y, z, shape, base_args, base_factors[1], top_factors[1], False, inverse_t)
    if axes & 2:
        c2 = _cylinder_moved(x, y + step, z, shape, base_args, base_factors[2], top_factors[2], False, inverse_t)
        c3 = _cylinder_moved(x, y - step, z, shape, base_args, base_factors[3], top_factors[3], False, inverse_t)
    if axes & 4:
        c4 = _cylinder_moved(x, y, z + step, shape, base_args, base_factors[4], top_factors[4], upright, inverse_t)
        c5 = _cylinder_moved(x, y, z - step, shape, base_args, base_factors[5], top_factors[5], upright, inverse_t)
    return c0, c1, c2, c3, c4, c5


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
    threshold = output_threshold(last - first)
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
        q += sigmoid_scalar((neuron_sum - output_threshold(offsets[j + 1] - offsets[j])) * inverse_t)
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
        q += sigmoid_scalar((neuron_sum - output_threshold(CYLINDER_NEURONS)) * inverse_t)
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
