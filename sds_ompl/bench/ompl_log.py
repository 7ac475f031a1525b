"""OMPL's benchmark log, written from this package's own run loop, and the Planner Arena database built from it.

The format is the one ``ompl::tools::Benchmark::saveResultsToStream`` writes and
``ompl.tools.readBenchmarkLog`` reads: an experiment header, then per planner its
common properties (its configuration, which Planner Arena shows), the names and
types of the per-run properties, and one line per run.
"""

import contextlib
import io
import math
import os
import platform
import shutil
import socket
import subprocess
from collections.abc import Mapping, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

from ompl import tools as ot

from ..files import write_text_atomic

__all__ = ["LOG_COLUMNS", "STATUS_ENUM", "format_log", "write_log", "write_database", "cpu_info"]

#: This package's per-run columns added to OMPL's (and so to the Planner Arena database), with OMPL's types.
LOG_COLUMNS: dict[str, str] = {
    "seed": "INTEGER",
    "iterations": "INTEGER",
    "min_clearance": "REAL",
    "collision_free": "BOOLEAN",
    "total_energy": "REAL",
    "collision_energy": "REAL",
    "path_energy": "REAL",
    "simplified_length": "REAL",
    "simplified_min_clearance": "REAL",
    "arm_feasible": "BOOLEAN",
    "arm_min_clearance": "REAL",
}

#: OMPL's ``PlannerStatus`` descriptions, by code, as its log's enum line lists them.
STATUS_ENUM: list[str] = [
    "Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
    "Approximate solution", "Exact solution", "Crash", "Abort", "Infeasible",
]


def cpu_info() -> str:
    """str: ``lscpu``'s report, as OMPL's log carries it (empty where ``lscpu`` is missing)."""
    if shutil.which("lscpu") is None:
        return ""
    try:
        return subprocess.run(["lscpu"], capture_output=True, text=True, timeout=10, check=False).stdout
    except (OSError, subprocess.SubprocessError):
        return ""


def _cell(value, kind):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if kind == "BOOLEAN":
        return str(int(bool(value)))
    return repr(float(value)) if kind == "REAL" else str(int(value))


def format_log(
    experiment: Mapping[str, Any],
    setup: str,
    planners: Mapping[str, Mapping[str, str]],
    records: Mapping[str, Sequence[Mapping[str, Any]]],
) -> str:
    """The text of an OMPL benchmark log.

    Parameters
    ----------
    experiment : dict
        ``name``, ``started`` (``YYYY-MM-DD HH:MM:SS``), ``seed``, ``time_limit`` (s), ``memory_limit`` (MB),
        ``runs``, ``duration`` (s spent), optional ``host`` and ``cpu``.
    setup : str
        The setup's description (``SimpleSetup.print()`` and the planners' specs).
    planners : dict
        Planner name (without ``geometric_``) -> its common properties by name.
    records : dict
        Planner name -> its runs in order, each with ``properties`` (OMPL's ``"name TYPE"`` -> string) and
        ``measured`` (this package's :data:`LOG_COLUMNS`, by name) and ``seed``.

    Returns
    -------
    text : str
    """
    lines = [
        f"OMPL version {metadata.version('ompl')}",
        f"Experiment {experiment['name']}",
        "0 experiment properties",
        f"Running on {experiment.get('host') or socket.gethostname() or platform.node() or 'UNKNOWN'}",
        f"Starting at {experiment['started']}",
        "<<<|", setup.rstrip("\n"), "|>>>",
        "<<<|", str(experiment.get("cpu", "")).rstrip("\n"), "|>>>",
        f"{int(experiment['seed'])} is the random seed",
        f"{float(experiment['time_limit']):g} seconds per run",
        f"{float(experiment['memory_limit']):g} MB per run",
        f"{int(experiment['runs'])} runs per planner",
        f"{float(experiment['duration']):g} seconds spent to collect the data",
        "1 enum type",
        "status|" + "|".join(STATUS_ENUM),
        f"{len(planners)} planners",
    ]
    for name, common in planners.items():
        runs = list(records.get(name, []))
        lines.append(f"geometric_{name}")
        lines.append(f"{len(common)} common properties")
        lines.extend(f"{key} = {common[key]}" for key in sorted(common))
        ompl_names = sorted({key for record in runs for key in record["properties"]})
        own = [key for key in ompl_names if key.rsplit(" ", 1)[0] not in LOG_COLUMNS]
        lines.append(f"{len(own) + len(LOG_COLUMNS)} properties for each run")
        lines.extend(own)
        lines.extend(f"{column} {kind}" for column, kind in LOG_COLUMNS.items())
        lines.append(f"{len(runs)} runs")
        for record in runs:
            values = {**record.get("measured", {}), "seed": record.get("seed")}
            cells = [record["properties"].get(key, "") for key in own]
            cells += [_cell(values.get(column), kind) for column, kind in LOG_COLUMNS.items()]
            lines.append("".join(f"{cell}; " for cell in cells))
        lines.append(".")
    return "\n".join(lines) + "\n"


def write_log(path: str | os.PathLike[str], *args: Any, **kwargs: Any) -> None:
    """Write :func:`format_log`'s text to ``path``, atomically."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, format_log(*args, **kwargs))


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
