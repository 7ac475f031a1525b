"""OMPL adapters: the only place that touches ``ompl.base.Planner``.

* :mod:`~sds_ompl.planners.problem`: state space, conversions, ``scene_setup``, segment checks;
* :mod:`~sds_ompl.planners.validity`: the exact validity checker and motion validator;
* :mod:`~sds_ompl.planners.base`: what the Python planners share (no exception escapes into OMPL);
* :mod:`~sds_ompl.planners.sds`: SDS, its settings (:mod:`~sds_ompl.planners.sds_options`), what a solve did
  (:mod:`~sds_ompl.planners.sds_run`) and its seed and fallback planners (:mod:`~sds_ompl.planners.sds_seeding`);
* :mod:`~sds_ompl.planners.irrt`: IRRT;
* :mod:`~sds_ompl.planners.registry`: planner names and how to build them.
"""

from .base import PythonPlanner
from .irrt import IRRT
from .problem import (
    array_to_path,
    invalid_segments,
    path_dimension,
    path_to_array,
    scene_setup,
    scene_space,
    set_state,
)
from .registry import PLANNERS, PlannerSpec, make_planner, planner_names, register_planner
from .sds import CULL_FROM_OBSTACLES, SDS, SDSWarning, clearance_energy
from .sds_options import SDSEnergy, SDSRepair, SDSSearch, SDSSmoothing, sds_keywords
from .sds_run import SDSRun
from .validity import (
    CollisionWorld,
    ExactMotionValidator,
    ExactValidityChecker,
    SceneMotionValidator,
    SceneValidityChecker,
)

__all__ = [
    "PythonPlanner",
    "IRRT",
    "SDS",
    "SDSWarning",
    "SDSEnergy",
    "SDSSearch",
    "SDSRepair",
    "SDSSmoothing",
    "SDSRun",
    "sds_keywords",
    "clearance_energy",
    "CULL_FROM_OBSTACLES",
    "array_to_path",
    "invalid_segments",
    "path_dimension",
    "path_to_array",
    "scene_setup",
    "scene_space",
    "set_state",
    "PLANNERS",
    "PlannerSpec",
    "make_planner",
    "register_planner",
    "planner_names",
    "CollisionWorld",
    "ExactMotionValidator",
    "ExactValidityChecker",
    "SceneMotionValidator",
    "SceneValidityChecker",
]
