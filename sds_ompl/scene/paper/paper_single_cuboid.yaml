name: paper_single_cuboid
description: >-
  Section 3.1 (Tables 1-2): one cuboid with vertices (3,3,0)..(8,8,8) in a [0,10]^3 workspace;
  the straight start-goal line gives total energy 13.180 in the paper.
units: m
bounds: {low: [0, 0, 0], high: [10, 10, 10]}
start: [0, 0, 0]
goal: [10, 10, 10]
obstacles:
  - {type: box, min: [3, 3, 0], max: [8, 8, 8]}
