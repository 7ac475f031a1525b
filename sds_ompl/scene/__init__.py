"""Scene files: the YAML loader and its JSON Schema, and the seeded random-scene generator."""

from .loader import Scene, load_scene, scene_from_dict, scene_schema
from .random_scenes import constant_density_scene_document, random_scene_document, write_random_scene

__all__ = ["Scene", "load_scene", "scene_from_dict", "scene_schema", "random_scene_document", "write_random_scene",
           "constant_density_scene_document"]
