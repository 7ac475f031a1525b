"""SDS's settings in four groups, what a solve did (SDSRun), and the questions every Python planner answers."""

from dataclasses import FrozenInstanceError, replace

import numpy as np
import pytest
from conftest import SCENES
from ompl import base as ob

from sds_ompl.geometry import Box
from sds_ompl.planners import (
    IRRT,
    SDS,
    SDSEnergy,
    SDSRepair,
    SDSRun,
    SDSSearch,
    SDSSmoothing,
    make_planner,
    path_to_array,
    scene_setup,
    sds_keywords,
)
from sds_ompl.planners.sds_run import TIME_SPLIT
from sds_ompl.scene import load_scene

EXACT = ob.PlannerStatus.EXACT_SOLUTION
APPROXIMATE = ob.PlannerStatus.APPROXIMATE_SOLUTION


@pytest.fixture(scope="module")
def cuboid():
    return load_scene(SCENES / "paper_single_cuboid.yaml")


@pytest.fixture(scope="module")
def multi():
    return load_scene(SCENES / "paper_multi_obstacle.yaml")


def unit_space(dimension):
    """SpaceInformation of the unit box in ``dimension`` dimensions, without a scene."""
    space = ob.RealVectorStateSpace(dimension)
    bounds = ob.RealVectorBounds(dimension)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    return ob.SpaceInformation(space)


def solved(scene, seconds=5.0, **sds_options):
    setup, _ = scene_setup(scene)
    planner = SDS(setup.getSpaceInformation(), scene, **sds_options)
    setup.setPlanner(planner)
    status = setup.solve(ob.timedPlannerTerminationCondition(seconds))
    return setup, planner, status


# --- each group refuses a bad value where it is written ---------------------------------------------------


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"temperature": 0.0}, r"invalid energy parameter temperature = 0\.0"),
        ({"temperature": float("nan")}, "invalid energy parameter temperature"),
        ({"collision_weight": -0.1}, "invalid energy parameter collision_weight"),
        ({"nodes": 2}, "invalid energy parameter nodes = 2"),
        ({"nodes": 50.0}, "invalid energy parameter nodes"),
        ({"sphere_exponent": 4}, "invalid energy parameter sphere_exponent"),
        ({"length_scale": 0.0}, "invalid energy parameter length_scale"),
    ],
)
def test_sds_energy_refuses_bad_values(values, message):
    with pytest.raises(ValueError, match=message):
        SDSEnergy(**values)


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"step": 0.0}, "step must be > 0, got 0.0"),
        ({"step": float("inf")}, "step must be > 0"),
        ({"model_step": 0.0}, "model_step must be > 0, got 0.0"),
        ({"model_step": float("nan")}, "model_step must be > 0"),
        ({"model_step": "0.1"}, "model_step must be > 0"),
        ({"step_floor": 0.0}, "step_floor must be > 0"),
        ({"max_iterations": 0}, "max_iterations must be >= 1"),
        ({"tolerance": -1e-9}, "tolerance must be >= 0"),
        ({"node_order": "zigzag"}, "node_order must be None, 'sequential' or 'red-black', got 'zigzag'"),
        ({"coarse_nodes": (30, 10)}, r"coarse_nodes must be increasing node counts >= 3, got \(30, 10\)"),
        ({"coarse_nodes": (2,)}, "coarse_nodes must be increasing node counts >= 3"),
        ({"coarse_nodes": (25,), "node_reduction": True}, "two ways to start coarse: give one"),
        ({"cull": "yes"}, "cull must be None, True or False, got 'yes'"),
        ({"cull": 1}, "cull must be None, True or False"),
    ],
)
def test_sds_search_refuses_bad_values(values, message):
    with pytest.raises(ValueError, match=message):
        SDSSearch(**values)


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"refinements": -1}, "refinements must be an integer >= 0, got -1"),
        ({"refinements": 1.5}, "refinements must be an integer >= 0, got 1.5"),
        ({"refinements": True}, "refinements must be an integer >= 0, got True"),
        ({"mode": "louder"}, r"repair mode must be one of \('weight', 'step'\), got 'louder'"),
    ],
)
def test_sds_repair_refuses_bad_values(values, message):
    with pytest.raises(ValueError, match=message):
        SDSRepair(**values)


@pytest.mark.parametrize("scope", [1, 0, "yes", None])
def test_sds_smoothing_refuses_anything_but_true_false_or_a_scope(scope):
    with pytest.raises(ValueError, match="smoothing scope must be False, True or one of"):
        SDSSmoothing(scope=scope)


def test_the_groups_keep_what_they_were_given_in_one_form_and_are_frozen():
    assert SDSSmoothing(scope=True).scope == "path" and SDSSmoothing(scope=False).scope is False
    assert SDSSmoothing(scope="run", simplify_seed=1).simplify_seed is True
    assert SDSSearch(coarse_nodes=[10, 30]).coarse_nodes == (10, 30)  # a list becomes a tuple
    assert SDSEnergy(temperature=0.3).overrides() == {"temperature": 0.3}
    assert SDSEnergy().overrides() == {}
    with pytest.raises(FrozenInstanceError):
        SDSSearch().step = 0.5
    with pytest.raises(ValueError, match="model_step must be > 0"):
        replace(SDSSearch(), model_step=-1.0)  # a replaced group is checked again


def test_smoothing_needs_obstacles_in_three_dimensions(cuboid):
    with pytest.raises(ValueError, match="smoothing needs obstacles in 3-D"):
        SDS(unit_space(3), smoothing=SDSSmoothing(scope=True))  # no obstacles
    with pytest.raises(ValueError, match="smoothing needs obstacles in 3-D"):
        SDS(unit_space(2), obstacles=[Box(center=(0.5, 0.5), size=(0.2, 0.2))], smoothing=SDSSmoothing(scope="run"))
    planner = SDS(unit_space(3))
    with pytest.raises(ValueError, match="smoothing needs obstacles in 3-D"):
        planner.smoothing = SDSSmoothing(scope="path")  # when assigned, too
    assert planner.smoothing == SDSSmoothing()  # the refused group changed nothing
    planner.smoothing = SDSSmoothing(simplify_seed=True)  # no smoothing pass: nothing needed
    setup, _ = scene_setup(cuboid)
    assert SDS(setup.getSpaceInformation(), cuboid, smoothing=SDSSmoothing(scope=True)).settings()["smooth"] == "path"


@pytest.mark.parametrize(
    ("group", "value"),
    [("energy", {"temperature": 0.3}), ("search", SDSEnergy()), ("repair", "weight"), ("smoothing", True)],
)
def test_a_group_of_the_wrong_type_is_refused(group, value):
    planner = SDS(unit_space(3))
    with pytest.raises(TypeError, match=f"{group} must be an SDS"):
        setattr(planner, group, value)


# --- sds_keywords: the flat names of the command line and the registry --------------------------------------


def test_sds_keywords_maps_flat_names_to_their_groups_and_passes_the_others_through():
    keywords = sds_keywords(
        temperature=0.3, nodes=60, step=0.01, variable_step=True, cull=False, refinements=0, repair="step",
        smooth=True, simplify_seed=True, fallback_planner=None, name="mine",
    )
    assert keywords == {
        "energy": SDSEnergy(temperature=0.3, nodes=60),
        "search": SDSSearch(step=0.01, variable_step=True, cull=False),
        "repair": SDSRepair(refinements=0, mode="step"),
        "smoothing": SDSSmoothing(scope="path", simplify_seed=True),
        "fallback_planner": None, "name": "mine",
    }
    assert sds_keywords(model_step=0.01) == {"search": SDSSearch(model_step=0.01)}  # only the groups changed
    assert sds_keywords() == {}
    assert sds_keywords(nodez=3) == {"nodez": 3}  # a misspelt name is passed through, and SDS refuses it
    with pytest.raises(TypeError, match="nodez"):
        SDS(unit_space(3), **sds_keywords(nodez=3))


def test_sds_keywords_starts_from_a_base_without_changing_it():
    base = {"search": SDSSearch(variable_step=True), "repair": SDSRepair(refinements=2), "name": "base"}
    keywords = sds_keywords(base, step=0.05, repair="step", name="mine")
    assert keywords == {
        "search": SDSSearch(variable_step=True, step=0.05),  # the base's group, with the flat setting replaced
        "repair": SDSRepair(refinements=2, mode="step"),
        "name": "mine",
    }
    assert base == {"search": SDSSearch(variable_step=True), "repair": SDSRepair(refinements=2), "name": "base"}
    assert sds_keywords({"energy": None}, nodes=40) == {"energy": SDSEnergy(nodes=40)}  # None: the group's defaults
    assert sds_keywords(base) == base and sds_keywords(base) is not base


def test_sds_keywords_checks_the_values_where_they_are_turned_into_groups():
    with pytest.raises(ValueError, match="model_step must be > 0"):
        sds_keywords(model_step=0.0)
    with pytest.raises(ValueError, match="repair mode must be one of"):
        sds_keywords(repair="louder")
    with pytest.raises(ValueError, match="smoothing scope must be"):
        sds_keywords(smooth="yes")


def test_the_registrys_paper_scheme_is_the_planner_written_with_the_groups(multi):
    setup, _ = scene_setup(multi)
    si = setup.getSpaceInformation()
    written = SDS(si, multi, search=SDSSearch(variable_step=True, coarse_nodes=(), cull=False),
                  repair=SDSRepair(refinements=0), fallback_planner=None, name="sds-var")
    assert written.settings() == make_planner("sds-var", si, multi).settings()
    flat = SDS(si, multi, **sds_keywords(variable_step=True, coarse_nodes=(), cull=False, refinements=0,
                                         fallback_planner=None))
    assert flat.settings() == written.settings()


def test_without_a_scene_the_length_scale_is_a_tenth_of_the_largest_extent():
    planner = SDS(unit_space(3))
    assert planner.energy_params.length_scale == pytest.approx(0.1)
    assert planner.step == pytest.approx(0.01)  # the paper's model step 0.1, in state units
    planner.energy = SDSEnergy(length_scale=2.0)
    assert planner.step == pytest.approx(0.2)
    planner.search = SDSSearch(step=0.05)  # a step in state units is taken as it is
    assert planner.step == 0.05 and planner.search_options.step == 0.05 and planner.settings()["step"] == 0.05


# --- what a solve did: SDSRun ----------------------------------------------------------------------------


def test_an_empty_run_says_none_of_everything():
    run = SDSRun()
    assert (run.returned, run.path, run.results, run.used_fallback) == ("none", None, [], False)
    assert run.result is None and run.iterations is None and run.refinements_used is None
    assert run.initial_energy is None and run.energy_history is None and run.final_energy is None
    assert run.time_split == dict.fromkeys(TIME_SPLIT, 0.0)


def test_a_single_search_run(multi):
    # the paper's variable-step scheme on the three obstacles: one search, one phase, exact (Table 3)
    setup, planner, status = solved(
        multi, search=SDSSearch(variable_step=True, coarse_nodes=()), repair=SDSRepair(refinements=0),
        fallback_planner=None,
    )
    assert status.getStatus() == EXACT
    run = planner.last_run
    (result,) = run.results
    assert run.result is result and run.returned == "search" and not run.used_fallback
    assert run.refinements_used == 0 and run.invalid_segments == [] and run.seed_path is None
    np.testing.assert_array_equal(run.path, path_to_array(setup.getSolutionPath()))
    np.testing.assert_array_equal(run.path, result.path)
    assert planner.iterations == run.iterations == result.iterations >= 1
    assert len(run.energy_history) == run.iterations + 1  # the straight line's row, then one per sweep
    np.testing.assert_array_equal(run.energy_history, result.total_energy)
    assert run.initial_energy == run.energy_history[0] == pytest.approx(10.815, abs=0.01)
    assert run.final_energy == pytest.approx(run.energy_history[-1], rel=1e-12)
    assert run.final_energy == pytest.approx(multi.energy().evaluate(run.path).total_energy, rel=1e-10)
    assert run.unsmoothed_path is None and run.time_split["repairs"] == run.time_split["fallback"] == 0.0


def test_a_repaired_run_adds_up_its_searches(cuboid):
    # the default on the single cuboid: a coarse level and the full count, which collides, then a weight repair
    setup, planner, status = solved(cuboid)
    assert status.getStatus() == EXACT
    run = planner.last_run
    results = run.results
    assert len(results) >= 2 and run.refinements_used == len(results) - 1 and run.result is results[-1]
    assert run.returned == "search" and not run.used_fallback
    assert planner.iterations == run.iterations == sum(result.iterations for result in results)
    rows = [len(result.total_energy) for result in results]
    assert len(run.energy_history) == rows[0] + sum(count - 1 for count in rows[1:])  # each start row once
    assert run.energy_history[0] == results[0].total_energy[0]
    assert run.energy_history[-1] == results[-1].total_energy[-1]
    assert run.initial_energy == results[0].initial_energy == pytest.approx(13.18, abs=0.01)
    assert run.final_energy == pytest.approx(cuboid.energy().evaluate(run.path).total_energy, rel=1e-10)
    assert set(run.time_split) == set(TIME_SPLIT) and all(seconds >= 0 for seconds in run.time_split.values())
    parts = run.time_split["search"] + run.time_split["repairs"] + run.time_split["checks"]
    assert run.time_split["repairs"] > 0 and parts <= run.time_split["total"]
    log = planner.run_log[-1]
    assert log == run.summary()
    assert (log["iterations"], log["refinements"], log["nodes"]) == (run.iterations, run.refinements_used, 100)
    assert log["total_energy"] == run.final_energy and log["invalid_segments"] == 0


def test_the_run_is_replaced_by_each_solve_and_forgotten_by_clear(cuboid):
    setup, planner, status = solved(cuboid)
    first = planner.last_run
    setup.solve(ob.timedPlannerTerminationCondition(5.0))
    assert planner.last_run is not first and len(planner.run_log) == 2
    np.testing.assert_array_equal(planner.last_run.path, first.path)  # deterministic
    planner.clear()
    assert planner.last_run is None and planner.iterations is None
    assert len(planner.run_log) == 2  # kept across clear()


def test_replacing_the_search_between_solves_changes_the_next_solves_step(multi):
    setup, planner, status = solved(
        multi, search=SDSSearch(coarse_nodes=()), repair=SDSRepair(refinements=0), fallback_planner=None,
    )
    assert planner.step == 0.1  # the paper's step, in the paper's units (length scale 1)
    np.testing.assert_array_equal(np.unique(planner.last_run.result.step), [0.1])
    first_path = planner.last_run.result.path
    planner.search = replace(planner.search, step=0.05)
    assert planner.step == 0.05 and planner.settings()["step"] == 0.05
    setup.clear()
    setup.solve(ob.timedPlannerTerminationCondition(5.0))
    np.testing.assert_array_equal(np.unique(planner.last_run.result.step), [0.05])  # every sweep moved by 0.05
    assert not np.array_equal(planner.last_run.result.path, first_path)
    assert planner.search == SDSSearch(step=0.05, coarse_nodes=())


# --- the PythonPlanner questions (what a benchmark asks every Python planner) --------------------------------


def test_sds_answers_the_python_planner_questions(cuboid):
    setup, _ = scene_setup(cuboid)
    si = setup.getSpaceInformation()
    planner = SDS(si, cuboid)
    assert planner.iterations is None and planner.graph_size() == (0, 0) and planner.run_report() == {}
    setup.setPlanner(planner)
    assert setup.solve(ob.timedPlannerTerminationCondition(5.0)).getStatus() == EXACT
    path = path_to_array(setup.getSolutionPath())
    assert planner.graph_size() == (len(path), len(path) - 1) == (100, 99)
    data = planner.planner_data(ob.PlannerData(si))
    assert planner.graph_size() == (data.numVertices(), data.numEdges())
    run = planner.last_run
    assert planner.iterations == run.iterations
    assert planner.run_report() == {"returned": "search", "fallback": False, "initial_energy": run.initial_energy,
                                    "final_energy": run.final_energy}
    assert planner.scoring_params(cuboid) is planner.energy_params
    assert planner.reseed(7) is None  # SDS is deterministic: nothing to seed


def test_an_approximate_sds_run_is_a_shorter_chain(cuboid):
    setup, planner, status = solved(cuboid, repair=SDSRepair(refinements=0), fallback_planner=None)
    assert status.getStatus() == APPROXIMATE
    path = path_to_array(setup.getSolutionPath())
    assert planner.graph_size() == (len(path), len(path) - 1) and len(path) < 100
    assert planner.run_report()["returned"] == "prefix"


def test_irrt_answers_the_python_planner_questions(multi):
    setup, _ = scene_setup(multi)
    planner = IRRT(setup.getSpaceInformation())
    setup.setPlanner(planner)
    sizes = []
    for _ in range(2):
        setup.clear()
        planner.reseed(11)
        assert planner.seed == 11
        assert setup.solve(ob.timedPlannerTerminationCondition(10.0)).getStatus() == EXACT
        sizes.append(planner.iterations)
    assert sizes[0] == sizes[1] == planner.vertices == len(planner.tree.positions) >= 2
    assert planner.graph_size() is None and planner.run_report() == {}  # the defaults: OMPL's planner data
    assert planner.scoring_params(multi) == multi.energy_params()
