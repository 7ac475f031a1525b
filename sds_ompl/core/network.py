"""The paper's obstacle network in the layout of the compiled sweeps (model units), kept per obstacle set.

The first hidden layer's planes (eq. 3) of every convex obstacle, then each
cylinder's two cap planes, in one array, so that both sweeps
(:mod:`sds_ompl.core.search` and :mod:`sds_ompl.core.culled_sweep`) and the
culling bounds (:mod:`sds_ompl.core.culling`) read one layout.
"""

from typing import NamedTuple

import numpy as np

from .culling import ObstacleIndex, obstacle_index
from .energy import EnergyParams, PackedObstacles

__all__ = ["Network", "NETWORKS_KEPT", "build_network", "network_of", "obstacle_index_of"]


class Network(NamedTuple):
    """The packed obstacles in the layout the compiled sweeps want (model units)."""

    neuron_planes: np.ndarray  # (P + 2C, 4): face planes, then each cylinder's two caps
    offsets: np.ndarray  # (J + 1,) int64: obstacle j owns neuron_planes[offsets[j]:offsets[j + 1]]
    spheres: np.ndarray  # (S, 4)
    cylinders: np.ndarray  # (C, 8)
    inverse_t: float
    exponent: int


def build_network(packed: PackedObstacles, params: EnergyParams) -> Network:
    """The :class:`Network` of packed obstacles (model units) with ``T`` and the sphere exponent of ``params``."""
    caps = []
    for base_x, base_y, base_z, axis_x, axis_y, axis_z, _, height in packed.cylinders:
        axis = np.array([axis_x, axis_y, axis_z])
        offset = axis @ (base_x, base_y, base_z)
        caps.append([*axis, -offset])
        caps.append([*(-axis), offset + height])
    neuron_planes = np.ascontiguousarray(np.concatenate([packed.planes, np.array(caps).reshape(-1, 4)]))
    return Network(
        neuron_planes, packed.plane_offsets, packed.spheres, packed.cylinders,
        1.0 / params.temperature, int(params.sphere_exponent),
    )


_NETWORKS: dict[int, tuple[PackedObstacles, float, float, Network]] = {}  # id(packed) -> its entry
_INDICES: dict[int, tuple[Network, ObstacleIndex]] = {}  # id(network) -> its entry
#: Obstacle sets whose network (and culling index) stay cached.
NETWORKS_KEPT = 16


def network_of(packed: PackedObstacles, params: EnergyParams) -> Network:
    """:func:`build_network`, kept for the last :data:`NETWORKS_KEPT` obstacle sets.

    A planner searches the same obstacles again and again, and building the network costs as much as a short
    search's sweeps; the entry holds the packed obstacles themselves, so a reused ``id`` of a freed object
    cannot hit it.
    """
    entry = _NETWORKS.get(id(packed))
    if entry is not None and entry[0] is packed and entry[1:3] == (params.temperature, params.sphere_exponent):
        return entry[3]
    network = build_network(packed, params)
    if len(_NETWORKS) >= NETWORKS_KEPT:
        _NETWORKS.pop(next(iter(_NETWORKS)))
    _NETWORKS[id(packed)] = (packed, params.temperature, params.sphere_exponent, network)
    return network


def obstacle_index_of(network: Network) -> ObstacleIndex:
    """The culled sweep's :class:`~sds_ompl.core.culling.ObstacleIndex` of a network, kept as the network is."""
    entry = _INDICES.get(id(network))
    if entry is not None and entry[0] is network:
        return entry[1]
    index = obstacle_index(network)
    if len(_INDICES) >= NETWORKS_KEPT:
        _INDICES.pop(next(iter(_INDICES)))
    _INDICES[id(network)] = (network, index)
    return index
