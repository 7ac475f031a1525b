"""What a Six-Direction Search is asked and what it answers: its options, its result, and the step rules
(eq. 9's variable step, Algorithm 1's supplementing of nodes) that the engines share."""

import functools
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .cull_counts import CullCounts
from .paths import check_points, resample_path

__all__ = ["SIX_DIRECTIONS", "SearchOptions", "SearchResult", "axis_directions", "supplement_nodes", "variable_step"]


def axis_directions(dimension: int) -> NDArray[np.float64]:
    """The ``2 n`` unit moves of eq. (8) generalised to ``n`` dimensions: ``+e_0, -e_0, +e_1, -e_1, ...``.

    Returns
    -------
    directions : (2 n, n) float
    """
    if not dimension >= 1:
        raise ValueError(f"dimension must be >= 1, got {dimension}")
    directions = np.zeros((2 * dimension, dimension))
    directions[0::2] = np.eye(dimension)
    directions[1::2] = -np.eye(dimension)
    return directions


#: The six unit moves of eq. (8) (j = 1..4, k = 2..4 give +-x, +-y, +-z).
SIX_DIRECTIONS: NDArray[np.float64] = axis_directions(3)


@dataclass(frozen=True)
class SearchOptions:
    """How the search runs; lengths are in scene units.

    Attributes
    ----------
    step : float
        ``delta`` of eq. (8), or ``delta_0`` of eq. (9) with ``variable_step``.
    variable_step : bool
        Eq. (9): each sweep uses ``max(||Q||_inf * step, step_floor)``.
    step_floor : float or None
        Smallest variable step; ``None`` means ``step / 10``.  Eq. (9)'s step
        tends to zero as the path leaves the obstacles, so without a floor
        the search would creep on with ever smaller moves.
    node_reduction : bool
        Algorithm 1: search on about half the nodes, supplement them to the
        full count by midpoint interpolation, and finish at the full count.
    max_iterations : int
        Upper bound on sweeps (both phases together with node reduction).
    tolerance : float
        The search has converged when a sweep lowers ``E`` by no more than this.
    coarse_nodes : tuple of int
        Coarse-to-fine levels: the search first runs on each of these node
        counts (increasing, each below the full count), resampling the path
        evenly to the next count in between, and finishes at the full count.
        A level of ``n`` nodes moves by the step times ``(N - 1) / (n - 1)``
        (the same fraction of the node spacing) and weighs the collision
        energy by ``N (N - 1) / (n (n - 1))``: for a path resampled to ``n``
        nodes ``L`` scales as ``1 / (n - 1)`` and ``C`` as ``n``, so this
        weight makes each level minimise the same energy as the full count,
        whose search then starts near its minimum and needs few sweeps.
        The full count's search minimises the paper's ``E`` unchanged.
        Not combined with ``node_reduction``.
    node_order : {None, "sequential", "red-black"}
        The order nodes move in within a sweep.  ``"sequential"`` is the
        paper's node after node; ``"red-black"`` moves every other node at
        once (an exact Gauss-Seidel step too, since those nodes share no
        segment), which lets a vectorised collision energy evaluate half
        the path in one call.  ``None``: sequential for the compiled network,
        red-black for a callable energy.
    cull : bool
        Certified culling (:mod:`sds_ompl.core.culled_sweep`): each node
        evaluates only the obstacles that can change its move and the same
        moves are taken; the history then records ``L`` per sweep, not ``C``
        or ``E`` (NaN), and the final path's energies are evaluated when read.
        The compiled network with a fixed step only (else ignored).
    """

    step: float = 0.1
    variable_step: bool = False
    step_floor: float | None = None
    node_reduction: bool = False
    max_iterations: int = 10_000
    tolerance: float = 1e-9
    node_order: str | None = None
    coarse_nodes: tuple[int, ...] = ()
    cull: bool = False

    def __post_init__(self) -> None:
        problems = []
        if not self.step > 0 or not np.isfinite(self.step):
            problems.append(f"step must be > 0, got {self.step}")
        if self.step_floor is not None and not self.step_floor > 0:
            problems.append(f"step_floor must be > 0, got {self.step_floor}")
        if not self.max_iterations >= 1:
            problems.append(f"max_iterations must be >= 1, got {self.max_iterations}")
        if not self.tolerance >= 0:
            problems.append(f"tolerance must be >= 0, got {self.tolerance}")
        if self.node_order not in (None, "sequential", "red-black"):
            problems.append(f"node_order must be None, 'sequential' or 'red-black', got {self.node_order!r}")
        coarse = tuple(self.coarse_nodes)
        if not all(isinstance(n, (int, np.integer)) and n >= 3 for n in coarse) or list(coarse) != sorted(set(coarse)):
            problems.append(f"coarse_nodes must be increasing node counts >= 3, got {self.coarse_nodes!r}")
        elif coarse and self.node_reduction:
            problems.append("coarse_nodes and node_reduction are two ways to start coarse: give one")
        if problems:
            raise ValueError("; ".join(problems))
        object.__setattr__(self, "coarse_nodes", tuple(int(n) for n in coarse))

    @property
    def floor(self) -> float:
        """float: the variable step's floor in scene units."""
        return self.step_floor if self.step_floor is not None else self.step / 10


@dataclass
class SearchResult:
    """Outcome of :func:`six_direction_search`.

    Attributes
    ----------
    path : (N, 3) float
        Final path in scene units, start and goal unchanged.
    iterations : int
        Sweeps that changed the path (the final, unchanging sweep that
        detects convergence is not counted).
    total_energy, path_energy, collision_energy, step : (rows,) float
        History.  Each phase adds a row for its starting path and one per
        sweep, so with one phase row ``k`` is the path after sweep ``k``
        (``rows = iterations + 1``); with node reduction or coarse levels each
        later phase starts at row ``phase_starts[p]`` on the supplemented or
        resampled path, and an earlier phase's rows are energies of its own
        node count (and, for a coarse level, its own collision weight).
        ``step[k]`` is the step that produced row ``k``.
    status : {"converged", "max_iterations", "terminated"}
    initial_energy : float
        ``E`` of the initial path at the full node count (the paper's 13.180);
        evaluated when first read if the search started at fewer nodes.
    phase_iterations : tuple of int
        Sweeps per phase: one entry, or one per coarse level or node-reduction phase and one at the full count.
    phase_starts : tuple of int
        History row where each phase starts.
    cull_counts : CullCounts or None
        With ``SearchOptions.cull``: what the culled sweeps did, all phases together.
    """

    path: np.ndarray
    iterations: int
    total_energy: np.ndarray
    path_energy: np.ndarray
    collision_energy: np.ndarray
    step: np.ndarray
    status: str
    initial_energy_of: Callable[[], float] = field(repr=False)
    phase_iterations: tuple[int, ...] = field(default_factory=tuple)
    phase_starts: tuple[int, ...] = field(default_factory=tuple)
    cull_counts: CullCounts | None = None
    final_energies_of: Callable[[], tuple[float, float, float]] | None = field(default=None, repr=False)
    cull_state: tuple[Any, ...] | None = field(default=None, repr=False)

    @functools.cached_property
    def initial_energy(self) -> float:
        """float: ``E`` of the initial path at the full node count."""
        return float(self.initial_energy_of())

    @functools.cached_property
    def final_energies(self) -> tuple[float, float, float]:
        """(L, C, E) of the final path with the last phase's weight (evaluated here after a culled phase)."""
        if np.isnan(self.total_energy[-1]) and self.final_energies_of is not None:
            length, collision, total = self.final_energies_of()
            return float(length), float(collision), float(total)
        return float(self.path_energy[-1]), float(self.collision_energy[-1]), float(self.total_energy[-1])

    @property
    def final_energy(self) -> float:
        """float: ``E`` of the final path."""
        return self.final_energies[2]

    def iterations_to_fraction(self, fraction: float = 0.5) -> tuple[int, float] | tuple[None, None]:
        """First sweep of the last phase whose ``E`` is at most ``fraction`` of the initial ``E`` (Table 1).

        Returns
        -------
        iteration : int or None
            Counted from the start of the search (earlier phases included).
        energy : float or None
        """
        start = self.phase_starts[-1] if self.phase_starts else 0
        below = np.flatnonzero(self.total_energy[start:] <= fraction * self.initial_energy)
        if len(below) == 0:
            return None, None
        earlier = sum(self.phase_iterations[:-1])
        return int(earlier + below[0]), float(self.total_energy[start + below[0]])


def variable_step(node_energies: ArrayLike, step0: float, floor: float) -> float:
    """Eq. (9): ``delta_p = ||Q||_inf * delta_0``, not below ``floor``.

    Parameters
    ----------
    node_energies : (N,) float
        ``Q``, the collision energy of each node.
    step0, floor : float

    Returns
    -------
    delta_p : float
    """
    return max(float(np.max(np.abs(node_energies), initial=0.0)) * step0, floor)


def supplement_nodes(path: ArrayLike, nodes: int) -> NDArray[np.float64]:
    """Algorithm 1: double the nodes of a path by inserting midpoints.

    Odd output nodes are the input nodes, even ones the midpoints of
    neighbours (1-based, as in the paper), so ``n`` nodes become ``2n - 1``.
    When ``nodes`` is ``2n`` (the paper supplements 50 nodes "to 100"), the
    ``2n - 1`` nodes are then resampled evenly along the path: every node
    stays on it, and a straight path keeps evenly spaced nodes (an extra
    midpoint in one segment would leave them uneven, which the search would
    then spend sweeps evening out).

    Parameters
    ----------
    path : (n, 3) float
    nodes : int
        ``2n - 1`` or ``2n``.

    Returns
    -------
    supplemented : (nodes, 3) float
    """
    path = check_points(path, dimension=None)
    n = len(path)
    if nodes not in (2 * n - 1, 2 * n):
        raise ValueError(f"Algorithm 1 turns {n} nodes into {2 * n - 1} (or {2 * n}), not {nodes}")
    doubled = np.empty((2 * n - 1, path.shape[1]))
    doubled[0::2] = path
    doubled[1::2] = 0.5 * (path[:-1] + path[1:])
    if nodes == 2 * n - 1:
        return doubled
    return resample_path(doubled, nodes)


# --- compiled engine -----------------------------------------------------------------------------------------


# The compiled sweep caches, for every node, e_k = exp(-s_k / T) of every plane neuron (the faces of convex
# obstacles and the two caps of each cylinder, s_k its signed distance).  An axis move by delta changes s_k by
# delta * w_k[axis], so the moved neuron is 1 / (1 + e_k * f_k) with f_k = exp(-delta * w_k[axis] / T) computed once
# per sweep: a candidate then costs one exponential per obstacle (the output neuron of eq. 5) instead of one per
# face.  f_k is exactly 1 where w_k[axis] = 0, so untouched neurons keep their value bit for bit.
