"""The Six-Direction Search core (Section 2.2, eqs. 7-9, Algorithm 1), free of OMPL.

Plain arrays in, arrays out.  One *iteration* is one sweep over the interior
nodes: each node tries the six axis moves of eq. (8) with the current step
and keeps the one that lowers the total energy ``E = L + w_c * C`` most (its
own collision energy plus its two adjacent segments of eq. 7), if any does.
Nodes are visited in order and a move takes effect at once (Gauss-Seidel), so
the total energy never increases from sweep to sweep.

Two engines run the same sweep: a compiled one over
:class:`~sds_ompl.energy.PackedObstacles` (numba, cached on disk), and a
plain one over any vectorised collision-energy callable, for energies that
are not the paper's network (for example one built from an OMPL validity
checker's ``clearance()``).
"""

import contextlib
import functools
import math
import time
import weakref
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .culled_sweep import CullCounts, HistoryRows, cull_sweep, culled_nodes, run_culled
from .energy import (
    EnergyParams,
    ObstacleEnergy,
    PackedObstacles,
    cylinder_radial_neuron,
    sigmoid_scalar,
    sphere_output,
)
from .energy import node_segments_energy as _segment_energy
from .energy import path_energy as _scene_path_energy
from .energy import path_energy_compiled as _path_energy
from .network import NETWORKS_KEPT, network_of, obstacle_index_of
from .paths import check_points, resample_path

__all__ = [
    "SearchOptions",
    "SearchResult",
    "SIX_DIRECTIONS",
    "variable_step",
    "supplement_nodes",
    "evaluate_path",
    "six_direction_search",
]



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
    coarse_nodes: tuple = ()
    cull: bool = False

    def __post_init__(self):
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
    phase_iterations: tuple = field(default_factory=tuple)
    phase_starts: tuple = field(default_factory=tuple)
    cull_counts: CullCounts | None = None
    final_energies_of: Callable[[], tuple[float, float, float]] | None = field(default=None, repr=False)
    cull_state: tuple | None = field(default=None, repr=False)

    @functools.cached_property
    def initial_energy(self) -> float:
        """float: ``E`` of the initial path at the full node count."""
        return float(self.initial_energy_of())

    @functools.cached_property
    def final_energies(self) -> tuple[float, float, float]:
        """(L, C, E) of the final path with the last phase's weight (evaluated here after a culled phase)."""
        if np.isnan(self.total_energy[-1]) and self.final_energies_of is not None:
            return tuple(float(value) for value in self.final_energies_of())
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


_UNMOVED = 6  # row of the move factors that holds ones: the node's own energy


class _Nodes(NamedTuple):
    """Per-node state of the compiled sweep, updated in place."""

    path: np.ndarray  # (N, 3) model units
    node_q: np.ndarray  # (N,) eq. (6) at each node
    exponentials: np.ndarray  # (N, P + 2C): e_k = exp(-s_k / T)
    neurons: np.ndarray  # (N, P + 2C): 1 / (1 + e_k)
    dirty: np.ndarray  # (N,) bool: node i must be evaluated again
    factors: np.ndarray  # (7, P + 2C): f_k of each move, then ones (_UNMOVED)


class _Sweep(NamedTuple):
    """What stays fixed over a phase of sweeps (model units)."""

    step0: float
    floor: float
    variable: bool
    tolerance: float
    weight: float
    low: np.ndarray  # (3,): a move that leaves the bounds is not a candidate
    high: np.ndarray


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _plane_exponentials(nodes, i, network):
    x, y, z = nodes.path[i, 0], nodes.path[i, 1], nodes.path[i, 2]
    planes = network.neuron_planes
    for k in range(planes.shape[0]):
        signed = planes[k, 0] * x + planes[k, 1] * y + planes[k, 2] * z + planes[k, 3]
        exponential = math.exp(-signed * network.inverse_t)
        nodes.exponentials[i, k] = exponential
        nodes.neurons[i, k] = 1.0 / (1.0 + exponential)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _energy_from_exponentials(x, y, z, nodes, i, d, network):
    """Eq. (6) at ``(x, y, z)`` from node ``i``'s plane exponentials times the factors of move ``d``.

    Rows are indexed here rather than sliced by the caller: a slice is a new
    array object whose reference counting costs as much as the arithmetic.
    """
    exponentials, neurons, factors = nodes.exponentials, nodes.neurons, nodes.factors
    offsets, inverse_t = network.offsets, network.inverse_t
    q = 0.0
    for j in range(offsets.shape[0] - 1):
        first, last = offsets[j], offsets[j + 1]
        neuron_sum = 0.0
        for k in range(first, last):
            factor = factors[d, k]
            # factor == 1 exactly when the move leaves this face's distance unchanged; the division
            # chain is the kernel's critical path, so the cached neuron saves most of it.
            neuron_sum += neurons[i, k] if factor == 1.0 else 1.0 / (1.0 + exponentials[i, k] * factor)
        q += sigmoid_scalar((neuron_sum - (last - first - 0.5)) * inverse_t)
    for j in range(network.spheres.shape[0]):
        q += sphere_output(x, y, z, network.spheres, j, inverse_t, network.exponent)
    caps = offsets[offsets.shape[0] - 1]
    for j in range(network.cylinders.shape[0]):
        base, top = caps + 2 * j, caps + 2 * j + 1
        base_factor, top_factor = factors[d, base], factors[d, top]
        base_neuron = neurons[i, base] if base_factor == 1.0 else 1.0 / (1.0 + exponentials[i, base] * base_factor)
        top_neuron = neurons[i, top] if top_factor == 1.0 else 1.0 / (1.0 + exponentials[i, top] * top_factor)
        neuron_sum = cylinder_radial_neuron(x, y, z, network.cylinders, j, inverse_t) + base_neuron + top_neuron
        q += sigmoid_scalar((neuron_sum - 2.5) * inverse_t)
    return q


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _run_sweeps(nodes, network, sweep, history, previous_step, first, max_sweeps):
    """Run up to ``max_sweeps`` sweeps in model units, writing history rows from ``first``.

    ``nodes.dirty[i]`` is False when node ``i`` and both neighbours are
    unchanged since node ``i`` last found no better move with the same step:
    the same evaluation would give the same answer, so it is skipped.

    Returns (sweeps that changed the path, converged flag, last step).
    """
    path, node_q, dirty, factors = nodes.path, nodes.node_q, nodes.dirty, nodes.factors
    neuron_planes, inverse_t, weight = network.neuron_planes, network.inverse_t, sweep.weight
    n = path.shape[0]
    done = 0
    energy = history.total[first - 1]
    step = previous_step
    while done < max_sweeps:
        new_step = sweep.step0
        if sweep.variable:
            largest = 0.0
            for i in range(n):
                largest = max(largest, node_q[i])
            new_step = max(largest * sweep.step0, sweep.floor)
        if new_step != step or done == 0:
            if new_step != step:
                dirty[:] = True
            step = new_step
            for d in range(6):
                signed_step = step if d % 2 == 0 else -step
                for k in range(neuron_planes.shape[0]):
                    factors[d, k] = math.exp(-signed_step * neuron_planes[k, d // 2] * inverse_t)
        moved = 0
        for i in range(1, n - 1):
            if not dirty[i]:
                continue
            x, y, z = path[i, 0], path[i, 1], path[i, 2]
            best = _segment_energy(x, y, z, path, i) + weight * node_q[i]
            best_direction = -1
            best_q = 0.0
            for d in range(6):
                delta = step if d % 2 == 0 else -step
                axis = d // 2
                moved_to = path[i, axis] + delta
                if moved_to < sweep.low[axis] or moved_to > sweep.high[axis]:
                    continue
                cx = x + delta if axis == 0 else x
                cy = y + delta if axis == 1 else y
                cz = z + delta if axis == 2 else z
                segments = _segment_energy(cx, cy, cz, path, i)
                if segments >= best:
                    continue  # q >= 0, so this move cannot win: skip the network
                q = _energy_from_exponentials(cx, cy, cz, nodes, i, d, network)
                candidate = segments + weight * q
                if candidate < best:
                    best = candidate
                    best_direction = d
                    best_q = q
            if best_direction < 0:
                dirty[i] = False
                continue
            path[i, best_direction // 2] += step if best_direction % 2 == 0 else -step
            # The move's factors give the new exponentials without calling exp; the relative drift is
            # about 1e-16 per move (tested against the model after whole searches).
            for k in range(neuron_planes.shape[0]):
                factor = factors[best_direction, k]
                if factor != 1.0:
                    nodes.exponentials[i, k] *= factor
                    nodes.neurons[i, k] = 1.0 / (1.0 + nodes.exponentials[i, k])
            node_q[i] = best_q
            dirty[i - 1] = True
            dirty[i + 1] = True
            moved += 1
        if moved == 0:
            return done, True, step
        length_energy = _path_energy(path)
        collision = 0.0
        for i in range(n):
            collision += node_q[i]
        new_energy = length_energy + weight * collision
        row = first + done
        history.total[row] = new_energy
        history.path[row] = length_energy
        history.collision[row] = collision
        history.step[row] = step
        done += 1
        if energy - new_energy <= sweep.tolerance:
            return done, True, step
        energy = new_energy
    return done, False, step


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _initial_state(nodes, network):
    for i in range(nodes.path.shape[0]):
        _plane_exponentials(nodes, i, network)
        nodes.node_q[i] = _energy_from_exponentials(
            nodes.path[i, 0], nodes.path[i, 1], nodes.path[i, 2], nodes, i, _UNMOVED, network
        )


class _History:
    def __init__(self, capacity):
        self.rows_of = HistoryRows(*(np.empty(capacity + 1) for _ in range(4)))
        self.total, self.path, self.collision, self.step = self.rows_of
        self.rows = 0
        self.counts = None
        self.cull_state = None  # (network, step, CulledNodes) of the last culled phase

    def add_counts(self, counts):
        """Add a culled phase's counts (``CulledNodes.counts``)."""
        self.counts = counts.copy() if self.counts is None else self.counts + counts

    @property
    def cull_counts(self):
        """CullCounts or None: every culled phase's counts together."""
        return None if self.counts is None else CullCounts(*self.counts.tolist())

    def start(self, length_energy, collision, weight, step):
        row = self.rows
        self.total[row] = length_energy + weight * collision
        self.path[row], self.collision[row], self.step[row] = length_energy, collision, step
        self.rows += 1


_POLL_SECONDS = 2e-4  # work between termination checks: a solve(t) returns well within t + 1 ms
_SECONDS_PER_NODE: dict = {}  # id(network) -> seconds a node's evaluation took in a sweep of its last phase
_LARGEST_CHUNK = 64


def _initial_nodes(model_path, network):
    """Node energies, plane exponentials and neurons, and move factors (moves unset) in model units."""
    n, planes = len(model_path), len(network.neuron_planes)
    nodes = _Nodes(
        path=model_path, node_q=np.empty(n), exponentials=np.empty((n, planes)), neurons=np.empty((n, planes)),
        dirty=np.ones(n, dtype=np.bool_), factors=np.ones((_UNMOVED + 1, planes)),
    )
    _initial_state(nodes, network)
    return nodes


class _Chunks:
    """How many sweeps a compiled phase runs between two termination checks.

    Each chunk returns to Python to ask ``should_stop`` (about every :data:`_POLL_SECONDS` of work), and each
    return costs a dispatch (some microseconds; tens with the culled sweep's arrays), so the first chunk is
    sized by what a node's evaluation cost in this network's last phase of the same engine (one sweep the
    first time), and later ones by this phase's own sweeps.
    """

    def __init__(self, key, nodes):
        self.key, self.nodes = key, nodes
        per_node = _SECONDS_PER_NODE.get(key)
        self.seconds_per_sweep = None if per_node is None else per_node * nodes

    def size(self, left):
        if self.seconds_per_sweep is None:
            return min(1, left)
        return min(left, int(min(_LARGEST_CHUNK, max(1, _POLL_SECONDS // self.seconds_per_sweep))))

    def record(self, elapsed, done):
        latest = elapsed / max(done, 1)  # a converged chunk ends with a sweep that moved nothing
        self.seconds_per_sweep = latest if self.seconds_per_sweep is None else max(latest, 0.5 * self.seconds_per_sweep)

    def close(self):
        if self.seconds_per_sweep is not None:
            if len(_SECONDS_PER_NODE) > 4 * NETWORKS_KEPT:
                _SECONDS_PER_NODE.clear()
            _SECONDS_PER_NODE[self.key] = self.seconds_per_sweep / self.nodes


def _run_chunked(run_chunk, key, nodes, budget, history, should_stop):
    """(sweeps, status) of a compiled phase: ``run_chunk(chunk) -> (done, converged)`` runs up to ``chunk``
    sweeps and writes their history rows, between checks of ``should_stop`` (see :class:`_Chunks`)."""
    sweeps, status = 0, "max_iterations"
    chunks = _Chunks(key, nodes)
    while sweeps < budget:
        if should_stop is not None and should_stop():
            status = "terminated"
            break
        started = time.perf_counter()
        done, converged = run_chunk(chunks.size(budget - sweeps))
        chunks.record(time.perf_counter() - started, done)
        sweeps += done
        history.rows += done
        if converged:
            status = "converged"
            break
    chunks.close()
    return sweeps, status


def _phase_compiled(path, packed, params, options, budget, history, should_stop, bounds, moving=None):
    scale = params.length_scale
    network = network_of(packed, params)
    nodes = _initial_nodes(np.ascontiguousarray(path / scale), network)
    if moving is not None:
        nodes.dirty[:] = moving
    step0, floor = options.step / scale, options.floor / scale
    low, high = bounds if bounds is not None else (np.full(3, -np.inf), np.full(3, np.inf))
    sweep = _Sweep(
        step0, floor, bool(options.variable_step), float(options.tolerance), float(params.collision_weight),
        np.asarray(low, dtype=float) / scale, np.asarray(high, dtype=float) / scale,
    )
    first_step = max(nodes.node_q.max(initial=0.0) * step0, floor) if options.variable_step else step0
    history.start(_path_energy(nodes.path), nodes.node_q.sum(), sweep.weight, first_step)
    step = [first_step]  # the variable step carries over from chunk to chunk

    def run_chunk(chunk):
        done, converged, step[0] = _run_sweeps(nodes, network, sweep, history.rows_of, step[0], history.rows, chunk)
        return done, converged

    sweeps, status = _run_chunked(run_chunk, id(network), len(path), budget, history, should_stop)
    return nodes.path * scale, sweeps, status


def _phase_culled(path, packed, params, options, budget, history, should_stop, bounds, moving=None, warm=None):
    """The compiled sweep with certified culling (:mod:`sds_ompl.core.culled_sweep`): the moves of
    :func:`_phase_compiled`, its history's ``C`` and ``E`` left NaN."""
    scale = params.length_scale
    network = network_of(packed, params)
    index = obstacle_index_of(network)
    step = options.step / scale
    carried = None
    if warm is not None and warm[0] is network and warm[1] == step:
        carried = warm[2]
    nodes = culled_nodes(path / scale, network, step, carried)
    if moving is not None:
        nodes.dirty[:] = moving
    low, high = bounds if bounds is not None else (np.full(3, -np.inf), np.full(3, np.inf))
    sweep = cull_sweep(network, step, float(options.tolerance), float(params.collision_weight),
                       np.asarray(low, dtype=float) / scale, np.asarray(high, dtype=float) / scale)
    history.start(_path_energy(nodes.path), np.nan, sweep.weight, step)
    sweeps, status = _run_chunked(
        lambda chunk: run_culled(nodes, network, index, sweep, history.rows_of, history.rows, chunk),
        ("culled", id(network)), len(path), budget, history, should_stop,
    )
    history.add_counts(nodes.counts)
    history.cull_state = (network, step, nodes)
    return nodes.path * scale, sweeps, status


# --- plain engine over a collision-energy callable ------------------------------------------------------------


class _Stopped(Exception):
    """``should_stop`` fired within an evaluation of a callable energy."""


class _PolledEnergy:
    """A collision-energy callable evaluated in slices of points, asking ``should_stop`` before each.

    A user's energy can cost milliseconds a point (an OMPL checker's
    ``clearance()`` in Python), so one call on a whole colour's candidates
    could outlast the termination condition by far.  The first slice is one
    point (or the size the same function's last search ended with); slices
    double while one takes less than half of :data:`_SLICE_SECONDS` and halve
    while one takes more than twice that, so a vectorised function soon gets
    few, large slices.  The values are the function's own, point for point.
    """

    def __init__(self, collision_fn, should_stop):
        self.collision_fn, self.should_stop = collision_fn, should_stop
        try:
            self.size = _SLICE_SIZES.get(collision_fn, 1)
        except TypeError:  # a callable that cannot be weakly referenced starts from one point each time
            self.size = 1

    def __call__(self, points):
        if self.should_stop is None:
            return np.asarray(self.collision_fn(points), dtype=float)
        values = np.empty(len(points))
        start = 0
        while start < len(points):
            if self.should_stop():
                raise _Stopped
            end = min(start + self.size, len(points))
            started = time.perf_counter()
            values[start:end] = np.asarray(self.collision_fn(points[start:end]), dtype=float)
            elapsed = time.perf_counter() - started
            if end - start == self.size and elapsed < 0.5 * _SLICE_SECONDS:
                self.size *= 2
            elif elapsed > 2.0 * _SLICE_SECONDS and self.size > 1:
                self.size //= 2
            start = end
        with contextlib.suppress(TypeError):  # as in __init__
            _SLICE_SIZES[self.collision_fn] = self.size
        return values


_SLICE_SIZES = weakref.WeakKeyDictionary()  # collision_fn -> the slice size its last evaluation ended with
_SLICE_SECONDS = 4e-4  # a callable energy's work between termination checks


def _phase_callable(path, collision_fn, params, options, budget, history, should_stop, bounds, moving=None):
    """Sweeps over any vectorised ``collision_fn`` (scene coordinates), in n dimensions.

    Red-black order (the default for callables) moves the odd interior nodes
    together, then the even ones: nodes of one colour share no segment, so
    each colour is one exact Gauss-Seidel step and one ``collision_fn`` call
    on all its candidates.  Sequential order visits node after node like the
    compiled engine, whose twin it is (the tests compare the two).  As in the
    compiled engine, a node whose neighbourhood is unchanged since it last
    found no move is not evaluated again until the step changes.

    ``collision_fn`` is called in slices with ``should_stop`` asked before
    each (:class:`_PolledEnergy`); when it fires, the colour being evaluated
    is dropped and the path is returned as the moves so far left it.
    """
    path = np.array(path, dtype=float)
    count, dimension = path.shape
    directions = axis_directions(dimension)
    low, high = bounds if bounds is not None else (np.full(dimension, -np.inf), np.full(dimension, np.inf))
    scale, weight = params.length_scale, params.collision_weight
    energy_of = _PolledEnergy(collision_fn, should_stop)
    length_energy = _scene_path_energy(path) / scale**2
    try:
        node_q = energy_of(path)
    except _Stopped:
        history.start(length_energy, np.nan, weight, options.step / scale)
        return path, 0, "terminated"
    first_step = variable_step(node_q, options.step, options.floor) if options.variable_step else options.step
    history.start(length_energy, float(node_q.sum()), weight, first_step / scale)
    energy = history.total[history.rows - 1]
    interior = np.arange(1, count - 1)
    colours = [interior[i:i + 1] for i in range(len(interior))] if options.node_order == "sequential" else [
        interior[0::2], interior[1::2]]
    colours = [colour for colour in colours if len(colour)]
    dirty = np.ones(count, dtype=bool) if moving is None else np.array(moving, dtype=bool)
    sweeps, status, step = 0, "max_iterations", None
    while sweeps < budget:
        if should_stop is not None and should_stop():
            status = "terminated"
            break
        new_step = variable_step(node_q, options.step, options.floor) if options.variable_step else options.step
        if new_step != step:
            if step is not None:
                dirty[:] = True
            step = new_step
            moves = step * directions  # (2n, n)
            square = 2.0 * step * step
        moved = 0
        try:
            for colour in colours:
                nodes = colour[dirty[colour]]
                if not len(nodes):
                    continue
                point = path[nodes]
                # The two segments' energy change for the move s * step * e_j: 2 s step (2p - a - b)_j + 2 step^2.
                bend = 2.0 * step * (2.0 * point - path[nodes - 1] - path[nodes + 1])
                change = np.empty((len(nodes), 2 * dimension))
                change[:, 0::2], change[:, 1::2] = square + bend, square - bend
                allowed = np.empty_like(change, dtype=bool)
                allowed[:, 0::2], allowed[:, 1::2] = point + step <= high, point - step >= low
                candidates = point[:, None, :] + moves[None, :, :]
                candidate_q = energy_of(candidates.reshape(-1, dimension)).reshape(len(nodes), 2 * dimension)
                gain = change / (scale * scale) + weight * (candidate_q - node_q[nodes, None])
                gain = np.where(allowed, gain, np.inf)
                best = np.argmin(gain, axis=1)  # first of equals, the compiled engine's tie rule
                rows = np.arange(len(nodes))
                better = gain[rows, best] < 0.0
                dirty[nodes[~better]] = False
                winners = nodes[better]
                path[winners] = candidates[rows[better], best[better]]
                node_q[winners] = candidate_q[rows[better], best[better]]
                dirty[winners - 1] = dirty[winners + 1] = dirty[winners] = True
                moved += len(winners)
        except _Stopped:
            status = "terminated"
        if moved == 0:
            if status != "terminated":
                status = "converged"
            break
        length_energy = _scene_path_energy(path) / scale**2
        collision = float(node_q.sum())
        new_energy = length_energy + weight * collision
        row = history.rows
        history.total[row], history.path[row], history.collision[row], history.step[row] = (
            new_energy, length_energy, collision, step / scale,
        )
        history.rows += 1
        sweeps += 1
        if status == "terminated":
            break
        if energy - new_energy <= options.tolerance:
            status = "converged"
            break
        energy = new_energy
    return path, sweeps, status


_PAPER_PARAMS = EnergyParams()
_DEFAULT_OPTIONS = SearchOptions()


def _engine(energy, params, options, dimension):
    """The phase runner for an energy: the compiled sweep for the paper's 3-D network in sequential order,
    else the vectorised sweep over a callable (the network's own vectorised form, for other cases)."""
    if isinstance(energy, PackedObstacles):
        if energy.dimension != dimension:
            raise ValueError(f"the obstacles are {energy.dimension}-D but the path is {dimension}-D")
        if dimension == 3 and options.node_order in (None, "sequential"):
            return (_phase_culled if options.cull and not options.variable_step else _phase_compiled), energy
        return _phase_callable, ObstacleEnergy(energy, params).collision_energy
    if not callable(energy):
        raise TypeError("energy must be PackedObstacles or a callable (k, n) -> (k,)")
    return _phase_callable, energy


def evaluate_path(
    path: ArrayLike,
    energy: PackedObstacles | Callable[[NDArray[np.float64]], ArrayLike],
    params: EnergyParams = _PAPER_PARAMS,
) -> tuple[float, float, float]:
    """``(L, C, E)`` of a path with either engine's energy (see :func:`six_direction_search`).

    Returns
    -------
    path_energy, collision_energy, total_energy : float
    """
    path = check_points(path, dimension=None)
    run_phase, energy = _engine(energy, params, SearchOptions(node_order="sequential"), path.shape[1])
    if run_phase in (_phase_compiled, _phase_culled):
        model_path = np.ascontiguousarray(path / params.length_scale)
        node_q = _initial_nodes(model_path, network_of(energy, params)).node_q
    else:
        node_q = np.asarray(energy(path), dtype=float)
    length_energy = _scene_path_energy(path) / params.length_scale**2
    collision = float(node_q.sum())
    return length_energy, collision, length_energy + params.collision_weight * collision


def _total_energy(path, energy, params):
    return evaluate_path(path, energy, params)[2]


@functools.lru_cache(maxsize=64)  # both arguments are frozen dataclasses; a planner asks for the same levels each run
def _coarse_levels(params, options):
    """(params, options) of each phase before the full count's: node reduction's half count, or the coarse levels."""
    nodes = params.nodes
    if options.node_reduction:
        return ((replace(params, nodes=(nodes + 1) // 2), options),)
    levels = []
    for count in options.coarse_nodes:
        if count >= nodes:
            raise ValueError(f"coarse_nodes must be below the full count of {nodes} nodes, got {options.coarse_nodes}")
        spacing = (nodes - 1) / (count - 1)
        weight = params.collision_weight * nodes * (nodes - 1) / (count * (count - 1))
        levels.append((
            replace(params, nodes=count, collision_weight=weight),
            replace(options, step=options.step * spacing, step_floor=options.floor * spacing, coarse_nodes=()),
        ))
    return tuple(levels)


def six_direction_search(
    initial_path: ArrayLike,
    energy: PackedObstacles | Callable[[NDArray[np.float64]], ArrayLike],
    params: EnergyParams = _PAPER_PARAMS,
    options: SearchOptions = _DEFAULT_OPTIONS,
    should_stop: Callable[[], bool] | None = None,
    bounds: tuple[ArrayLike, ArrayLike] | None = None,
    moving_nodes: ArrayLike | None = None,
    warm_start: "SearchResult | None" = None,
) -> SearchResult:
    """Minimise ``E = L + w_c * C`` over a path by six-direction search.

    Parameters
    ----------
    initial_path : (m, n) float
        Start and goal are its first and last rows and never move.  It is
        resampled to ``params.nodes`` evenly spaced nodes unless it has that
        many already (pass the straight line for the paper's setting).  The
        ``2 n`` axis moves of :func:`axis_directions` generalise eq. (8).
    energy : PackedObstacles or callable
        The paper's obstacle network (compiled engine in 3-D with sequential
        order, its vectorised form otherwise), or a function
        ``(k, n) float -> (k,) float`` giving the collision energy ``q`` of
        points in scene coordinates.  Either way ``L`` is taken in model
        units (``p / params.length_scale``), so both minimise the same ``E``.
    params : EnergyParams
        ``T``, ``w_c``, node count, sphere exponent and length scale.
    options : SearchOptions
    should_stop : callable or None
        Checked between chunks of sweeps (about every 0.2 ms of work);
        returning True ends the search (``status == "terminated"``), for
        OMPL's termination conditions.
    bounds : (low, high) or None
        Each (n,) float: a move that would leave them is not a candidate, so
        the path stays inside (if it starts inside).
    moving_nodes : (N,) bool or None
        The nodes the first sweep evaluates (all by default); any other node
        is evaluated once a neighbour has moved, so a search from a path that
        is already converged except near some nodes (a repair) touches only
        what those moves reach.  The full count's nodes; not with coarse
        levels or node reduction, and a variable step that changes
        evaluates every node again.
    warm_start : SearchResult or None
        An earlier search over the same obstacles (a repair's predecessor):
        with ``options.cull`` and the same step and node count, its nodes'
        obstacle lists are reused (they hold wherever a node stays near its
        anchor), so that its first sweep costs no new anchors.

    Returns
    -------
    result : SearchResult
    """
    path = check_points(initial_path, dimension=None)
    nodes = params.nodes
    if len(path) != nodes:
        path = resample_path(path, nodes)
    if bounds is not None:
        bounds = tuple(np.asarray(side, dtype=float).reshape(path.shape[1]) for side in bounds)
    run_phase, phase_energy = _engine(energy, params, options, path.shape[1])
    levels = _coarse_levels(params, options)
    if moving_nodes is not None:
        moving_nodes = np.asarray(moving_nodes, dtype=bool)
        if levels or moving_nodes.shape != (nodes,):
            raise ValueError(f"moving_nodes must be ({nodes},) bool, for a search without coarse levels or node "
                             f"reduction; got shape {moving_nodes.shape} with {len(levels)} coarse phases")
    history = _History(options.max_iterations + len(levels) + 2)
    phases, phase_starts = [], []
    budget, status = options.max_iterations, "converged"
    full_path = path
    for level_params, level_options in levels:
        phase_starts.append(history.rows)
        coarse, sweeps, status = run_phase(
            resample_path(path, level_params.nodes), phase_energy, level_params, level_options, budget, history,
            should_stop, bounds,
        )
        phases.append(sweeps)
        budget -= sweeps
        # Algorithm 1's supplement for node reduction; even resampling between coarse-to-fine levels
        path = supplement_nodes(coarse, nodes) if options.node_reduction else coarse
        if status != "converged":
            break
    if len(path) != nodes:
        path = resample_path(path, nodes)
    if status == "converged" and budget > 0:
        phase_starts.append(history.rows)
        warm = getattr(warm_start, "cull_state", None) if run_phase is _phase_culled else None
        extra = {"warm": warm} if warm is not None else {}
        path, sweeps, status = run_phase(
            path, phase_energy, params, options, budget, history, should_stop, bounds, moving_nodes, **extra
        )
        phases.append(sweeps)
    elif status == "converged":
        status = "max_iterations"
    rows = history.rows
    # The first row is a smaller node count's, or a culled phase's without E: evaluate the full count's start
    # if it is asked for
    if levels or np.isnan(history.total[0]):
        initial_energy_of = functools.partial(_total_energy, full_path, energy, params)
    else:
        initial_energy_of = functools.partial(float, history.total[0])
    return SearchResult(
        path=path,
        iterations=int(sum(phases)),
        total_energy=history.total[:rows].copy(),
        path_energy=history.path[:rows].copy(),
        collision_energy=history.collision[:rows].copy(),
        step=history.step[:rows].copy(),
        status=status,
        initial_energy_of=initial_energy_of,
        phase_iterations=tuple(phases),
        phase_starts=tuple(phase_starts),
        cull_counts=history.cull_counts,
        final_energies_of=functools.partial(evaluate_path, path, energy, params),
        cull_state=history.cull_state,
    )
