"""Framework-free numerics of the paper: numpy and numba only, no OMPL, no FCL.

* :mod:`~sds_ompl.core.energy`: the obstacle network (eqs. 1-6) and path energy (eq. 7);
* :mod:`~sds_ompl.core.search`: the six-direction search (eq. 8), variable step (eq. 9) and path node
  reduction (Algorithm 1), on plain arrays;
* :mod:`~sds_ompl.core.repair`: the repair policy (heavier weight or half the step) over an injected ``segments_valid``;
* :mod:`~sds_ompl.core.irrt`: the IRRT tree search over injected sampling and validity callables;
* :mod:`~sds_ompl.core.paths`: straight line, resampling, length;
* :mod:`~sds_ompl.core.tolerances`: every numerical tolerance, named.
"""

from .energy import EnergyParams, ObstacleEnergy, PackedObstacles, PathEnergy, pack_obstacles, path_energy
from .irrt import IRRTSettings, IRRTTree, irrt_search
from .paths import check_points, path_length, resample_path, straight_line
from .repair import RepairedSearch, search_with_repairs
from .search import SearchOptions, SearchResult, evaluate_path, six_direction_search
from .tolerances import TOL, Tolerances

__all__ = [
    "EnergyParams",
    "ObstacleEnergy",
    "PackedObstacles",
    "PathEnergy",
    "pack_obstacles",
    "path_energy",
    "IRRTSettings",
    "IRRTTree",
    "irrt_search",
    "check_points",
    "path_length",
    "resample_path",
    "straight_line",
    "RepairedSearch",
    "search_with_repairs",
    "SearchOptions",
    "SearchResult",
    "evaluate_path",
    "six_direction_search",
    "TOL",
    "Tolerances",
]
