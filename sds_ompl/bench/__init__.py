"""Benchmarks: one planning query and its measurement, the harness, OMPL's log and database, plots."""

from .harness import DEFAULT_PLANNERS, RUN_COLUMNS, Campaign, result_row, run_campaign, run_scene, summarise
from .ompl_log import add_columns_to_log
from .query import STATUS_NAMES, measure_run, plan, quiet_ompl, seed_ompl, timed_solves, warm_up

__all__ = [
    "DEFAULT_PLANNERS",
    "RUN_COLUMNS",
    "Campaign",
    "result_row",
    "run_campaign",
    "run_scene",
    "summarise",
    "add_columns_to_log",
    "STATUS_NAMES",
    "measure_run",
    "plan",
    "quiet_ompl",
    "seed_ompl",
    "timed_solves",
    "warm_up",
]
