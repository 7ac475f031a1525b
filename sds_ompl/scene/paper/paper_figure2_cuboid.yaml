name: paper_figure2_cuboid
description: >-
  The cuboid of Figure 2, whose first-layer coefficients the paper lists:
  x >= 2, x <= 8, y >= 3, y <= 7, z >= 1, z <= 5.
units: m
bounds: {low: [0, 0, 0], high: [10, 10, 10]}
start: [0, 0, 0]
goal: [10, 10, 10]
obstacles:
  - {type: box, min: [2, 3, 1], max: [8, 7, 5]}
