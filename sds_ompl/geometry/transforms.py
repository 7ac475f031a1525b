"""Rotations as the scene files write them: unit quaternions ``(w, x, y, z)``, the convention of FCL."""

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core.tolerances import TOL

__all__ = ["check_unit_quaternion", "quaternion_to_matrix", "matrix_to_quaternion"]


def check_unit_quaternion(quaternion: ArrayLike) -> NDArray[np.float64]:
    """The quaternion ``(w, x, y, z)``, normalised, if its norm is 1 within ``TOL.quaternion_norm``.

    A quaternion further off is more likely a typo than rounding, so it is refused rather than normalised.

    Parameters
    ----------
    quaternion : (4,) float

    Returns
    -------
    quaternion : (4,) float
        Of unit norm.

    Raises
    ------
    ValueError
        Not four finite numbers, or a norm off 1 by more than the tolerance (the message gives the norm).
    """
    values = np.asarray(quaternion, dtype=float)
    if values.shape != (4,) or not np.all(np.isfinite(values)):
        raise ValueError(f"must be a unit quaternion (w, x, y, z): four finite numbers, got {values.tolist()}")
    norm = float(np.linalg.norm(values))
    if abs(norm - 1.0) > TOL.quaternion_norm:
        raise ValueError(f"must be a unit quaternion (w, x, y, z), its norm is {norm:g}")
    unit: NDArray[np.float64] = values / norm
    return unit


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


def matrix_to_quaternion(rotation: ArrayLike) -> list[float]:
    """The unit quaternion of a rotation matrix (Shepperd's method), the inverse of :func:`quaternion_to_matrix`.

    Parameters
    ----------
    rotation : (3, 3) float

    Returns
    -------
    quaternion : list of 4 float
        ``(w, x, y, z)``, ``w >= 0``.
    """
    m = np.asarray(rotation, dtype=float)
    trace = np.trace(m)
    if trace > 0:
        s = 2.0 * np.sqrt(1.0 + trace)
        q = np.array([0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s])
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
        q = np.zeros(4)
        q[0] = (m[k, j] - m[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (m[j, i] + m[i, j]) / s
        q[1 + k] = (m[k, i] + m[i, k]) / s
    q /= np.linalg.norm(q)
    quaternion: list[float] = (q if q[0] >= 0 else -q).tolist()
    return quaternion
