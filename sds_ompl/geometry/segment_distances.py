"""Minimum signed distance along segments (numba): closed form for boxes and spheres, golden-section search for
the others (a convex body's signed distance is convex along a segment), with bounding spheres to skip far
primitives; the kernels of path clearance, batch segment distances and threshold tests.
"""

import math

import numba
import numpy as np

from .point_distances import _BOX, _SPHERE, _sdf

__all__: list[str] = []  # kernels of sds_ompl.geometry.clearance

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0
_SEARCH_STEPS = 90  # 0.618 ** 90 ~ 1e-19: t is exact to double precision


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _box_segment_candidates(p0, ux, uy, uz, prm, candidates):
    """Every t in [0, 1] where a box's SDF along the segment can be smallest; returns how many were written.

    In the box frame each coordinate is linear in t, so the SDF is piecewise: ``sqrt(sum max(q_i, 0)^2)``
    outside and ``max q_i`` inside, with ``q_i = |p_i| - h_i``.  Its minimum (it is convex) lies at an end,
    at a breakpoint (``p_i = 0`` or ``p_i = +-h_i``), where two inside pieces ``+-p_i - h_i`` meet, or at
    the stationary point of an outside piece, a sum of squares over some axes with fixed signs.
    """
    dx, dy, dz = p0[0] - prm[0], p0[1] - prm[1], p0[2] - prm[2]
    a = (prm[3] * dx + prm[6] * dy + prm[9] * dz, prm[4] * dx + prm[7] * dy + prm[10] * dz,
         prm[5] * dx + prm[8] * dy + prm[11] * dz)
    u = (prm[3] * ux + prm[6] * uy + prm[9] * uz, prm[4] * ux + prm[7] * uy + prm[10] * uz,
         prm[5] * ux + prm[8] * uy + prm[11] * uz)
    h = (prm[12], prm[13], prm[14])
    count = 0
    candidates[count], candidates[count + 1] = 0.0, 1.0
    count += 2
    for i in range(3):
        if u[i] != 0.0:
            for level in (-h[i], 0.0, h[i]):
                candidates[count] = (level - a[i]) / u[i]
                count += 1
    for i in range(3):
        for j in range(i + 1, 3):
            for s_i in (-1.0, 1.0):
                for s_j in (-1.0, 1.0):
                    slope = s_i * u[i] - s_j * u[j]
                    if slope != 0.0:
                        candidates[count] = (h[i] - h[j] - s_i * a[i] + s_j * a[j]) / slope
                        count += 1
    for code in range(1, 27):  # each axis inactive, + or -: 3^3 - 1 sign patterns
        numerator, denominator, rest = 0.0, 0.0, code
        for i in range(3):
            sign = rest % 3
            rest //= 3
            if sign:
                s_i = 1.0 if sign == 1 else -1.0
                numerator -= s_i * u[i] * (s_i * a[i] - h[i])
                denominator += u[i] * u[i]
        if denominator > 0.0:
            candidates[count] = numerator / denominator
            count += 1
    return count


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _segment_min_sdf_closed(p0, ux, uy, uz, kind, prm, planes, plane_offsets, triangles, triangle_offsets, out,
                            below=-np.inf):
    """min over t of SDF(p0 + t u) for a box or a sphere, exactly: the SDF at every candidate t, the least kept.

    With ``below``, the first candidate whose SDF is less is returned at once (the minimum is less too).
    """
    candidates = np.empty(64)
    if kind == _SPHERE:
        length_squared = ux * ux + uy * uy + uz * uz
        along = ((prm[0] - p0[0]) * ux + (prm[1] - p0[1]) * uy + (prm[2] - p0[2]) * uz)
        candidates[0] = along / length_squared if length_squared > 0.0 else 0.0
        count = 1
    else:
        count = _box_segment_candidates(p0, ux, uy, uz, prm, candidates)
    scratch = np.empty(3)
    best, best_t = np.inf, 0.0
    for c in range(count):
        t = min(1.0, max(0.0, candidates[c]))
        value = _sdf(p0[0] + t * ux, p0[1] + t * uy, p0[2] + t * uz, kind, prm, planes, plane_offsets, triangles,
                     triangle_offsets, scratch)
        if value < best:
            best, best_t = value, t
            out[0], out[1], out[2] = scratch[0], scratch[1], scratch[2]
            if best < below:
                break
    return best, best_t


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _golden_min_sdf(p0, ux, uy, uz, kind, prm, planes, plane_offsets, triangles, triangle_offsets, out, threshold):
    """(min over t of SDF(p0 + t u), its t) by golden section, or, with a finite ``threshold``, stopped early.

    The full search (``threshold = -inf``) runs every step and takes the least of the ends and the bracket's
    middle.  With a threshold it evaluates the same points in the same order and stops with the comparison
    the full search would give: at a point clearly below the threshold (the minimum is lower still; that
    SDF is returned), or once the SDF's 1-Lipschitz bound proves every point of the bracket, which holds the
    minimum of the convex SDF, clearly above it (that bound is returned); a near tie runs to the end.  The
    ends are tried first then.  ``out`` gets the nearest surface point only from a full search.
    """
    scratch = np.empty(3)
    early = threshold > -np.inf
    if early:
        for t in (0.0, 1.0):
            value = _sdf(p0[0] + t * ux, p0[1] + t * uy, p0[2] + t * uz, kind, prm, planes, plane_offsets,
                         triangles, triangle_offsets, scratch)
            if value < threshold:
                return value, t
    length = math.sqrt(ux * ux + uy * uy + uz * uz)
    # the margin keeps rounding from deciding a near tie that the full search, run to its end, decides
    margin = 1e-12 * (1.0 + abs(threshold)) if early else 0.0
    low, high = 0.0, 1.0
    left = high - _GOLDEN * (high - low)
    right = low + _GOLDEN * (high - low)
    f_left = _sdf(p0[0] + left * ux, p0[1] + left * uy, p0[2] + left * uz, kind, prm,
                  planes, plane_offsets, triangles, triangle_offsets, scratch)
    f_right = _sdf(p0[0] + right * ux, p0[1] + right * uy, p0[2] + right * uz, kind, prm,
                   planes, plane_offsets, triangles, triangle_offsets, scratch)
    for _ in range(_SEARCH_STEPS):
        if early:
            nearer = min(f_left, f_right)
            if nearer < threshold - margin:
                return nearer, left if f_left <= f_right else right
            if nearer - length * (high - low) > threshold + margin:
                return nearer - length * (high - low), 0.5 * (low + high)
        if f_left <= f_right:
            high, right, f_right = right, left, f_left
            left = high - _GOLDEN * (high - low)
            f_left = _sdf(p0[0] + left * ux, p0[1] + left * uy, p0[2] + left * uz, kind, prm,
                          planes, plane_offsets, triangles, triangle_offsets, scratch)
        else:
            low, left, f_left = left, right, f_right
            right = low + _GOLDEN * (high - low)
            f_right = _sdf(p0[0] + right * ux, p0[1] + right * uy, p0[2] + right * uz, kind, prm,
                           planes, plane_offsets, triangles, triangle_offsets, scratch)
    best_t, best = 0.0, np.inf
    for t in (0.0, 0.5 * (low + high), 1.0):  # the ends too: the minimum can sit on one
        value = _sdf(p0[0] + t * ux, p0[1] + t * uy, p0[2] + t * uz, kind, prm,
                     planes, plane_offsets, triangles, triangle_offsets, scratch)
        if value < best:
            best, best_t = value, t
            out[0], out[1], out[2] = scratch[0], scratch[1], scratch[2]
    return best, best_t


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _segment_min_sdf(p0, p1, kind, prm, planes, plane_offsets, triangles, triangle_offsets, out):
    """min over t in [0, 1] of SDF(p0 + t (p1 - p0)) (SDF is convex along the segment).

    Boxes and spheres in closed form (the least SDF over the candidate points where the minimum can lie);
    cylinders and polytopes by golden section.  Returns (distance, t) and writes the obstacle's nearest
    surface point to ``out``.
    """
    ux, uy, uz = p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]
    if kind in (_BOX, _SPHERE):
        return _segment_min_sdf_closed(p0, ux, uy, uz, kind, prm, planes, plane_offsets, triangles,
                                       triangle_offsets, out)
    return _golden_min_sdf(p0, ux, uy, uz, kind, prm, planes, plane_offsets, triangles, triangle_offsets, out,
                           -np.inf)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _path_sdf(path, centers, radii, kinds, parameters, planes, plane_offsets, triangles, triangle_offsets,
              distances, parameters_t, nearest):
    """Each segment's distance to the primitives that can be its nearest, nearest bounding sphere first (as in
    :func:`_segments_sdf`); the others stay ``inf``, so each row's minimum is exact."""
    lower = np.empty(kinds.shape[0])
    for s in range(path.shape[0] - 1):
        ux, uy, uz = path[s + 1, 0] - path[s, 0], path[s + 1, 1] - path[s, 1], path[s + 1, 2] - path[s, 2]
        length_squared = ux * ux + uy * uy + uz * uz
        for j in range(kinds.shape[0]):
            lower[j] = _sphere_bound(path[s], ux, uy, uz, length_squared, centers[j], radii[j])
            distances[s, j] = np.inf
        best = np.inf
        for j in np.argsort(lower):
            if lower[j] >= best:
                break
            distance, t = _segment_min_sdf(
                path[s], path[s + 1], kinds[j], parameters[j], planes, plane_offsets, triangles,
                triangle_offsets, nearest[s, j],
            )
            distances[s, j] = distance
            parameters_t[s, j] = t
            best = min(best, distance)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _sphere_bound(start, ux, uy, uz, length_squared, center, radius):
    """A lower bound of a segment's distance to whatever its bounding sphere (``center``, ``radius``) holds."""
    cx, cy, cz = center[0] - start[0], center[1] - start[1], center[2] - start[2]
    t = (cx * ux + cy * uy + cz * uz) / length_squared if length_squared > 0.0 else 0.0
    t = min(1.0, max(0.0, t))
    dx, dy, dz = cx - t * ux, cy - t * uy, cz - t * uz
    return math.sqrt(dx * dx + dy * dy + dz * dz) - radius


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _segments_sdf(starts, ends, centers, radii, kinds, parameters, planes, plane_offsets, triangles,
                  triangle_offsets, out):
    """The smallest of the segments' distances to the primitives, nearest bounding sphere first.

    A primitive whose bounding sphere is no nearer than the smallest distance found so far cannot be nearer
    itself (its distance is at least the sphere's), so it is skipped: the result equals the minimum over all.
    """
    scratch = np.empty(3)
    lower = np.empty(kinds.shape[0])
    for s in range(starts.shape[0]):
        ux, uy, uz = ends[s, 0] - starts[s, 0], ends[s, 1] - starts[s, 1], ends[s, 2] - starts[s, 2]
        length_squared = ux * ux + uy * uy + uz * uz
        for j in range(kinds.shape[0]):
            lower[j] = _sphere_bound(starts[s], ux, uy, uz, length_squared, centers[j], radii[j])
        best = np.inf
        for j in np.argsort(lower):
            if lower[j] >= best:
                break
            distance, _ = _segment_min_sdf(
                starts[s], ends[s], kinds[j], parameters[j], planes, plane_offsets, triangles, triangle_offsets,
                scratch,
            )
            best = min(best, distance)
        out[s] = best


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _segments_reach(starts, ends, thresholds, centers, radii, kinds, parameters, planes, plane_offsets, triangles,
                    triangle_offsets, out):
    """Whether each segment stays at least its threshold from every primitive, with the cheap tests first.

    A primitive whose bounding sphere is at least the threshold away cannot come nearer; an end point nearer
    than the threshold fails the segment without a search along it.
    """
    scratch = np.empty(3)
    for s in range(starts.shape[0]):
        threshold = thresholds[s]
        ux, uy, uz = ends[s, 0] - starts[s, 0], ends[s, 1] - starts[s, 1], ends[s, 2] - starts[s, 2]
        length_squared = ux * ux + uy * uy + uz * uz
        reaches = True
        for j in range(kinds.shape[0]):
            if _sphere_bound(starts[s], ux, uy, uz, length_squared, centers[j], radii[j]) >= threshold:
                continue
            if kinds[j] == _BOX or kinds[j] == _SPHERE:  # closed form: as cheap as the early stops
                reaches_this = _segment_min_sdf_closed(
                    starts[s], ux, uy, uz, kinds[j], parameters[j], planes, plane_offsets, triangles,
                    triangle_offsets, scratch, threshold,
                )[0] >= threshold
            else:
                reaches_this = _golden_min_sdf(starts[s], ux, uy, uz, kinds[j], parameters[j], planes,
                                               plane_offsets, triangles, triangle_offsets, scratch, threshold,
                                               )[0] >= threshold
            if not reaches_this:
                reaches = False
                break
        out[s] = reaches
