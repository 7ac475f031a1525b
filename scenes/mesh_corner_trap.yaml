name: mesh_corner_trap
description: >-
  Three walls (OBJ mesh) meeting in a corner that faces the start: the straight line runs into the
  concave corner, a local minimum for energy descent. The mesh is modelled around its origin and placed here.
units: m
bounds: {low: [0, 0, 0], high: [10, 10, 10]}
start: [0, 0, 0]
goal: [10, 10, 10]
obstacles:
  - {type: mesh, file: meshes/corner_trap.obj, scale: 1.0, translation: [6, 6, 6], rotation: [1, 0, 0, 0]}
  - {type: sphere, center: [2, 8, 5], radius: 1}
