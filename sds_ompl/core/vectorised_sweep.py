"""The plain engine: the same sweep over any vectorised collision-energy callable, in ``n`` dimensions.

It runs what the compiled network cannot: obstacles in another dimension, a user's ``clearance_fn``, an OMPL
checker's ``clearance()``, and red-black order.  A callable is evaluated in slices with the termination
condition asked before each, since a user's energy can cost milliseconds a point.
"""

import contextlib
import time
import weakref
from typing import Any

import numpy as np

from .energy import path_energy as _scene_path_energy
from .search_options import axis_directions, variable_step

__all__: list[str] = []  # the search's engine: six_direction_search is its interface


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


#: collision_fn -> the slice size its last evaluation ended with
_SLICE_SIZES: weakref.WeakKeyDictionary[Any, int] = weakref.WeakKeyDictionary()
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
