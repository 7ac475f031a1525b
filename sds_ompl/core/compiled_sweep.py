"""The compiled sweep (numba, cached on disk) over the paper's 3-D network, and the phases that run it.

It caches per node ``exp(-s_k / T)`` of every face neuron; an axis move changes only the faces whose normal has
a component on that axis, by a factor computed once per sweep, so a candidate costs one exponential per
obstacle.  A phase runs the sweeps in chunks between checks of the termination condition; with certified
culling the same chunks run :mod:`sds_ompl.core.culled_sweep`'s sweep instead.
"""

import math
import time
from typing import NamedTuple

import numba
import numpy as np

from .cull_counts import ANCHORS
from .culled_sweep import (
    NO_ANCHOR_LIMIT,
    NO_PARENT,
    CullCounts,
    CullState,
    HistoryRows,
    cull_sweep,
    culled_nodes,
    parent_lists,
    run_culled,
)
from .energy import CYLINDER_NEURONS, cylinder_radial_neuron, output_threshold, sigmoid_scalar, sphere_output
from .energy import node_segments_energy as _segment_energy
from .energy import path_energy_compiled as _path_energy
from .network import NETWORKS_KEPT, network_of, obstacle_index_of

__all__: list[str] = []  # the search's engine: six_direction_search is its interface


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
        q += sigmoid_scalar((neuron_sum - output_threshold(last - first)) * inverse_t)
    for j in range(network.spheres.shape[0]):
        q += sphere_output(x, y, z, network.spheres, j, inverse_t, network.exponent)
    caps = offsets[offsets.shape[0] - 1]
    for j in range(network.cylinders.shape[0]):
        base, top = caps + 2 * j, caps + 2 * j + 1
        base_factor, top_factor = factors[d, base], factors[d, top]
        base_neuron = neurons[i, base] if base_factor == 1.0 else 1.0 / (1.0 + exponentials[i, base] * base_factor)
        top_neuron = neurons[i, top] if top_factor == 1.0 else 1.0 / (1.0 + exponentials[i, top] * top_factor)
        neuron_sum = cylinder_radial_neuron(x, y, z, network.cylinders, j, inverse_t) + base_neuron + top_neuron
        q += sigmoid_scalar((neuron_sum - output_threshold(CYLINDER_NEURONS)) * inverse_t)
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
        self.cull_state = None  # the last culled phase's CullState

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


_SECONDS_PER_ANCHOR: dict = {}  # (id(network), step) -> seconds a culled call took per anchor it made (upper estimate)
_FIRST_ANCHORS = 8  # a network's first call under a termination condition, before its anchors' cost is known


class _AnchorBudget:
    """How many nodes a culled call may anchor before it returns to ask ``should_stop``: anchoring a node bounds
    every obstacle near its face slabs, so at a thousand obstacles a first sweep of 100 nodes, all anchored,
    outlasts a termination condition of milliseconds unless it can stop part of the way (about every
    :data:`_POLL_SECONDS` of anchors)."""

    def __init__(self, key, limited):
        self.key, self.limited = key, limited

    def size(self):
        if not self.limited:
            return NO_ANCHOR_LIMIT
        per_anchor = _SECONDS_PER_ANCHOR.get(self.key)
        return _FIRST_ANCHORS if per_anchor is None else max(1, int(_POLL_SECONDS / per_anchor))

    def record(self, elapsed, anchors, spent):
        """A call took ``elapsed`` seconds and made ``anchors`` anchors; ``spent``: it returned because its
        anchors were spent.  Only such calls update a known estimate: the time of one that ended with its
        sweeps is mostly theirs, and read per anchor it would shrink the next solve's first calls."""
        known = _SECONDS_PER_ANCHOR.get(self.key)
        if anchors and (spent or known is None):
            latest = elapsed / anchors
            if len(_SECONDS_PER_ANCHOR) > 4 * NETWORKS_KEPT:
                _SECONDS_PER_ANCHOR.clear()
            _SECONDS_PER_ANCHOR[self.key] = latest if known is None else max(latest, 0.5 * known)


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
        if done or converged:  # a call that only went part of a sweep (the culled sweep's anchors) says little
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
    :func:`_phase_compiled`, its history's ``C`` and ``E`` left NaN.

    ``warm``: an earlier culled phase's ``history.cull_state`` over the same obstacles.  With the same step and
    node count its nodes' anchors are kept (a repair); a phase with fewer nodes and a step at least this one's
    (a coarse level) lends its anchors' obstacle lists to this phase's anchors (:class:`ParentLists`).
    """
    scale = params.length_scale
    network = network_of(packed, params)
    index = obstacle_index_of(network)
    step = options.step / scale
    low, high = bounds if bounds is not None else (np.full(3, -np.inf), np.full(3, np.inf))
    sweep = cull_sweep(network, step, float(options.tolerance), float(params.collision_weight),
                       np.asarray(low, dtype=float) / scale, np.asarray(high, dtype=float) / scale)
    carried, coarser = None, None
    if warm is not None and warm.network is network:
        if warm.sweep.step == step and len(warm.nodes.path) == len(path):
            carried, coarser = warm.nodes, warm.coarser
        elif warm.sweep.step >= step and len(warm.nodes.path) < len(path):
            coarser = warm
    parent = NO_PARENT if coarser is None else parent_lists(coarser, sweep.tiers)
    nodes = culled_nodes(path / scale, network, step, carried)
    if moving is not None:
        nodes.dirty[:] = moving
    history.start(_path_energy(nodes.path), np.nan, sweep.weight, step)
    anchors = _AnchorBudget((id(network), step), should_stop is not None)  # a coarse level's anchors cost more

    def run_chunk(chunk):
        started, made, allowed = time.perf_counter(), int(nodes.counts[ANCHORS]), anchors.size()
        result = run_culled(nodes, network, index, sweep, history.rows_of, history.rows, chunk, allowed,
                            parent=parent)
        made = int(nodes.counts[ANCHORS]) - made
        anchors.record(time.perf_counter() - started, made, made >= allowed)
        return result

    # a repair (some nodes moving, anchors kept) sizes its chunks by the last repair's sweeps, not by a first
    # search's, whose first sweep anchors every node
    key = ("culled", id(network), step, moving is not None)
    sweeps, status = _run_chunked(run_chunk, key, len(path), budget, history, should_stop)
    history.add_counts(nodes.counts)
    history.cull_state = CullState(network, sweep, nodes, coarser)
    return nodes.path * scale, sweeps, status
