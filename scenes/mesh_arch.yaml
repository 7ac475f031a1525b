name: mesh_arch
description: >-
  A non-convex gate (STL mesh) whose beam blocks the straight line; a path can pass under the beam,
  over it or around the legs.
units: m
bounds: {low: [0, 0, 0], high: [10, 10, 10]}
start: [0, 0, 0]
goal: [10, 10, 10]
obstacles:
  - {type: mesh, file: meshes/arch.stl}
