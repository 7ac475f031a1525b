"""The Six-Direction Search core (Section 2.2, eqs. 7-9, Algorithm 1), free of OMPL.

Plain arrays in, arrays out.  One *iteration* is one sweep over the interior
nodes: each node tries the six axis moves of eq. (8) with the current step
and keeps the one that lowers the total energy ``E = L + w_c * C`` most (its
own collision energy plus its two adjacent segments of eq. 7), if any does.
Nodes are visited in order and a move takes effect at once (Gauss-Seidel), so
the total energy never increases from sweep to sweep.

Two engines run the same sweep: a compiled one over
:class:`~sds_ompl.core.energy.PackedObstacles` (:mod:`sds_ompl.core.compiled_sweep`,
numba, cached on disk), and a plain one over any vectorised collision-energy
callable (:mod:`sds_ompl.core.vectorised_sweep`), for energies that are not the
paper's network (for example one built from an OMPL validity checker's
``clearance()``).  This module is the driver: levels, phases, the result.
"""

import functools
from collections.abc import Callable
from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .compiled_sweep import _History, _initial_nodes, _phase_compiled, _phase_culled
from .energy import EnergyParams, ObstacleEnergy, PackedObstacles
from .energy import path_energy as _scene_path_energy
from .network import network_of
from .paths import check_points, resample_path
from .search_options import (
    SIX_DIRECTIONS,
    SearchOptions,
    SearchResult,
    supplement_nodes,
    variable_step,
)
from .vectorised_sweep import _phase_callable

__all__ = [
    "SearchOptions",
    "SearchResult",
    "SIX_DIRECTIONS",
    "variable_step",
    "supplement_nodes",
    "evaluate_path",
    "six_direction_search",
]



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
    if isinstance(energy, PackedObstacles):  # _engine gave a compiled phase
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
    box = None if bounds is None else tuple(np.asarray(side, dtype=float).reshape(path.shape[1]) for side in bounds)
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
            should_stop, box,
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
        # a repair's predecessor, else this search's coarse level (its anchors' lists serve the full count's)
        warm = getattr(warm_start, "cull_state", None) or history.cull_state if run_phase is _phase_culled else None
        extra = {"warm": warm} if warm is not None else {}
        path, sweeps, status = run_phase(
            path, phase_energy, params, options, budget, history, should_stop, box, moving_nodes, **extra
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
