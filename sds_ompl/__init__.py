"""Six-Direction Search (Li et al., Sensors 2024) as an OMPL planner.

Layers, each importing only those below it: ``scene`` (files, schema,
obstacles) -> ``energy`` (eqs. 1-7) -> ``search`` (the SDS core on plain
arrays) -> ``planners`` (OMPL adapters) -> ``bench``; ``cli`` uses them all.
"""

from .clearance import path_clearance
from .energy import EnergyParams, ObstacleEnergy
from .errors import InputError, SceneError
from .irrt import IRRT
from .planners import SDS, scene_setup
from .scene import Scene, load_scene

__all__ = [
    "EnergyParams",
    "ObstacleEnergy",
    "Scene",
    "SceneError",
    "InputError",
    "load_scene",
    "SDS",
    "IRRT",
    "scene_setup",
    "path_clearance",
]
__version__ = "0.1.0"
