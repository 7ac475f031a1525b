"""What a benchmark campaign runs: its planners, scenes, runs, limits and options, checked before anything runs."""

import importlib
from dataclasses import dataclass, field
from typing import Any

from ..planners.registry import resolve_planner_name
from .supervisor import DEFAULT_GRACE

__all__ = ["DEFAULT_PLANNERS", "MEMORY_LIMIT_MB", "Campaign", "CampaignError"]

DEFAULT_PLANNERS: list[str] = ["sds", "sds-var", "sds-reduce", "sds-0.01", "rrt", "rrtconnect", "irrt"]

#: The memory limit OMPL's log records per run, MB (recorded, not enforced: OMPL's loop enforces it).
MEMORY_LIMIT_MB = 4096.0


class CampaignError(ValueError):
    """A campaign that cannot start: a scene given twice, a Dask scheduler out of reach.

    Attributes
    ----------
    field : str
        What is at fault, as the command line names it (``SCENE``, ``--scheduler``).
    """

    def __init__(self, field: str, message: str):
        super().__init__(message)
        self.field = field


@dataclass(frozen=True)
class Campaign:
    """What a benchmark campaign runs.

    Attributes
    ----------
    scenes : list of str
        Scene files.
    planners : list of str
        Registry names.
    runs : int
        Runs per scene and planner.
    time_limit : float
        Seconds per run.
    seed : int
        The campaign seed: each run is seeded with :func:`~sds_ompl.bench.runs.run_seed` of it, the scene,
        the planner and the run index.
    simplify : bool
        Also simplify each path with OMPL's PathSimplifier and report it.
    save_paths : bool
        Write every run's path as CSV.
    grace : float
        Seconds a solve may run past ``time_limit`` before its worker is stopped and the run is a timeout.
    plugins : list of str
        Modules every worker imports first: they may register planners
        (:func:`sds_ompl.planners.registry.register_planner`) that the campaign then names.
    """

    scenes: list[str]
    planners: list[str] = field(default_factory=lambda: list(DEFAULT_PLANNERS))
    runs: int = 20
    time_limit: float = 10.0
    seed: int = 1
    simplify: bool = True
    save_paths: bool = False
    grace: float = DEFAULT_GRACE
    plugins: list[str] = field(default_factory=list)

    def __post_init__(self):
        for module in self.plugins:
            importlib.import_module(module)
        # OMPL's spellings (RRTConnect) name the registry's planners, so the rows carry one name each
        object.__setattr__(self, "planners", [resolve_planner_name(name) for name in self.planners])
        repeated = sorted({name for name in self.planners if self.planners.count(name) > 1})
        if repeated:
            raise ValueError(f"planners named more than once: {', '.join(repeated)}")
        if self.runs < 1:
            raise ValueError(f"runs must be >= 1, got {self.runs}")
        if not self.time_limit > 0:
            raise ValueError(f"time_limit must be > 0, got {self.time_limit}")
        if not self.grace >= 0:
            raise ValueError(f"grace must be >= 0, got {self.grace}")

    def scene_config(self) -> dict[str, Any]:
        """dict: the settings that make a finished scene reusable by ``resume``."""
        return {"planners": list(self.planners), "runs": self.runs, "time_limit": self.time_limit,
                "seed": self.seed, "simplify": self.simplify, "save_paths": self.save_paths,
                "plugins": list(self.plugins)}
