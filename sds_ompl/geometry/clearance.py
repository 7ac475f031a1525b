"""Exact clearance of a polyline path: over whole segments, not only waypoints.

For each segment and obstacle the signed distance ``SDF(p(t))`` along the
segment is minimised.  The signed distance of a convex body is a convex
function of the point, and the segment is affine in ``t``, so the minimum over
``t`` in ``[0, 1]`` is found to machine precision by golden-section search;
each ``SDF`` is closed form:

* box: ``|max(q, 0)| + min(max_i q_i, 0)`` with ``q = |R^T (p - c)| - h``;
* sphere: ``|p - c| - r`` (the segment minimum is itself closed form);
* cylinder: radial ``rho - r`` and axial excess combined the same way;
* convex polytope (shapes, mesh pieces): inside, the largest outward face
  distance; outside, the distance to the nearest hull triangle.

A negative minimum is the deepest penetration of that segment.  FCL answers
the same question independently (:func:`sds_ompl.geometry.fcl_check.fcl_path_clearance`);
the tests compare the two within ``TOL.analytic_distance`` where FCL is
exact (boxes, spheres, convex pieces as FCL triangle meshes) and
``TOL.fcl_distance`` on cylinders (FCL's GJK).
"""

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core.paths import check_points
from ..core.tolerances import TOL
from .primitives import Primitive, flatten_obstacles
from .shapes import Box, ConvexPolytope, Cylinder, MeshObstacle, Sphere

__all__ = [
    "PathClearance",
    "ClearanceWorld",
    "path_clearance",
    "clearance_from_distances",
    "segment_distances",
    "segments_reach",
    "point_distances",
]

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0
_SEARCH_STEPS = 90  # 0.618 ** 90 ~ 1e-19: t is exact to double precision
_BOX, _SPHERE, _CYLINDER, _POLYTOPE = 0, 1, 2, 3


@dataclass
class PathClearance:
    """Clearance of a path.

    Attributes
    ----------
    min_clearance : float
        Smallest signed distance between the path and any obstacle: negative
        when the path penetrates (then ``-max_penetration``).
    segment : int
        Segment (from waypoint ``segment`` to ``segment + 1``) where it occurs.
    nearest_points : (2, 3) float
        The point on the path, then the nearest point on the obstacle's surface.
    obstacle : int
        Index of the scene obstacle.
    collision_free : bool
        Every segment keeps more than ``TOL.contact`` from every obstacle
        (touching is contact, as for the validity checker and FCL).
    max_penetration : float
        Deepest penetration over all segments, 0 when collision free.
    segment_clearance : (m - 1,) float
        Signed minimum distance of each segment.
    """

    min_clearance: float
    segment: int
    nearest_points: np.ndarray
    obstacle: int
    collision_free: bool
    max_penetration: float
    segment_clearance: np.ndarray

    def as_dict(self) -> dict[str, Any]:
        """dict: the JSON fields of ``sds-ompl clearance``."""
        return {
            "min_clearance": float(self.min_clearance),
            "segment": int(self.segment),
            "nearest_points": np.asarray(self.nearest_points).tolist(),
            "obstacle": int(self.obstacle),
            "collision_free": bool(self.collision_free),
            "max_penetration": float(self.max_penetration),
        }


class ClearanceWorld:
    """Convex primitives packed for the compiled signed-distance kernels.

    Parameters
    ----------
    primitives : sequence of sds_ompl.geometry.primitives.Primitive

    Attributes
    ----------
    kinds, parameters : arrays
        One row per primitive: its kind code and 16 parameters.
    owners : (k,) int
        Scene obstacle index of each primitive (a mesh owns its pieces).
    planes, plane_offsets, triangles, triangle_offsets : arrays
        Faces and hull triangles of the polytopes.
    """

    def __init__(self, primitives: Iterable[Primitive]) -> None:
        kinds, parameters, owners = [], [], []
        planes, plane_offsets, triangles, triangle_offsets = [], [0], [], [0]
        for owner, shape in primitives:
            row = np.zeros(16)
            if shape.kind == "box":
                row[:3], row[3:12], row[12:15] = shape.center, shape.matrix.ravel(), 0.5 * shape.size
                kinds.append(_BOX)
            elif shape.kind == "sphere":
                row[:3], row[3] = shape.center, shape.radius
                kinds.append(_SPHERE)
            elif shape.kind == "cylinder":
                row[:3], row[3:6], row[6], row[7] = shape.base, shape.axis, shape.radius, shape.height
                kinds.append(_CYLINDER)
            else:
                row[0] = len(plane_offsets) - 1  # polytope number
                kinds.append(_POLYTOPE)
                faces = shape.half_spaces()
                planes.append(-faces)  # outward: n . p + d <= 0 inside
                plane_offsets.append(plane_offsets[-1] + len(faces))
                corners = shape.hull_corners
                triangles.append(corners.reshape(-1, 9))
                triangle_offsets.append(triangle_offsets[-1] + len(corners))
            parameters.append(row)
            owners.append(owner)
        self.kinds = np.array(kinds, dtype=np.int64)
        self.parameters = np.array(parameters, dtype=float).reshape(-1, 16)
        self.owners = np.array(owners, dtype=np.int64)
        self.planes = np.concatenate(planes) if planes else np.zeros((0, 4))
        self.plane_offsets = np.array(plane_offsets, dtype=np.int64)
        self.triangles = np.concatenate(triangles) if triangles else np.zeros((0, 9))
        self.triangle_offsets = np.array(triangle_offsets, dtype=np.int64)
        self.bounding_centers, self.bounding_radii = self._bounding_spheres()

    def _bounding_spheres(self):
        """(k, 3) centres and (k,) radii of spheres that hold each primitive (for culling, not exact)."""
        centers, radii = np.zeros((len(self.kinds), 3)), np.zeros(len(self.kinds))
        for j, (kind, row) in enumerate(zip(self.kinds, self.parameters)):
            if kind == _BOX:
                centers[j], radii[j] = row[:3], np.linalg.norm(row[12:15])
            elif kind == _SPHERE:
                centers[j], radii[j] = row[:3], row[3]
            elif kind == _CYLINDER:
                half = 0.5 * row[7] * row[3:6] / np.linalg.norm(row[3:6])
                centers[j], radii[j] = row[:3] + half, math.hypot(row[6], np.linalg.norm(half))
            else:
                number = int(row[0])
                corners = self.triangles[self.triangle_offsets[number]:self.triangle_offsets[number + 1]].reshape(-1, 3)
                centers[j] = corners.mean(axis=0)
                radii[j] = np.linalg.norm(corners - centers[j], axis=1).max()
        return centers, radii * (1.0 + 1e-12) + 1e-12  # rounding must not make a sphere too small

    @classmethod
    def from_obstacles(
        cls, obstacles: Iterable[Box | Sphere | Cylinder | ConvexPolytope | MeshObstacle]
    ) -> "ClearanceWorld":
        """Build from scene obstacles (meshes become their pieces)."""
        return cls(flatten_obstacles(obstacles))

    @property
    def polytope_mask(self) -> NDArray[np.bool_]:
        """(k,) bool: the primitives that are convex polytopes (boxes excluded: they are closed form)."""
        return self.kinds == _POLYTOPE

    @property
    def arrays(
        self,
    ) -> tuple[
        NDArray[np.int64], NDArray[np.float64], NDArray[np.float64],
        NDArray[np.int64], NDArray[np.float64], NDArray[np.int64],
    ]:
        """The arrays the compiled kernels take, in their order."""
        return self.kinds, self.parameters, self.planes, self.plane_offsets, self.triangles, self.triangle_offsets

    def signed_distance(self, points: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Signed distance of each point to each primitive.

        Parameters
        ----------
        points : (n, 3) float

        Returns
        -------
        distances : (n, k) float
            Negative inside.
        nearest : (n, k, 3) float
            Nearest point on each primitive's surface.
        """
        points = np.ascontiguousarray(check_points(points))
        distances = np.empty((len(points), len(self.kinds)))
        nearest = np.empty((len(points), len(self.kinds), 3))
        _points_sdf(points, *self.arrays, distances, nearest)
        return distances, nearest


# --- closed-form signed distances (numba) -----------------------------------------------------------------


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


def clearance_from_distances(
    path: NDArray[np.float64],
    distances: NDArray[np.float64],
    parameters_t: NDArray[np.float64] | None,
    nearest: NDArray[np.float64] | None,
    owners: NDArray[np.int64],
) -> PathClearance:
    """The :class:`PathClearance` of per-segment, per-primitive distances.

    Parameters
    ----------
    path : (m, 3) float
    distances : (m - 1, k) float
        Signed minimum distance of each segment to each primitive.
    parameters_t : (m - 1, k) float
        Where along each segment (0 to 1) that minimum lies.
    nearest : (m - 1, k, 3) float
        The nearest point on each primitive.
    owners : (k,) int
        Scene obstacle of each primitive.
    """
    if distances.shape[1] == 0 or len(path) < 2:
        nothing = np.full(max(len(path) - 1, 0), np.inf)
        return PathClearance(np.inf, -1, np.full((2, 3), np.nan), -1, True, 0.0, nothing)
    per_segment = distances.min(axis=1)
    segment = int(np.argmin(per_segment))
    primitive = int(np.argmin(distances[segment]))
    t = parameters_t[segment, primitive]
    on_path = path[segment] + t * (path[segment + 1] - path[segment])
    minimum = float(distances[segment, primitive])
    collision_free = bool(minimum > TOL.contact)
    return PathClearance(
        min_clearance=minimum,
        segment=segment,
        nearest_points=np.array([on_path, nearest[segment, primitive]]),
        obstacle=int(owners[primitive]),
        collision_free=collision_free,
        max_penetration=max(-minimum, 0.0),
        segment_clearance=per_segment,
    )


def path_clearance(scene_or_world, path: ArrayLike) -> PathClearance:
    """Exact clearance of a polyline against a scene's obstacles.

    Parameters
    ----------
    scene_or_world : Scene, ObstacleGeometry or ClearanceWorld
        Anything with a ``geometry`` (a scene) or a ``clearance`` world, or the world itself.
    path : (m, 3) float
        At least two waypoints; a single point is treated as a zero-length segment.

    Returns
    -------
    clearance : PathClearance
    """
    world = scene_or_world
    if hasattr(world, "geometry"):
        world = world.geometry
    if not isinstance(world, ClearanceWorld):
        world = world.clearance
    path = np.ascontiguousarray(check_points(path))
    if len(path) == 1:
        path = np.repeat(path, 2, axis=0)
    segments, primitives = len(path) - 1, len(world.kinds)
    distances = np.empty((segments, primitives))
    parameters_t = np.empty((segments, primitives))
    nearest = np.empty((segments, primitives, 3))
    _path_sdf(path, world.bounding_centers, world.bounding_radii, *world.arrays, distances, parameters_t, nearest)
    return clearance_from_distances(path, distances, parameters_t, nearest, world.owners)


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


def segment_distances(world: ClearanceWorld, starts: ArrayLike, ends: ArrayLike) -> NDArray[np.float64]:
    """Exact minimum signed distance from each of many separate segments to the nearest obstacle.

    Parameters
    ----------
    world : ClearanceWorld
    starts, ends : (k, 3) float
        The segments' end points.

    Returns
    -------
    distances : (k,) float
        Negative where a segment penetrates (the deepest penetration); ``inf`` without obstacles.
    """
    starts = np.ascontiguousarray(check_points(starts))
    ends = np.ascontiguousarray(check_points(ends))
    out = np.empty(len(starts))
    _segments_sdf(starts, ends, world.bounding_centers, world.bounding_radii, *world.arrays, out)
    return out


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


def segments_reach(
    world: ClearanceWorld, starts: ArrayLike, ends: ArrayLike, thresholds: ArrayLike
) -> NDArray[np.bool_]:
    """Whether each segment's minimum distance to the obstacles is at least its threshold.

    The same answer as ``segment_distances(world, starts, ends) >= thresholds``, found with far less work
    where most obstacles are clearly far or an end point is already too near.

    Parameters
    ----------
    world : ClearanceWorld
    starts, ends : (k, 3) float
    thresholds : (k,) float

    Returns
    -------
    reaches : (k,) bool
    """
    starts = np.ascontiguousarray(check_points(starts))
    ends = np.ascontiguousarray(check_points(ends))
    thresholds = np.ascontiguousarray(np.broadcast_to(np.asarray(thresholds, dtype=float), (len(starts),)))
    out = np.empty(len(starts), dtype=np.bool_)
    _segments_reach(starts, ends, thresholds, world.bounding_centers, world.bounding_radii, *world.arrays, out)
    return out


def point_distances(world: ClearanceWorld, points: ArrayLike) -> NDArray[np.float64]:
    """(n,) float: each point's signed distance to the nearest obstacle (negative inside; ``inf`` without any)."""
    distances, _ = world.signed_distance(points)
    return distances.min(axis=1, initial=np.inf)
