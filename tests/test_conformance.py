"""Every name in the planner registry through the checks OMPL's own PlannerTest puts its planners through:
solve, clear and solve again; a termination condition that has already fired; a problem with no solution; a
start that is already in the goal. Each must return an honest status (exact only with an exact path) and a path
that the exact clearance check finds collision-free, or none."""

import numpy as np
import pytest
from ompl import base as ob

from sds_ompl.geometry.clearance import path_clearance
from sds_ompl.planners import path_to_array, scene_setup
from sds_ompl.planners.registry import PLANNERS, make_planner, planner_names
from sds_ompl.query import status_name
from sds_ompl.scene import scene_from_dict

#: Seconds a solve may take here: the asymptotically optimal planners spend all of it.
TIME_LIMIT = 0.2

OPEN = {
    "name": "open_box", "units": "m", "bounds": {"low": [0, 0, 0], "high": [10, 10, 10]},
    "start": [1, 1, 1], "goal": [9, 9, 9],
    "obstacles": [{"type": "box", "min": [4, 4, 0], "max": [6, 6, 7]}],
}
#: A wall across the whole box between the start and the goal: no path exists.
WALLED = {**OPEN, "name": "walled_box", "obstacles": [{"type": "box", "min": [4.5, -1, -1], "max": [5.5, 11, 11]}]}
IN_GOAL = {**OPEN, "name": "start_in_goal", "goal": [1, 1, 1]}


def _prepared(document, name):
    scene = scene_from_dict(document)
    setup, _ = scene_setup(scene)
    planner = make_planner(name, setup.getSpaceInformation(), scene)
    setup.setPlanner(planner)
    # Set up outside the termination condition: a timed condition counts from its creation, and the first SDS
    # of a process loads its compiled kernels in setup(), which can outlast TIME_LIMIT (it would return the
    # straight line's valid prefix, approximate: honest, but not what these checks are about).
    setup.setup()
    return scene, setup, planner


def _honest(scene, setup, status):
    """The status names what was returned: exact with an exact path that ends in the goal, and any path
    collision-free by the exact check. Returns the status's name."""
    name = status_name(status)
    if not setup.haveSolutionPath():
        assert name != "exact", "exact without a path"
        return name
    points = path_to_array(setup.getSolutionPath(), 3)
    assert len(points) >= 1
    np.testing.assert_allclose(points[0], scene.start)
    if len(points) > 1:
        assert path_clearance(scene, points).collision_free, f"{name} path collides"
    if name == "exact":
        assert setup.haveExactSolutionPath()
        assert np.linalg.norm(points[-1] - scene.goal) < 1e-6
    return name


#: The paper's plain schemes: SDS without a fallback or repairs, which may converge into collision and then
#: return their path's valid prefix (approximate), the same every time.
PLAIN_SCHEMES = {name for name, spec in PLANNERS.items()
                 if spec.kind == "sds" and "fallback_planner" in spec.sds_options
                 and spec.sds_options["fallback_planner"] is None}


def test_the_plain_schemes_are_the_papers():
    assert {"sds-0.1", "sds-0.01", "sds-var", "sds-reduce", "sds-reduce-fixed"} == PLAIN_SCHEMES


@pytest.mark.parametrize("name", planner_names())
def test_solve_clear_and_solve_again(name):
    scene, setup, planner = _prepared(OPEN, name)
    first = _honest(scene, setup, setup.solve(ob.timedPlannerTerminationCondition(TIME_LIMIT)))
    setup.clear()  # SimpleSetup.clear() clears the planner too
    again = _honest(scene, setup, setup.solve(ob.timedPlannerTerminationCondition(TIME_LIMIT)))
    assert again == first
    assert first == "exact" or (name in PLAIN_SCHEMES and first == "approximate")


@pytest.mark.parametrize("name", planner_names())
def test_a_termination_condition_that_has_fired_gets_an_honest_status(name):
    scene, setup, _ = _prepared(OPEN, name)
    # a condition of OMPL's own: a Python callable would deadlock PRM, whose roadmap thread asks it while the
    # solving thread holds the interpreter's lock
    fired = ob.timedPlannerTerminationCondition(1e-9)
    assert _honest(scene, setup, setup.solve(fired)) in ("exact", "approximate", "timeout", "abort")


@pytest.mark.parametrize("name", planner_names())
def test_a_problem_without_a_solution_is_never_exact(name):
    scene, setup, _ = _prepared(WALLED, name)
    assert _honest(scene, setup, setup.solve(ob.timedPlannerTerminationCondition(TIME_LIMIT))) != "exact"


#: OMPL 2.0.1's own planners that fail a start already in the goal (the SDS schemes and the other OMPL planners
#: return it as an exact one-state or zero-length path): what each does instead.
OMPL_START_IN_GOAL_FAILURES = {
    "informedrrtstar": (RuntimeError, "raises 'The transformation is not up to date in the PHS class' (its "
                                      "informed sampler's ellipse of zero width)"),
    "sorrtstar": (RuntimeError, "raises as InformedRRT* does"),
    "aorrtc": (AssertionError, "returns INVALID_GOAL ('Zero-length path found. May have a common start/goal.')"),
}


@pytest.mark.parametrize("name", [
    pytest.param(name, marks=pytest.mark.xfail(strict=True, raises=OMPL_START_IN_GOAL_FAILURES[name][0],
                                               reason=OMPL_START_IN_GOAL_FAILURES[name][1]))
    if name in OMPL_START_IN_GOAL_FAILURES else name
    for name in planner_names()])
def test_a_start_in_the_goal_is_solved(name):
    scene, setup, _ = _prepared(IN_GOAL, name)
    assert _honest(scene, setup, setup.solve(ob.timedPlannerTerminationCondition(TIME_LIMIT))) == "exact"
