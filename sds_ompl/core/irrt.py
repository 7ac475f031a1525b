"""IRRT, the improved RRT the paper compares SDS with (its reference [11]), on plain arrays.

The reference is not available; the most likely source is J. Li, C. Li,
T. Chen, Y. Zhang, "Improved RRT Algorithm for AUV Target Search in Unknown
3D Environment", J. Mar. Sci. Eng. 10(6):826, 2022.  Its three rules for
growing the tree are implemented here, for a known environment:

1. **Goal-directed sub-target sampling.**  With probability ``goal_bias``
   the sample is the goal.  Otherwise, with probability ``subtarget_bias``,
   it is a *sub-target*: the point one ``range`` from the tree node nearest the
   goal, towards the goal, displaced by Gaussian noise of standard deviation
   ``subtarget_spread * range`` per axis; otherwise a uniform sample.
2. **Node screening.**  A new node is kept only if the motion to it is valid
   and no tree node lies within ``screen_radius`` of it: near-duplicates add
   vertices without exploring.
3. **Secondary parent selection.**  Among tree nodes within ``parent_radius``
   of the new node whose straight motion to it is valid, the one with the
   smallest cost-to-come plus distance becomes its parent (RRT*'s choose-parent
   step; there is no rewiring).

The search ends when a new node sees the goal within ``range`` by a valid
motion, or when ``should_stop`` says so.  The source's rolling windows, which
bound the search to the part of an *unknown* environment its sensors see,
are left out, because the paper's scenes are known.  Sampling, distances and
validity are injected, as caelan's motion-planners injects ``collision_fn``
and ``distance_fn``.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["IRRTSettings", "IRRTTree", "irrt_search", "sample_target", "euclidean_distances"]


@dataclass(frozen=True)
class IRRTSettings:
    """The rules' parameters, in state units.

    Attributes
    ----------
    range : float
        Extension step.
    goal_bias, subtarget_bias : float
        Probabilities of sampling the goal and a sub-target (rule 1).
    subtarget_spread : float
        Gaussian spread of a sub-target, in units of ``range``.
    screen_radius : float
        Rule 2's radius.
    parent_radius : float
        Rule 3's radius.
    """

    range: float
    goal_bias: float = 0.05
    subtarget_bias: float = 0.3
    subtarget_spread: float = 0.5
    screen_radius: float | None = None
    parent_radius: float | None = None

    def __post_init__(self) -> None:
        for label in ("goal_bias", "subtarget_bias"):
            value = getattr(self, label)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{label} must be in [0, 1], got {value}")
        if self.goal_bias + self.subtarget_bias > 1.0:
            raise ValueError(f"goal_bias + subtarget_bias must be <= 1, got {self.goal_bias + self.subtarget_bias}")
        for label in ("range", "screen_radius", "parent_radius"):
            value = getattr(self, label)
            if value is not None and not value > 0:
                raise ValueError(f"{label} must be > 0, got {value}")

    @property
    def screen(self) -> float:
        """float: rule 2's radius; ``None`` means 0.25 ``range``."""
        return self.screen_radius if self.screen_radius is not None else 0.25 * self.range

    @property
    def parent(self) -> float:
        """float: rule 3's radius; ``None`` means 2 ``range``."""
        return self.parent_radius if self.parent_radius is not None else 2.0 * self.range


@dataclass
class IRRTTree:
    """The tree a search grew.

    Attributes
    ----------
    positions : (k, d) float
        Vertex 0 is the start.
    parents : (k,) int
        ``-1`` for the root.
    costs : (k,) float
        Cost-to-come along the tree.
    goal_parent : int or None
        The vertex joined to the goal, when the goal was reached.
    screened : int
        Candidates rejected by rule 2 (or by an invalid motion).
    reparented : int
        New vertices whose parent rule 3 changed.
    """

    positions: np.ndarray
    parents: np.ndarray
    costs: np.ndarray
    goal_parent: int | None = None
    screened: int = 0
    reparented: int = 0

    def branch(self, node: int) -> NDArray[np.float64]:
        """(j, d) float: the tree path from the root to ``node``."""
        points = []
        while node >= 0:
            points.append(self.positions[node])
            node = int(self.parents[node])
        return np.array(points[::-1])


def euclidean_distances(points: NDArray[np.float64], point: NDArray[np.float64]) -> NDArray[np.float64]:
    """(k,) float: distances from each of ``points`` (k, d) to ``point`` (d,)."""
    distances: NDArray[np.float64] = np.linalg.norm(points - point, axis=1)
    return distances


def sample_target(
    positions: NDArray[np.float64],
    goal: NDArray[np.float64],
    low: ArrayLike,
    high: ArrayLike,
    settings: IRRTSettings,
    rng: np.random.Generator,
    sample_uniform: Callable[[np.random.Generator], NDArray[np.float64]],
    distances: Callable[[NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64]] = euclidean_distances,
) -> NDArray[np.float64]:
    """Rule 1: the goal, a sub-target ahead of the vertex nearest the goal, or a uniform sample.

    Parameters
    ----------
    positions : (k, d) float
        The tree's vertices.
    goal, low, high : (d,) float
    settings : IRRTSettings
    rng : numpy.random.Generator
    sample_uniform : callable
        ``(rng) -> (d,) float``.
    distances : callable

    Returns
    -------
    target : (d,) float
    """
    draw = rng.random()
    if draw < settings.goal_bias:
        return goal.copy()
    if draw < settings.goal_bias + settings.subtarget_bias:
        closest = positions[int(np.argmin(distances(positions, goal)))]
        towards = goal - closest
        distance = float(np.linalg.norm(towards))
        target = closest + (towards / distance * min(settings.range, distance) if distance > 0 else 0.0)
        subtarget: NDArray[np.float64] = np.clip(
            target + rng.normal(0.0, settings.subtarget_spread * settings.range, len(goal)), low, high)
        return subtarget
    return sample_uniform(rng)


def irrt_search(
    start: ArrayLike,
    goal: ArrayLike,
    low: ArrayLike,
    high: ArrayLike,
    settings: IRRTSettings,
    motion_valid: Callable[[NDArray[np.float64], NDArray[np.float64]], bool],
    should_stop: Callable[[], bool],
    rng: np.random.Generator,
    sample_uniform: Callable[[np.random.Generator], NDArray[np.float64]] | None = None,
    distances: Callable[[NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64]] = euclidean_distances,
) -> IRRTTree:
    """Grow an IRRT tree from ``start`` until it reaches ``goal`` or ``should_stop()``.

    Parameters
    ----------
    start, goal : (d,) float
    low, high : (d,) float
        Bounds; new vertices are clipped into them.
    settings : IRRTSettings
    motion_valid : callable
        ``(a, b) -> bool``: ``b`` is valid and so is the straight motion from ``a``.
    should_stop : callable
        ``() -> bool``, polled once per sample.
    rng : numpy.random.Generator
    sample_uniform : callable or None
        ``(rng) -> (d,) float``; default uniform in the bounds.
    distances : callable
        ``(points (k, d), point (d,)) -> (k,) float``, for nearest-vertex queries.

    Returns
    -------
    tree : IRRTTree
    """
    start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    if sample_uniform is None:
        sample_uniform = lambda generator: generator.uniform(low, high)  # noqa: E731
    step, screen, parent_radius = settings.range, settings.screen, settings.parent
    tree = IRRTTree(start[None, :].copy(), np.array([-1]), np.array([0.0]))

    while not should_stop():
        target = sample_target(tree.positions, goal, low, high, settings, rng, sample_uniform, distances)
        to_target = distances(tree.positions, target)
        nearest = int(np.argmin(to_target))
        direction = target - tree.positions[nearest]
        length = float(np.linalg.norm(direction))
        if length == 0.0:
            continue
        new = np.clip(tree.positions[nearest] + direction * min(1.0, step / length), low, high)
        to_new = distances(tree.positions, new)
        # rule 2: node screening
        if np.min(to_new) < screen or not motion_valid(tree.positions[nearest], new):
            tree.screened += 1
            continue
        # rule 3: secondary parent selection
        near = np.flatnonzero(to_new <= parent_radius)
        candidates = tree.costs[near] + to_new[near]
        parent, cost = nearest, tree.costs[nearest] + float(to_new[nearest])
        for index in np.argsort(candidates):
            candidate = int(near[index])
            if candidates[index] >= cost:
                break
            if motion_valid(tree.positions[candidate], new):
                parent, cost = candidate, float(candidates[index])
                tree.reparented += 1
                break
        tree.positions = np.vstack([tree.positions, new])
        tree.parents = np.append(tree.parents, parent)
        tree.costs = np.append(tree.costs, cost)
        if np.linalg.norm(goal - new) <= step and motion_valid(new, goal):
            tree.goal_parent = len(tree.positions) - 1
            break
    return tree
