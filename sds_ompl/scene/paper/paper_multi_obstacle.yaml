name: paper_multi_obstacle
description: >-
  Section 3.4 (Table 3): a cuboid, a vertical cylinder and a sphere, start (0,0,0), goal (10,10,10).
units: m
bounds: {low: [0, 0, 0], high: [10, 10, 10]}
start: [0, 0, 0]
goal: [10, 10, 10]
obstacles:
  - {type: box, min: [3, 2, 0], max: [6, 4, 7]}
  - {type: cylinder, base: [2, 8, 0], radius: 1, height: 8}
  - {type: sphere, center: [7, 7, 7], radius: 1.5}
