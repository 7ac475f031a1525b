"""Six-Direction Search (Li et al., Sensors 2024) as an OMPL planner.

Layers, each importing only those below it: ``scene`` (files, schema,
obstacles) -> ``energy`` (eqs. 1-7) -> ``search`` (the SDS core on plain
arrays) -> ``planners`` (OMPL adapters) -> ``bench``; ``cli`` uses them all.
"""

from .energy import EnergyParams, ObstacleEnergy
from .errors import SceneError
from .scene import Scene, load_scene

__all__ = ["EnergyParams", "ObstacleEnergy", "Scene", "SceneError", "load_scene"]
__version__ = "0.1.0"
