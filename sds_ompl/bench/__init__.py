"""Benchmarks: one planning query and its measurement, the harness, OMPL's log and database, plots."""

from ..query import STATUS_NAMES, measure_run, plan, quiet_ompl, seed_ompl, timed_solves, warm_up
from .harness import DEFAULT_PLANNERS, RUN_COLUMNS, Campaign, result_row, run_campaign, summarise
from .ompl_log import format_log
from .runs import SceneRunner, run_seed

__all__ = [
    "DEFAULT_PLANNERS",
    "RUN_COLUMNS",
    "Campaign",
    "result_row",
    "run_campaign",
    "SceneRunner",
    "run_seed",
    "summarise",
    "format_log",
    "STATUS_NAMES",
    "measure_run",
    "plan",
    "quiet_ompl",
    "seed_ompl",
    "timed_solves",
    "warm_up",
]
