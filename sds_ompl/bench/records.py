"""The rows of a benchmark: one per run (:func:`result_row`, columns :data:`RUN_COLUMNS` with their units) and
the summary per scene and planner (:func:`summarise`)."""

import math
from collections.abc import Mapping
from typing import Any

import pandas as pd

from ..query import STATUS_NAMES

__all__ = ["INTEGER_COLUMNS", "RUN_COLUMNS", "result_row", "summarise"]

#: ``runs.csv`` columns, in order, with their units.  Lengths and clearances are in the scene's units;
#: times in seconds; energies are the paper's (dimensionless); ``iterations`` is the sweep count for SDS
#: and the number of tree (or roadmap) vertices for every other planner.
RUN_COLUMNS: dict[str, str] = {
    "scene": "scene name",
    "planner": "registry name",
    "run": "run index from 0",
    "seed": "the run's own OMPL seed, from the campaign seed, scene, planner and run (sds_ompl.bench.runs.run_seed)",
    "status": "exact, approximate, timeout, crash, invalid_start, invalid_goal, unrecognized_goal_type, ...",
    "solved": "OMPL found a path (exact or approximate)",
    "exact": "OMPL's exact solution",
    "time_s": "the solve's wall time, s (SimpleSetup.solve with a thread-free termination condition)",
    "iterations": "SDS sweeps; tree or roadmap vertices otherwise",
    "path_length": "length of the returned path",
    "segments": "segments of the returned path",
    "min_clearance": "exact minimum signed distance to the obstacles over whole segments (negative: inside)",
    "mean_clearance": "mean of the checker's clearance() over the waypoints (OMPL's 'solution clearance')",
    "collision_free": "no segment within TOL.contact (1e-9) of an obstacle, by the exact clearance",
    "smoothness": "OMPL's path smoothness (sum of squared turning terms; lower is smoother)",
    "total_energy": "E = L + w_c C of the path resampled to the energy's nodes (SDS: its own path)",
    "collision_energy": "C of that path",
    "path_energy": "L of that path",
    "nodes": "waypoints of the returned path",
    "simplified_length": "length after OMPL's PathSimplifier (empty without simplification)",
    "simplified_min_clearance": "exact minimum clearance of the simplified path",
    "arm_feasible": "the scene's robot can follow the path (sds_ompl.robots; empty without a robot block)",
    "arm_min_clearance": "smallest distance between the robot's links and the obstacles along the path, mm",
}

INTEGER_COLUMNS = ("run", "seed", "iterations", "segments", "nodes")


def _with_integer_columns(runs):
    return runs.astype({column: "Int64" for column in INTEGER_COLUMNS})


def _number(value):
    return None if value is None or (isinstance(value, float) and math.isnan(value)) else value


def result_row(
    scene: str,
    planner: str,
    run: int,
    seed: int,
    ompl_run: Mapping[str, Any],
    measured: Mapping[str, Any],
) -> dict[str, Any]:
    """One row of ``runs.csv``: the single definition of a benchmark result.

    Parameters
    ----------
    scene, planner : str
    run, seed : int
    ompl_run : dict
        OMPL's recorded properties of the run (``RunProperties.to_dict()``), keys with their types.
    measured : dict
        What the harness measured on the run's path (see :data:`RUN_COLUMNS`).

    Returns
    -------
    row : dict
        Keys exactly :data:`RUN_COLUMNS`.
    """

    def ompl(name, kind=float):
        for key, value in ompl_run.items():
            if key.rsplit(" ", 1)[0] == name:
                try:
                    return kind(float(value))
                except ValueError:
                    return None
        return None

    status_code = ompl("status", int)
    status = measured.get("status") or STATUS_NAMES.get(status_code, "unknown")
    solved = ompl("solution length") is not None  # OMPL records a solution's properties only when there is one
    row = {
        "scene": scene,
        "planner": planner,
        "run": int(run),
        "seed": int(seed),
        "status": status,
        "solved": solved and status in ("exact", "approximate"),
        "exact": status == "exact",
        "time_s": ompl("time"),
        "iterations": measured.get("iterations"),
        "path_length": ompl("solution length") if solved else None,
        "segments": ompl("solution segments", int) if solved else None,
        "min_clearance": measured.get("min_clearance"),
        "mean_clearance": ompl("solution clearance") if solved else None,
        "collision_free": measured.get("collision_free"),
        "smoothness": ompl("solution smoothness") if solved else None,
        "total_energy": measured.get("total_energy"),
        "collision_energy": measured.get("collision_energy"),
        "path_energy": measured.get("path_energy"),
        "nodes": measured.get("nodes"),
        "simplified_length": measured.get("simplified_length"),
        "simplified_min_clearance": measured.get("simplified_min_clearance"),
        "arm_feasible": measured.get("arm_feasible"),
        "arm_min_clearance": measured.get("arm_min_clearance"),
    }
    return {key: _number(row[key]) for key in RUN_COLUMNS}


def _quantiles(column):
    values = column.dropna()
    if values.empty:
        return (None, None, None)
    return tuple(float(values.quantile(q)) for q in (0.25, 0.5, 0.75))


def summarise(runs: pd.DataFrame) -> pd.DataFrame:
    """Per scene and planner: runs, success rates, and quartiles of time, iterations, length and clearance.

    Parameters
    ----------
    runs : pandas.DataFrame
        ``runs.csv``.

    Returns
    -------
    summary : pandas.DataFrame
        ``success_rate``: share of runs with an exact solution; ``exact_collision_free_rate``: exact and
        collision-free by the clearance module; ``*_q1``, ``*_median``, ``*_q3`` over the exact runs.
    """
    rows = []
    for (scene, planner), group in runs.groupby(["scene", "planner"], sort=False):
        exact = group[group["exact"].astype(bool)]
        row = {
            "scene": scene, "planner": planner, "runs": len(group),
            "success_rate": float(group["exact"].astype(bool).mean()),
            "exact_collision_free_rate": float(
                (group["exact"].astype(bool) & group["collision_free"].eq(True)).mean()
            ),
            "crashes": int((group["status"] == "crash").sum()),
        }
        for column in ("time_s", "iterations", "path_length", "min_clearance"):
            q1, median, q3 = _quantiles(exact[column])
            row.update({f"{column}_q1": q1, f"{column}_median": median, f"{column}_q3": q3})
        rows.append(row)
    return pd.DataFrame(rows)


