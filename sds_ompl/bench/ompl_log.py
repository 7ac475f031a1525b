"""OMPL's benchmark log with this package's per-run columns, and the Planner Arena database built from it."""

import contextlib
import io
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ompl import tools as ot

from ..files import write_text_atomic

__all__ = ["LOG_COLUMNS", "add_columns_to_log", "add_planner_settings", "write_database"]

#: Extra per-run columns added to OMPL's log (and so to the Planner Arena database), with OMPL's types.
LOG_COLUMNS: dict[str, str] = {
    "iterations": "INTEGER",
    "min_clearance": "REAL",
    "collision_free": "BOOLEAN",
    "total_energy": "REAL",
    "collision_energy": "REAL",
    "path_energy": "REAL",
    "simplified_min_clearance": "REAL",
    "arm_feasible": "BOOLEAN",
    "arm_min_clearance": "REAL",
}


def add_columns_to_log(log: str | os.PathLike[str], measured: Mapping[str, Sequence[Mapping[str, Any]]]) -> None:
    """Add this package's per-run columns to an OMPL benchmark log, in place (atomically).

    OMPL's post-run event gets a copy of the run's properties, so extra
    properties cannot reach the log through it; the saved log is rewritten
    instead, which is what ``readBenchmarkLog`` then puts into the database.

    Parameters
    ----------
    log : Path
    measured : dict
        Planner name (without ``geometric_``) -> list of per-run dicts.
    """
    lines = Path(log).read_text().splitlines()
    output, index, planner = [], 0, None
    while index < len(lines):
        line = lines[index]
        if line.startswith("geometric_") and index + 1 < len(lines) and lines[index + 1].endswith("common properties"):
            planner = line.removeprefix("geometric_")
        if planner is not None and line.endswith("properties for each run"):
            count = int(line.split()[0])
            own = lines[index + 1 : index + 1 + count]
            # A planner that reports a property of the same name (RRT* reports its iterations) keeps its own:
            # a second column of one name would break the database.
            taken = {property_line.rsplit(" ", 1)[0] for property_line in own}
            columns = {name: kind for name, kind in LOG_COLUMNS.items() if name not in taken}
            output.append(f"{count + len(columns)} properties for each run")
            output.extend(own)
            output.extend(f"{name} {kind}" for name, kind in columns.items())
            index += 1 + count
            runs_line = lines[index]
            run_count = int(runs_line.split()[0])
            output.append(runs_line)
            for run in range(run_count):
                values = measured.get(planner, [])
                extra = values[run] if run < len(values) else {}
                cells = []
                for name, kind in columns.items():
                    value = extra.get(name)
                    if value is None or (isinstance(value, float) and not math.isfinite(value)):
                        cells.append("")
                    elif kind == "BOOLEAN":
                        cells.append(str(int(bool(value))))
                    else:
                        cells.append(repr(float(value)) if kind == "REAL" else str(int(value)))
                output.append(lines[index + 1 + run].rstrip() + " " + "; ".join(cells) + "; ")
            index += 1 + run_count
            planner = None
            continue
        output.append(line)
        index += 1
    write_text_atomic(log, "\n".join(output) + "\n")


def write_database(out_dir: Path) -> None:
    """Build ``benchmark.db`` (Planner Arena's SQLite database) from ``out_dir/logs/*.log``, atomically."""
    logs = sorted((out_dir / "logs").glob("*.log"))
    database = out_dir / "benchmark.db"
    temporary = out_dir / ".benchmark.db.tmp"
    temporary.unlink(missing_ok=True)
    if logs:
        with contextlib.redirect_stdout(io.StringIO()):  # readBenchmarkLog prints a line per file
            ot.readBenchmarkLog(str(temporary), [str(log) for log in logs], False)
        temporary.replace(database)


def _format_setting(value):
    if isinstance(value, bool):
        return str(int(value))
    if value is None:
        return "none"
    return str(value)


def add_planner_settings(log: str | os.PathLike[str], settings: Mapping[str, Mapping[str, Any]]) -> None:
    """Write Python planners' settings into an OMPL benchmark log, in place (atomically).

    The OMPL 2.0.1 wheel does not bind ``params()`` or ``getSpecs()`` for Python planners, so OMPL's
    log says nothing of their configuration and that they report approximate solutions.  For each named
    planner this adds its settings to the planner's common properties (which ``readBenchmarkLog`` stores as
    the planner configuration, so Planner Arena tells ``sds`` from ``sds-var``), lists them in its specs
    and says that it reports approximate solutions.

    Parameters
    ----------
    log : Path
    settings : dict
        Planner name (without ``geometric_``) -> its settings by name.
    """
    lines = Path(log).read_text().splitlines()
    output, index = [], 0
    while index < len(lines):
        line = lines[index]
        spec = line.removeprefix("Planner ").removesuffix(" specs:") if line.startswith("Planner ") else None
        if spec in settings:
            output.append(line)
            index += 1
            while index < len(lines) and not lines[index].startswith(("Planner ", "|>>>")):
                current = lines[index]
                if current.startswith("Reports approximate solutions:"):
                    current = "Reports approximate solutions: Yes"
                elif current.startswith("Aware of the following parameters:"):
                    current = "Aware of the following parameters: " + " ".join(settings[spec])
                output.append(current)
                index += 1
            continue
        name = line.removeprefix("geometric_")
        if line.startswith("geometric_") and name in settings and index + 1 < len(lines) and \
                lines[index + 1].endswith("common properties"):
            count = int(lines[index + 1].split()[0])
            extra = [f"{key} = {_format_setting(value)}" for key, value in settings[name].items()]
            output.extend([line, f"{count + len(extra)} common properties", *lines[index + 2:index + 2 + count],
                           *extra])
            index += 2 + count
            continue
        output.append(line)
        index += 1
    write_text_atomic(log, "\n".join(output) + "\n")
