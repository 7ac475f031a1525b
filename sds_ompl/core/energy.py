"""The paper's neural-network obstacle energy (eqs. 1-6) and path energy (eq. 7).

Layer by layer, for a point ``p`` (all in model units ``p / length_scale``):

* first hidden layer, one neuron per face of a convex obstacle (eq. 3):
  ``u_jk = sigmoid((w_jk . p + sigma_ujk) / T)``; for a sphere (eq. 4)
  ``u_j = r**e - |p - c|**2`` with ``e = 2`` by default (see
  :class:`EnergyParams`); for a cylinder, a radial neuron
  ``sigmoid((r - rho) / T)`` and two cap neurons;
* second hidden layer (eq. 5): ``o_j = sigmoid((sum_k u_jk - sigma_oj) / T)``
  with ``sigma_oj = k - 0.5`` (``0.5`` for the sphere);
* output (eq. 6): ``q = sum_j o_j``.

The total energy of a path is ``E = L + w_c * C`` with ``L`` of eq. (7) and
``C = sum_i q_i`` over its nodes; ``T = 0.2``, ``w_c = 0.25`` and 100 nodes
reproduce the paper's straight-line 13.180 (Section 3.1; the paper gives
neither ``T`` nor ``w_c``, see the README's calibration).

This module is framework-free (numpy and numba): obstacles reach it as flat
arrays (:class:`PackedObstacles`), built from scene shapes by
:mod:`sds_ompl.geometry.primitives`.
"""

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, fields, replace
from typing import Any, NamedTuple

import numba
import numba.extending
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .paths import check_points

__all__ = [
    "EnergyParams",
    "PackedObstacles",
    "PathEnergy",
    "sigmoid",
    "pack_obstacles",
    "face_neurons",
    "sphere_neurons",
    "cylinder_neurons",
    "obstacle_output",
    "output_threshold",
    "BOX_NEURONS",
    "CYLINDER_NEURONS",
    "SPHERE_NEURONS",
    "ObstacleEnergy",
    "path_energy",
    "sigmoid_scalar",
    "sphere_value",
    "sphere_output",
    "radial_neuron",
    "cylinder_radial_neuron",
    "path_energy_compiled",
    "node_segments_energy",
    "axis_move",
]


@dataclass(frozen=True)
class EnergyParams:
    """Parameters of the energy model; the defaults are the paper's calibration.

    Attributes
    ----------
    temperature : float
        ``T`` of eqs. (3) and (5), in model units.
    collision_weight : float
        ``w_c`` in ``E = L + w_c * C``.
    nodes : int
        Path nodes ``s + 1`` of the initial straight line.
    sphere_exponent : {2, 3}
        Exponent of ``r`` in eq. (4).  The paper prints ``r**3``; ``2`` makes
        ``u = 0`` the true sphere surface, so it is the default.
    length_scale : float
        Scene length units per model unit: the model sees ``p / length_scale``.
        ``1`` for the paper's scenes; an ``mm`` scene of the same geometry
        scaled by 1000 gives the same energies with ``length_scale = 1000``.
    """

    temperature: float = 0.2
    collision_weight: float = 0.25
    nodes: int = 100
    sphere_exponent: int = 2
    length_scale: float = 1.0

    def __post_init__(self):
        checks = {
            "temperature": self.temperature > 0,
            "collision_weight": self.collision_weight >= 0,
            "nodes": isinstance(self.nodes, (int, np.integer)) and self.nodes >= 3,
            "sphere_exponent": self.sphere_exponent in (2, 3),
            "length_scale": self.length_scale > 0,
        }
        for name, ok in checks.items():
            value = getattr(self, name)
            if not ok or (isinstance(value, float) and not math.isfinite(value)):
                raise ValueError(f"invalid energy parameter {name} = {value!r}")

    @classmethod
    def from_overrides(cls, section: Mapping[str, Any] | None = None, **overrides: Any) -> "EnergyParams":
        """Defaults, then ``section`` (a scene's ``energy:`` mapping), then ``overrides``.

        ``overrides`` whose value is ``None`` are ignored, so options that
        were not given can be passed straight through.
        """
        known = {f.name for f in fields(cls)}
        values = {k: v for k, v in (section or {}).items() if k in known}
        values.update({k: v for k, v in overrides.items() if v is not None})
        return replace(cls(), **values)


class PackedObstacles(NamedTuple):
    """Obstacle parameters as flat arrays, in model units, for compiled kernels.

    Attributes
    ----------
    planes : (P, n + 1) float
        Rows ``[w_x, w_y, w_z, sigma]`` of every convex obstacle, one obstacle
        after another (in ``n`` dimensions, ``n`` normal components).
    plane_offsets : (J + 1,) int64
        Obstacle ``j`` owns ``planes[plane_offsets[j]:plane_offsets[j + 1]]``.
    spheres : (S, n + 1) float
        Rows ``[c_x, c_y, c_z, r]``.
    cylinders : (C, 8) float
        Rows ``[b_x, b_y, b_z, a_x, a_y, a_z, r, h]``: base centre, unit axis,
        radius, height (3-D only).
    """

    planes: np.ndarray
    plane_offsets: np.ndarray
    spheres: np.ndarray
    cylinders: np.ndarray

    @property
    def dimension(self) -> int:
        """int: the dimension ``n`` of the points the obstacles live among."""
        return int(self.planes.shape[1] - 1)

    @property
    def obstacle_count(self) -> int:
        """int: number of energy obstacles ``n`` of eq. (6)."""
        return len(self.plane_offsets) - 1 + len(self.spheres) + len(self.cylinders)


def pack_obstacles(
    polytopes: Iterable[ArrayLike] = (),
    spheres: ArrayLike = (),
    cylinders: ArrayLike = (),
    length_scale: float = 1.0,
    dimension: int = 3,
) -> PackedObstacles:
    """Pack obstacle parameters given in scene units into :class:`PackedObstacles` (model units).

    Parameters
    ----------
    polytopes : sequence of (k_j, n + 1) float
        Each convex obstacle's inward half-spaces ``[w_x, w_y, w_z, sigma]``
        with unit normals (eq. 2).
    spheres : (S, n + 1) float
        Rows ``[c_x, c_y, c_z, r]``.
    cylinders : (C, 8) float
        Rows ``[b_x, b_y, b_z, a_x, a_y, a_z, r, h]`` (3-D only).
    length_scale : float
        Scene units per model unit.
    dimension : int
        ``n``, the dimension of the points.

    Returns
    -------
    packed : PackedObstacles
    """
    width = dimension + 1
    blocks = [np.asarray(planes, dtype=float).reshape(-1, width) for planes in polytopes]
    planes = np.concatenate(blocks) if blocks else np.zeros((0, width))
    planes[:, -1] /= length_scale  # normals are unit, so only the offset scales
    offsets = np.concatenate([[0], np.cumsum([len(p) for p in blocks])]).astype(np.int64)
    spheres = np.array(spheres, dtype=float).reshape(-1, width) / length_scale
    cylinders = np.array(cylinders, dtype=float).reshape(-1, 8)
    if len(cylinders) and dimension != 3:
        raise ValueError(f"cylinders are 3-D obstacles; these obstacles are {dimension}-D")
    cylinders[:, [0, 1, 2, 6, 7]] /= length_scale
    return PackedObstacles(planes, offsets, spheres, cylinders)


def sigmoid(x: ArrayLike) -> NDArray[np.float64]:
    """Logistic function ``1 / (1 + exp(-x))``, elementwise, without overflow for large ``|x|``.

    ``exp(-|x|)`` never overflows, and dividing it by ``1 + exp(-|x|)`` for
    negative ``x`` keeps full relative precision far into the tail.
    """
    x = np.asarray(x, dtype=float)
    decay = np.exp(-np.abs(x))
    return np.where(x >= 0.0, 1.0 / (1.0 + decay), decay / (1.0 + decay))


def face_neurons(points: NDArray[np.float64], planes: NDArray[np.float64], temperature: float) -> NDArray[np.float64]:
    """First hidden layer of convex obstacles, eq. (3).

    Parameters
    ----------
    points : (m, n) float
    planes : (P, n + 1) float
    temperature : float

    Returns
    -------
    u : (m, P) float
    """
    return sigmoid((points @ planes[:, :-1].T + planes[:, -1]) / temperature)


def sphere_neurons(points: NDArray[np.float64], spheres: NDArray[np.float64], exponent: float) -> NDArray[np.float64]:
    """First hidden layer of spheres, eq. (4): ``r**e - |p - c|**2``.

    Returns
    -------
    u : (n, S) float
    """
    squared = ((points[:, None, :] - spheres[None, :, :-1]) ** 2).sum(axis=2)
    return spheres[:, -1] ** exponent - squared


def cylinder_neurons(
    points: NDArray[np.float64], cylinders: NDArray[np.float64], temperature: float
) -> NDArray[np.float64]:
    """First hidden layer of cylinders: radial, base-cap and top-cap neurons.

    The paper gives no cylinder model; a radial neuron ``sigmoid((r - rho)/T)``
    plus the two cap planes is the convex-obstacle form of eq. (3) with the
    side faces replaced by the exact side surface.

    Returns
    -------
    u : (n, C, 3) float
    """
    offset = points[:, None, :] - cylinders[None, :, :3]
    axis = cylinders[None, :, 3:6]
    axial = (offset * axis).sum(axis=2)
    rho = np.linalg.norm(offset - axial[..., None] * axis, axis=2)
    radius, height = cylinders[:, 6], cylinders[:, 7]
    return sigmoid(np.stack([radius - rho, axial, height - axial], axis=2) / temperature)


#: First-layer neurons (eq. 4) of each closed-form kind: a box's six faces, a cylinder's radial neuron and its two
#: caps, a sphere's one (a general polytope has one a face).
BOX_NEURONS, CYLINDER_NEURONS, SPHERE_NEURONS = 6, 3, 1


@numba.extending.register_jitable(inline="always")
def output_threshold(neurons):
    """Eq. (5)'s threshold ``sigma_oj = k - 0.5`` of an obstacle of ``k`` first-layer neurons: its output fires
    only when all ``k`` do. The one place it is written; the compiled kernels inline it, Python calls it as it is
    (``k`` an int or an int array)."""
    return neurons - 0.5


def obstacle_output(neuron_sum: ArrayLike, neuron_count: ArrayLike, temperature: float) -> NDArray[np.float64]:
    """Second hidden layer, eq. (5): ``sigmoid((sum u - (k - 0.5)) / T)``."""
    return sigmoid((np.asarray(neuron_sum) - output_threshold(np.asarray(neuron_count))) / temperature)


class PathEnergy(NamedTuple):
    """Energies of one path.

    Attributes
    ----------
    path_energy : float
        ``L`` of eq. (7).
    collision_energy : float
        ``C``: eq. (6) summed over the nodes.
    total_energy : float
        ``L + w_c * C``.
    """

    path_energy: float
    collision_energy: float
    total_energy: float


def path_energy(path: ArrayLike) -> float:
    """Eq. (7): sum of squared segment lengths, ``L``.

    Parameters
    ----------
    path : (m, n) float

    Returns
    -------
    L : float
    """
    path = check_points(path, dimension=None)
    return float((np.diff(path, axis=0) ** 2).sum())


class ObstacleEnergy:
    """Collision energy of a set of obstacles, vectorised over points.

    Parameters
    ----------
    packed : PackedObstacles
        In model units (see :func:`pack_obstacles`).
    params : EnergyParams
    """

    def __init__(self, packed: PackedObstacles, params: EnergyParams = EnergyParams()) -> None:
        self.packed = packed
        self.params = params
        self._face_counts = np.diff(packed.plane_offsets)

    def obstacle_energies(self, points: ArrayLike) -> NDArray[np.float64]:
        """Energy of each obstacle at each point, eq. (5).

        Parameters
        ----------
        points : (n, 3) float
            Scene coordinates.

        Returns
        -------
        o : (n, J) float
            Convex obstacles first, then spheres, then cylinders (the order
            of :class:`PackedObstacles`).
        """
        params, packed = self.params, self.packed
        model_points = check_points(points, packed.dimension) / params.length_scale
        T = params.temperature
        columns = []
        if len(self._face_counts):
            u = face_neurons(model_points, packed.planes, T)
            sums = np.add.reduceat(u, packed.plane_offsets[:-1], axis=1)
            columns.append(obstacle_output(sums, self._face_counts, T))
        if len(packed.spheres):
            u = sphere_neurons(model_points, packed.spheres, params.sphere_exponent)
            columns.append(obstacle_output(u, 1, T))
        if len(packed.cylinders):
            u = cylinder_neurons(model_points, packed.cylinders, T)
            columns.append(obstacle_output(u.sum(axis=2), 3, T))
        if not columns:
            return np.zeros((len(model_points), 0))
        return np.concatenate(columns, axis=1)

    def collision_energy(self, points: ArrayLike) -> NDArray[np.float64]:
        """Eq. (6): ``q_i``, the energy of each point summed over obstacles.

        Parameters
        ----------
        points : (n, 3) float

        Returns
        -------
        q : (n,) float
        """
        return self.obstacle_energies(points).sum(axis=1)

    def evaluate(self, path: ArrayLike) -> PathEnergy:
        """Path, collision and total energy of a path.

        Parameters
        ----------
        path : (m, 3) float
            Scene coordinates, start and goal included.

        Returns
        -------
        energy : PathEnergy
        """
        path = check_points(path, self.packed.dimension)
        L = path_energy(path / self.params.length_scale)
        C = float(self.collision_energy(path).sum())
        return PathEnergy(L, C, L + self.params.collision_weight * C)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def sigmoid_scalar(x):
    """Logistic function of one float, for compiled kernels.

    ``exp(-x)`` overflows to ``inf`` for ``x < -709`` and the result is then
    exactly 0, the right limit; for negative ``x`` this form keeps full
    relative precision, unlike ``(1 + tanh(x / 2)) / 2``.
    """
    return 1.0 / (1.0 + math.exp(-x))


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def sphere_value(dx, dy, dz, power, inverse_t):
    """Eqs. (4)-(5) of a sphere at offset ``(dx, dy, dz)`` from its centre, ``power`` being ``r**e`` (model units).

    Scalars in and out: an array handed to an inlined helper is reference-counted on every call, which in the
    culled sweep's loop over obstacles cost more than the arithmetic (:mod:`sds_ompl.core.culled_moves`).
    """
    return sigmoid_scalar((power - (dx * dx + dy * dy + dz * dz) - output_threshold(SPHERE_NEURONS)) * inverse_t)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def sphere_output(x, y, z, spheres, j, inverse_t, sphere_exponent):
    """Eqs. (4)-(5) of sphere ``j`` at one point (model units): ``sigmoid((r**e - |p - c|**2 - 0.5) / T)``."""
    radius = spheres[j, 3]
    # r * r (* r) rather than r ** e: a float power in the kernels' loops slows them about 3x
    power = radius * radius * radius if sphere_exponent == 3 else radius * radius
    return sphere_value(x - spheres[j, 0], y - spheres[j, 1], z - spheres[j, 2], power, inverse_t)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def radial_neuron(dx, dy, dz, axis_x, axis_y, axis_z, radius, inverse_t):
    """A cylinder's radial neuron ``sigmoid((r - rho) / T)`` at offset ``(dx, dy, dz)`` from its base centre, its
    axis ``(axis_x, axis_y, axis_z)`` (model units; scalars, as :func:`sphere_value`)."""
    axial = dx * axis_x + dy * axis_y + dz * axis_z
    rx = dx - axial * axis_x
    ry = dy - axial * axis_y
    rz = dz - axial * axis_z
    return sigmoid_scalar((radius - math.sqrt(rx * rx + ry * ry + rz * rz)) * inverse_t)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def cylinder_radial_neuron(x, y, z, cylinders, j, inverse_t):
    """The radial neuron ``sigmoid((r - rho) / T)`` of cylinder ``j`` (model units)."""
    return radial_neuron(x - cylinders[j, 0], y - cylinders[j, 1], z - cylinders[j, 2], cylinders[j, 3],
                         cylinders[j, 4], cylinders[j, 5], cylinders[j, 6], inverse_t)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def path_energy_compiled(path):
    """Eq. (7), ``L``, of a (m, 3) path, for compiled kernels."""
    total = 0.0
    for i in range(path.shape[0] - 1):
        for axis in range(3):
            d = path[i + 1, axis] - path[i, axis]
            total += d * d
    return total


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def node_segments_energy(x, y, z, path, i):
    """Eq. (7)'s two terms that involve node ``i`` of a (m, 3) path placed at ``(x, y, z)``."""
    ax, ay, az = path[i - 1, 0], path[i - 1, 1], path[i - 1, 2]
    bx, by, bz = path[i + 1, 0], path[i + 1, 1], path[i + 1, 2]
    before = (x - ax) * (x - ax) + (y - ay) * (y - ay) + (z - az) * (z - az)
    after = (bx - x) * (bx - x) + (by - y) * (by - y) + (bz - z) * (bz - z)
    return before + after


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def axis_move(x, y, z, d, step):
    """The point moved by move ``d`` of eq. (8) (0: +x, 1: -x, 2: +y, 3: -y, 4: +z, 5: -z) of ``step``."""
    delta = step if d % 2 == 0 else -step
    axis = d // 2
    return x + delta if axis == 0 else x, y + delta if axis == 1 else y, z + delta if axis == 2 else z
