"""SDS through OMPL: SimpleSetup, Benchmark, honest statuses, the clearance fallback."""

import time
from dataclasses import replace

import numpy as np
import pytest
from conftest import SCENES
from ompl import base as ob
from ompl import geometric as og
from ompl import tools as ot

from sds_ompl.geometry.fcl_check import fcl_points_collide
from sds_ompl.planners import (
    SDS,
    SDSEnergy,
    SDSRepair,
    SDSSearch,
    SDSSmoothing,
    array_to_path,
    path_to_array,
    scene_setup,
)
from sds_ompl.query import status_name
from sds_ompl.scene import load_scene, scene_from_dict

EXACT = ob.PlannerStatus.EXACT_SOLUTION
APPROXIMATE = ob.PlannerStatus.APPROXIMATE_SOLUTION


def densely_collision_free(scene, path, spacing=0.005):
    """Independent check: FCL's own point query at close samples along every segment."""
    for first, second in zip(path[:-1], path[1:]):
        count = max(2, int(np.ceil(np.linalg.norm(second - first) / spacing)) + 1)
        samples = first + np.linspace(0.0, 1.0, count)[:, None] * (second - first)
        if fcl_points_collide(scene.geometry, samples).any():
            return False
    return True


def solve(scene, seconds=5.0, **sds_options):
    setup, checker = scene_setup(scene)
    planner = SDS(setup.getSpaceInformation(), scene, **sds_options)
    setup.setPlanner(planner)
    status = setup.solve(ob.timedPlannerTerminationCondition(seconds))
    return setup, planner, status, checker


@pytest.fixture(scope="module", params=["paper_single_cuboid", "paper_multi_obstacle"])
def paper_scene(request):
    return load_scene(SCENES / f"{request.param}.yaml")


@pytest.mark.parametrize(
    "search", [SDSSearch(), SDSSearch(variable_step=True), SDSSearch(step=0.01)],
    ids=["default", "variable", "fixed-0.01"],
)
def test_sds_solves_paper_scenes_exactly(paper_scene, search):
    setup, planner, status, _ = solve(paper_scene, search=search)
    assert status.getStatus() == EXACT
    assert setup.haveExactSolutionPath()
    path = path_to_array(setup.getSolutionPath())
    assert len(path) == 100
    np.testing.assert_array_equal(path[0], paper_scene.start)
    np.testing.assert_array_equal(path[-1], paper_scene.goal)
    assert densely_collision_free(paper_scene, path)
    run = planner.last_run
    assert run.initial_energy == pytest.approx(
        13.18 if paper_scene.name == "paper_single_cuboid" else 10.815, abs=0.01
    )
    assert run.final_energy < run.initial_energy
    assert planner.iterations == run.iterations >= 1


def test_plain_scheme_that_collides_returns_its_valid_prefix_as_approximate(shipped_scene):
    # Fixed step 0.1 without refinement converges with nodes inside the cuboid (0.35 deep with the default calibration, see the README).
    scene = shipped_scene("paper_single_cuboid")
    setup, planner, status, _ = solve(scene, repair=SDSRepair(refinements=0), fallback_planner=None)
    assert status.getStatus() == APPROXIMATE
    assert not setup.haveExactSolutionPath()
    first_invalid = planner.last_run.invalid_segments[0]
    searched = planner.last_run.result.path
    assert not densely_collision_free(scene, searched)  # the full search stays on the planner, collisions and all
    returned = path_to_array(setup.getSolutionPath())
    np.testing.assert_array_equal(returned, searched[: first_invalid + 1])
    assert densely_collision_free(scene, returned)
    assert planner.last_run.returned == "prefix"
    np.testing.assert_array_equal(planner.last_run.path, returned)
    difference = setup.getProblemDefinition().getSolutionDifference()
    assert difference == pytest.approx(np.linalg.norm(returned[-1] - scene.goal))


def wall_scene():
    return scene_from_dict({
        "name": "wall", "units": "m", "bounds": {"low": [0, 0, 0], "high": [10, 10, 10]},
        "start": [0, 5, 5], "goal": [10, 5, 5],
        "obstacles": [{"type": "box", "min": [4, 0.2, 0.2], "max": [6, 9.8, 9.8]}],
    })


def test_energy_minimum_in_collision_gives_a_valid_approximate_prefix_not_exact():
    scene = wall_scene()
    setup, planner, status, _ = solve(scene, fallback_planner=None)
    assert status.getStatus() == APPROXIMATE
    assert not setup.haveExactSolutionPath()
    path = path_to_array(setup.getSolutionPath())
    np.testing.assert_array_equal(path[0], scene.start)
    assert densely_collision_free(scene, path)
    assert path[:, 0].max() < 4.0  # short of the wall
    assert not densely_collision_free(scene, planner.last_run.result.path)


@pytest.mark.parametrize("scene_name", ["mesh_corner_trap"])  # the only scene of the suite whose search fails
def test_the_default_falls_back_on_rrtconnect_where_the_energy_minimum_collides(scene_name):
    from sds_ompl.planners import make_planner

    scene = load_scene(SCENES / f"{scene_name}.yaml")
    _, plain, plain_status, _ = solve(scene, fallback_planner=None)  # the default's search, without its fallback
    assert plain_status.getStatus() != EXACT
    setup, checker = scene_setup(scene)
    for planner in (make_planner("sds", setup.getSpaceInformation(), scene), SDS(setup.getSpaceInformation(), scene)):
        setup.setPlanner(planner)  # the registry's sds and a user's SDS(si, scene) are one default
        status = setup.solve(ob.timedPlannerTerminationCondition(10.0))
        assert status.getStatus() == EXACT and planner.last_run.used_fallback
    path = path_to_array(setup.getSolutionPath())
    np.testing.assert_array_equal(path[0], scene.start)
    np.testing.assert_array_equal(path[-1], scene.goal)
    assert path.shape[1] == 3 and densely_collision_free(scene, path)
    assert planner.last_run.returned in ("refined", "seed") and planner.last_run.seed_path is not None
    assert planner.settings()["fallback_planner"] == "RRTConnect"


def test_the_fallback_is_not_used_where_the_search_succeeds(shipped_scene):
    from sds_ompl.planners import make_planner

    scene = shipped_scene("paper_single_cuboid")
    setup, checker = scene_setup(scene)
    planner = make_planner("sds", setup.getSpaceInformation(), scene)
    setup.setPlanner(planner)
    assert setup.solve(ob.timedPlannerTerminationCondition(10.0)).getStatus() == EXACT
    assert not planner.last_run.used_fallback and planner.last_run.returned == "search"


def closed_wall_scene():
    """A wall across the whole box: no path exists, so the search ends in collision and any fallback finds none."""
    return scene_from_dict({
        "name": "closed_wall", "units": "m", "bounds": {"low": [0, 0, 0], "high": [10, 10, 10]},
        "start": [0, 5, 5], "goal": [10, 5, 5],
        "obstacles": [{"type": "box", "min": [4, -1, -1], "max": [6, 11, 11]}],
    })


class SlowFailingPlanner(ob.Planner):
    """A fallback that spends ``seconds`` and finds nothing."""

    def __init__(self, si, seconds):
        super().__init__(si, "SlowFailing")
        self.seconds = seconds

    def solve(self, ptc):
        time.sleep(self.seconds)
        return ob.PlannerStatus(ob.PlannerStatus.ABORT)


def test_a_fallback_that_finds_nothing_is_recorded_as_run_with_its_time(shipped_scene):
    scene = shipped_scene("paper_single_cuboid")
    setup, _ = scene_setup(scene)
    si = setup.getSpaceInformation()
    planner = SDS(si, scene, repair=SDSRepair(refinements=0), fallback_planner=SlowFailingPlanner(si, 0.05))
    setup.setPlanner(planner)
    status = setup.solve(ob.timedPlannerTerminationCondition(5.0))
    run = planner.last_run
    assert status.getStatus() == APPROXIMATE and run.returned == "prefix"  # the search's own answer stays
    assert run.used_fallback and run.seed_path is None
    assert 0.05 <= run.time_split["fallback"] <= run.time_split["total"]
    [logged] = planner.run_log
    assert logged["used_fallback"] and logged["returned"] == "prefix"
    assert logged["time_split"] == run.time_split


def test_a_real_fallback_that_times_out_is_recorded_as_run_with_its_time():
    # a first solve compiles whatever kernels a cold cache lacks, so that the timed one's search is quick
    setup, planner, _, _ = solve(closed_wall_scene(), seconds=0.5)
    setup.clear()
    status = setup.solve(ob.timedPlannerTerminationCondition(0.5))
    run = planner.last_run
    assert status.getStatus() in (APPROXIMATE, ob.PlannerStatus.TIMEOUT)
    assert run.used_fallback and run.returned in ("prefix", "none")
    # RRT-Connect has the rest of the half second; the search from the straight line takes a few milliseconds
    assert run.time_split["fallback"] > 0.25 and run.time_split["fallback"] <= run.time_split["total"]
    assert len(planner.run_log) == 2
    logged = planner.run_log[-1]
    assert logged["used_fallback"] and logged["time_split"]["fallback"] == run.time_split["fallback"]


def test_every_solve_logs_exactly_one_run(shipped_scene):
    scene = shipped_scene("paper_single_cuboid")
    setup, _ = scene_setup(scene)
    space = setup.getStateSpace()
    planner = SDS(setup.getSpaceInformation(), scene)
    setup.setPlanner(planner)

    def solve_from(start, goal):
        start_state, goal_state = space.allocState(), space.allocState()
        for axis in range(3):
            start_state[axis], goal_state[axis] = float(start[axis]), float(goal[axis])
        setup.clear()
        setup.setStartAndGoalStates(start_state, goal_state)
        return setup.solve(ob.timedPlannerTerminationCondition(5.0)).getStatus()

    outcomes = [
        (solve_from(scene.start, scene.goal), EXACT, "search"),
        (solve_from(scene.goal, scene.goal), EXACT, "start"),  # the start satisfies the goal at once
        (solve_from([5, 5, 4], scene.goal), ob.PlannerStatus.INVALID_START, "none"),  # inside the cuboid
    ]
    assert [status for status, _, _ in outcomes] == [expected for _, expected, _ in outcomes]
    assert len(planner.run_log) == len(outcomes)
    assert [run["returned"] for run in planner.run_log] == [returned for _, _, returned in outcomes]
    assert all(run["time_split"]["total"] > 0 for run in planner.run_log)


def test_a_termination_condition_that_fires_ends_the_search(shipped_scene):
    # How promptly it returns is measured in benchmarks/time_limits.py.
    scene = shipped_scene("paper_single_cuboid")
    setup, checker = scene_setup(scene)
    planner = SDS(setup.getSpaceInformation(), scene, search=SDSSearch(step=0.001, max_iterations=1_000_000))
    setup.setPlanner(planner)
    setup.setup()
    polls = []
    setup.solve(ob.PlannerTerminationCondition(lambda: polls.append(1) or len(polls) > 3))
    assert planner.last_run.result.status == "terminated"
    assert planner.iterations < 1_000_000


def test_runs_in_ompl_benchmark_beside_rrt_and_rrtconnect(shipped_scene, tmp_path):
    scene = shipped_scene("paper_multi_obstacle")
    setup, checker = scene_setup(scene)
    si = setup.getSpaceInformation()
    benchmark = ot.Benchmark(setup, "sds-beside-rrt")
    planners = [SDS(si, scene), og.RRT(si), og.RRTConnect(si)]
    for planner in planners:
        benchmark.addPlanner(planner)
    request = ot.Request()
    request.maxTime, request.runCount, request.displayProgress = 2.0, 3, False
    request.saveConsoleOutput = False  # it would write a .console file into the working folder
    benchmark.benchmark(request)
    log = tmp_path / "benchmark.log"
    benchmark.saveResultsToFile(str(log))
    experiment = benchmark.getRecordedExperimentData()
    names = [planner.name for planner in experiment.planners]
    assert names == ["geometric_SDS", "geometric_RRT", "geometric_RRTConnect"]
    assert all(len(planner.runs) == 3 for planner in experiment.planners)
    text = log.read_text()
    assert "geometric_SDS" in text
    # Benchmark calls clear() around every run; the run log keeps what each run did.
    assert len(planners[0].run_log) == 3
    assert all(run["iterations"] >= 1 and run["invalid_segments"] == 0 for run in planners[0].run_log)


def test_clear_resets_and_solves_again(shipped_scene):
    scene = shipped_scene("paper_multi_obstacle")
    setup, planner, status, _ = solve(scene)
    first = path_to_array(setup.getSolutionPath())
    setup.clear()
    assert planner.last_run is None and planner.iterations is None
    assert setup.solve(ob.timedPlannerTerminationCondition(5.0)).getStatus() == EXACT
    np.testing.assert_array_equal(path_to_array(setup.getSolutionPath()), first)  # deterministic


def test_the_option_groups_are_replaced_and_the_values_in_force_are_read_only(shipped_scene):
    scene = shipped_scene("paper_multi_obstacle")
    setup, _ = scene_setup(scene)
    planner = SDS(setup.getSpaceInformation(), scene, energy=SDSEnergy(nodes=60),
                  search=SDSSearch(step=0.05, variable_step=True))
    assert (planner.step, planner.energy_params.nodes) == (0.05, 60)
    assert (planner.search.variable_step, planner.search.node_reduction) == (True, False)
    planner.energy = replace(planner.energy, temperature=0.3, collision_weight=0.5)
    planner.search = replace(planner.search, node_reduction=True)
    params = planner.energy_params
    assert (params.temperature, params.collision_weight, params.nodes) == (0.3, 0.5, 60)
    assert planner.search_options.node_reduction and planner.settings()["node_reduction"]
    with pytest.raises(ValueError, match="step must be > 0"):
        planner.search = replace(planner.search, step=0.0)
    assert planner.step == 0.05  # the refused group changed nothing
    with pytest.raises(AttributeError):
        planner.step = 0.1  # read-only: what is in force comes from the groups
    with pytest.raises(TypeError, match="search must be an SDSSearch"):
        planner.search = {"step": 0.1}
    with pytest.raises(ValueError, match="invalid energy parameter nodes"):
        SDSEnergy(nodes=2)


def test_an_initial_path_is_where_the_search_starts(shipped_scene):
    scene = shipped_scene("paper_single_cuboid")
    seed = np.array([[0, 0, 0], [0, 0, 9], [10, 10, 9], [10, 10, 10]], dtype=float)
    setup, planner, status, _ = solve(scene, initial_path=seed, repair=SDSRepair(refinements=0))
    assert status.getStatus() == EXACT
    assert path_to_array(setup.getSolutionPath())[:, 2].max() > 8  # it went over the top, as seeded


class SphereClearanceChecker(ob.StateValidityChecker):
    """A user's own checker: one ball, with an exact signed-distance clearance()."""

    center, radius = np.array([5.0, 5.3, 4.8]), 1.5

    def isValid(self, state):
        return self.clearance(state) > 0

    def clearance(self, state):
        return float(np.linalg.norm(np.array([state[0], state[1], state[2]]) - self.center) - self.radius)


def test_clearance_fallback_in_a_users_own_pipeline():
    space = ob.RealVectorStateSpace(3)
    bounds = ob.RealVectorBounds(3)
    bounds.setLow(0)
    bounds.setHigh(10)
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    si = setup.getSpaceInformation()
    checker = SphereClearanceChecker(si)
    setup.setStateValidityChecker(checker)
    start, goal = space.allocState(), space.allocState()
    for axis in range(3):
        start[axis], goal[axis] = 0.0, 10.0
    setup.setStartAndGoalStates(start, goal)
    planner = SDS(si, energy=SDSEnergy(nodes=40), search=SDSSearch(step=0.2))
    assert planner.energy_source == "checker"
    setup.setPlanner(planner)
    status = setup.solve(ob.timedPlannerTerminationCondition(30.0))
    path = path_to_array(setup.getSolutionPath())
    assert status.getStatus() == EXACT
    assert np.linalg.norm(path - checker.center, axis=1).min() > checker.radius


def test_array_path_round_trip(shipped_scene):
    scene = shipped_scene("paper_single_cuboid")
    setup, _ = scene_setup(scene)
    points = np.random.default_rng(7).uniform(0, 10, (12, 3))
    np.testing.assert_array_equal(path_to_array(array_to_path(setup.getSpaceInformation(), points)), points)


@pytest.mark.parametrize("mode", ["weight", "step"])
def test_a_repaired_run_reports_the_papers_energy_of_its_path(shipped_scene, mode):
    scene = shipped_scene("paper_single_cuboid")  # the fixed step's minimum collides here
    setup, planner, status, _ = solve(scene, repair=SDSRepair(mode=mode))
    run = planner.last_run
    assert status.getStatus() == EXACT and run.refinements_used >= 1
    path = path_to_array(setup.getSolutionPath())
    np.testing.assert_array_equal(path[[0, -1]], [scene.start, scene.goal])
    assert densely_collision_free(scene, path)
    assert run.final_energy == pytest.approx(scene.energy().evaluate(path).total_energy, rel=1e-10)
    assert planner.run_log[-1]["total_energy"] == run.final_energy
    assert planner.run_log[-1]["initial_energy"] == pytest.approx(13.18, abs=0.01)


def test_coarse_levels_follow_the_node_count_and_the_paper_schemes_have_none(shipped_scene):
    from sds_ompl.planners import make_planner

    scene = shipped_scene("paper_single_cuboid")
    setup, _ = scene_setup(scene)
    si = setup.getSpaceInformation()
    planner = SDS(si, scene)
    assert planner.coarse_nodes == (25,) and planner.settings()["coarse_nodes"] == [25]
    assert planner.search_options.coarse_nodes == (25,) and planner.settings()["repair"] == "weight"
    planner.energy = replace(planner.energy, nodes=60)
    assert planner.coarse_nodes == (15,)
    assert SDS(si, scene, energy=SDSEnergy(nodes=19)).coarse_nodes == ()
    assert SDS(si, scene, search=SDSSearch(node_reduction=True)).coarse_nodes == ()
    assert SDS(si, scene, search=SDSSearch(coarse_nodes=(10, 30))).coarse_nodes == (10, 30)
    for name in ("sds-0.1", "sds-0.01", "sds-var", "sds-reduce", "sds-reduce-fixed"):
        assert make_planner(name, si, scene).coarse_nodes == (), name
    with pytest.raises(ValueError, match="coarse_nodes must be increasing"):
        SDSSearch(coarse_nodes=(30, 10))
    with pytest.raises(ValueError, match="give one"):
        SDSSearch(coarse_nodes=(25,), node_reduction=True)
    with pytest.raises(ValueError, match="repair mode must be one of"):
        SDSRepair(mode="louder")


def test_smoothing_takes_true_false_or_a_scope_and_nothing_else(shipped_scene):
    scene = shipped_scene("paper_single_cuboid")
    setup, _ = scene_setup(scene)
    si = setup.getSpaceInformation()
    values = (True, False, "run", "path")
    scopes = [SDS(si, scene, smoothing=SDSSmoothing(scope=value)).smoothing.scope for value in values]
    assert scopes == ["path", False, "run", "path"]
    assert [SDS(si, scene, smoothing=SDSSmoothing(scope=value)).settings()["smooth"] for value in (True, "run")] == [
        "path", "run"]
    for value in (1, 0, "yes"):
        with pytest.raises(ValueError, match="smoothing scope must be False, True or one of"):
            SDSSmoothing(scope=value)


_FIRST_SOLVE = """
import sys

import numba
from ompl import base as ob

from sds_ompl import SDS, scene_setup
from sds_ompl.query import quiet_ompl
from sds_ompl.scene import constant_density_scene_document, scene_from_dict


def loaded():
    counts = {}
    for name, module in list(sys.modules.items()):
        if name.startswith("sds_ompl"):
            for attribute, value in list(vars(module).items()):
                if isinstance(value, numba.core.registry.CPUDispatcher):
                    counts[f"{name}.{attribute}"] = len(value.overloads)
    return counts


quiet_ompl()
scene = scene_from_dict(constant_density_scene_document(1, 120))  # a scene whose solve repairs
setup, checker = scene_setup(scene)
planner = SDS(setup.getSpaceInformation(), scene)
setup.setPlanner(planner)
setup.setup()
before = loaded()
setup.solve(ob.timedPlannerTerminationCondition(10.0))
assert planner.last_run.refinements_used >= 1, planner.last_run.refinements_used
after = loaded()
print(sorted(name for name, count in after.items() if count != before.get(name, 0)))
"""


def test_after_setup_the_first_solve_loads_no_compiled_kernel():
    """setup() loads every kernel a solve calls (the checker's point test, the batch segment check, the search
    and the repairs' re-check): numba reads a kernel from its disk cache at its first call, a few milliseconds
    that would otherwise fall inside the first solve's termination condition.  A fresh process, so that no
    other test has loaded them."""
    import subprocess
    import sys

    result = subprocess.run([sys.executable, "-c", _FIRST_SOLVE], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-2000:]
    assert result.stdout.strip().splitlines()[-1] == "[]"


def test_every_exit_of_a_solve_logs_one_run():
    """Issue 31's list: solved by the search, the start in the goal, the fallback's path, an approximate path and
    a termination condition that fired before the first sweep; each solve leaves one entry saying which."""
    from sds_ompl.scene import scene_from_dict

    walls = [{"type": "box", "min": [4.5, 0, 0], "max": [5.5, 7, 10]},  # a wall with a hole at y, z in [7, 9]
             {"type": "box", "min": [4.5, 9, 0], "max": [5.5, 10, 10]},
             {"type": "box", "min": [4.5, 7, 0], "max": [5.5, 9, 7]},
             {"type": "box", "min": [4.5, 7, 9], "max": [5.5, 9, 10]}]
    scene = scene_from_dict({"name": "holed_wall", "units": "m", "bounds": {"low": [0, 0, 0], "high": [10, 10, 10]},
                             "start": [1, 3, 3], "goal": [9, 3, 3], "obstacles": walls})
    setup, _ = scene_setup(scene)
    space = setup.getStateSpace()
    planner = SDS(setup.getSpaceInformation(), scene)
    setup.setPlanner(planner)
    setup.setup()  # the kernels load here, outside the fired condition below

    def solve(start, goal, seconds=5.0):
        start_state, goal_state = space.allocState(), space.allocState()
        for axis in range(3):
            start_state[axis], goal_state[axis] = float(start[axis]), float(goal[axis])
        setup.clear()
        setup.setStartAndGoalStates(start_state, goal_state)
        status = status_name(setup.solve(ob.timedPlannerTerminationCondition(seconds)))
        return status, planner.last_run.returned, planner.last_run.used_fallback

    outcomes = [
        solve([1, 3, 3], [3, 3, 3]),  # in front of the wall: the search alone
        solve([3, 3, 3], [3, 3, 3]),  # the start in the goal
        solve([1, 3, 3], [9, 3, 3]),  # through the hole: the search's path collides, the fallback's is refined
        solve([1, 3, 3], [9, 3, 3], seconds=1e-9),  # fired before the first sweep
    ]
    assert outcomes[:2] == [("exact", "search", False), ("exact", "start", False)]
    assert outcomes[2][0] == "exact" and outcomes[2][1] in ("refined", "seed") and outcomes[2][2]
    assert outcomes[3][0] in ("approximate", "timeout") and outcomes[3][1] in ("prefix", "none")
    assert [(run["returned"], run["used_fallback"]) for run in planner.run_log] == [
        (returned, fallback) for _, returned, fallback in outcomes]
