"""Closed-form signed distances of points to the convex primitives (numba): box, sphere, cylinder, polytope.

Each kernel writes the distance (negative inside) and the nearest surface point; :func:`_points_sdf` takes every
point against every primitive of a :class:`~sds_ompl.geometry.clearance.ClearanceWorld`'s arrays.
"""

import math

import numba
import numpy as np

__all__: list[str] = []  # kernels of sds_ompl.geometry.clearance

#: The primitives' kinds in a clearance world's ``kinds`` array.
_BOX, _SPHERE, _CYLINDER, _POLYTOPE = 0, 1, 2, 3


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _box_axis(local, half):
    """(excess over the half extent, the coordinate clamped onto the box) of one local coordinate."""
    return abs(local) - half, min(max(local, -half), half)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _box_sdf(px, py, pz, prm, out):
    dx, dy, dz = px - prm[0], py - prm[1], pz - prm[2]
    # local = R^T d with R stored row-major in prm[3:12]
    local_x = prm[3] * dx + prm[6] * dy + prm[9] * dz
    local_y = prm[4] * dx + prm[7] * dy + prm[10] * dz
    local_z = prm[5] * dx + prm[8] * dy + prm[11] * dz
    q_x, clamped_x = _box_axis(local_x, prm[12])
    q_y, clamped_y = _box_axis(local_y, prm[13])
    q_z, clamped_z = _box_axis(local_z, prm[14])
    outside2 = max(q_x, 0.0) ** 2 + max(q_y, 0.0) ** 2 + max(q_z, 0.0) ** 2
    if outside2 > 0.0:
        distance = math.sqrt(outside2)
    else:
        # inside: push the nearest face's coordinate onto that face (the first of equals, x before y before z)
        distance = max(q_x, q_y, q_z)
        if q_x >= q_y and q_x >= q_z:
            clamped_x = prm[12] if local_x >= 0.0 else -prm[12]
        elif q_y >= q_z:
            clamped_y = prm[13] if local_y >= 0.0 else -prm[13]
        else:
            clamped_z = prm[14] if local_z >= 0.0 else -prm[14]
    for j in range(3):
        out[j] = prm[j] + prm[3 + 3 * j] * clamped_x + prm[4 + 3 * j] * clamped_y + prm[5 + 3 * j] * clamped_z
    return distance


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _sphere_sdf(px, py, pz, prm, out):
    dx, dy, dz = px - prm[0], py - prm[1], pz - prm[2]
    norm = math.sqrt(dx * dx + dy * dy + dz * dz)
    if norm > 0.0:
        out[0], out[1], out[2] = prm[0] + prm[3] * dx / norm, prm[1] + prm[3] * dy / norm, prm[2] + prm[3] * dz / norm
    else:
        out[0], out[1], out[2] = prm[0] + prm[3], prm[1], prm[2]
    return norm - prm[3]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _cylinder_sdf(px, py, pz, prm, out):
    bx, by, bz, ax, ay, az, radius, height = prm[0], prm[1], prm[2], prm[3], prm[4], prm[5], prm[6], prm[7]
    dx, dy, dz = px - bx, py - by, pz - bz
    axial = dx * ax + dy * ay + dz * az
    rx, ry, rz = dx - axial * ax, dy - axial * ay, dz - axial * az
    rho = math.sqrt(rx * rx + ry * ry + rz * rz)
    if rho > 0.0:
        ux, uy, uz = rx / rho, ry / rho, rz / rho
    else:  # on the axis: any radial direction
        ux, uy, uz = (1.0, 0.0, 0.0) if abs(ax) < 0.9 else (0.0, 1.0, 0.0)
        dot = ux * ax + uy * ay + uz * az
        ux, uy, uz = ux - dot * ax, uy - dot * ay, uz - dot * az
        norm = math.sqrt(ux * ux + uy * uy + uz * uz)
        ux, uy, uz = ux / norm, uy / norm, uz / norm
    radial_excess = rho - radius
    axial_excess = max(-axial, axial - height)
    if radial_excess > 0.0 or axial_excess > 0.0:
        distance = math.sqrt(max(radial_excess, 0.0) ** 2 + max(axial_excess, 0.0) ** 2)
        near_rho, near_axial = min(rho, radius), min(max(axial, 0.0), height)
    else:
        distance = max(radial_excess, axial_excess)
        near_rho, near_axial = rho, axial
        if radial_excess >= axial_excess:
            near_rho = radius
        else:
            near_axial = 0.0 if axial < height - axial else height
    out[0] = bx + near_axial * ax + near_rho * ux
    out[1] = by + near_axial * ay + near_rho * uy
    out[2] = bz + near_axial * az + near_rho * uz
    return distance


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _closest_on_triangle(px, py, pz, t, out):
    """Ericson's closest point on triangle ``t`` (9 floats) to p; writes it to ``out``."""
    ax, ay, az, bx, by, bz, cx, cy, cz = t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], t[8]
    abx, aby, abz = bx - ax, by - ay, bz - az
    acx, acy, acz = cx - ax, cy - ay, cz - az
    apx, apy, apz = px - ax, py - ay, pz - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        out[0], out[1], out[2] = ax, ay, az
        return
    bpx, bpy, bpz = px - bx, py - by, pz - bz
    d3 = abx * bpx + aby * bpy + abz * bpz
    d4 = acx * bpx + acy * bpy + acz * bpz
    if d3 >= 0.0 and d4 <= d3:
        out[0], out[1], out[2] = bx, by, bz
        return
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        v = d1 / (d1 - d3)
        out[0], out[1], out[2] = ax + v * abx, ay + v * aby, az + v * abz
        return
    cpx, cpy, cpz = px - cx, py - cy, pz - cz
    d5 = abx * cpx + aby * cpy + abz * cpz
    d6 = acx * cpx + acy * cpy + acz * cpz
    if d6 >= 0.0 and d5 <= d6:
        out[0], out[1], out[2] = cx, cy, cz
        return
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        w = d2 / (d2 - d6)
        out[0], out[1], out[2] = ax + w * acx, ay + w * acy, az + w * acz
        return
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        out[0], out[1], out[2] = bx + w * (cx - bx), by + w * (cy - by), bz + w * (cz - bz)
        return
    denominator = 1.0 / (va + vb + vc)
    v, w = vb * denominator, vc * denominator
    out[0] = ax + abx * v + acx * w
    out[1] = ay + aby * v + acy * w
    out[2] = az + abz * v + acz * w


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _polytope_sdf(px, py, pz, number, planes, plane_offsets, triangles, triangle_offsets, out):
    largest, face = -np.inf, -1
    for k in range(plane_offsets[number], plane_offsets[number + 1]):
        value = planes[k, 0] * px + planes[k, 1] * py + planes[k, 2] * pz + planes[k, 3]
        if value > largest:
            largest, face = value, k
    if largest <= 0.0:  # inside (or on the surface): the nearest face is the nearest surface
        out[0] = px - largest * planes[face, 0]
        out[1] = py - largest * planes[face, 1]
        out[2] = pz - largest * planes[face, 2]
        return largest
    best = np.inf
    candidate = np.empty(3)
    for k in range(triangle_offsets[number], triangle_offsets[number + 1]):
        _closest_on_triangle(px, py, pz, triangles[k], candidate)
        dx, dy, dz = px - candidate[0], py - candidate[1], pz - candidate[2]
        squared = dx * dx + dy * dy + dz * dz
        if squared < best:
            best = squared
            out[0], out[1], out[2] = candidate[0], candidate[1], candidate[2]
    return math.sqrt(best)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _sdf(px, py, pz, kind, prm, planes, plane_offsets, triangles, triangle_offsets, out):
    if kind == _BOX:
        return _box_sdf(px, py, pz, prm, out)
    if kind == _SPHERE:
        return _sphere_sdf(px, py, pz, prm, out)
    if kind == _CYLINDER:
        return _cylinder_sdf(px, py, pz, prm, out)
    return _polytope_sdf(px, py, pz, int(prm[0]), planes, plane_offsets, triangles, triangle_offsets, out)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _points_sdf(points, kinds, parameters, planes, plane_offsets, triangles, triangle_offsets, distances, nearest):
    for i in range(points.shape[0]):
        for j in range(kinds.shape[0]):
            distances[i, j] = _sdf(
                points[i, 0], points[i, 1], points[i, 2], kinds[j], parameters[j],
                planes, plane_offsets, triangles, triangle_offsets, nearest[i, j],
            )
