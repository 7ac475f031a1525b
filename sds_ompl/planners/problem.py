"""OMPL problems from scenes: the state space, state and path conversions, setup and segment checks."""

import os
import sys
import tempfile
from collections.abc import Callable, Iterable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from ompl import base as ob
from ompl import geometric as og

from .validity import CollisionWorld, ExactMotionValidator, SceneMotionValidator, SceneValidityChecker

__all__ = [
    "bounded_space",
    "path_planner_data",
    "scene_space",
    "scene_setup",
    "set_state",
    "path_dimension",
    "path_to_array",
    "array_to_path",
    "invalid_segments",
    "segments_valid_function",
]


def bounded_space(low: ArrayLike, high: ArrayLike) -> ob.RealVectorStateSpace:
    """ompl.base.RealVectorStateSpace: the box ``low`` .. ``high``, one dimension per coordinate."""
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    space = ob.RealVectorStateSpace(len(low))
    bounds = ob.RealVectorBounds(len(low))
    for axis in range(len(low)):
        bounds.setLow(axis, float(low[axis]))
        bounds.setHigh(axis, float(high[axis]))
    space.setBounds(bounds)
    return space


def scene_space(scene) -> ob.RealVectorStateSpace:
    """ompl.base.RealVectorStateSpace: the scene's bounded 3D workspace."""
    return bounded_space(scene.low, scene.high)


def set_state(state, point: Iterable[float]):
    """Write a point's coordinates into an OMPL real-vector state; returns the state."""
    for axis, value in enumerate(point):
        state[axis] = float(value)
    return state


def scene_setup(scene, margin: float = 0.0) -> tuple[og.SimpleSetup, SceneValidityChecker]:
    """A ``SimpleSetup`` for a scene, with its exact validity checker and motion validator, start and goal.

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
    margin : float
        Safety margin of the validity checker.

    Returns
    -------
    setup : ompl.geometric.SimpleSetup
    checker : SceneValidityChecker
        Its ``motion_validator`` attribute holds the :class:`SceneMotionValidator`.
        Keep a reference to it: the Python objects must outlive the setup.
    """
    space = scene_space(scene)
    setup = og.SimpleSetup(space)
    si = setup.getSpaceInformation()
    world = CollisionWorld(scene, margin)
    checker = SceneValidityChecker(si, world)
    checker.motion_validator = SceneMotionValidator(si, world)
    setup.setStateValidityChecker(checker)
    si.setMotionValidator(checker.motion_validator)
    start, goal = space.allocState(), space.allocState()
    setup.setStartAndGoalStates(set_state(start, scene.start), set_state(goal, scene.goal))
    return setup, checker


def path_dimension(path: og.PathGeometric) -> int:
    """int: the dimension of the real vector space a path's states live in (0 for a path without states).

    The 2.0.1 wheel's ``PathGeometric`` exposes neither its space information nor its states' size; only
    ``print()``, which writes the path to the process's standard output, a state a line
    (``RealVectorState [x y z]``) whether or not its space is set up. The first state's line is read back from a
    temporary file put in place of file descriptor 1 (the C++ stream writes there, not to Python's
    ``sys.stdout``), so nothing reaches the terminal.

    Raises
    ------
    ValueError
        For a path whose states are not real vectors (a compound or SE(3) state).
    """
    if path.getStateCount() == 0:
        return 0
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with tempfile.TemporaryFile() as capture:
            os.dup2(capture.fileno(), 1)
            try:
                path.print()  # each line ends in std::endl, which flushes the C++ stream
            finally:
                os.dup2(saved, 1)
            capture.seek(0)
            capture.readline()  # "Geometric path with N states"
            first_state = capture.readline().decode(errors="replace").strip()
    finally:
        os.close(saved)
    prefix = "RealVectorState ["
    if not (first_state.startswith(prefix) and first_state.endswith("]")):
        raise ValueError(f"path_to_array reads paths of real vector states; this path's first state prints as "
                         f"{first_state[:60]!r}")
    return len(first_state[len(prefix):-1].split())


def path_to_array(path: og.PathGeometric, dimension: int | None = None) -> NDArray[np.float64]:
    """(m, n) float: the states of an ``og.PathGeometric`` over an ``n``-D real vector space.

    Parameters
    ----------
    path : og.PathGeometric
    dimension : int or None
        ``n``; by default the path's own (its state space's dimension, read by :func:`path_dimension`). Giving it
        (``si.getStateDimension()``) skips that read; a smaller ``n`` takes each state's first ``n``
        coordinates (a larger one would read past the state's values: the wheel cannot check it).

    Returns
    -------
    points : (m, n) float
        ``(0, 0)`` for a path without states and no ``dimension`` given.

    Raises
    ------
    ValueError
        Without ``dimension``, for a path whose states are not real vectors.
    """
    if dimension is None:
        dimension = path_dimension(path)
    if path.getStateCount() == 0:
        return np.empty((0, dimension))
    axes = range(dimension)
    return np.array([[state[axis] for axis in axes] for state in path.getStates()], dtype=float).reshape(-1, dimension)


def array_to_path(si: ob.SpaceInformation, points: ArrayLike) -> og.PathGeometric:
    """og.PathGeometric through ``points`` (m, n)."""
    path = og.PathGeometric(si)
    state = si.allocState()  # append() copies the state, so one scratch state serves every waypoint
    append = path.append  # bound once: the loop is most of a short SDS solve's own time
    # (the space that si.getStateSpace() returns crashes in copyFromReals in the 2.0.1 wheel)
    rows = np.asarray(points, dtype=float).tolist()
    if rows and len(rows[0]) == 3:  # unpacked: 0.37 us a state against 0.64 for the loop over axes
        for x, y, z in rows:
            state[0] = x
            state[1] = y
            state[2] = z
            append(state)
        return path
    for point in rows:
        for axis, value in enumerate(point):
            state[axis] = value
        append(state)
    return path


def segments_valid_function(
    si: ob.SpaceInformation, should_stop: Callable[[], bool] | None = None
) -> Callable[[ArrayLike], NDArray[np.bool_]]:
    """``(m, n) float -> (m - 1,) bool``: which segments of a polyline the space information accepts.

    A segment counts as valid when both its states are valid and the motion
    validator accepts the motion (so an invalid start or goal fails too).
    An :class:`ExactMotionValidator` is asked for all segments in one
    compiled call; any other validator is asked segment by segment in order
    along the path, after ``isValid`` of the first state: OMPL's
    ``checkMotion(s1, s2)`` assumes ``s1`` valid and checks ``s2`` itself, so
    the other states are not asked for twice.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    should_stop : callable or None
        Asked before each segment that a Python validator checks: once it
        returns True, the segments not checked yet count as invalid, so a
        slow checker cannot hold a planner past its termination condition
        and what is reported valid has been checked.
    """
    validator = si.getMotionValidator()
    if isinstance(validator, ExactMotionValidator):
        return validator.segments_valid
    first, second = si.allocState(), si.allocState()

    def segments_valid(points):
        valid = np.zeros(max(len(points) - 1, 0), dtype=bool)
        if not len(valid) or (should_stop is not None and should_stop()):
            return valid
        set_state(second, points[0])
        start_valid = si.isValid(second)
        for i in range(len(valid)):
            if i and should_stop is not None and should_stop():
                break
            set_state(first, points[i])
            set_state(second, points[i + 1])
            valid[i] = start_valid and si.checkMotion(first, second)
            # a motion accepted has a valid end; after one refused, the end is asked for itself
            start_valid = bool(valid[i]) or si.isValid(second)
        return valid

    return segments_valid


def invalid_segments(si: ob.SpaceInformation, points: ArrayLike) -> list[int]:
    """list of int: segments of a polyline ``(m, 3)`` that :func:`segments_valid_function` rejects."""
    return [int(i) for i in np.flatnonzero(~segments_valid_function(si)(points))]


def path_planner_data(si: ob.SpaceInformation, points: ArrayLike, data: ob.PlannerData, reaches_goal: bool = True):
    """Fill ``data`` with a polyline as a chain of vertices and edges: the first a start vertex, the last a goal
    vertex when ``reaches_goal``.  Returns the states the vertices refer to: keep them alive with ``data``."""
    states = [set_state(si.allocState(), point) for point in np.asarray(points, dtype=float)]
    indices = []
    for position, state in enumerate(states):
        vertex = ob.PlannerDataVertex(state)
        if position == 0:
            indices.append(data.addStartVertex(vertex))
        elif position == len(states) - 1 and reaches_goal:
            indices.append(data.addGoalVertex(vertex))
        else:
            indices.append(data.addVertex(vertex))
    for first, second in zip(indices[:-1], indices[1:]):
        data.addEdge(first, second)
    return states
