"""Take the docs' screenshots of the viewer and the report in headless Chromium: ``python tests/viz_screenshots.py``.

Writes ``docs/viewer.png`` (``sds-ompl view`` of the paper's multi-obstacle scene with the paths of sds and
rrtconnect) and ``docs/report.png`` (the top of the report of a small campaign on two of the paper's scenes),
1200 x 800.  The paths and the campaign are made in a temporary folder with the command line.
"""

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import viz_browser

REPO = Path(__file__).resolve().parents[1]
SCENES = REPO / "scenes"
SCRIPT = Path(sys.executable).parent / "sds-ompl"  # the console script, so that the report shows its command line
CLI = [str(SCRIPT)] if SCRIPT.exists() else [sys.executable, "-c", "from sds_ompl.cli import console_main; console_main()"]


def _run(*argv):
    result = subprocess.run([*CLI, *map(str, argv)], capture_output=True, text=True, cwd=REPO)
    if result.returncode:
        raise SystemExit(result.stderr)


def main(out=REPO / "docs") -> None:
    from sds_ompl.viz import view_scene, write_report

    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        scene = SCENES / "paper_multi_obstacle.yaml"
        files = []
        for planner in ("sds", "rrtconnect"):
            files.append(folder / f"{planner}.csv")
            _run("plan", scene, "--planner", planner, "--seed", "1", "--out", files[-1])
        viewer = view_scene(scene, files, out=folder / "viewer.html")
        campaign = folder / "results"
        scenes = [SCENES / "paper_multi_obstacle.yaml", SCENES / "paper_single_cuboid.yaml"]
        _run("bench", *scenes, "--planners", "sds,sds-var,rrtconnect,rrt", "--runs", "10", "--out", campaign,
             "--no-simplify", "--save-paths")
        report = write_report(campaign, folder / "report.html", scene_files=scenes)
        driver = viz_browser.start(1200, 800)
        try:
            viz_browser.open_page(driver, viewer, 1)
            time.sleep(0.5)
            print(out / "viewer.png", viz_browser.screenshot_colours(driver, out / "viewer.png"))
            viz_browser.open_page(driver, report, 4)
            time.sleep(0.5)
            print(out / "report.png", viz_browser.screenshot_colours(driver, out / "report.png"))
        finally:
            driver.quit()


if __name__ == "__main__":
    main()
