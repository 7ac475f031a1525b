"""Every Python example in the README and the documentation runs as written, from the repository root, in a
fresh process; the documentation's includes exist and its result tables are what their CSV files say."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

from sds_ompl.bench.tables import render_markdown

REPO = Path(__file__).resolve().parents[1]
DOCS = REPO / "docs"
PAGES = [REPO / "README.md", *sorted(DOCS.glob("*.md"))]
TEXT = "\n".join(page.read_text() for page in PAGES)
EXAMPLES = re.findall(r"```python\n(.*?)```", TEXT, re.S)
RESULT_TABLES = sorted((DOCS / "results").glob("*.csv"))


def test_the_readme_has_python_examples():
    assert len(EXAMPLES) >= 1


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda text: text.splitlines()[0][:40])
def test_readme_python_example_runs_as_written(example):
    # The example's last expression statements are printed, so a failure shows what it computed.
    result = subprocess.run(
        [sys.executable, "-c", example], cwd=REPO, capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 0, result.stderr[-3000:]
    assert "Traceback" not in result.stderr


def test_readme_sds_example_gives_an_exact_100_node_path():
    example = next(text for text in EXAMPLES if "SDS(" in text)
    program = example + (
        "\nassert status.getStatus() == ob.PlannerStatus.EXACT_SOLUTION, status"
        "\nassert path.shape == (100, 3), path.shape"
        "\nassert (path[0] == scene.start).all() and (path[-1] == scene.goal).all()"
    )
    result = subprocess.run([sys.executable, "-c", program], cwd=REPO, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]


def test_readme_plugin_example_benchmarks_a_planner_of_ones_own(tmp_path):
    """The plugin module and the bench command that names it, as written, in a folder with the scenes."""
    module = next(text for text in EXAMPLES if text.startswith("# my_planners.py"))
    command = re.search(r"```bash\n(PYTHONPATH=\. sds-ompl bench .*?)```", TEXT, re.S).group(1)
    (tmp_path / "my_planners.py").write_text(module)
    (tmp_path / "scenes").symlink_to(REPO / "scenes")
    environment = {"PATH": f"{Path(sys.executable).parent}:/usr/bin:/bin", "HOME": str(tmp_path)}
    result = subprocess.run(["bash", "-c", command], cwd=tmp_path, capture_output=True, text=True, timeout=300,
                            env=environment)
    assert result.returncode == 0, result.stderr[-3000:]
    import pandas as pd

    runs = pd.read_csv(tmp_path / "results" / "mine" / "runs.csv")
    assert runs.groupby("planner")["status"].agg(list).to_dict() == {
        "rrtconnect": ["exact"] * 5, "rrtconnect-short": ["exact"] * 5}
    log = (tmp_path / "results" / "mine" / "logs" / "paper_single_cuboid.log").read_text()
    short = log[log.index("geometric_rrtconnect-short"):]
    assert "range = 0.5" in short[:short.index("properties for each run")]


def test_the_docs_include_result_tables_that_exist():
    includes = re.findall(r'^--8<-- "(.+?)"$', TEXT, re.M)
    assert includes, "the pages include no result table"
    for include in includes:
        assert (DOCS / include).is_file(), include


@pytest.mark.parametrize("table", RESULT_TABLES, ids=lambda path: path.stem)
def test_each_result_table_is_what_its_csv_says(table):
    assert table.with_suffix(".md").read_text() == render_markdown(table)


def test_every_result_table_is_included_somewhere():
    included = set(re.findall(r'^--8<-- "results/(.+?)\.md"$', TEXT, re.M))
    assert {table.stem for table in RESULT_TABLES} <= included


def test_the_readme_is_short():
    assert len((REPO / "README.md").read_text().splitlines()) < 300


@pytest.mark.parametrize(("verdict", "status"), [("pass", 0), ("fail", 1)])
def test_the_test_command_ends_without_nanobinds_leak_lines(verdict, status, tmp_path):
    """A run whose OMPL objects outlive it (here, one kept alive by hand) ends with pytest's own last line, not
    with the bindings' "nanobind: leaked" list, and keeps its exit status."""
    import shutil

    shutil.copy(REPO / "tests" / "conftest.py", tmp_path / "conftest.py")
    (tmp_path / "test_leaky.py").write_text(
        "import ctypes\n\nfrom ompl import base as ob\n\n\n"
        "def test_an_ompl_object_outlives_the_run():\n"
        "    space = ob.RealVectorStateSpace(3)\n"
        "    ctypes.pythonapi.Py_IncRef(ctypes.py_object(space))  # as a reference held from C++ would\n"
        f"    assert {verdict == 'pass'}\n")
    result = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(tmp_path)],
                            cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert result.returncode == status, result.stdout + result.stderr
    assert "nanobind" not in result.stdout + result.stderr
    assert result.stdout.strip().splitlines()[-1].startswith(f"1 {verdict.replace('pass', 'passed').replace('fail', 'failed')}")


def test_the_readme_says_how_to_run_the_command_from_the_quick_starts_venv():
    readme = (REPO / "README.md").read_text()
    quick_start = readme[readme.index("## Quick start"):readme.index("## Command line")]
    command_line = readme[readme.index("## Command line"):readme.index("## SDS in your own OMPL code")]
    assert quick_start.count("python3 -m venv .venv") == 2  # both commands make or reuse .venv
    assert ".venv/bin/sds-ompl" in command_line and "source .venv/bin/activate" in command_line
