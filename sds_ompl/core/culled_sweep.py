"""The compiled six-direction sweep with certified culling (:mod:`sds_ompl.core.culling`): same moves, less work.

Each node keeps an *anchor* (its position when its obstacle lists were
made) and, from the spread bounds of :mod:`sds_ompl.core.culling` over the
cube of half-width ``rho + delta`` round the anchor, *tiers*: the obstacles
whose ``w_c`` times bound exceeds each of :attr:`CullTolerances.tiers` in
turn, with the summed bounds, per axis, of everything each tier leaves out
(later tiers, obstacles of no tier, remote obstacles).  A node is evaluated
on its first tier; its candidates' energy gains are then known within
``w_c`` times the left-out bound of each candidate's axis.  When the best
candidate (staying put included) beats every other by more than both bounds
and the margin, it is the uncut sweep's choice too; otherwise the next tier is
added, and if the last still does not separate them the node is evaluated on
every obstacle, as the uncut sweep would.  A node that drifts more than
``rho`` from its anchor is anchored again; while it does not move, its
candidates' energy changes are kept (a neighbour's move changes only its
segments).

Only differences are computed, so a culled phase records the path energy
``L`` of each sweep exactly but not ``C`` or ``E`` (NaN in the history); the
final path's energies are evaluated when asked for.  The convergence test
``E`` decreasing by no more than the tolerance uses the certified bounds of
the sweep's decrease, and evaluates the moved nodes in full in the rare sweep
whose bounds straddle the tolerance.
"""

import math
import threading
from typing import NamedTuple

import numba
import numpy as np

from .cull_counts import (
    COARSE_ANCHORS,
    EVALUATED_OBSTACLES,
    EVALUATIONS,
    FIRST_TIER,
    FULL,
    LATER_TIERS,
    WIDENED,
    CullCounts,
)
from .culled_moves import (
    _add_polytope_changes,
    _anchor,
    _box_changes,
    _certified_choice,
    _cylinder_changes,
    _exact_choice,
    _gains,
    _point_energy,
    _sphere_changes,
    parent_row,
)
from .culling import (
    CULL,
    REMOTE_GAP,
    CullTolerances,
    ObstacleIndex,
    remote_spreads,
)
from .energy import node_segments_energy as _segment_energy
from .energy import path_energy_compiled as _path_energy
from .network import Network

__all__ = [
    "CulledNodes", "CullCounts", "CullState", "CullSweep", "HistoryRows", "ParentLists", "NO_PARENT",
    "PARENT_COVERS", "culled_nodes", "cull_sweep", "parent_lists", "run_culled", "run_culled_sweeps",
]


class CulledNodes(NamedTuple):
    """Per-node state of the culled sweep (model units), updated in place."""

    path: np.ndarray  # (N, 3)
    dirty: np.ndarray  # (N,) bool, as in the uncut sweep
    anchor: np.ndarray  # (N, 3); NaN: not anchored yet
    kept: np.ndarray  # (N, J) int64: the tiers' obstacles, tier after tier
    kept_axes: np.ndarray  # (N, J) int64: bit mask of the axes along which each kept obstacle is evaluated
    tier_ends: np.ndarray  # (N, T) int64: where each tier ends in kept[i]
    left: np.ndarray  # (N, T, 3): spread bounds, per axis, of every obstacle after tier t
    factors: np.ndarray  # (7, P + 2C): exp(-delta w_k[axis] / T) of each move, then ones
    counts: np.ndarray  # (8,) int64: see CullCounts
    scratch: np.ndarray  # (2, F + 1): a polytope's exponentials and neurons at the node
    spread: np.ndarray  # (3,)
    tier_buffers: np.ndarray  # (T, J) int64
    axis_buffers: np.ndarray  # (T, J) int64: the axis masks of tier_buffers
    tier_sizes: np.ndarray  # (T + 1,) int64: obstacles per tier, then of no tier
    tier_sums: np.ndarray  # (T + 1, 3): their spread bounds summed per axis
    changes: np.ndarray  # (N, T, 6): the collision-energy changes of each move, through tier t, at the node
    tiers_done: np.ndarray  # (N,) int64: tiers whose changes hold for the node's position
    before: np.ndarray  # (N, 3): the path at the start of the sweep
    resume: np.ndarray  # (4,): a sweep left before node resume[0] > 0, with its moves and decrease bounds so far
    partial: np.ndarray  # (N,) bool: the node's tiers hold only a coarser level's nearest obstacles (ParentLists)


class CullSweep(NamedTuple):
    """What stays fixed over a culled phase (model units)."""

    step: float
    tolerance: float
    weight: float
    low: np.ndarray
    high: np.ndarray
    drift: float  # rho
    half_width: float  # rho + step
    tiers: np.ndarray  # (T,): the tolerances' tiers over the collision weight (spread units)
    margin: float
    remote_gap: float
    remote: np.ndarray  # (4,): remote_spreads per kind
    move_factor: float  # exp(-step / T): an axis-aligned face's exponential after a step into it


class ParentLists(NamedTuple):
    """A coarser level's anchors and tiers (model units), from which a finer phase's anchors start.

    A node whose cube lies inside a coarse node's anchor cube (:func:`~sds_ompl.core.culled_moves.parent_row`)
    bounds only the obstacles of that coarse node's first ``tiers`` tiers, and takes the coarse node's
    left-out bound after them for all the others; if its move is not certified then, it bounds every obstacle
    and tries again, so the moves stay those of the uncut sweep.
    """

    anchor: np.ndarray  # (M, 3); NaN: never anchored
    kept: np.ndarray  # (M, J) int64
    tier_ends: np.ndarray  # (M, T) int64
    left: np.ndarray  # (M, T, 3)
    half_width: float  # the coarse phase's rho + delta
    tiers: int  # the coarse tiers whose obstacles a finer anchor bounds


#: No coarser level: every anchor scans all obstacles.
NO_PARENT = ParentLists(np.empty((0, 3)), np.empty((0, 0), dtype=np.int64), np.empty((0, 0), dtype=np.int64),
                        np.empty((0, 0, 3)), 0.0, 0)

#: A finer anchor's first tiers that its coarse node's lists must hold: 4 takes the coarse tiers down to the
#: finer phase's fourth, 2.5e-5 (``benchmarks/sds_scaling.py``'s scenes, the first search: with the earlier tiers
#: down from 2.5e-3, taking the coarse tiers down to the finer 2.5e-5 or 2.5e-4 gave 0.85-0.88x the full scan at
#: 120 obstacles and 0.80x at 480, all the coarse tiers 0.9 and 0.85x).
PARENT_COVERS = 4


class CullState(NamedTuple):
    """What a culled phase leaves for a later phase over the same obstacles (``SearchResult.cull_state``)."""

    network: Network
    sweep: CullSweep  # its step, tiers (spread units) and anchor cubes' half width
    nodes: CulledNodes
    coarser: "CullState | None"  # the coarser phase whose lists its anchors started from


def parent_lists(state: CullState, tiers, covers: int = PARENT_COVERS) -> ParentLists:
    """The :class:`ParentLists` that a finished coarser phase gives a phase whose tiers (spread units) are
    ``tiers``: its tiers down to the first whose bound is at most the finer ``tiers[covers - 1]``, which hold
    every obstacle of the finer node's first ``covers`` tiers (a spread over the coarse cube and step bounds it
    over any cube inside and any smaller step)."""
    finer = float(tiers[covers - 1])
    coarse_tiers = state.sweep.tiers.tolist()
    used = next((t + 1 for t, bound in enumerate(coarse_tiers) if bound <= finer), len(coarse_tiers))
    nodes = state.nodes
    return ParentLists(nodes.anchor, nodes.kept, nodes.tier_ends, nodes.left, float(state.sweep.half_width), used)


_WORKSPACES: dict = {}  # (thread, id(network), step, nodes) -> (network, CulledNodes)
_WORKSPACES_KEPT = 16


def _workspace(network, step, n):
    """The arrays of a culled phase, kept per thread, network, step and node count: a planner runs the same
    phases solve after solve, and allocating them (and the move factors' exponentials) costs as much as
    a short phase's sweeps."""
    key = (threading.get_ident(), id(network), step, n)
    entry = _WORKSPACES.get(key)
    if entry is not None and entry[0] is network:
        return entry[1]
    planes = len(network.neuron_planes)
    obstacles = len(network.offsets) - 1 + len(network.spheres) + len(network.cylinders)
    faces = int(np.max(np.diff(network.offsets), initial=0))
    factors = np.ones((7, planes))
    for d in range(6):
        signed = step if d % 2 == 0 else -step
        factors[d] = np.exp(-signed * network.neuron_planes[:, d // 2] * network.inverse_t)
    nodes = CulledNodes(
        path=np.empty((n, 3)), dirty=np.ones(n, dtype=np.bool_), anchor=np.full((n, 3), np.nan),
        kept=np.empty((n, obstacles), dtype=np.int64), kept_axes=np.empty((n, obstacles), dtype=np.int64),
        tier_ends=np.zeros((n, len(CULL.tiers)), dtype=np.int64),
        left=np.zeros((n, len(CULL.tiers), 3)), factors=factors, counts=np.zeros(len(CullCounts._fields),
                                                                                                dtype=np.int64),
        scratch=np.empty((2, faces + 1)), spread=np.empty(3),
        tier_buffers=np.empty((len(CULL.tiers), obstacles), dtype=np.int64),
        axis_buffers=np.empty((len(CULL.tiers), obstacles), dtype=np.int64),
        tier_sizes=np.zeros(len(CULL.tiers) + 1, dtype=np.int64), tier_sums=np.zeros((len(CULL.tiers) + 1, 3)),
        before=np.empty((n, 3)),
        changes=np.empty((n, len(CULL.tiers), 6)), tiers_done=np.zeros(n, dtype=np.int64), resume=np.zeros(4),
        partial=np.zeros(n, dtype=np.bool_),
    )
    if len(_WORKSPACES) >= _WORKSPACES_KEPT:
        _WORKSPACES.pop(next(iter(_WORKSPACES)))
    _WORKSPACES[key] = (network, nodes)
    return nodes


def culled_nodes(model_path, network, step, carried=None):
    """:class:`CulledNodes` for a path (model units), unanchored, with the move factors of ``step``.

    ``carried``: the nodes of an earlier phase with the same network, step and node count, whose anchors and
    obstacle lists stay valid (they depend on the anchors, not on the path): a repair's first sweep then
    makes no anchors.
    """
    n = len(model_path)
    nodes = _workspace(network, step, n) if carried is None or len(carried.path) != n else carried
    if nodes is carried:  # a node's changes hold where it has not moved since
        nodes.tiers_done[np.any(nodes.path != model_path, axis=1)] = 0
    else:
        nodes.anchor[:] = np.nan
        nodes.tiers_done[:] = 0
    nodes.path[:] = model_path
    nodes.dirty[:] = True
    nodes.counts[:] = 0
    nodes.resume[:] = 0.0  # a phase starts a sweep of its own
    return nodes


_SWEEPS: dict = {}  # the phase's arguments -> (network, CullSweep)


def cull_sweep(network, step, tolerance, weight, low, high, tolerances: CullTolerances = CULL) -> CullSweep:
    """The :class:`CullSweep` of a phase (model units), kept: its remote bounds and move factor cost
    exponentials, and a planner runs the same phases solve after solve."""
    key = (id(network), step, tolerance, weight, low.tobytes(), high.tobytes(), tolerances)
    entry = _SWEEPS.get(key)
    if entry is not None and entry[0] is network:
        return entry[1]
    sweep = _new_cull_sweep(network, step, tolerance, weight, low, high, tolerances)
    if len(_SWEEPS) >= _WORKSPACES_KEPT:
        _SWEEPS.pop(next(iter(_SWEEPS)))
    _SWEEPS[key] = (network, sweep)
    return sweep


def _new_cull_sweep(network, step, tolerance, weight, low, high, tolerances):
    drift = tolerances.drift_steps * step
    return CullSweep(
        float(step), float(tolerance), float(weight), low, high, float(drift), float(drift + step),
        np.array(tolerances.tiers, dtype=float) / max(float(weight), 1e-300), float(tolerances.margin),
        float(REMOTE_GAP), remote_spreads(drift + step, step, network.inverse_t, network.exponent),
        float(math.exp(-step * network.inverse_t)),
    )


@numba.njit(cache=True, nogil=True, error_model="numpy")
def run_culled_sweeps(nodes, network, index, sweep, parent, history, first, max_sweeps, max_anchors):
    """Up to ``max_sweeps`` culled sweeps, writing history rows from ``first`` (L exact, C and E NaN).

    A node to anchor beyond the ``max_anchors``-th of the call leaves the sweep there (``nodes.resume``), so that
    a call returns in bounded time however many nodes need anchors; the next call goes on with that sweep, node
    for node as if it had not stopped (the moves do not depend on where calls end).

    Returns (sweeps that changed the path and ended, converged flag).
    """
    path, dirty, counts = nodes.path, nodes.dirty, nodes.counts
    anchors, kept, tier_ends, left, before = nodes.anchor, nodes.kept, nodes.tier_ends, nodes.left, nodes.before
    kept_axes, partial = nodes.kept_axes, nodes.partial
    changes, tiers_done = nodes.changes, nodes.tiers_done
    kinds, low, high = index.kinds, index.low, index.high
    offsets, planes, spheres, cylinders = network.offsets, network.neuron_planes, network.spheres, network.cylinders
    factors, scratch, inverse_t, exponent = nodes.factors, nodes.scratch, network.inverse_t, network.exponent
    bounds_low, bounds_high = sweep.low, sweep.high
    into, away = sweep.move_factor, 1.0 / sweep.move_factor
    n = path.shape[0]
    step, weight, margin, drift = sweep.step, sweep.weight, sweep.margin, sweep.drift
    polytopes = offsets.shape[0] - 1
    first_cylinder = polytopes + spheres.shape[0]
    first_cap = offsets[polytopes]
    gains = np.empty(6)
    change = np.empty(6)
    allowed = np.empty(6, dtype=np.bool_)
    resume = nodes.resume
    done = 0
    anchored = 0
    while done < max_sweeps:
        if resume[0] > 0:  # the sweep an earlier call left
            first_node, moved = int(resume[0]), int(resume[1])
            decrease_low, decrease_high = resume[2], resume[3]
            resume[0] = 0.0
        else:
            first_node, moved = 1, 0
            decrease_low = decrease_high = 0.0
            before[:, :] = path
        for i in range(first_node, n - 1):
            if not dirty[i]:
                continue
            x, y, z = path[i, 0], path[i, 1], path[i, 2]
            if not (abs(x - anchors[i, 0]) <= drift and abs(y - anchors[i, 1]) <= drift
                    and abs(z - anchors[i, 2]) <= drift):
                if anchored >= max_anchors:  # this call's anchors are spent: leave the sweep here
                    resume[0], resume[1], resume[2], resume[3] = i, moved, decrease_low, decrease_high
                    return done, False
                # also when unanchored (NaN compares False)
                k = parent_row(x, y, z, i, n, parent.anchor, parent.half_width, sweep.half_width)
                if k >= 0:
                    last = parent.tiers - 1
                    _anchor(nodes, i, network, index, sweep, parent.kept[k], parent.tier_ends[k, last],
                            parent.left[k, last, 0], parent.left[k, last, 1], parent.left[k, last, 2])
                else:
                    _anchor(nodes, i, network, index, sweep, kept[i], -1, 0.0, 0.0, 0.0)
                partial[i] = k >= 0
                counts[COARSE_ANCHORS] += partial[i]
                anchored += 1
            counts[EVALUATIONS] += 1
            here = _segment_energy(x, y, z, path, i)
            for d in range(6):
                moved_to = path[i, d // 2] + (step if d % 2 == 0 else -step)
                allowed[d] = bounds_low[d // 2] <= moved_to <= bounds_high[d // 2]
                change[d] = 0.0
            choice, start, tier = -2, 0, 0
            while tier < tier_ends.shape[1]:
                end = tier_ends[i, tier]
                if tier < tiers_done[i]:  # the node has not moved since: only its segments changed
                    for d in range(6):
                        change[d] = changes[i, tier, d]
                else:
                    for m in range(start, end):
                        # dispatched here with scalars (see culled_moves): polytopes, then spheres, then cylinders
                        j, axes = kept[i, m], kept_axes[i, m]
                        if j < polytopes:
                            if kinds[j] != 1:
                                _add_polytope_changes(x, y, z, offsets[j], offsets[j + 1], axes, planes, factors,
                                                      inverse_t, scratch, change)
                                continue
                            c0, c1, c2, c3, c4, c5 = _box_changes(
                                x, y, z, low[j, 0], low[j, 1], low[j, 2], high[j, 0], high[j, 1], high[j, 2], axes,
                                inverse_t, into, away)
                        elif j < first_cylinder:
                            s = j - polytopes
                            c0, c1, c2, c3, c4, c5 = _sphere_changes(
                                x, y, z, spheres[s, 0], spheres[s, 1], spheres[s, 2], spheres[s, 3], axes, inverse_t,
                                exponent, step)
                        else:
                            c = j - first_cylinder
                            base, top = first_cap + 2 * c, first_cap + 2 * c + 1
                            c0, c1, c2, c3, c4, c5 = _cylinder_changes(
                                x, y, z, cylinders[c, 0], cylinders[c, 1], cylinders[c, 2], cylinders[c, 3],
                                cylinders[c, 4], cylinders[c, 5], cylinders[c, 6],
                                (planes[base, 0], planes[base, 1], planes[base, 2], planes[base, 3]),
                                (planes[top, 0], planes[top, 1], planes[top, 2], planes[top, 3]),
                                (factors[0, base], factors[1, base], factors[2, base], factors[3, base],
                                 factors[4, base], factors[5, base]),
                                (factors[0, top], factors[1, top], factors[2, top], factors[3, top], factors[4, top],
                                 factors[5, top]),
                                axes, inverse_t, step)
                        change[0] += c0
                        change[1] += c1
                        change[2] += c2
                        change[3] += c3
                        change[4] += c4
                        change[5] += c5
                    counts[EVALUATED_OBSTACLES] += end - start
                    for d in range(6):
                        changes[i, tier, d] = change[d]
                    tiers_done[i] = tier + 1
                start = end
                _gains(x, y, z, path, i, here, weight, step, change, gains)
                choice = _certified_choice(gains, allowed, left, i, tier, weight, margin)
                if choice != -2:
                    counts[FIRST_TIER if tier == 0 else LATER_TIERS] += 1
                    if choice >= 0:
                        decrease_low -= gains[choice] + weight * left[i, tier, choice // 2]
                        decrease_high -= gains[choice] - weight * left[i, tier, choice // 2]
                    break
                tier += 1
                if tier == tier_ends.shape[1] and partial[i]:
                    # the coarse node's nearest obstacles did not settle it: bound every obstacle, then again
                    _anchor(nodes, i, network, index, sweep, kept[i], -1, 0.0, 0.0, 0.0)
                    partial[i] = False
                    counts[WIDENED] += 1
                    anchored += 1
                    for d in range(6):
                        change[d] = 0.0
                    start, tier = 0, 0
            if choice == -2:
                counts[FULL] += 1
                counts[EVALUATED_OBSTACLES] += kept.shape[1]
                choice, best_gain = _exact_choice(x, y, z, path, i, here, offsets, planes, spheres, cylinders,
                                                  inverse_t, exponent, step, weight, allowed)
                if choice >= 0:
                    decrease_low -= best_gain
                    decrease_high -= best_gain
            if choice < 0:
                dirty[i] = False
                continue
            path[i, choice // 2] += step if choice % 2 == 0 else -step
            tiers_done[i] = 0
            dirty[i - 1] = True
            dirty[i + 1] = True
            moved += 1
        if moved == 0:
            return done, True
        length_energy = _path_energy(path)
        row = first + done
        history.total[row] = np.nan
        history.path[row] = length_energy
        history.collision[row] = np.nan
        history.step[row] = step
        done += 1
        if decrease_high <= sweep.tolerance:
            return done, True
        if decrease_low <= sweep.tolerance:  # the bounds straddle the tolerance: the moved nodes in full
            collision_change = 0.0
            for i in range(1, n - 1):
                if path[i, 0] != before[i, 0] or path[i, 1] != before[i, 1] or path[i, 2] != before[i, 2]:
                    collision_change += _point_energy(path[i, 0], path[i, 1], path[i, 2], offsets, planes, spheres,
                                                      cylinders, inverse_t, exponent)
                    collision_change -= _point_energy(before[i, 0], before[i, 1], before[i, 2], offsets, planes,
                                                      spheres, cylinders, inverse_t, exponent)
            if _path_energy(before) - length_energy - weight * collision_change <= sweep.tolerance:
                return done, True
    return done, False


class HistoryRows(NamedTuple):
    """A search's history arrays, one row per sweep (:mod:`sds_ompl.core.search` keeps them; both engines write
    them)."""

    total: np.ndarray
    path: np.ndarray
    collision: np.ndarray
    step: np.ndarray


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _run_unpacked(path, dirty, anchor, kept, kept_axes, tier_ends, left, factors, counts, scratch, spread,
                  tier_buffers, axis_buffers, tier_sizes, tier_sums, changes, tiers_done, before, resume, partial,
                  neuron_planes, offsets, spheres, cylinders, inverse_t, exponent, kinds, low, high, plane_norms, step,
                  tolerance, weight, bounds_low, bounds_high, drift, half_width, tiers, margin, remote_gap, remote,
                  move_factor, parent_anchor, parent_kept, parent_tier_ends, parent_left, parent_half_width,
                  parent_tiers, total, path_rows, collision, step_rows, first, max_sweeps, max_anchors):
    nodes = CulledNodes(path, dirty, anchor, kept, kept_axes, tier_ends, left, factors, counts, scratch, spread,
                        tier_buffers, axis_buffers, tier_sizes, tier_sums, changes, tiers_done, before, resume, partial)
    network = Network(neuron_planes, offsets, spheres, cylinders, inverse_t, exponent)
    index = ObstacleIndex(kinds, low, high, plane_norms)
    sweep = CullSweep(step, tolerance, weight, bounds_low, bounds_high, drift, half_width, tiers, margin, remote_gap,
                      remote, move_factor)
    parent = ParentLists(parent_anchor, parent_kept, parent_tier_ends, parent_left, parent_half_width, parent_tiers)
    return run_culled_sweeps(nodes, network, index, sweep, parent, HistoryRows(total, path_rows, collision, step_rows),
                             first, max_sweeps, max_anchors)


#: ``max_anchors`` of a call that need not return early.
NO_ANCHOR_LIMIT = 2**62


def run_culled(nodes, network, index, sweep, history, first, max_sweeps, max_anchors=NO_ANCHOR_LIMIT,
               parent=NO_PARENT):
    """:func:`run_culled_sweeps` called with every array as an argument of its own: numba unboxes a named tuple
    of arrays several times slower than the same arrays one by one (20 us against 7 us a call here), and a
    phase calls it once per 0.2 ms of sweeps."""
    return _run_unpacked(*nodes, *network, *index, *sweep, *parent, *history, first, max_sweeps, max_anchors)
