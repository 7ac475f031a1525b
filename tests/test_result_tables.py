"""Result tables: the CSV keeps the cells and their provenance, the Markdown is rendered from the CSV alone."""

import csv
from pathlib import Path

import pytest

from sds_ompl.bench.tables import PROVENANCE_COLUMNS, ResultTable, render_markdown, save_tables


@pytest.fixture
def table():
    result = ResultTable("speed", ["planner", "time ms"])
    result.add("sds", "1.25")
    result.add("a|b", 0.5)
    return result


def test_markdown_is_the_header_rule_and_rows(table):
    assert table.markdown() == "| planner | time ms |\n|---|---|\n| sds | 1.25 |\n| a\\|b | 0.5 |\n"


def test_saved_csv_has_the_cells_then_one_provenance_for_every_row(table, tmp_path):
    csv_path, markdown_path = table.save(tmp_path, command="python benchmarks/speed.py --runs 3")
    with open(csv_path, newline="") as handle:
        header, *rows = list(csv.reader(handle))
    assert header == ["planner", "time ms", *PROVENANCE_COLUMNS]
    assert [row[:2] for row in rows] == [["sds", "1.25"], ["a|b", "0.5"]]
    assert rows[0][2:] == rows[1][2:]
    assert rows[0][-1] == "python benchmarks/speed.py --runs 3"
    text = markdown_path.read_text()
    assert text.startswith(f"*Measured {rows[0][2]}, commit `{rows[0][3]}`, {rows[0][4]}: "
                           "`python benchmarks/speed.py --runs 3`.*\n\n")
    assert text.endswith(table.markdown())
    assert render_markdown(csv_path) == text


def test_a_row_of_the_wrong_width_is_refused(table):
    with pytest.raises(ValueError, match="a row needs 2 cells, got 1"):
        table.add("rrt")


@pytest.mark.parametrize("name", ["", "a b", "../x", "table.md"])
def test_names_that_are_not_file_stems_are_refused(name):
    with pytest.raises(ValueError, match="letters, digits"):
        ResultTable(name, ["a"])


def test_a_column_named_like_provenance_is_refused():
    with pytest.raises(ValueError, match="provenance columns"):
        ResultTable("t", ["commit"])


def test_rows_of_different_provenance_are_refused(table, tmp_path):
    csv_path, _ = table.save(tmp_path, command="one")
    lines = csv_path.read_text().splitlines()
    lines[-1] = lines[-1].replace(",one", ",another")
    csv_path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match="different times, commits"):
        render_markdown(csv_path)


def test_a_csv_without_provenance_is_refused(tmp_path):
    path = tmp_path / "plain.csv"
    path.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="the last columns must be"):
        render_markdown(path)


def test_save_tables_writes_the_out_folder_and_the_published_one(table, tmp_path):
    save_tables([table], tmp_path / "out", tmp_path / "docs")
    assert (tmp_path / "out" / "speed.md").read_text().endswith(table.markdown())
    assert (tmp_path / "docs" / "speed.csv").is_file()
    save_tables([table], tmp_path / "only", None)
    assert sorted(path.name for path in (tmp_path / "only").iterdir()) == ["speed.csv", "speed.md"]


def test_make_out_folder_makes_it_or_is_the_parsers_one_line_error(tmp_path, capsys):
    import argparse

    from sds_ompl.bench.tables import make_out_folder

    parser = argparse.ArgumentParser(prog="bench.py")
    assert make_out_folder(parser, tmp_path / "a" / "b") == tmp_path / "a" / "b" and (tmp_path / "a" / "b").is_dir()
    (tmp_path / "file").write_text("")
    with pytest.raises(SystemExit, match="2"):
        make_out_folder(parser, tmp_path / "file" / "out")
    assert "bench.py: error: --out " in capsys.readouterr().err


# -- the README's status table says what the goal tables say ------------------------------------------------

#: The README's status cells that carry a verdict, by the first words of their row, and the published goals each
#: covers: (goal table, goal, the words the cell uses for it). A goal whose table says "met" must be named
#: before the cell's "not met:", one that says "NOT met" after it; every goal of these tables that is not met
#: must be named somewhere.
README_VERDICTS = {
    "SDS in a user's own OMPL code": [
        ("time_limits", "median overshoot, sections 1-3", "median overshoot <= 1 ms"),
        ("time_limits", "worst solve, sections 1-3", "worst solve <= 5 ms"),
        ("user_checker_cost", "SDS with clearance_fn", "SDS with `clearance_fn` within 3x"),
        ("user_checker_cost", "SDS with checker", "SDS with only the checker's `clearance()` in 7-D"),
    ],
    "SDS as fast as simplified RRT-Connect": [
        ("sds_vs_peers", "1. time", "its time"),
        ("sds_vs_peers", "2. success", "as often exact"),
        ("sds_vs_peers", "3. quality, clearance", "clearer"),
        ("sds_vs_peers", "3. quality, length", "about as short"),
        ("sds_vs_peers", "3. quality, smoothness", "smoothness for the default `sds`"),
        ("sds_vs_peers", "4. scaling", "a first sweep's cost from 20 to 200 boxes"),
    ],
    "SDS whose cost follows the path": [
        ("sds_scaling", "1. time, the aim", "the aim of 1x"),
        ("sds_scaling", "1. time, the floor", "within 2x of simplified RRT-Connect's time at every size"),
        ("sds_scaling", "2. success", "exact by its own search"),
        ("sds_scaling", "3. quality, clearance", "clearance 2x at every size"),
        ("sds_scaling", "3. quality, length", "about as short"),
        ("sds_scaling", "4. the paper's scale", "1x on the paper-scale suite"),
        ("sds_scaling", "5. the paper's schemes", "the paper's schemes unchanged"),
    ],
}
RESULTS = Path(__file__).resolve().parents[1] / "docs" / "results"


def _goal_verdicts(table):
    with open(RESULTS / f"{table}_goals.csv", newline="") as handle:
        return {row["goal"]: row["met"] for row in csv.DictReader(handle)}


def _readme_status_cells():
    text = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    status = text[text.index("## Status"):text.index("## Where to read on")]
    cells = {}
    for line in status.splitlines():
        if line.startswith("| ") and not line.startswith("| part |"):
            part, state = (cell.strip() for cell in line.strip("|").split(" | ", 1))
            cells[part] = state
    return cells


@pytest.mark.parametrize("row", list(README_VERDICTS))
def test_the_readme_status_agrees_with_the_goal_tables(row):
    [cell] = [state for part, state in _readme_status_cells().items() if part.startswith(row)]
    said_met, _, said_not_met = cell.partition("not met:")
    for table, goal, words in README_VERDICTS[row]:
        verdict = _goal_verdicts(table)[goal]
        if verdict == "NOT met":
            assert words in said_not_met and words not in said_met, f"{table}: {goal} is NOT met: {cell}"
        else:
            assert verdict == "met", f"{table}: {goal}: {verdict}"
            assert words in said_met and words not in said_not_met, f"{table}: {goal} is met: {cell}"


def test_every_goal_not_met_is_in_the_readme_status():
    named = {(table, goal) for goals in README_VERDICTS.values() for table, goal, _ in goals}
    for table in {table for goals in README_VERDICTS.values() for table, _, _ in goals}:
        for goal, verdict in _goal_verdicts(table).items():
            assert verdict != "NOT met" or (table, goal) in named, f"{table}: {goal} is NOT met; the README omits it"
