"""Shapes, transforms, meshes, closed-form distances and path clearance, and the FCL cross-check.

* :mod:`~sds_ompl.geometry.shapes`: Box, Sphere, Cylinder, ConvexPolytope, MeshObstacle;
* :mod:`~sds_ompl.geometry.transforms`: quaternions to rotation matrices;
* :mod:`~sds_ompl.geometry.meshes`: trimesh loading and cached CoACD decomposition;
* :mod:`~sds_ompl.geometry.primitives`: the one flattening of obstacles into convex primitives;
* :mod:`~sds_ompl.geometry.intersection`: compiled exact point and segment tests;
* :mod:`~sds_ompl.geometry.clearance`: exact signed distances and path clearance;
* :mod:`~sds_ompl.geometry.obstacle_geometry`: every layout of a scene's obstacles, built once;
* :mod:`~sds_ompl.geometry.fcl_check`: the same questions asked of FCL (imported on first use).
"""

from .clearance import ClearanceWorld, PathClearance, path_clearance
from .obstacle_geometry import ObstacleGeometry
from .primitives import Primitive, flatten_obstacles
from .shapes import Box, ConvexPolytope, Cylinder, MeshObstacle, Sphere
from .transforms import quaternion_to_matrix

__all__ = [
    "ClearanceWorld",
    "PathClearance",
    "path_clearance",
    "Primitive",
    "flatten_obstacles",
    "Box",
    "ConvexPolytope",
    "Cylinder",
    "MeshObstacle",
    "Sphere",
    "quaternion_to_matrix",
    "ObstacleGeometry",
]
