"""Six-Direction Search (Li et al., Sensors 2024) as an OMPL planner.

Subpackages, each importing only those below it: ``core`` (numpy and numba:
the energy, eqs. 1-7, and the search, eqs. 8-9 and Algorithm 1) ->
``geometry`` (shapes, meshes, exact distances) -> ``scene`` (files and
schema) -> ``planners`` (the OMPL adapters) -> ``robots`` (the RV-2F-D) ->
``query`` (one planning query and its measurement, what ``sds-ompl plan``
runs) -> ``bench`` (the harness); ``cli`` uses them all.

The names that need OMPL (``SDS``, ``IRRT``, ``scene_setup``) are imported
on first use (PEP 562), so ``import sds_ompl.core`` loads neither OMPL nor FCL.
"""

from importlib import import_module

__all__ = [
    "EnergyParams",
    "ObstacleEnergy",
    "Scene",
    "SceneError",
    "InputError",
    "load_scene",
    "path_clearance",
    "SDS",
    "IRRT",
    "scene_setup",
    "ExactValidityChecker",
    "ExactMotionValidator",
    "Box",
    "Sphere",
]
__version__ = "0.1.0"

_HOMES = {
    "EnergyParams": "sds_ompl.core.energy",
    "ObstacleEnergy": "sds_ompl.core.energy",
    "Scene": "sds_ompl.scene.loader",
    "load_scene": "sds_ompl.scene.loader",
    "SceneError": "sds_ompl.errors",
    "InputError": "sds_ompl.errors",
    "path_clearance": "sds_ompl.geometry.clearance",
    "SDS": "sds_ompl.planners.sds",
    "IRRT": "sds_ompl.planners.irrt",
    "scene_setup": "sds_ompl.planners.problem",
    "ExactValidityChecker": "sds_ompl.planners.validity",
    "ExactMotionValidator": "sds_ompl.planners.validity",
    "Box": "sds_ompl.geometry.shapes",
    "Sphere": "sds_ompl.geometry.shapes",
}


def __getattr__(name):
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module 'sds_ompl' has no attribute {name!r}")
    value = getattr(import_module(home), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted([*globals(), *__all__])
