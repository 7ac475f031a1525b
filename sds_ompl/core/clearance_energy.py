"""Collision energy from signed distances, for pipelines without the paper's obstacle network."""

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .energy import sigmoid

__all__ = ["clearance_energy"]


def clearance_energy(
    clearance: Callable[[NDArray[np.float64]], ArrayLike], temperature: float, length_scale: float = 1.0
) -> Callable[[NDArray[np.float64]], NDArray[np.float64]]:
    """Collision energy from signed distances.

    ``q(p) = sigmoid(-(d(p) / length_scale) / T)``: 1/2 on an obstacle surface,
    towards 1 inside (negative distance), towards 0 away from obstacles,
    like one face neuron of eq. (3).

    Parameters
    ----------
    clearance : callable
        ``(k, n) float -> (k,) float``: signed distance to the nearest obstacle, negative inside.
    temperature : float
    length_scale : float

    Returns
    -------
    collision_fn : callable
        ``(k, n) float -> (k,) float``.
    """

    def collision_fn(points: NDArray[np.float64]) -> NDArray[np.float64]:
        distances = np.asarray(clearance(points), dtype=float)
        if distances.shape != (len(points),):
            raise ValueError(
                f"clearance_fn must return one signed distance per point, shape ({len(points)},) for points of "
                f"shape {np.shape(points)}; it returned shape {distances.shape}"
            )
        energies: NDArray[np.float64] = sigmoid(-distances / (length_scale * temperature))
        return energies

    return collision_fn
