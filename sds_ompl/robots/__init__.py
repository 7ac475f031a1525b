"""Robot models: the Mitsubishi RV-2F-D arm (kinematics, link geometry, URDF) and the check of a tool path."""

from .check import ArmCheck, check_path, check_scene_path, densify, link_clearances, robot_for_scene
from .rv2f import POINTING_DOWN, RV2F, Joint

__all__ = [
    "RV2F", "Joint", "POINTING_DOWN", "ArmCheck", "check_path", "check_scene_path", "densify", "link_clearances",
    "robot_for_scene",
]
