"""SDS in a user's own OMPL pipeline, tried as a user writes it: own spaces, own checkers, own goals.

Every check of a returned path here is written independently of the package: a dense sampling of each
segment against obstacles tested by hand-written numpy, the bounds, the dimension and the end points.
"""

import time
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from ompl import base as ob
from ompl import geometric as og

from sds_ompl import SDS
from sds_ompl.bench.user_worlds import energy_options, user_world
from sds_ompl.bench.user_worlds import user_setup as user_worlds_setup
from sds_ompl.core.paths import straight_line
from sds_ompl.geometry import Box, Sphere
from sds_ompl.planners import ExactMotionValidator, ExactValidityChecker, SDSRepair, SDSSearch, path_to_array
from sds_ompl.planners.sds import SDSWarning

EXACT = ob.PlannerStatus.EXACT_SOLUTION
APPROXIMATE = ob.PlannerStatus.APPROXIMATE_SOLUTION


class BoxWorld:
    """Axis-aligned boxes in the unit cube of any dimension, tested by hand (no package code)."""

    def __init__(self, dimension, boxes):
        self.dimension = dimension
        self.boxes = [(np.asarray(low, dtype=float), np.asarray(high, dtype=float)) for low, high in boxes]

    def free(self, points):
        points = np.atleast_2d(points)
        inside_bounds = np.all((points >= 0.0) & (points <= 1.0), axis=1)
        hit = np.zeros(len(points), dtype=bool)
        for low, high in self.boxes:
            hit |= np.all((points >= low) & (points <= high), axis=1)
        return inside_bounds & ~hit

    def clearance(self, points):
        """Signed distance to the nearest box (negative inside), vectorised."""
        points = np.atleast_2d(points)
        distances = []
        for low, high in self.boxes:
            centre, half = (low + high) / 2, (high - low) / 2
            excess = np.abs(points - centre) - half
            distances.append(np.linalg.norm(np.maximum(excess, 0), axis=1) + np.minimum(excess.max(axis=1), 0))
        return np.min(distances, axis=0) if distances else np.full(len(points), np.inf)

    def path_is_valid(self, path, spacing=1e-3):
        for first, second in zip(path[:-1], path[1:]):
            count = max(2, int(np.ceil(np.linalg.norm(second - first) / spacing)) + 1)
            samples = first + np.linspace(0, 1, count)[:, None] * (second - first)
            if not self.free(samples).all():
                return False
        return True

    def shapes(self):
        return [Box(center=(low + high) / 2, size=high - low) for low, high in self.boxes]


class UserChecker(ob.StateValidityChecker):
    """The tutorial idiom: a validity checker subclass; returns a Python bool."""

    def __init__(self, si, world):
        super().__init__(si)
        self.world = world

    def isValid(self, state):
        return bool(self.world.free([state[i] for i in range(self.world.dimension)])[0])


def user_setup(world, start, goal, checker=True, exact_motion=False):
    """A user's own SimpleSetup on the unit box; ``exact_motion``: with the package's exact motion validator."""
    dimension = world.dimension
    space = ob.RealVectorStateSpace(dimension)
    bounds = ob.RealVectorBounds(dimension)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    keep = UserChecker(setup.getSpaceInformation(), world) if checker else None
    if checker:
        setup.setStateValidityChecker(keep)
    else:
        setup.setStateValidityChecker(lambda state: bool(world.free([state[i] for i in range(dimension)])[0]))
    start_state, goal_state = space.allocState(), space.allocState()
    for axis in range(dimension):
        start_state[axis], goal_state[axis] = float(start[axis]), float(goal[axis])
    setup.setStartAndGoalStates(start_state, goal_state)
    if exact_motion:
        si = setup.getSpaceInformation()
        si.setMotionValidator(ExactMotionValidator(si, world.shapes()))
    return setup, keep


def check_exact(setup, world, start, goal, status):
    assert status.getStatus() == EXACT, status
    path = path_to_array(setup.getSolutionPath(), world.dimension)
    assert path.shape[1] == world.dimension
    np.testing.assert_allclose(path[0], start, atol=1e-12)
    np.testing.assert_allclose(path[-1], goal, atol=1e-12)
    assert np.all(path >= 0.0) and np.all(path <= 1.0)
    assert world.path_is_valid(path)
    return path


def middle_box(dimension, half=0.15):
    return [(np.full(dimension, 0.5 - half), np.full(dimension, 0.5 + half))]


def offset_box(dimension):
    """A box that the straight line from 0.1 to 0.9 cuts through off its centre."""
    low = np.full(dimension, 0.35)
    low[0] = 0.45
    return [(low, low + 0.3)]


# --- dimensions -----------------------------------------------------------------------------------------


def test_one_dimension_plans_along_the_line():
    world = BoxWorld(1, [([0.95], [1.0])])
    setup, _ = user_setup(world, [0.1], [0.9])
    planner = SDS(setup.getSpaceInformation(), obstacles=world.shapes())
    setup.setPlanner(planner)
    check_exact(setup, world, [0.1], [0.9], setup.solve(ob.timedPlannerTerminationCondition(2.0)))


@pytest.mark.parametrize("dimension", [2, 3, 5, 7])
def test_user_obstacles_in_n_dimensions_give_exact_valid_paths(dimension):
    world = BoxWorld(dimension, offset_box(dimension))
    start, goal = np.full(dimension, 0.1), np.full(dimension, 0.9)
    setup, _ = user_setup(world, start, goal, exact_motion=True)
    si = setup.getSpaceInformation()
    planner = SDS(si, obstacles=world.shapes())
    setup.setPlanner(planner)
    path = check_exact(setup, world, start, goal, setup.solve(ob.timedPlannerTerminationCondition(5.0)))
    assert planner.iterations > 0 and len(path) == 100  # it had to move round the box


@pytest.mark.parametrize("how", ["default", "refiner", "no fallback"])
def test_a_box_centred_on_the_line_in_seven_dimensions(how):
    # Centred on the straight line, the box leaves SDS's descent no preferred side, and in 7-D the paper's energy
    # (T = 0.2, w_c = 0.25) may then converge inside it: SDS(si) falls back on RRT-Connect and is exact, as is
    # refining RRT-Connect's path; without a fallback it returns a followable path (exact, or the valid prefix).
    world = BoxWorld(7, middle_box(7))
    start, goal = np.full(7, 0.1), np.full(7, 0.9)
    setup, _ = user_setup(world, start, goal, exact_motion=True)
    si = setup.getSpaceInformation()
    options = {"refiner": {"seed_planner": og.RRTConnect(si)}, "no fallback": {"fallback_planner": None}}
    planner = SDS(si, obstacles=world.shapes(), **options.get(how, {}))
    setup.setPlanner(planner)
    status = setup.solve(ob.timedPlannerTerminationCondition(5.0))
    if how != "no fallback":
        check_exact(setup, world, start, goal, status)
        assert planner.last_run.returned in ("search", "refined", "seed")
        assert how == "default" or planner.last_run.seed_path is not None
        return
    assert status.getStatus() in (EXACT, APPROXIMATE)
    path = path_to_array(setup.getSolutionPath(), 7)
    assert world.path_is_valid(path) and np.all(path >= 0) and np.all(path <= 1)
    np.testing.assert_allclose(path[0], start)
    if status.getStatus() == EXACT:
        np.testing.assert_allclose(path[-1], goal)


@pytest.mark.parametrize("dimension", [2, 3])
def test_a_vectorised_clearance_fn_is_enough(dimension):
    world = BoxWorld(dimension, offset_box(dimension))
    start, goal = np.full(dimension, 0.1), np.full(dimension, 0.9)
    setup, _ = user_setup(world, start, goal, exact_motion=True)
    si = setup.getSpaceInformation()
    planner = SDS(si, clearance_fn=world.clearance)
    setup.setPlanner(planner)
    check_exact(setup, world, start, goal, setup.solve(ob.timedPlannerTerminationCondition(5.0)))
    assert planner.energy_source == "clearance_fn"


def test_seven_dimensions_without_obstacles_ends_in_the_goal():
    world = BoxWorld(7, [])
    start, goal = np.full(7, 0.2), np.linspace(0.3, 0.9, 7)
    setup, _ = user_setup(world, start, goal)
    setup.setPlanner(SDS(setup.getSpaceInformation(), obstacles=[]))
    path = check_exact(setup, world, start, goal, setup.solve(ob.timedPlannerTerminationCondition(2.0)))
    np.testing.assert_allclose(path, np.linspace(start, goal, len(path)), atol=1e-12)  # nothing to avoid


@pytest.mark.parametrize("space", [ob.SE2StateSpace, ob.SE3StateSpace], ids=["SE2", "SE3"])
def test_other_spaces_are_refused_at_construction(space):
    si = ob.SpaceInformation(space())
    with pytest.raises(ValueError, match=r"RealVectorStateSpace of any dimension.*this space is"):
        SDS(si)


def test_obstacles_of_another_dimension_are_refused():
    world = BoxWorld(2, middle_box(2))
    setup, _ = user_setup(world, [0.1, 0.1], [0.9, 0.9])
    with pytest.raises(ValueError, match="the obstacles are 3-D but the state space is 2-D"):
        SDS(setup.getSpaceInformation(), obstacles=[Sphere(np.zeros(3), 0.1)])


# --- goals ----------------------------------------------------------------------------------------------


def test_goal_states_plan_to_the_nearest_goal_first():
    world = BoxWorld(2, middle_box(2))
    setup, _ = user_setup(world, [0.1, 0.1], [0.9, 0.9])
    si = setup.getSpaceInformation()
    goals = ob.GoalStates(si)
    for point in ([0.9, 0.9], [0.2, 0.85], [0.9, 0.1]):
        state = si.allocState()
        state[0], state[1] = point
        goals.addState(state)
    setup.setGoal(goals)
    setup.setPlanner(SDS(si, obstacles=world.shapes()))
    status = setup.solve(ob.timedPlannerTerminationCondition(2.0))
    path = check_exact(setup, world, [0.1, 0.1], [0.2, 0.85], status)  # (0.2, 0.85) is the nearest goal
    assert len(path) == 100


class DiscGoal(ob.GoalSampleableRegion):
    """A user's sampleable goal region: a disc of radius 0.05 round (0.8, 0.8)."""

    def __init__(self, si):
        super().__init__(si)
        self.setThreshold(0.05)
        self.rng = np.random.default_rng(4)

    def distanceGoal(self, state):
        return max(0.0, float(np.hypot(state[0] - 0.8, state[1] - 0.8)) - 0.05)

    def sampleGoal(self, state):
        angle, radius = self.rng.uniform(0, 2 * np.pi), 0.05 * np.sqrt(self.rng.uniform())
        state[0], state[1] = 0.8 + radius * np.cos(angle), 0.8 + radius * np.sin(angle)

    def maxSampleCount(self):
        return 1000


def test_a_sampleable_goal_region_is_reached():
    world = BoxWorld(2, middle_box(2))
    setup, _ = user_setup(world, [0.1, 0.1], [0.9, 0.9])
    si = setup.getSpaceInformation()
    region = DiscGoal(si)
    setup.setGoal(region)
    setup.setPlanner(SDS(si, obstacles=world.shapes()))
    assert setup.solve(ob.timedPlannerTerminationCondition(2.0)).getStatus() == EXACT
    path = path_to_array(setup.getSolutionPath(), 2)
    assert np.hypot(path[-1, 0] - 0.8, path[-1, 1] - 0.8) <= 0.05 + 1e-12
    assert world.path_is_valid(path)


class DistanceOnlyGoal(ob.GoalRegion):
    def __init__(self, si):
        super().__init__(si)
        self.setThreshold(0.05)

    def distanceGoal(self, state):
        return float(np.hypot(state[0] - 0.8, state[1] - 0.8))


def test_a_plain_goal_region_is_refused_with_a_message(capfd):
    world = BoxWorld(2, [])
    setup, _ = user_setup(world, [0.1, 0.1], [0.9, 0.9])
    si = setup.getSpaceInformation()
    goal = DistanceOnlyGoal(si)
    setup.setGoal(goal)
    setup.setPlanner(SDS(si, obstacles=[]))
    status = setup.solve(ob.timedPlannerTerminationCondition(1.0))
    assert status.getStatus() == ob.PlannerStatus.UNRECOGNIZED_GOAL_TYPE
    assert "needs an ompl.base.GoalState, GoalStates or GoalSampleableRegion" in capfd.readouterr().err


def test_start_equal_to_goal_is_a_one_state_exact_solution():
    world = BoxWorld(3, [])
    setup, _ = user_setup(world, [0.3, 0.3, 0.3], [0.3, 0.3, 0.3])
    setup.setPlanner(SDS(setup.getSpaceInformation(), obstacles=[]))
    assert setup.solve(ob.timedPlannerTerminationCondition(1.0)).getStatus() == EXACT
    assert path_to_array(setup.getSolutionPath()).tolist() == [[0.3, 0.3, 0.3]]


# --- the planner contract -------------------------------------------------------------------------------


def test_solve_twice_clear_then_solve_and_a_new_problem_definition():
    world = BoxWorld(2, middle_box(2))
    setup, _ = user_setup(world, [0.1, 0.1], [0.9, 0.9])
    si = setup.getSpaceInformation()
    planner = SDS(si, obstacles=world.shapes())
    setup.setPlanner(planner)
    first = check_exact(setup, world, [0.1, 0.1], [0.9, 0.9], setup.solve(ob.timedPlannerTerminationCondition(2.0)))
    again = planner.solve(ob.timedPlannerTerminationCondition(2.0))  # no clear() in between
    assert again.getStatus() == EXACT
    planner.clear()
    assert planner.solve(ob.timedPlannerTerminationCondition(2.0)).getStatus() == EXACT
    np.testing.assert_allclose(path_to_array(setup.getSolutionPath(), 2), first)
    pdef = ob.ProblemDefinition(si)
    start, goal = si.allocState(), si.allocState()
    start[0], start[1], goal[0], goal[1] = 0.9, 0.1, 0.1, 0.9
    pdef.setStartAndGoalStates(start, goal)
    planner.setProblemDefinition(pdef)
    assert planner.solve(ob.timedPlannerTerminationCondition(2.0)).getStatus() == EXACT
    path = path_to_array(pdef.getSolutionPath(), 2)
    np.testing.assert_allclose(path[[0, -1]], [[0.9, 0.1], [0.1, 0.9]])
    assert world.path_is_valid(path)


def test_a_tight_time_limit_is_kept_generously():
    # The real figure (within the limit plus about 0.3 ms) is measured in benchmarks/time_limits.py.
    world = BoxWorld(3, middle_box(3))
    setup, _ = user_setup(world, [0.1] * 3, [0.9] * 3)
    planner = SDS(setup.getSpaceInformation(), obstacles=world.shapes(),
                  search=SDSSearch(step=1e-5, max_iterations=10**8))
    setup.setPlanner(planner)
    setup.solve(ob.timedPlannerTerminationCondition(0.5))  # warm-up: compiled kernels load
    setup.clear()
    started = time.perf_counter()
    setup.solve(ob.timedPlannerTerminationCondition(0.001))
    assert time.perf_counter() - started < 0.25
    assert planner.last_run.result.status == "terminated"


def test_planner_data_holds_the_path():
    world = BoxWorld(2, middle_box(2))
    setup, _ = user_setup(world, [0.1, 0.1], [0.9, 0.9])
    si = setup.getSpaceInformation()
    planner = SDS(si, obstacles=world.shapes())
    setup.setPlanner(planner)
    setup.solve(ob.timedPlannerTerminationCondition(2.0))
    data = planner.planner_data(ob.PlannerData(si))
    assert (data.numVertices(), data.numEdges()) == (100, 99)
    assert (data.numStartVertices(), data.numGoalVertices()) == (1, 1)


def test_numpy_bool_from_is_valid_is_named(capfd):
    world = BoxWorld(2, [])

    class NumpyChecker(ob.StateValidityChecker):
        def isValid(self, state):
            return np.bool_(True)

    setup, _ = user_setup(world, [0.1, 0.1], [0.9, 0.9])
    si = setup.getSpaceInformation()
    checker = NumpyChecker(si)
    setup.setStateValidityChecker(checker)
    planner = SDS(si, obstacles=[])
    setup.setPlanner(planner)
    assert setup.solve(ob.timedPlannerTerminationCondition(1.0)).getStatus() == ob.PlannerStatus.CRASH
    assert "numpy.bool" in planner.last_error and "return bool(...)" in planner.last_error


def test_a_checker_without_clearance_is_warned_about_with_the_three_fixes():
    world = BoxWorld(2, middle_box(2))
    setup, _ = user_setup(world, [0.1, 0.1], [0.9, 0.9], checker=False)  # a plain validity function
    planner = SDS(setup.getSpaceInformation())
    setup.setPlanner(planner)
    with pytest.warns(SDSWarning, match=r"does not override clearance\(\).*obstacles.*clearance_fn.*clearance\(state\)"):
        setup.solve(ob.timedPlannerTerminationCondition(1.0))


@pytest.mark.parametrize("fallback", ["RRTConnect", None], ids=["fallback", "no fallback"])
def test_the_flat_energy_warning_says_what_sds_then_returns(fallback):
    world = BoxWorld(2, middle_box(2))  # the straight line crosses the box
    setup, _ = user_setup(world, [0.1, 0.1], [0.9, 0.9], checker=False)
    planner = SDS(setup.getSpaceInformation(), fallback_planner=fallback)
    setup.setPlanner(planner)
    said = (r"search leaves the straight line unchanged and returns it only where it is collision-free; where it "
            r"collides, SDS falls back on RRTConnect and returns its path" if fallback else
            r"where it collides, SDS, without a fallback planner, returns only the line's collision-free part")
    with pytest.warns(SDSWarning, match=said):
        status = setup.solve(ob.timedPlannerTerminationCondition(5.0))
    run = planner.last_run
    if fallback:
        assert status.getStatus() == EXACT and run.used_fallback and run.returned in ("refined", "seed")
    else:
        assert status.getStatus() == APPROXIMATE and run.returned == "prefix"
        # the search kept the straight line, as the warning says
        np.testing.assert_allclose(run.result.path, straight_line([0.1, 0.1], [0.9, 0.9], len(run.result.path)),
                                   atol=1e-12)


def test_the_checker_clearance_fallback_plans_round_the_box():
    world = BoxWorld(2, offset_box(2))
    setup, _ = user_setup(world, [0.1, 0.1], [0.9, 0.9], checker=False)
    si = setup.getSpaceInformation()
    checker = ExactValidityChecker(si, world.shapes())
    setup.setStateValidityChecker(checker)
    si.setMotionValidator(ExactMotionValidator(si, world.shapes()))
    planner = SDS(si)
    setup.setPlanner(planner)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # it overrides clearance(): no warning
        status = setup.solve(ob.timedPlannerTerminationCondition(10.0))
    check_exact(setup, world, [0.1, 0.1], [0.9, 0.9], status)
    assert planner.energy_source == "checker"


# --- honest solutions, and the refiner ------------------------------------------------------------------


def wall_with_a_hole():
    """A wall across x in [0.45, 0.55] with a square hole round (y, z) = (0.8, 0.8); the straight line hits the wall."""
    slab = (0.45, 0.55)
    return BoxWorld(3, [
        ([slab[0], 0.0, 0.0], [slab[1], 0.7, 1.0]),
        ([slab[0], 0.9, 0.0], [slab[1], 1.0, 1.0]),
        ([slab[0], 0.7, 0.0], [slab[1], 0.9, 0.7]),
        ([slab[0], 0.7, 0.9], [slab[1], 0.9, 1.0]),
    ])


@pytest.mark.parametrize("name", ["default", "refiner", "no fallback"])
def test_the_wall_with_a_hole(name):
    world = wall_with_a_hole()
    start, goal = [0.1, 0.3, 0.3], [0.9, 0.3, 0.3]
    setup, _ = user_setup(world, start, goal, exact_motion=True)
    si = setup.getSpaceInformation()
    options = {"refiner": {"seed_planner": og.RRTConnect(si)}, "no fallback": {"fallback_planner": None}}
    planner = SDS(si, obstacles=world.shapes(), **options.get(name, {}))
    setup.setPlanner(planner)
    status = setup.solve(ob.timedPlannerTerminationCondition(5.0))
    if name == "default":
        check_exact(setup, world, start, goal, status)
        assert planner.last_run.used_fallback and planner.last_run.returned in ("refined", "seed")
    elif name == "no fallback":
        assert status.getStatus() == APPROXIMATE
        path = path_to_array(setup.getSolutionPath())
        np.testing.assert_allclose(path[0], start)
        assert world.path_is_valid(path) and path[:, 0].max() < 0.45
    else:
        check_exact(setup, world, start, goal, status)


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 10_000), boxes=st.integers(3, 9))
def test_approximate_solutions_are_valid_and_the_refiner_never_worsens_its_seed(seed, boxes):
    rng = np.random.default_rng(seed)
    lows = rng.uniform(0.15, 0.7, (boxes, 3))
    world = BoxWorld(3, [(low, low + rng.uniform(0.05, 0.3, 3)) for low in lows])
    start, goal = np.array([0.05, 0.05, 0.05]), np.array([0.95, 0.95, 0.95])
    if not world.free(np.array([start, goal])).all():
        return
    for refiner in (False, True):
        setup, _ = user_setup(world, start, goal, exact_motion=True)
        si = setup.getSpaceInformation()
        planner = SDS(si, obstacles=world.shapes(), seed_planner=og.RRTConnect(si) if refiner else None,
                      repair=SDSRepair(refinements=4 if refiner else 0))
        setup.setPlanner(planner)
        status = setup.solve(ob.timedPlannerTerminationCondition(5.0))
        if status.getStatus() in (EXACT, APPROXIMATE):
            path = path_to_array(setup.getSolutionPath())
            assert world.path_is_valid(path)
            np.testing.assert_allclose(path[0], start)
        if status.getStatus() == EXACT:
            np.testing.assert_allclose(path[-1], goal)
        if refiner and planner.last_run.seed_path is not None:
            assert status.getStatus() == EXACT
            seed_energy = planner.total_energy(planner.last_run.seed_path)
            assert planner.total_energy(path) <= seed_energy + 1e-12


# --- the worlds users reported, with their own Python checker (sds_ompl.bench.user_worlds) -------------------


def free_of(world, points):
    """(k,) bool: points outside every box and ball of a UserWorld, by hand (no package geometry)."""
    points = np.atleast_2d(points)
    free = np.ones(len(points), dtype=bool)
    for box in world.boxes:
        free &= ~np.all(np.abs(points - box.center) <= box.size / 2, axis=1)
    for ball in world.spheres:
        free &= ((points - ball.center) ** 2).sum(axis=1) > ball.radius**2
    return free


def densely_free(world, path, spacing=1e-3):
    for first, second in zip(path[:-1], path[1:]):
        count = max(2, int(np.ceil(np.linalg.norm(second - first) / spacing)) + 1)
        if not free_of(world, first + np.linspace(0, 1, count)[:, None] * (second - first)).all():
            return False
    return True


@pytest.mark.parametrize("source", ["shapes", "clearance_fn", "checker"])
@pytest.mark.parametrize("name", ["2d", "7d", "wall"])
def test_plain_sds_of_a_user_is_exact_where_rrt_connect_is(name, source):
    world = user_world(name)
    setup, checker = user_worlds_setup(world)
    planner = SDS(setup.getSpaceInformation(), **energy_options(world, source))
    setup.setPlanner(planner)
    status = setup.solve(ob.timedPlannerTerminationCondition(30.0))
    assert status.getStatus() == EXACT, (planner.last_run.returned, planner.last_run.used_fallback)
    path = path_to_array(setup.getSolutionPath(), world.dimension)
    np.testing.assert_allclose(path[[0, -1]], [world.start, world.goal], atol=1e-9)
    assert np.all(path >= world.low) and np.all(path <= world.high)
    assert densely_free(world, path)
    assert planner.settings()["fallback_planner"] == "RRTConnect"


def test_a_named_or_no_fallback_and_a_bad_one():
    setup, _ = user_worlds_setup(user_world("2d"))
    si = setup.getSpaceInformation()
    assert SDS(si, fallback_planner="RRT").settings()["fallback_planner"] == "RRT"
    assert SDS(si, fallback_planner=None).settings()["fallback_planner"] is None
    with pytest.raises(ValueError, match=r"fallback_planner must be .*'RRTConnect'.* got 'NoSuchPlanner'"):
        SDS(si, fallback_planner="NoSuchPlanner")


SLOW_CALL_SECONDS = 2e-4  # the slow checker: 0.2 ms a call
CONTRACT_SLACK_SECONDS = 0.05  # generous for a shared machine; benchmarks/time_limits.py measures the real figure


@pytest.mark.parametrize("source", ["shapes", "clearance_fn", "checker"])
@pytest.mark.parametrize("name", ["2d", "3d", "7d"])
def test_a_slow_checker_does_not_hold_sds_past_its_termination_condition(name, source):
    world = user_world(name)
    setup, checker = user_worlds_setup(world, SLOW_CALL_SECONDS)
    planner = SDS(setup.getSpaceInformation(), **energy_options(world, source))
    setup.setPlanner(planner)
    setup.setup()  # loads the compiled kernels, as a user's first solve would
    for limit in (0.002, 0.02):
        setup.clear()
        started = time.perf_counter()
        status = setup.solve(ob.timedPlannerTerminationCondition(limit))
        assert time.perf_counter() - started < limit + CONTRACT_SLACK_SECONDS, (limit, planner.last_run.time_split)
        if setup.haveSolutionPath():  # what it returns has been checked: valid as far as it goes
            path = path_to_array(setup.getSolutionPath(), world.dimension)
            assert densely_free(world, path)
            assert status.getStatus() != EXACT or np.allclose(path[-1], world.goal)


@pytest.mark.parametrize("dimension", [1, 3, 6, 7])
def test_path_to_array_gives_the_paths_own_dimension_and_prints_nothing(dimension, capfd):
    space = ob.RealVectorStateSpace(dimension)
    space.setBounds(-10.0, 10.0)
    si = ob.SpaceInformation(space)  # not set up: the dimension is read all the same
    rng = np.random.default_rng(dimension)
    expected = rng.uniform(-10, 10, size=(5, dimension))
    path = og.PathGeometric(si)
    state = si.allocState()
    for row in expected:
        for axis, value in enumerate(row):
            state[axis] = float(value)
        path.append(state)
    capfd.readouterr()
    points = path_to_array(path)
    assert points.shape == (5, dimension)
    np.testing.assert_array_equal(points, expected)  # exact: read from the states, not the printed matrix
    assert capfd.readouterr() == ("", "")
    np.testing.assert_array_equal(path_to_array(path, 1), expected[:, :1])
    assert path_to_array(og.PathGeometric(si)).shape == (0, 0)


def test_path_to_array_refuses_a_path_of_other_states():
    space = ob.SE3StateSpace()
    bounds = ob.RealVectorBounds(3)
    bounds.setLow(-1.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    path = og.PathGeometric(si, si.allocState())
    with pytest.raises(ValueError, match=r"reads paths of real vector states; this path's first state prints as "
                                         r"'Compound state \['"):
        path_to_array(path)
