"""The RV-2F-D model: kinematics by hand and by pinocchio from the URDF, IK round trips, the path check."""

import json
import math
import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest
from conftest import SCENES
from hypothesis import given, settings
from hypothesis import strategies as st

from sds_ompl.robots import POINTING_DOWN, RV2F, check_path, check_scene_path, link_clearances
from sds_ompl.scene import load_scene

ROBOT = RV2F()


def chain_by_hand(q):
    """The maker's chain written out: translate to each joint's origin, rotate about its axis."""

    def rotation(axis, angle):
        c, s = math.cos(angle), math.sin(angle)
        return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) if axis == "z" else np.array([[c, 0, s], [0, 1, 0],
                                                                                        [-s, 0, c]])

    origins = [(0, 0, 0), (0, 0, 295), (0, 0, 230), (-50, 0, 0), (0, 0, 270), (0, 0, 70)]
    axes = "zyyzyz"
    pose = np.eye(4)
    for origin, axis, angle in zip(origins, axes, q):
        step = np.eye(4)
        step[:3, :3], step[:3, 3] = rotation(axis, angle), origin
        pose = pose @ step
    return pose


def test_zero_pose_points_straight_up():
    pose = ROBOT.fk(np.zeros(6))
    np.testing.assert_allclose(pose[:3, 3], [-50.0, 0.0, 865.0])  # 295 + 230 + 270 + 70 up, 50 back
    np.testing.assert_allclose(pose[:3, :3], np.eye(3), atol=1e-15)


def test_j2_at_90_degrees_lays_the_arm_forward():
    # J2 tips everything above it forward: the upper arm (230) along +x; the forearm's (-50, 270 + 70)
    # becomes (+340, +50).
    pose = ROBOT.fk([0, math.pi / 2, 0, 0, 0, 0])
    np.testing.assert_allclose(pose[:3, 3], [570.0, 0.0, 345.0], atol=1e-12)
    np.testing.assert_allclose(pose[:3, 2], [1.0, 0.0, 0.0], atol=1e-15)


def random_configurations(count, seed):
    return np.random.default_rng(seed).uniform(ROBOT.lower, ROBOT.upper, (count, 6))


def test_fk_is_the_chain_and_vectorised():
    q = random_configurations(50, 3)
    poses = ROBOT.fk(q)
    assert poses.shape == (50, 4, 4)
    for angles, pose in zip(q, poses):
        np.testing.assert_allclose(pose, chain_by_hand(angles), atol=1e-9)


def test_fk_agrees_with_pinocchio_from_the_urdf():
    pinocchio = pytest.importorskip("pinocchio")
    model = pinocchio.buildModelFromXML(ROBOT.urdf())
    data = model.createData()
    assert model.nq == 6
    for q in random_configurations(200, 5):
        pinocchio.forwardKinematics(model, data, q)
        flange = data.oMi[6]
        pose = ROBOT.fk(q)
        np.testing.assert_allclose(flange.rotation, pose[:3, :3], atol=1e-12)
        np.testing.assert_allclose(1000.0 * flange.translation, pose[:3, 3], atol=1e-9)  # URDF in metres


def test_the_urdf_holds_the_models_ranges_speeds_and_origins():
    root = ElementTree.fromstring(ROBOT.urdf())
    joints = [joint for joint in root.findall("joint") if joint.get("type") == "revolute"]
    assert [joint.get("name") for joint in joints] == [f"rv2fr_joint_{k}" for k in range(1, 7)]
    for joint, model in zip(joints, ROBOT.joints):
        limit = joint.find("limit")
        assert float(limit.get("lower")) == pytest.approx(model.lower)
        assert float(limit.get("upper")) == pytest.approx(model.upper)
        assert float(limit.get("velocity")) == pytest.approx(model.max_speed)
        origin = [1000.0 * float(value) for value in joint.find("origin").get("xyz").split()]
        np.testing.assert_allclose(origin, model.origin)
        axis = [float(value) for value in joint.find("axis").get("xyz").split()]
        assert axis == ([0, 0, 1] if model.axis == "z" else [0, 1, 0])


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=6, max_size=6))
def test_ik_of_fk_contains_q(fractions):
    q = ROBOT.lower + np.array(fractions) * (ROBOT.upper - ROBOT.lower)
    pose = ROBOT.fk(q)
    solutions = ROBOT.ik(pose)
    if abs(math.sin(q[4])) < 1e-6:
        # A wrist singularity: J4 and J6 are aligned and only their sum is fixed; the solution keeps J1-J3, J5.
        assert any(np.max(np.abs(solution[[0, 1, 2, 4]] - q[[0, 1, 2, 4]])) < 1e-6 for solution in solutions)
    else:
        assert any(np.max(np.abs(solution - q)) < 1e-6 for solution in solutions)
    for solution in solutions:
        assert ROBOT.within_limits(solution)
        np.testing.assert_allclose(ROBOT.fk(solution), pose, atol=1e-6)


def test_out_of_reach_has_no_solution_and_the_command_says_so(capsys):
    from sds_ompl.cli import main

    pose = np.eye(4)
    pose[:3, :3], pose[:3, 3] = POINTING_DOWN, [900.0, 0.0, 300.0]  # the wrist reaches 505 mm from J2
    assert ROBOT.ik(pose) == [] and ROBOT.ik(pose, within_limits=False) == []
    assert main(["arm", "ik", "900", "0", "300"]) == 2
    assert capsys.readouterr().err.strip() == (
        "sds-ompl: error: position: [900, 0, 300] mm with the default orientation, the tool pointing down (--quaternion W X "
        "Y Z gives another): out of the arm's reach"
    )


def test_arm_check_refuses_a_path_file_with_the_wrong_columns(tmp_path, capsys):
    from sds_ompl.cli import main

    (tmp_path / "bad.csv").write_text("q1,q2,q3\n0,0,0\n1,1,1\n")
    assert main(["arm", "check", str(SCENES / "paper_rv2f_cylinder.yaml"), str(tmp_path / "bad.csv")]) == 2
    assert "header: must be x,y,z, got q1,q2,q3" in capsys.readouterr().err


def test_within_limits():
    assert ROBOT.within_limits(np.zeros(6))
    assert not ROBOT.within_limits([0, 0, -0.1, 0, 0, 0])  # J3 starts at 0
    assert ROBOT.within_limits(np.radians([240, 120, 160, 200, 120, 360]))


# --- the Section 4 scene ----------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def arm_scene():
    return load_scene(SCENES / "paper_rv2f_cylinder.yaml")


def test_the_sds_path_passes_the_check(arm_scene):
    from sds_ompl.query import plan

    report = plan(arm_scene, "sds")
    check = check_scene_path(arm_scene, report["path"])
    assert check.feasible, check.reason
    assert check.min_link_clearance > 0 and check.traversal_time_s > 0
    assert check.max_joint_step_rad < 0.2
    tool = arm_scene.robot["tool"]
    for q, point in zip(check.joints, check.points):  # the flange holds the tool point, pointing down
        pose = ROBOT.fk(q)
        np.testing.assert_allclose(pose[:3, :3], POINTING_DOWN, atol=1e-9)
        np.testing.assert_allclose(pose[:3, 3] + pose[:3, :3] @ tool, point, atol=1e-6)
    speeds = np.abs(np.diff(check.joints, axis=0)) / np.diff(check.times)[:, None]
    assert np.all(speeds <= ROBOT.max_speed * (1 + 1e-9))  # the shortest time keeps every joint at its limit


def test_a_straight_path_through_the_cylinder_fails_with_its_arc_length(arm_scene):
    check = check_scene_path(arm_scene, [[150, -50, 170], [350, 150, 170]])  # through the cylinder's middle
    assert not check.feasible and check.link_collision
    assert 0 < check.first_failure_at < 283
    assert "collides" in check.reason


def test_a_goal_800_mm_away_is_unreachable(arm_scene):
    check = check_scene_path(arm_scene, [[150, -50, 170], [150, -850, 170]])
    assert not check.feasible and not check.reachable
    assert check.first_failure_at is not None


def test_a_path_over_the_base_axis_forces_a_branch_flip_and_says_so():
    # The wrist centre crosses the J1 axis at arc length 100; the branch followed so far leans back past it
    # until J5 leaves its range, and the nearest solution inside the ranges has J1 half a turn away.
    check = check_path(ROBOT, [], [[100.0, 0.0, 400.0], [-100.0, 0.0, 400.0]], tool=(0, 0, 0))
    assert not check.feasible
    assert check.max_joint_step_rad == pytest.approx(math.pi, abs=0.1)
    assert "leaves the range of J5" in check.reason and "3.142 rad away, J1" in check.reason
    assert 100.0 <= check.first_failure_at <= 150.0


def test_a_quaternion_orientation_is_accepted():
    check = check_path(ROBOT, [], [[300.0, 0.0, 300.0], [300.0, 0.0, 310.0]], orientation=[0.0, 1.0, 0.0, 0.0])
    assert check.feasible  # a quaternion orientation (half a turn about x: pointing down) is accepted


def test_bad_orientations_and_poses_are_refused():
    with pytest.raises(ValueError, match="rotation matrix or a unit quaternion"):
        check_path(ROBOT, [], [[300.0, 0.0, 300.0]], orientation=2 * np.eye(3))
    with pytest.raises(ValueError, match="orientation must be a unit quaternion .* its norm is 2"):
        check_path(ROBOT, [], [[300.0, 0.0, 300.0]], orientation=[0.0, 2.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"finite \(4, 4\)"):
        ROBOT.ik(np.eye(3))
    with pytest.raises(ValueError, match="not a rotation matrix"):
        ROBOT.ik(np.diag([2.0, 1.0, 1.0, 1.0]))


def test_the_tool_is_checked_against_the_obstacles(arm_scene):
    # The tool point itself runs through the cylinder while the links stay above it.
    check = check_scene_path(arm_scene, [[150, -50, 170], [350, 150, 370]])
    assert not check.feasible and check.link_collision
    assert check.reason.startswith("the tool collides")


def test_arm_check_command_writes_the_trajectory(tmp_path, arm_scene):
    from sds_ompl.cli import main

    path = tmp_path / "path.csv"
    path.write_text("x,y,z\n150,-50,170\n150,-50,260\n350,150,370\n")
    trajectory = tmp_path / "trajectory.csv"
    status = main(["arm", "check", str(SCENES / "paper_rv2f_cylinder.yaml"), str(path), "--trajectory",
                   str(trajectory), "--json"])
    lines = trajectory.read_text().splitlines()
    assert lines[0] == "t,q1,q2,q3,q4,q5,q6,v1,v2,v3,v4,v5,v6" and len(lines) > 100
    assert status == 0  # the arm can follow this path (test_the_zero_pose_and_the_section_4_path_...)


def test_plan_check_arm_json(capsys):
    from sds_ompl.cli import main

    assert main(["plan", str(SCENES / "paper_rv2f_cylinder.yaml"), "--check-arm", "--json"]) == 0
    arm = json.loads(capsys.readouterr().out)["arm"]
    assert arm["feasible"] is True and arm["min_link_clearance"] > 0 and arm["traversal_time_s"] > 0
    assert {"reachable", "within_limits", "max_joint_step_rad", "link_collision", "first_failure_at"} <= set(arm)


def test_a_robot_block_naming_an_unknown_model_is_refused(tmp_path):
    from sds_ompl.cli import main

    text = (SCENES / "paper_rv2f_cylinder.yaml").read_text().replace("model: rv2f", "model: ur5")
    (tmp_path / "bad.yaml").write_text(text)
    assert main(["scene", "check", str(tmp_path / "bad.yaml")]) == 2


def test_benchmark_rows_carry_the_arm_check(tmp_path):
    from sds_ompl.bench import Campaign, run_campaign

    campaign = Campaign(scenes=[str(SCENES / "paper_rv2f_cylinder.yaml"), str(SCENES / "paper_single_cuboid.yaml")],
                        planners=["sds", "rrtconnect"], runs=1, time_limit=2.0, simplify=False)
    runs, _ = run_campaign(campaign, tmp_path, show_progress=False, plots=False, log=lambda line: None)
    arm = runs[runs["scene"] == "paper_rv2f_cylinder"].set_index("planner")
    assert arm.loc["sds", "arm_feasible"] and arm.loc["sds", "arm_min_clearance"] > 0  # deterministic
    assert arm["arm_feasible"].notna().all() and arm["arm_min_clearance"].notna().all()
    assert runs[runs["scene"] == "paper_single_cuboid"]["arm_feasible"].isna().all()  # no robot block


def test_the_joint_space_checker_agrees_with_the_link_capsule_distances(arm_scene):
    from sds_ompl.robots.joint_space import joint_space_setup

    setup, checker = joint_space_setup(ROBOT, arm_scene, np.zeros(6), np.zeros(6))
    si = setup.getSpaceInformation()
    state = si.allocState()
    agreed = 0
    for q in random_configurations(300, 13):
        for joint in range(6):
            state[joint] = float(q[joint])
        distances = link_clearances(ROBOT, arm_scene, q)
        assert checker.isValid(state) == bool(distances.min() > 0)
        assert checker.clearance(state) == pytest.approx(distances.min())
        agreed += 1
    assert agreed == 300


def test_sds_plans_in_the_joint_space(shipped_scene):
    from ompl import base as ob

    from sds_ompl.planners import SDS, path_to_array
    from sds_ompl.robots.joint_space import arm_clearance_fn, joint_space_setup

    scene = shipped_scene("paper_rv2f_cylinder")
    start, goal = np.radians([-18.4, -12.5, 153.8, 0.0, 38.7, 161.6]), np.radians([23.2, 28.4, 63.1, 0.0, 88.5, 203.2])
    setup, checker = joint_space_setup(ROBOT, scene, start, goal)
    si = setup.getSpaceInformation()
    planner = SDS(si, clearance_fn=arm_clearance_fn(ROBOT, scene))
    assert len(planner.settings()) and planner.dimension == 6
    setup.setPlanner(planner)
    assert setup.solve(ob.timedPlannerTerminationCondition(10.0)).getStatus() == ob.PlannerStatus.EXACT_SOLUTION
    path = path_to_array(setup.getSolutionPath(), 6)
    np.testing.assert_allclose(path[[0, -1]], [start, goal])
    samples = np.concatenate([np.linspace(a, b, 20) for a, b in zip(path[:-1], path[1:])])
    assert ROBOT.within_limits(samples).all()
    assert link_clearances(ROBOT, scene, samples).min() > 0


def test_melfa_program_and_pictures_of_a_checked_path(tmp_path, arm_scene):
    from sds_ompl.query import plan
    from sds_ompl.robots.melfa import melfa_program, rotation_to_abc
    from sds_ompl.robots.pictures import animate_arm, draw_arm_poses

    check = check_scene_path(arm_scene, plan(arm_scene, "sds")["path"])
    program = melfa_program(ROBOT, check, tool=arm_scene.robot["tool"], every=10).splitlines()
    assert "TOOL (+0.000,+0.000,+100.000,+0.000,+0.000,+0.000)" in program and "MOV J1" in program
    positions = [line for line in program if line.startswith("P")]
    moves = [line for line in program if line.startswith("MVS P")]
    assert len(positions) == len(moves) >= 3 and program[program.index("END") - 1] == moves[-1]
    assert positions[-1].startswith(f"P{len(positions)} = (+350.000,+150.000,+370.000,")
    speed = int(next(line for line in program if line.startswith("SPD ")).split()[1])
    tool_steps = np.linalg.norm(np.diff(check.points, axis=0), axis=1)
    joint_speeds = speed * np.abs(np.diff(check.joints, axis=0)) / tool_steps[:, None]
    assert np.all(joint_speeds <= ROBOT.max_speed)  # at SPD no segment's joints exceed their maximum speed
    assert rotation_to_abc(POINTING_DOWN) == pytest.approx((180.0, 0.0, 0.0), abs=1e-9)
    with pytest.raises(ValueError, match="not feasible"):
        melfa_program(ROBOT, check_path(ROBOT, arm_scene, [[150, -50, 170], [350, 150, 170]]))
    png = draw_arm_poses(ROBOT, arm_scene, check, tmp_path / "arm.png")
    gif = animate_arm(ROBOT, arm_scene, check, tmp_path / "arm.gif", frames=4)
    assert png.read_bytes()[:4] == b"\x89PNG" and gif.read_bytes()[:3] == b"GIF"


# --- time the arm can keep, and a program that matches its check --------------------------------------------


def motion_limits(timed, step=5e-4):
    """(velocity / limit, acceleration / limit) at their largest over the motion sampled every ``step`` s, by
    finite differences (the second over the mean of the two intervals)."""
    t, q = timed.sample(step)
    velocities = np.diff(q, axis=0) / np.diff(t)[:, None]
    accelerations = np.diff(velocities, axis=0) / (0.5 * (np.diff(t)[:-1] + np.diff(t)[1:]))[:, None]
    limits = ROBOT.limits
    return (np.abs(velocities) / limits.max_velocity).max(), (np.abs(accelerations) / limits.max_acceleration).max()


def test_the_maker_s_limits_are_read_from_its_file():
    limits = ROBOT.limits  # joint_limits.yaml of the maker's description (rad/s, rad/s^2)
    np.testing.assert_allclose(limits.max_velocity, np.radians([300, 150, 300, 450, 450, 720]))
    np.testing.assert_allclose(limits.max_acceleration, [117.67, 58.95, 117.67, 175.5, 175.5, 282.6])


@pytest.mark.parametrize("angle", [0.05, 1.0, 3.0])
def test_a_j1_move_takes_the_rest_to_rest_minimum(angle):
    from sds_ompl.robots.timing import timed_path

    joints = np.zeros((201, 6))
    joints[:, 0] = np.linspace(0.0, angle, 201)
    v, a = np.radians(300), 117.67
    # by hand: a triangle profile below v^2 / a = 0.233 rad, else a trapezoid
    minimum = 2 * np.sqrt(angle / a) if angle <= v * v / a else angle / v + v / a
    timed = timed_path(joints)
    assert minimum <= timed.duration <= 1.03 * minimum  # 2 % of each limit kept in reserve
    velocity, acceleration = motion_limits(timed)
    assert velocity <= 1.0 and acceleration <= 1.0


def test_closely_spaced_samples_do_not_make_the_motion_faster_than_rest_to_rest():
    from sds_ompl.robots.timing import rest_to_rest_time, timed_path

    joints = np.zeros((7, 6))
    joints[:, 0] = [0.0, 0.001, 0.002, 0.3, 0.301, 0.302, 0.303]  # a new-user trial's case
    timed = timed_path(joints)
    assert timed.duration >= rest_to_rest_time(joints[-1] - joints[0])
    assert max(motion_limits(timed)) <= 1.0


def test_a_checked_trajectory_keeps_every_velocity_and_acceleration_limit(tmp_path, arm_scene):
    from sds_ompl.cli import main
    from sds_ompl.query import plan
    from sds_ompl.robots.timing import rest_to_rest_time, timed_path

    path = tmp_path / "path.csv"
    path.write_text("x,y,z\n" + "\n".join(",".join(map(repr, point)) for point in plan(arm_scene, "sds")["path"]))
    trajectory = tmp_path / "trajectory.csv"
    assert main(["arm", "check", str(SCENES / "paper_rv2f_cylinder.yaml"), str(path), "--trajectory",
                 str(trajectory)]) == 0
    table = np.loadtxt(trajectory, delimiter=",", skiprows=1)
    times, joints, velocities = table[:, 0], table[:, 1:7], table[:, 7:13]
    assert np.all(np.diff(times) >= 0) and np.all(np.abs(velocities) <= ROBOT.limits.max_velocity)
    np.testing.assert_array_equal(velocities[[0, -1]], 0.0)  # rest to rest
    assert times[-1] >= rest_to_rest_time(joints[-1] - joints[0])
    velocity, acceleration = motion_limits(timed_path(joints))  # the motion between the samples too
    assert velocity <= 1.0 and acceleration <= 1.0


def test_the_300_mm_line_takes_at_least_what_j1_needs():
    from sds_ompl.robots.timing import rest_to_rest_time

    check = check_path(ROBOT, [], [[250, -150, 250], [250, 150, 250]], tool=[0.0, 0.0, 100.0])
    assert check.feasible, check.reason
    j1 = abs(check.joints[-1, 0] - check.joints[0, 0])
    assert check.traversal_time_s >= rest_to_rest_time([j1, 0, 0, 0, 0, 0]) > 0.2


def test_arm_melfa_writes_the_checked_tool_and_nothing_for_an_infeasible_path(tmp_path, capsys):
    from sds_ompl.cli import main

    scene = str(SCENES / "paper_rv2f_cylinder.yaml")
    good, bad = tmp_path / "good.csv", tmp_path / "bad.csv"
    good.write_text("x,y,z\n150,-50,170\n150,-50,260\n350,150,370\n")
    bad.write_text("x,y,z\n150,-50,170\n350,150,170\n")  # straight through the cylinder
    program = tmp_path / "good.prg"
    assert main(["arm", "melfa", scene, str(good), "--out", str(program)]) == 0
    lines = program.read_text().splitlines()
    assert "TOOL (+0.000,+0.000,+100.000,+0.000,+0.000,+0.000)" in lines  # the scene's 100 mm tool, as checked
    angles = np.array([[float(value) for value in line.split("=")[1].split(")")[0].strip(" (").split(",")[3:]]
                       for line in lines if line.startswith("P")])
    assert np.abs(np.diff(angles, axis=0)).max() < 180.0  # no flip between +180 and -180
    assert main(["arm", "melfa", scene, str(bad), "--out", str(tmp_path / "bad.prg")]) == 3
    assert not (tmp_path / "bad.prg").exists() and "no program written" in capsys.readouterr().err


def test_a_program_for_another_tool_than_the_checked_one_is_refused(arm_scene):
    from sds_ompl.robots.melfa import melfa_program

    check = check_scene_path(arm_scene, [[150, -50, 170], [150, -50, 260], [350, 150, 370]])
    with pytest.raises(ValueError, match=r"checked with the tool \[0, 0, 100\] mm, not \[0, 0, 0\]"):
        melfa_program(ROBOT, check, tool=[0.0, 0.0, 0.0])


# --- self-collision: the link pairs the maker's SRDF does not call never-colliding ------------------------------


def test_the_srdf_leaves_seven_link_pairs_and_the_tool_against_five_links():
    from sds_ompl.robots.rv2f import NEVER_COLLIDING

    assert len(NEVER_COLLIDING) == 14 and frozenset(("upper_arm", "wrist")) in NEVER_COLLIDING
    assert ROBOT.self_collision_pairs() == [  # the 21 pairs of seven links less the SRDF's 14
        ("base", "elbow"), ("base", "forearm"), ("base", "wrist"), ("base", "hand_flange"),
        ("shoulder", "forearm"), ("shoulder", "wrist"), ("shoulder", "hand_flange")]
    assert [pair for pair in ROBOT.self_collision_pairs(tool=True) if "tool" in pair] == [
        ("base", "tool"), ("shoulder", "tool"), ("upper_arm", "tool"), ("elbow", "tool"), ("forearm", "tool")]


def test_a_pose_folding_the_forearm_into_the_base_fails_with_the_pair_named():
    pinocchio = pytest.importorskip("pinocchio")
    import coal

    folded = np.radians([0.0, 110.0, 140.0, 0.0, -120.0, 0.0])  # inside every range
    assert ROBOT.within_limits(folded)
    pose = ROBOT.fk(folded)
    check = check_path(ROBOT, [], [pose[:3, 3]], orientation=pose[:3, :3], start_q=folded)
    np.testing.assert_allclose(check.joints[0], folded, atol=1e-9)
    assert not check.feasible and check.self_collision and check.min_self_clearance < 0
    assert "self-collision: the forearm meets the base" in check.reason
    # independently: pinocchio poses the maker's full meshes, and coal finds them touching
    path = RV2F.urdf_path()
    model = pinocchio.buildModelFromUrdf(str(path))
    geometry = pinocchio.buildGeomFromUrdf(model, str(path), pinocchio.GeometryType.COLLISION,
                                           package_dirs=[str(path.parent)])
    data, geometry_data = model.createData(), geometry.createData()
    pinocchio.updateGeometryPlacements(model, data, geometry, geometry_data, folded)
    index = {obj.name.removeprefix("rv2fr_").rsplit("_", 1)[0]: k for k, obj in enumerate(geometry.geometryObjects)}
    base, forearm = index["base"], index["forearm"]
    result = coal.CollisionResult()
    touching = coal.collide(geometry.geometryObjects[base].geometry,
                            coal.Transform3s(geometry_data.oMg[base].rotation, geometry_data.oMg[base].translation),
                            geometry.geometryObjects[forearm].geometry,
                            coal.Transform3s(geometry_data.oMg[forearm].rotation,
                                             geometry_data.oMg[forearm].translation),
                            coal.CollisionRequest(), result)
    assert touching


def test_the_zero_pose_and_the_section_4_path_are_free_of_self_collision(arm_scene):
    assert ROBOT.self_clearances(np.zeros(6)).min() > 100.0
    check = check_scene_path(arm_scene, [[150, -50, 170], [150, -50, 260], [350, 150, 370]])
    assert check.feasible and not check.self_collision and check.min_self_clearance > 0


def test_the_stop_at_every_sample_fallback_keeps_the_limits(monkeypatch):
    import types

    from sds_ompl.robots import timing

    real = timing._toppra()

    class FailingParametrisation:
        def __init__(self, *args, **kwargs):
            pass

        def compute_parameterization(self, *args):
            return None, None, None

    failing = types.SimpleNamespace(SplineInterpolator=real.SplineInterpolator, constraint=real.constraint,
                                    algorithm=types.SimpleNamespace(TOPPRA=FailingParametrisation))
    monkeypatch.setattr(timing, "_toppra", lambda: failing)
    joints = np.zeros((5, 6))
    joints[:, 0] = [0.0, 0.2, 0.2, 0.5, 0.4]  # a repeated sample and a turn back
    joints[:, 1] = [0.0, 0.0, 0.0, 0.1, 0.3]
    timed = timing.timed_path(joints)
    np.testing.assert_array_equal(timed.velocities, 0.0)  # it stops at every sample
    assert timed.times[2] == timed.times[1]  # the repeated sample takes no time
    each_segment = sum(timing.rest_to_rest_time(step) for step in np.diff(joints, axis=0))
    assert timed.duration >= each_segment
    assert max(motion_limits(timed)) <= 1.0


def test_arm_ik_prints_a_header_with_its_units(capsys):
    from sds_ompl.cli import main

    assert main(["arm", "ik", "150", "-50", "170", "--tool", "0", "0", "100", "--degrees"]) == 0
    lines = capsys.readouterr().out.splitlines()
    solutions = [list(map(float, line.split())) for line in lines[2:]]
    assert lines[0] == (f"{len(solutions)} solutions for the tool point [150, -50, 170] mm with the tool [0, 0, 100] "
                        "mm, joint angles J1 to J6 in deg:")
    assert lines[1].split() == ["J1", "J2", "J3", "J4", "J5", "J6"]
    assert "+0.000000" in "\n".join(lines) and "-0.000000" not in "\n".join(lines)  # one zero, one sign
    assert solutions and all(len(solution) == 6 for solution in solutions)
    flange2base = ROBOT.fk(np.radians(solutions[0]))
    np.testing.assert_allclose(flange2base[:3, 3] + flange2base[:3, :3] @ [0, 0, 100], [150, -50, 170], atol=1e-4)


def test_messages_print_vectors_one_way():
    from sds_ompl.wording import counted, vector_text

    assert vector_text(np.array([326.3630001, 0.0, -417.355])) == "[326.363, 0, -417.355]"
    assert vector_text([900.0, 0, 300]) == "[900, 0, 300]"
    assert [counted(1, "obstacle"), counted(2, "box"), counted(0, "convex mesh piece"), counted(3, "body")] == [
        "1 obstacle", "2 boxes", "0 convex mesh pieces", "3 bodies"]
