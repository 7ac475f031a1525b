"""The 3-D viewer, the arm animation and the campaign report: their figures, and the pages in a real browser.

The browser tests drive Debian's headless Chromium (``/usr/bin/chromium``, ``/usr/bin/chromedriver``; see
``viz_browser.py``): where it is missing they are skipped with the install line, or fail where the environment asks
for them (``CI=true`` or ``SDS_OMPL_BROWSER_TESTS=1``, as ``.ci/run`` sets).
"""

import json
import re
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest
import viz_browser
from conftest import REPO, SCENES

from sds_ompl.errors import InputError
from sds_ompl.files import write_points_csv
from sds_ompl.geometry.clearance import path_clearance
from sds_ompl.scene import random_scene_document, scene_from_dict
from sds_ompl.scene.loader import load_scene
from sds_ompl.scene.mesh_worlds import mesh_world
from sds_ompl.viz import scene_figure, trace_count, view_scene, write_figure_html, write_report
from sds_ompl.viz.arm_animation import LINK_TRIANGLES, MAX_FRAMES, add_arm_animation, frame_indices, link_meshes
from sds_ompl.viz.meshes import BOX_FACES, cluster_decimate, cylinder_meshes, obstacle_meshes, sphere_meshes
from sds_ompl.viz.report import find_scene_files, planner_settings

#: What the issue asks of a large scene: open in the browser in under this (seconds).
OPEN_WITHIN_S = 5.0

HAND_MADE = {
    "name": "hand_made", "units": "m", "bounds": {"low": [0, 0, 0], "high": [10, 10, 10]},
    "start": [0.5, 0.5, 0.5], "goal": [9.5, 9.5, 9.5],
    "obstacles": [
        {"type": "box", "min": [2, 2, 2], "max": [3, 3, 3]},
        {"type": "sphere", "center": [5, 5, 5], "radius": 1},
        {"type": "box", "center": [7, 2, 2], "size": [1, 2, 1], "rotation": [0.9238795, 0, 0, 0.3826834]},
        {"type": "cylinder", "base": [2, 7, 0], "radius": 0.5, "height": 3},
        {"type": "convex", "vertices": [[6, 6, 8], [8, 6, 8], [6, 8, 8], [6, 6, 9.5]]},
        {"type": "cylinder", "base": [8, 8, 0], "radius": 0.5, "height": 2},
    ],
}


@pytest.fixture(scope="module")
def hand_made():
    return scene_from_dict(HAND_MADE)


def _trace(figure, name):
    return next(trace for trace in figure.data if trace.name == name)


# -- figures ------------------------------------------------------------------------------------------------


def test_one_merged_mesh_per_kind_with_the_expected_vertices_and_faces(hand_made):
    meshes = obstacle_meshes(hand_made.obstacles)
    assert list(meshes) == ["box", "sphere", "cylinder", "convex"]
    assert (len(meshes["box"].vertices), len(meshes["box"].faces)) == (16, 24)
    assert (len(meshes["sphere"].vertices), len(meshes["sphere"].faces)) == (642, 1280)  # icosphere, 3 subdivisions
    assert (len(meshes["cylinder"].vertices), len(meshes["cylinder"].faces)) == (2 * 98, 2 * 192)  # 48 segments
    assert (len(meshes["convex"].vertices), len(meshes["convex"].faces)) == (4, 4)
    assert meshes["box"].owners.tolist() == [0] * 8 + [2] * 8
    assert set(meshes["cylinder"].owners.tolist()) == {3, 5}
    figure = scene_figure(hand_made)
    boxes = _trace(figure, "boxes (2)")
    assert boxes.type == "mesh3d" and len(boxes.x) == 16 and len(boxes.i) == 24
    assert [trace.type for trace in figure.data].count("mesh3d") == 4
    assert len(figure.data) == trace_count(hand_made, 0) == 4 + 3


def test_the_merged_solids_are_closed_and_wound_outwards(hand_made):
    import trimesh

    box = hand_made.obstacles[2]
    merged = obstacle_meshes([box])["box"]
    solid = trimesh.Trimesh(merged.vertices, merged.faces, process=False)
    assert solid.is_watertight and solid.volume == pytest.approx(np.prod(box.size))
    cylinder = cylinder_meshes([hand_made.obstacles[3]], [3], segments=64)
    solid = trimesh.Trimesh(cylinder.vertices, cylinder.faces, process=False)
    assert solid.is_watertight and solid.volume == pytest.approx(np.pi * 0.25 * 3, rel=0.01)
    sphere = sphere_meshes([hand_made.obstacles[1]], [1])
    solid = trimesh.Trimesh(sphere.vertices, sphere.faces, process=False)
    assert solid.volume == pytest.approx(4 / 3 * np.pi, rel=0.02)
    assert BOX_FACES.shape == (12, 3)


def test_a_thousand_obstacles_are_three_traces_with_fewer_triangles_each():
    scene = scene_from_dict(random_scene_document(1, 1000))
    meshes = obstacle_meshes(scene.obstacles)
    assert list(meshes) == ["box", "sphere", "cylinder"]
    assert sum(len(mesh.faces) for mesh in meshes.values()) < 60_000
    figure = scene_figure(scene, {"line": [scene.start, scene.goal]})
    assert len(figure.data) == trace_count(scene, 1) == 3 + 3 + 2


def test_each_path_has_its_colour_and_legend_name_and_its_nearest_approach_at_path_clearances_point(hand_made):
    paths = {"sds": [hand_made.start, [5, 1, 5], hand_made.goal], "rrtconnect": [hand_made.start, hand_made.goal]}
    figure = scene_figure(hand_made, paths)
    assert len(figure.data) == trace_count(hand_made, 2)
    for label, points in paths.items():
        clearance = path_clearance(hand_made, np.array(points, dtype=float))
        legend = f"{label}: clearance" if clearance.collision_free else f"{label}: in collision"
        path = next(trace for trace in figure.data if trace.name.startswith(legend))
        near = _trace(figure, f"{label}: nearest approach")
        assert path.line.color == near.line.color
        assert np.allclose(np.column_stack([near.x, near.y, near.z]), clearance.nearest_points)
        if clearance.min_clearance >= 0:
            assert f"nearest approach {clearance.min_clearance:.4g} m" in near.hovertext[0]
        else:
            assert f"penetrates by {-clearance.min_clearance:.4g} m" in near.hovertext[0]
        assert figure.layout.meta["clearances"][label] == pytest.approx(clearance.min_clearance)
    assert _trace(figure, "sds: nearest approach").line.color != _trace(figure, "rrtconnect: nearest approach").line.color


def test_a_scene_without_obstacles_draws_no_nearest_approach():
    empty = scene_from_dict({**HAND_MADE, "obstacles": []})
    figure = scene_figure(empty, {"line": [empty.start, empty.goal]})
    assert [trace.name for trace in figure.data] == ["bounds", "start", "goal", "line"]
    assert len(figure.data) == trace_count(empty, 1)


def test_the_view_holds_the_bounds_with_equal_scales(hand_made):
    layout = scene_figure(hand_made).layout.scene
    ranges = np.array([layout.xaxis.range, layout.yaxis.range, layout.zaxis.range])
    assert np.all(ranges[:, 0] <= 0) and np.all(ranges[:, 1] >= 10)
    extents = ranges[:, 1] - ranges[:, 0]
    ratios = np.array([layout.aspectratio.x, layout.aspectratio.y, layout.aspectratio.z])
    assert np.allclose(ratios, extents / extents.max())


def test_cluster_decimation_keeps_at_most_the_target_within_the_outline():
    import trimesh

    mesh = trimesh.creation.icosphere(subdivisions=4)  # 5120 triangles
    vertices, faces = cluster_decimate(mesh.vertices, mesh.faces, 500)
    assert 100 < len(faces) <= 500 and faces.max() < len(vertices)
    assert np.all(np.abs(np.linalg.norm(vertices, axis=1) - 1) < 0.2)
    same = cluster_decimate(mesh.vertices, mesh.faces, 10_000)
    assert len(same[1]) == len(mesh.faces)


def test_a_mesh_past_the_drawing_budget_is_decimated_and_repeated_stems_keep_their_folder():
    import trimesh

    from sds_ompl.geometry.shapes import MeshObstacle
    from sds_ompl.viz.html import path_labels
    from sds_ompl.viz.meshes import surface_meshes

    sphere = MeshObstacle("ball.stl", trimesh.creation.icosphere(subdivisions=4), ())
    assert len(surface_meshes([sphere], [0]).faces) == 5120
    drawn = surface_meshes([sphere], [7], max_triangles=600)
    assert len(drawn.faces) <= 600 and set(drawn.owners.tolist()) == {7}
    assert path_labels(["a/sds/0.csv", "a/rrt/0.csv", "b/line.csv"]) == ["sds/0", "rrt/0", "line"]


def test_the_arm_links_are_the_makers_meshes_decimated():
    meshes = link_meshes()
    assert len(meshes) == 7
    for (vertices, faces), limit in zip(meshes, LINK_TRIANGLES.values()):
        assert 50 < len(faces) <= limit and faces.max() < len(vertices)
    assert np.ptp(meshes[0][0], axis=0).max() > 150  # millimetres: the base is about 250 mm across
    assert frame_indices(500).tolist()[:2] == [0, 8] and len(frame_indices(500)) == MAX_FRAMES
    assert frame_indices(500)[-1] == 499 and frame_indices(3).tolist() == [0, 1, 2]


@pytest.fixture(scope="module")
def rv2f_path(tmp_path_factory):
    """A path of SDS on the paper's RV-2F-D scene, as a CSV file."""
    from sds_ompl.query import plan

    scene = load_scene(SCENES / "paper_rv2f_cylinder.yaml")
    result = plan(scene, "sds", time_limit=5.0)
    assert result["status"] == "exact"
    target = tmp_path_factory.mktemp("rv2f") / "sds.csv"
    write_points_csv(target, result["path"])
    return target


def test_the_arm_animation_has_a_frame_per_sample_up_to_sixty_and_follows_the_tool(rv2f_path):
    from sds_ompl.files import read_waypoints
    from sds_ompl.robots import check_scene_path

    scene = load_scene(SCENES / "paper_rv2f_cylinder.yaml")
    check = check_scene_path(scene, np.array(read_waypoints(rv2f_path)))
    figure = scene_figure(scene, {"sds": read_waypoints(rv2f_path)})
    before = len(figure.data)
    add_arm_animation(figure, scene, check, label="sds")
    assert len(figure.data) == before + 3
    assert len(figure.frames) == min(MAX_FRAMES, len(check.joints))
    assert len(figure.layout.sliders[0].steps) == len(figure.frames)
    arm = figure.data[before + 1]
    for frame in figure.frames:
        assert list(frame.traces) == [before + 1, before + 2]
        assert len(frame.data[0].x) == len(arm.x)
    last = figure.frames[-1].data[1]
    assert np.allclose([last.x[1], last.y[1], last.z[1]], check.points[-1])
    x_range = figure.layout.scene.xaxis.range
    assert x_range[0] < -100  # the view grew to hold the arm's base behind the workspace bounds


# -- pages and bad input ----------------------------------------------------------------------------------


def test_a_page_is_self_contained_with_plotly_inline_once(tmp_path, hand_made):
    out = write_figure_html(scene_figure(hand_made, {"line": [hand_made.start, hand_made.goal]}), tmp_path / "v.html")
    text = out.read_text()
    assert text.count("* plotly.js v") == 1
    assert not re.search(r"<script[^>]+src=", text) and not re.search(r"<link[^>]+href=\"http", text)
    assert not list(tmp_path.glob(".v.html.*"))  # the temporary file was renamed


def test_view_scene_labels_paths_by_file_stem(tmp_path):
    scene = load_scene(SCENES / "paper_multi_obstacle.yaml")
    first, second = tmp_path / "one.csv", tmp_path / "two.csv"
    write_points_csv(first, [scene.start, [0, 10, 0], scene.goal])
    write_points_csv(second, [scene.start, [10, 0, 0], scene.goal])
    out = view_scene(SCENES / "paper_multi_obstacle.yaml", [first, second], out=tmp_path / "view.html")
    figure = json.loads(re.search(r'id="viewer-figure">(.*?)</script>', out.read_text(), re.S).group(1))
    names = [trace["name"] for trace in figure["data"]]
    assert any(name.startswith("one: clearance") for name in names)
    assert any(name.startswith("two: clearance") for name in names)
    assert len(figure["data"]) == trace_count(scene, 2)


def test_bad_viewer_input_names_the_file_and_field(tmp_path):
    scene = SCENES / "paper_multi_obstacle.yaml"
    with pytest.raises(InputError, match=r"missing\.csv: cannot read the file"):
        view_scene(scene, [tmp_path / "missing.csv"], out=tmp_path / "v.html")
    wrong = tmp_path / "wrong.csv"
    wrong.write_text("a,b,c\n0,0,0\n1,1,1\n")
    with pytest.raises(InputError, match=r"wrong\.csv: header: must be x,y,z, got a,b,c"):
        view_scene(scene, [wrong], out=tmp_path / "v.html")
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y,z\n0,0,0\n1,one,1\n")
    with pytest.raises(InputError, match=r"bad\.csv: row 3\.y: not a number"):
        view_scene(scene, [bad], out=tmp_path / "v.html")
    with pytest.raises(InputError, match=r"nowhere\.yaml"):
        view_scene(tmp_path / "nowhere.yaml", [], out=tmp_path / "v.html")
    good = tmp_path / "good.csv"
    write_points_csv(good, [[0, 0, 0], [10, 10, 10]])
    with pytest.raises(InputError, match=r"paper_multi_obstacle\.yaml: robot: the scene has no robot block"):
        view_scene(scene, [good], arm=True, out=tmp_path / "v.html")
    with pytest.raises(InputError, match=r"paper_rv2f_cylinder\.yaml: the arm follows the first path"):
        view_scene(SCENES / "paper_rv2f_cylinder.yaml", [], arm=True, out=tmp_path / "v.html")
    assert not (tmp_path / "v.html").exists()


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    """A tiny campaign: two planners, two runs each, on the paper's single cuboid, paths saved."""
    out = tmp_path_factory.mktemp("campaign") / "results"
    result = subprocess.run(
        [sys.executable, "-c", "from sds_ompl.cli import console_main; console_main()", "bench",
         str(SCENES / "paper_single_cuboid.yaml"), "--planners", "rrtconnect,sds", "--runs", "2", "--out", str(out),
         "--no-simplify", "--save-paths"], capture_output=True, text=True, timeout=600, cwd=REPO)
    assert result.returncode == 0, result.stderr
    return out


def test_the_report_has_the_settings_a_table_per_scene_and_the_paths(campaign, tmp_path):
    out = write_report(campaign, tmp_path / "report.html", scene_files=[SCENES / "paper_single_cuboid.yaml"])
    text = out.read_text()
    assert text.count("* plotly.js v") == 1
    for expected in ("Campaign", "Environment", "paper_single_cuboid", "git_revision", "time_limit",
                     "clearance (m)", "smoothness", "energy", "OMPL's record of the planners' settings",
                     "longest_valid_segment_fraction"):
        assert expected in text, expected
    figures = {match.group(1): json.loads(match.group(2))
               for match in re.finditer(r'id="([\w-]+)-figure">(.*?)</script>', text, re.S)}
    assert set(figures) == {"s0-ecdf", "s0-box", "s0-view"}
    assert [trace["name"] for trace in figures["s0-ecdf"]["data"]] == ["rrtconnect", "sds"]
    scene = load_scene(SCENES / "paper_single_cuboid.yaml")
    assert len(figures["s0-view"]["data"]) == trace_count(scene, 2)
    settings = planner_settings(campaign / "logs" / "paper_single_cuboid.log")
    assert {"geometric_sds", "geometric_rrtconnect"} <= set(settings)


def test_the_report_finds_a_scene_by_its_name_or_goes_without_its_viewer(campaign, tmp_path):
    copied = tmp_path / "results"
    shutil.copytree(campaign, copied)
    record = json.loads((copied / "campaign.json").read_text())
    del record["scene_files"]  # as campaigns written before bench recorded their scene files
    (copied / "campaign.json").write_text(json.dumps(record))
    assert find_scene_files(["paper_single_cuboid"], {}, copied, None, search=()) == {}
    text = write_report(copied, copied / "alone.html", search=()).read_text()
    assert "No 3-D view: the scene file of paper_single_cuboid was not found" in text and "s0-view" not in text
    shutil.copy(SCENES / "paper_single_cuboid.yaml", copied / "paper_single_cuboid.yaml")
    found = find_scene_files(["paper_single_cuboid"], {}, copied, None, search=())
    assert found["paper_single_cuboid"].name == "paper_single_cuboid"
    assert 's0-view' in write_report(copied, search=()).read_text()  # beside the results: found
    assert (copied / "report.html").exists()


def _report_figures(page):
    return {match.group(1) for match in re.finditer(r'id="([\w-]+)-figure">', page.read_text())}


def test_the_report_finds_the_recorded_scenes_from_any_working_folder(tmp_path, monkeypatch, capsys):
    from sds_ompl.cli import main

    work = tmp_path / "work"
    (work / "my_scenes").mkdir(parents=True)
    shutil.copy(SCENES / "paper_single_cuboid.yaml", work / "my_scenes" / "cuboid.yaml")
    monkeypatch.chdir(work)  # bench given a relative scene and a relative --out, as a user types them
    assert main(["bench", "my_scenes/cuboid.yaml", "--planners", "rrtconnect", "--runs", "1", "--out",
                 "out/results", "--no-simplify", "--save-paths", "--no-report"]) == 0
    recorded = json.loads((work / "out" / "results" / "campaign.json").read_text())["scene_files"]
    assert recorded == {"paper_single_cuboid": ["../../my_scenes/cuboid.yaml", str(work / "my_scenes" / "cuboid.yaml")]}
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # no scenes/ here, and the scene's file is not named after it
    capsys.readouterr()
    assert main(["report", str(work / "out" / "results"), "--out", "report.html"]) == 0
    assert "s0-view" in _report_figures(elsewhere / "report.html")
    assert "warning" not in capsys.readouterr().err
    moved = tmp_path / "moved"
    work.rename(moved)  # the absolute path is gone; the one relative to the campaign folder holds
    assert main(["report", "../moved/out/results", "--out", "moved.html"]) == 0
    assert "s0-view" in _report_figures(elsewhere / "moved.html")
    shutil.move(moved / "out" / "results", elsewhere / "alone")  # the campaign folder moved alone: the
    (work / "my_scenes").mkdir(parents=True)                       # absolute path holds, the relative not
    shutil.copy(moved / "my_scenes" / "cuboid.yaml", work / "my_scenes" / "cuboid.yaml")
    assert main(["report", "alone", "--out", "alone.html"]) == 0
    assert "s0-view" in _report_figures(elsewhere / "alone.html")


def test_a_deleted_scene_file_is_a_warning_and_the_page_is_still_written(tmp_path, monkeypatch, capsys):
    from sds_ompl.cli import main

    shutil.copy(SCENES / "paper_single_cuboid.yaml", tmp_path / "cuboid.yaml")
    results = tmp_path / "results"
    assert main(["bench", str(tmp_path / "cuboid.yaml"), "--planners", "rrtconnect", "--runs", "1", "--out",
                 str(results), "--no-simplify", "--no-report"]) == 0
    (tmp_path / "cuboid.yaml").unlink()
    monkeypatch.chdir(tmp_path)
    capsys.readouterr()
    assert main(["report", "results", "--out", "report.html"]) == 0
    warnings = [line for line in capsys.readouterr().err.splitlines() if line.startswith("sds-ompl: warning: ")]
    assert len(warnings) == 1 and f"its file {tmp_path / 'cuboid.yaml'} is gone" in warnings[0], warnings
    assert "paper_single_cuboid" in warnings[0]
    page = (tmp_path / "report.html").read_text()
    assert "No 3-D view: the scene file of paper_single_cuboid was not found" in page
    assert "s0-view" not in _report_figures(tmp_path / "report.html")


def _campaign_with_long_environment_cells(campaign, folder):
    """A copy of ``campaign`` whose environment.json has cells far wider than a 1400 px window, with no spaces."""
    shutil.copytree(campaign, folder)
    environment = json.loads((folder / "environment.json").read_text())
    environment["command_line"] = ["/home/" + "a_very_long_folder_name_" * 30 + "/sds-ompl", "bench", "--out",
                                   "results_" * 40]
    environment["platform"] = "Linux-" + "6.1.0-amd64-x86_64-with-glibc2.36-" * 12
    (folder / "environment.json").write_text(json.dumps(environment))
    return folder


def test_the_reports_environment_table_wraps_its_cells(campaign, tmp_path):
    folder = _campaign_with_long_environment_cells(campaign, tmp_path / "results")
    text = write_report(folder, tmp_path / "report.html", scene_files=[SCENES / "paper_single_cuboid.yaml"]).read_text()
    environment = re.search(r'<h3>Environment</h3>\s*<table class="([^"]*)"', text)
    assert environment is not None and {"key-values", "environment"} <= set(environment.group(1).split())
    rules = {selector.strip(): body for selector, body in re.findall(r"([^{}]+)\{([^}]*)\}", text.split("</style>")[0])}
    assert "table-layout: fixed" in rules["table.key-values"] and "max-width: 100%" in rules["table.key-values"]
    assert "overflow-wrap: anywhere" in rules["table.key-values td"]
    assert "white-space: normal" in rules["table.key-values td:first-child"]  # not the settings tables' nowrap
    assert "max-content" not in rules[".header"]  # a column as wide as its longest line would widen the page


def test_bad_report_input_names_the_file_and_field(campaign, tmp_path):
    with pytest.raises(InputError, match=r"nothing: not a folder"):
        write_report(tmp_path / "nothing")
    broken = tmp_path / "broken"
    shutil.copytree(campaign, broken)
    (broken / "campaign.json").unlink()
    with pytest.raises(InputError, match=r"broken: not a campaign's results folder: it has no campaign\.json"):
        write_report(broken)
    (broken / "campaign.json").mkdir()
    with pytest.raises(InputError, match=r"campaign\.json: cannot read the file"):
        write_report(broken)
    (broken / "campaign.json").rmdir()
    shutil.copy(campaign / "campaign.json", broken / "campaign.json")
    (broken / "runs.csv").write_text("scene,planner\npaper_single_cuboid,sds\n")
    with pytest.raises(InputError, match=r"runs\.csv: header: missing column\(s\) run, exact, time_s"):
        write_report(broken)


# -- in a real browser ------------------------------------------------------------------------------------


def _require_browser():
    """Skip the calling test where no browser is installed, or fail where the environment asks for the browser tests."""
    problem = viz_browser.missing()
    if problem:
        if viz_browser.required():
            pytest.fail(f"{problem}; CI or SDS_OMPL_BROWSER_TESTS asks for the browser tests")
        pytest.skip(problem)


@pytest.mark.parametrize(("environ", "asked"), [
    ({}, False), ({"CI": "true"}, True), ({"CI": "false"}, False), ({"SDS_OMPL_BROWSER_TESTS": "1"}, True),
    ({"SDS_OMPL_BROWSER_TESTS": "0"}, False), ({"CI": "", "SDS_OMPL_BROWSER_TESTS": "yes"}, True)])
def test_which_environments_ask_for_the_browser_tests(environ, asked):
    assert viz_browser.required(environ) is asked


@pytest.mark.parametrize(("environ", "outcome"), [({}, pytest.skip.Exception), ({"CI": "true"}, pytest.fail.Exception),
                                                  ({"SDS_OMPL_BROWSER_TESTS": "1"}, pytest.fail.Exception)])
def test_a_missing_browser_is_skipped_unless_asked_for(environ, outcome, monkeypatch, tmp_path):
    monkeypatch.setattr(viz_browser, "CHROMEDRIVER", tmp_path / "no-chromedriver")
    for name in viz_browser.REQUIRED_BY:
        monkeypatch.delenv(name, raising=False)
    for name, value in environ.items():
        monkeypatch.setenv(name, value)
    with pytest.raises(outcome, match=r"no-chromedriver missing: .*Debian's chromium and chromium-driver"):
        _require_browser()


@pytest.fixture(scope="module")
def browser():
    _require_browser()
    driver = viz_browser.start(1200, 800)
    yield driver
    driver.quit()


PLOT_STATE = """
return Array.from(document.querySelectorAll('.js-plotly-plot')).map(function (div) {
  var canvas = div.querySelector('canvas.gl-canvas, .gl-container canvas');
  var webgl = !!(canvas && (canvas.getContext('webgl') || canvas.getContext('webgl2')));
  return {id: div.id, traces: div.data.length, webgl: webgl, frames: (div._transitionData || {})._frames ? div._transitionData._frames.length : 0};
});
"""
NETWORK = """
return performance.getEntriesByType('resource').map(function (entry) { return entry.name; })
  .filter(function (name) { return !/^(file|data|blob):/.test(name); });
"""


def _check_page(driver, page, plots, shot):
    seconds = viz_browser.open_page(driver, page, plots)
    state = driver.execute_script(PLOT_STATE)
    assert viz_browser.severe_console_entries(driver) == []
    assert driver.execute_script(NETWORK) == []
    colours, drawn = viz_browser.screenshot_colours(driver, shot)
    assert colours > 300 and drawn > 0.05, (colours, drawn)
    return seconds, {plot["id"]: plot for plot in state}


def test_the_viewer_draws_two_paths_in_webgl_in_a_real_browser(browser, tmp_path):
    from sds_ompl.query import plan

    scene = load_scene(SCENES / "paper_multi_obstacle.yaml")
    files = []
    for planner in ("sds", "rrtconnect"):
        result = plan(scene, planner, time_limit=5.0)
        files.append(tmp_path / f"{planner}.csv")
        write_points_csv(files[-1], result["path"])
    out = view_scene(SCENES / "paper_multi_obstacle.yaml", files, out=tmp_path / "view.html")
    seconds, state = _check_page(browser, out, 1, tmp_path / "view.png")
    assert state["viewer"]["webgl"] and state["viewer"]["traces"] == trace_count(scene, 2) == 10
    print(f"viewer ready in {seconds:.2f} s, {out.stat().st_size / 1e6:.1f} MB")


def test_the_arm_follows_the_path_in_a_real_browser(browser, rv2f_path, tmp_path):
    scene = load_scene(SCENES / "paper_rv2f_cylinder.yaml")
    out = view_scene(SCENES / "paper_rv2f_cylinder.yaml", [rv2f_path], arm=True, out=tmp_path / "arm.html")
    size = out.stat().st_size
    assert size < 8e6, size  # plotly.js (4.8 MB) and at most 60 frames of the decimated arm
    seconds, state = _check_page(browser, out, 1, tmp_path / "arm.png")
    viewer = state["viewer"]
    assert viewer["webgl"] and viewer["traces"] == trace_count(scene, 1) + 3 and 2 <= viewer["frames"] <= MAX_FRAMES
    shown = browser.execute_script(
        "var div = document.getElementById('viewer');"
        "return Plotly.animate(div, [String(div._transitionData._frames.length - 1)],"
        " {frame: {duration: 0, redraw: true}, transition: {duration: 0}, mode: 'immediate'})"
        ".then(function () { var tool = div.data[div.data.length - 1]; return [tool.x[1], tool.y[1], tool.z[1]]; });")
    assert np.allclose(shown, scene.goal, atol=1e-3)
    assert viz_browser.severe_console_entries(browser) == []
    print(f"arm viewer ready in {seconds:.2f} s, {size / 1e6:.1f} MB, {viewer['frames']} frames")


def test_the_report_opens_in_a_real_browser(browser, campaign, tmp_path):
    out = write_report(campaign, tmp_path / "report.html", scene_files=[SCENES / "paper_single_cuboid.yaml"])
    scene = load_scene(SCENES / "paper_single_cuboid.yaml")
    seconds, state = _check_page(browser, out, 3, tmp_path / "report.png")
    assert {key: value["traces"] for key, value in state.items()} == {
        "s0-ecdf": 2, "s0-box": 2, "s0-view": trace_count(scene, 2)}
    assert state["s0-view"]["webgl"]
    browser.execute_script("document.querySelector('details[data-plot]').open = false")
    time.sleep(0.5)
    assert browser.execute_script("return window.sdsViz.ready") == 2  # closing the viewer frees its WebGL
    print(f"report ready in {seconds:.2f} s, {out.stat().st_size / 1e6:.1f} MB")


def test_a_long_environment_cell_does_not_widen_the_report_past_1400_px(browser, campaign, tmp_path):
    folder = _campaign_with_long_environment_cells(campaign, tmp_path / "results")
    out = write_report(folder, tmp_path / "report.html", scene_files=[SCENES / "paper_single_cuboid.yaml"])
    metrics = {"width": 1400, "height": 900, "deviceScaleFactor": 1, "mobile": False}
    browser.execute_cdp_cmd("Emulation.setDeviceMetricsOverride", metrics)
    try:
        viz_browser.open_page(browser, out, 3)
        page_width, table_right, cell_height = browser.execute_script(
            "var table = document.querySelector('table.environment');"
            "var cell = Array.from(table.querySelectorAll('td')).find(function (td) {"
            "  return td.textContent.indexOf('a_very_long_folder_name_') >= 0; });"
            "return [document.documentElement.scrollWidth, table.getBoundingClientRect().right,"
            "        cell.getBoundingClientRect().height];")
    finally:
        browser.execute_cdp_cmd("Emulation.setDeviceMetricsOverride", {**metrics, "width": 1200, "height": 800})
    assert page_width <= 1400 and table_right <= 1400, (page_width, table_right)
    assert cell_height > 40, cell_height  # the command line wrapped onto several lines rather than running on


@pytest.fixture(scope="module")
def large_pages(tmp_path_factory):
    folder = tmp_path_factory.mktemp("large")
    small = scene_from_dict(HAND_MADE)
    pages = {"warm": (write_figure_html(scene_figure(small), folder / "warm.html"), trace_count(small, 0))}
    crowded = scene_from_dict(random_scene_document(1, 1000))
    pages["1,000 obstacles"] = (write_figure_html(scene_figure(crowded, {"line": [crowded.start, crowded.goal]}),
                                                  folder / "crowded.html"), trace_count(crowded, 1))
    apartment = load_scene(mesh_world("apartment", 0, folder))
    triangles = sum(len(obstacle.mesh.faces) for obstacle in apartment.obstacles)
    assert triangles >= 40_000
    pages[f"{triangles:,}-triangle mesh"] = (write_figure_html(
        scene_figure(apartment, {"line": [apartment.start, apartment.goal]}), folder / "apartment.html"),
        trace_count(apartment, 1))
    return pages


@pytest.mark.parametrize("which", ["1,000 obstacles", "mesh"])
def test_a_large_scene_opens_in_under_five_seconds(browser, large_pages, which, tmp_path):
    name = next(key for key in large_pages if which in key and key != "warm")
    page, traces = large_pages[name]
    viz_browser.open_page(browser, large_pages["warm"][0], 1)  # plotly.js compiled once, as a browser keeps it
    times = []
    for _ in range(2):  # the better of two loads: the machine is shared, the bound is the page's, not the neighbours'
        browser.get("about:blank")
        started = time.perf_counter()
        viz_browser.open_page(browser, page, 1)
        browser.execute_script("return new Promise(function (done) {"
                               " requestAnimationFrame(function () { requestAnimationFrame(done); }); })")
        times.append(time.perf_counter() - started)
        state = browser.execute_script(PLOT_STATE)[0]
        assert state["webgl"] and state["traces"] == traces
        assert viz_browser.severe_console_entries(browser) == []
    colours, drawn = viz_browser.screenshot_colours(browser, tmp_path / "large.png")
    assert colours > 300 and drawn > 0.05
    print(f"{name}: {page.stat().st_size / 1e6:.1f} MB, open (driver.get to drawn and two frames): "
          + ", ".join(f"{value:.2f} s" for value in times))
    assert min(times) < OPEN_WITHIN_S, times


def test_bench_writes_the_report_beside_its_summary_unless_told_not_to(campaign, tmp_path):
    assert (campaign / "report.html").is_file() and (campaign / "summary.csv").is_file()
    out = tmp_path / "quiet"
    result = subprocess.run(
        [sys.executable, "-c", "from sds_ompl.cli import console_main; console_main()", "bench",
         str(SCENES / "paper_single_cuboid.yaml"), "--planners", "rrtconnect", "--runs", "1", "--out", str(out),
         "--no-simplify", "--no-report"], capture_output=True, text=True, timeout=600, cwd=REPO)
    assert result.returncode == 0, result.stderr
    assert (out / "summary.csv").is_file() and not (out / "report.html").exists()


def test_the_report_command_names_a_page_it_cannot_write(campaign, tmp_path, capsys):
    from sds_ompl.cli import main

    assert main(["report", str(campaign), "--out", str(tmp_path / "no" / "report.html")]) == 2
    lines = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert lines == [f"sds-ompl: error: {tmp_path / 'no' / 'report.html'}: cannot write the page: "
                     "No such file or directory"]
