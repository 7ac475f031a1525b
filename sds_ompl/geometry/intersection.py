"""Exact point and segment tests against convex obstacles, compiled.

These closed-form tests are what the validity checker and the motion
validator call thousands of times per plan; FCL gives the same answers
(the tests check it) but a Python round trip to FCL costs about 8 us a
query.  A *world* is one flat float array so that a compiled call from
Python has few arguments to dispatch:

``[n_polytopes, n_planes, n_spheres, n_cylinders, offsets (n_polytopes + 1),
planes (n_planes x 4), spheres (n_spheres x 4), cylinders (n_cylinders x 8)]``

A safety margin is applied by inflation: face offsets move out by the
margin, sphere and cylinder radii grow by it and cylinders grow by it at both
caps.  For a polytope this contains the true Minkowski sum with a ball, so
the margin test is conservative (never calls a point within the margin free).
"""

import math
from collections.abc import Iterable
from typing import TYPE_CHECKING, NamedTuple

import numba
import numpy as np
from numpy.typing import NDArray

from ..core.tolerances import TOL

if TYPE_CHECKING:
    from .primitives import Primitive

__all__ = [
    "CONTACT_DEPTH",
    "pack_world",
    "point_inside_world",
    "segment_hits_world",
    "segments_hit_world",
    "point_free",
    "segment_free",
    "WorldND",
    "pack_world_nd",
    "point_inside_nd",
    "segment_hits_nd",
    "segments_hit_nd",
    "segments_hit_world_near",
    "segments_free_within",
]


#: Points and segments collide when deeper than this inside an obstacle; it is negative, so that touching
#: (or passing within TOL.contact of the surface) collides, as FCL's collision queries say.
CONTACT_DEPTH = -TOL.contact


def pack_world(primitives: "Iterable[Primitive]", margin: float = 0.0) -> NDArray[np.float64]:
    """Pack convex primitives (scene units) into a world array.

    Parameters
    ----------
    primitives : sequence of sds_ompl.geometry.primitives.Primitive
    margin : float

    Returns
    -------
    world : (w,) float
    """
    polytopes, spheres, cylinders = [], [], []
    for _, shape in primitives:
        if shape.kind == "sphere":
            spheres.append([*shape.center, shape.radius + margin])
        elif shape.kind == "cylinder":
            base = shape.base - margin * shape.axis
            cylinders.append([*base, *shape.axis, shape.radius + margin, shape.height + 2 * margin])
        else:
            planes = shape.half_spaces().copy()
            planes[:, 3] += margin
            polytopes.append(planes)
    offsets = np.concatenate([[0], np.cumsum([len(p) for p in polytopes])])
    planes = np.concatenate(polytopes) if polytopes else np.zeros((0, 4))
    header = [len(polytopes), len(planes), len(spheres), len(cylinders)]
    return np.concatenate(
        [
            np.array(header, dtype=float),
            offsets.astype(float),
            planes.ravel(),
            np.array(spheres, dtype=float).ravel(),
            np.array(cylinders, dtype=float).ravel(),
        ]
    )


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _layout(world):
    n_polytopes, n_planes = int(world[0]), int(world[1])
    n_spheres, n_cylinders = int(world[2]), int(world[3])
    offsets_at = 4
    planes_at = offsets_at + n_polytopes + 1
    spheres_at = planes_at + 4 * n_planes
    cylinders_at = spheres_at + 4 * n_spheres
    return n_polytopes, n_spheres, n_cylinders, offsets_at, planes_at, spheres_at, cylinders_at


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _clip(low, high, s0, rate):
    """The part of the segment's parameter interval ``[low, high]`` inside one face, ``s0 + t * rate > 0``."""
    if rate == 0.0:
        return (low, high) if s0 > 0.0 else (1.0, 0.0)
    if rate > 0.0:
        return max(low, -s0 / rate), high
    return low, min(high, -s0 / rate)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def point_inside_world(world, x, y, z, depth):
    """True when the point is deeper than ``depth`` inside any obstacle."""
    n_polytopes, n_spheres, n_cylinders, offsets_at, planes_at, spheres_at, cylinders_at = _layout(world)
    for j in range(n_polytopes):
        first, last = int(world[offsets_at + j]), int(world[offsets_at + j + 1])
        inside = True
        for k in range(first, last):
            row = planes_at + 4 * k
            if world[row] * x + world[row + 1] * y + world[row + 2] * z + world[row + 3] <= depth:
                inside = False
                break
        if inside:
            return True
    for j in range(n_spheres):
        row = spheres_at + 4 * j
        dx, dy, dz = x - world[row], y - world[row + 1], z - world[row + 2]
        if world[row + 3] - math.sqrt(dx * dx + dy * dy + dz * dz) > depth:
            return True
    for j in range(n_cylinders):
        row = cylinders_at + 8 * j
        dx, dy, dz = x - world[row], y - world[row + 1], z - world[row + 2]
        ax, ay, az = world[row + 3], world[row + 4], world[row + 5]
        axial = dx * ax + dy * ay + dz * az
        rx, ry, rz = dx - axial * ax, dy - axial * ay, dz - axial * az
        radial = math.sqrt(rx * rx + ry * ry + rz * rz)
        if min(min(axial, world[row + 7] - axial), world[row + 6] - radial) > depth:
            return True
    return False


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _polytope_hit(world, offsets_at, planes_at, j, x0, y0, z0, ux, uy, uz, depth):
    """Each half-space of polytope ``j`` clips the segment's parameter interval; a part left is a hit."""
    first, last = int(world[offsets_at + j]), int(world[offsets_at + j + 1])
    low, high = 0.0, 1.0
    for k in range(first, last):
        row = planes_at + 4 * k
        s0 = world[row] * x0 + world[row + 1] * y0 + world[row + 2] * z0 + world[row + 3] - depth
        rate = world[row] * ux + world[row + 1] * uy + world[row + 2] * uz
        low, high = _clip(low, high, s0, rate)
        if low >= high:
            return False
    return low < high


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _sphere_hit(world, spheres_at, j, x0, y0, z0, ux, uy, uz, depth):
    row = spheres_at + 4 * j
    cx, cy, cz, radius = world[row], world[row + 1], world[row + 2], world[row + 3] - depth
    if radius <= 0.0:
        return False
    length2 = ux * ux + uy * uy + uz * uz
    t = 0.0
    if length2 > 0.0:
        t = min(1.0, max(0.0, ((cx - x0) * ux + (cy - y0) * uy + (cz - z0) * uz) / length2))
    dx, dy, dz = x0 + t * ux - cx, y0 + t * uy - cy, z0 + t * uz - cz
    return dx * dx + dy * dy + dz * dz < radius * radius


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _cylinder_hit(world, cylinders_at, j, x0, y0, z0, ux, uy, uz, depth):
    row = cylinders_at + 8 * j
    bx, by, bz = world[row], world[row + 1], world[row + 2]
    ax, ay, az = world[row + 3], world[row + 4], world[row + 5]
    radius, height = world[row + 6] - depth, world[row + 7]
    if radius <= 0.0:
        return False
    # axial(t) = a0 + t * a_rate must lie in (depth, height - depth)
    dx, dy, dz = x0 - bx, y0 - by, z0 - bz
    a0 = dx * ax + dy * ay + dz * az
    a_rate = ux * ax + uy * ay + uz * az
    low, high = 0.0, 1.0
    if a_rate == 0.0:
        if not (depth < a0 < height - depth):
            return False
    else:
        t_a, t_b = (depth - a0) / a_rate, (height - depth - a0) / a_rate
        low, high = max(low, min(t_a, t_b)), min(high, max(t_a, t_b))
        if low >= high:
            return False
    # radial vector r(t) = r0 + t * r_rate; minimise |r(t)|^2 on [low, high]
    r0x, r0y, r0z = dx - a0 * ax, dy - a0 * ay, dz - a0 * az
    rrx, rry, rrz = ux - a_rate * ax, uy - a_rate * ay, uz - a_rate * az
    rate2 = rrx * rrx + rry * rry + rrz * rrz
    t = low
    if rate2 > 0.0:
        t = min(high, max(low, -(r0x * rrx + r0y * rry + r0z * rrz) / rate2))
    px, py, pz = r0x + t * rrx, r0y + t * rry, r0z + t * rrz
    return px * px + py * py + pz * pz < radius * radius


@numba.njit(cache=True, nogil=True, error_model="numpy")
def segment_hits_world(world, x0, y0, z0, x1, y1, z1, depth):
    """True when some point of the segment is deeper than ``depth`` inside an obstacle.

    Exact: each half-space clips the segment's parameter interval; a sphere
    or cylinder side is a quadratic minimised over the (cap-clipped) interval.
    """
    n_polytopes, n_spheres, n_cylinders, offsets_at, planes_at, spheres_at, cylinders_at = _layout(world)
    ux, uy, uz = x1 - x0, y1 - y0, z1 - z0
    for j in range(n_polytopes):
        if _polytope_hit(world, offsets_at, planes_at, j, x0, y0, z0, ux, uy, uz, depth):
            return True
    for j in range(n_spheres):
        if _sphere_hit(world, spheres_at, j, x0, y0, z0, ux, uy, uz, depth):
            return True
    for j in range(n_cylinders):  # noqa: SIM110 - numba compiles no generator expression for any()
        if _cylinder_hit(world, cylinders_at, j, x0, y0, z0, ux, uy, uz, depth):
            return True
    return False


@numba.njit(cache=True, nogil=True, error_model="numpy")
def segments_hit_world_near(world, centers, radii, by_x, sorted_x, path, depth, out):
    """:func:`segments_hit_world` with a bounding-sphere cull: obstacle ``j`` (the world's order) is tested
    only where the segment passes within ``radii[j] - depth`` of ``centers[j]``; same answers.

    ``centers`` (k, 3) and ``radii`` (k,) must hold each obstacle as packed in ``world`` (margin included);
    ``by_x`` (k,) int64 orders them by ``centers[:, 0]`` and ``sorted_x`` (k,) holds those, so that a segment
    looks only at the spheres whose centre is within the largest radius of its x range.
    """
    n_polytopes, n_spheres, n_cylinders, offsets_at, planes_at, spheres_at, cylinders_at = _layout(world)
    largest = radii.max() - depth if radii.shape[0] else 0.0
    for i in range(path.shape[0] - 1):
        x0, y0, z0 = path[i, 0], path[i, 1], path[i, 2]
        ux, uy, uz = path[i + 1, 0] - x0, path[i + 1, 1] - y0, path[i + 1, 2] - z0
        length2 = ux * ux + uy * uy + uz * uz
        first = np.searchsorted(sorted_x, min(x0, x0 + ux) - largest)
        last = np.searchsorted(sorted_x, max(x0, x0 + ux) + largest, side="right")
        hit = False
        for m in range(first, last):
            j = by_x[m]
            cx, cy, cz = centers[j, 0] - x0, centers[j, 1] - y0, centers[j, 2] - z0
            t = 0.0 if length2 == 0.0 else min(1.0, max(0.0, (cx * ux + cy * uy + cz * uz) / length2))
            dx, dy, dz = cx - t * ux, cy - t * uy, cz - t * uz
            reach = radii[j] - depth
            if dx * dx + dy * dy + dz * dz > reach * reach:
                continue
            if j < n_polytopes:
                hit = _polytope_hit(world, offsets_at, planes_at, j, x0, y0, z0, ux, uy, uz, depth)
            elif j < n_polytopes + n_spheres:
                hit = _sphere_hit(world, spheres_at, j - n_polytopes, x0, y0, z0, ux, uy, uz, depth)
            else:
                hit = _cylinder_hit(world, cylinders_at, j - n_polytopes - n_spheres, x0, y0, z0, ux, uy, uz, depth)
            if hit:
                break
        out[i] = hit


@numba.njit(cache=True, nogil=True, error_model="numpy")
def segments_hit_world(world, path, depth, out):
    """Segment test for every segment of a polyline ``path`` (m, 3); writes ``out`` (m - 1,) bool."""
    for i in range(path.shape[0] - 1):
        out[i] = segment_hits_world(
            world, path[i, 0], path[i, 1], path[i, 2], path[i + 1, 0], path[i + 1, 1], path[i + 1, 2], depth
        )


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _in_box(bounds, x, y, z):
    return bounds[0] <= x <= bounds[3] and bounds[1] <= y <= bounds[4] and bounds[2] <= z <= bounds[5]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def point_free(world, bounds, x, y, z, depth):
    """True when the point is inside ``bounds`` ``[low..., high...]`` and in no obstacle (one compiled call)."""
    return _in_box(bounds, x, y, z) and not point_inside_world(world, x, y, z, depth)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def segment_free(world, bounds, x0, y0, z0, x1, y1, z1, depth):
    """True when both ends are inside ``bounds`` (so is the segment: the bounds are convex) and no point
    of the segment is in an obstacle."""
    if not (_in_box(bounds, x0, y0, z0) and _in_box(bounds, x1, y1, z1)):
        return False
    return not segment_hits_world(world, x0, y0, z0, x1, y1, z1, depth)


# --- any dimension: axis-aligned boxes (as polytopes) and balls -------------------------------------------


class WorldND(NamedTuple):
    """Convex polytopes and balls in ``n`` dimensions, for the compiled tests below (scene units).

    Attributes
    ----------
    planes : (P, n + 1) float
        Inward half-spaces ``[w, sigma]`` (``w . p + sigma >= 0`` inside), already moved out by the margin.
    offsets : (J + 1,) int64
        Polytope ``j`` owns ``planes[offsets[j]:offsets[j + 1]]``.
    balls : (S, n + 1) float
        Rows ``[c, r]``, radii grown by the margin.
    """

    planes: np.ndarray
    offsets: np.ndarray
    balls: np.ndarray


def pack_world_nd(primitives, dimension: int, margin: float = 0.0) -> WorldND:
    """Pack primitives of any dimension (boxes, convex polytopes, spheres) into a :class:`WorldND`.

    Raises
    ------
    ValueError
        For a shape with no ``n``-D form here (cylinders and meshes are 3-D).
    """
    polytopes, balls = [], []
    for owner, shape in primitives:
        if shape.kind == "sphere":
            balls.append([*shape.center, shape.radius + margin])
        elif shape.kind in ("box", "convex"):
            planes = shape.half_spaces().copy()
            planes[:, -1] += margin
            polytopes.append(planes)
        else:
            raise ValueError(f"obstacle {owner} is a {shape.kind}, which has no {dimension}-D form")
    width = dimension + 1
    planes = np.ascontiguousarray(np.concatenate(polytopes) if polytopes else np.zeros((0, width)))
    offsets = np.concatenate([[0], np.cumsum([len(p) for p in polytopes])]).astype(np.int64)
    return WorldND(planes, offsets, np.ascontiguousarray(np.array(balls, dtype=float).reshape(-1, width)))


@numba.njit(cache=True, nogil=True, error_model="numpy")
def point_inside_nd(planes, offsets, balls, point, depth):
    """True when ``point`` (n,) is deeper than ``depth`` inside a polytope or ball."""
    n = point.shape[0]
    for j in range(offsets.shape[0] - 1):
        inside = True
        for k in range(offsets[j], offsets[j + 1]):
            signed = planes[k, n]
            for axis in range(n):
                signed += planes[k, axis] * point[axis]
            if signed <= depth:
                inside = False
                break
        if inside:
            return True
    for j in range(balls.shape[0]):
        squared = 0.0
        for axis in range(n):
            squared += (point[axis] - balls[j, axis]) ** 2
        if balls[j, n] - math.sqrt(squared) > depth:
            return True
    return False


@numba.njit(cache=True, nogil=True, error_model="numpy")
def segment_hits_nd(planes, offsets, balls, a, b, depth):
    """True when some point of the segment ``a``-``b`` is deeper than ``depth`` inside an obstacle (exact)."""
    n = a.shape[0]
    for j in range(offsets.shape[0] - 1):
        low, high = 0.0, 1.0
        for k in range(offsets[j], offsets[j + 1]):
            s0 = planes[k, n] - depth
            rate = 0.0
            for axis in range(n):
                s0 += planes[k, axis] * a[axis]
                rate += planes[k, axis] * (b[axis] - a[axis])
            low, high = _clip(low, high, s0, rate)
            if low >= high:
                break
        if low < high:
            return True
    for j in range(balls.shape[0]):
        radius = balls[j, n] - depth
        if radius <= 0.0:
            continue
        length2, along = 0.0, 0.0
        for axis in range(n):
            u = b[axis] - a[axis]
            length2 += u * u
            along += (balls[j, axis] - a[axis]) * u
        t = min(1.0, max(0.0, along / length2)) if length2 > 0.0 else 0.0
        squared = 0.0
        for axis in range(n):
            squared += (a[axis] + t * (b[axis] - a[axis]) - balls[j, axis]) ** 2
        if squared < radius * radius:
            return True
    return False


@numba.njit(cache=True, nogil=True, error_model="numpy")
def segments_hit_nd(planes, offsets, balls, path, depth, out):
    """:func:`segment_hits_nd` for every segment of ``path`` (m, n); writes ``out`` (m - 1,) bool."""
    for i in range(path.shape[0] - 1):
        out[i] = segment_hits_nd(planes, offsets, balls, path[i], path[i + 1], depth)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def segments_free_within(hits, path, low, high, out):
    """``out[i]``: segment ``i`` of ``path`` (m, n) is free (``not hits[i]``) and both its ends lie within
    ``low`` .. ``high`` (n,), so the whole segment does; ``out`` (m - 1,) bool.  Compiled: the four numpy
    calls it replaces cost a 100-node path's check as much as the segment tests."""
    dimension = path.shape[1]
    inside_before = True
    for axis in range(dimension):
        inside_before = inside_before and low[axis] <= path[0, axis] <= high[axis]
    for i in range(path.shape[0] - 1):
        inside = True
        for axis in range(dimension):
            inside = inside and low[axis] <= path[i + 1, axis] <= high[axis]
        out[i] = not hits[i] and inside_before and inside
        inside_before = inside
