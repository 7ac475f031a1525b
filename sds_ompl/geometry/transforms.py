"""Rotations as the scene files write them: unit quaternions ``(w, x, y, z)``, the convention of FCL."""

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["quaternion_to_matrix"]


def quaternion_to_matrix(quaternion: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrix of a unit quaternion.

    Parameters
    ----------
    quaternion : (4,) float
        ``(w, x, y, z)``.

    Returns
    -------
    rotation : (3, 3) float
        ``child2parent`` rotation, applied as ``rotation @ p``.
    """
    w, x, y, z = np.asarray(quaternion, dtype=float) / np.linalg.norm(quaternion)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
