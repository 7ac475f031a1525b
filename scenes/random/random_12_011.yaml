name: random_12_011
description: 12 random obstacles, seed 11 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [1.703, 4.561, 4.6765]
  max: [2.355, 5.427, 6.9475]
- type: sphere
  center: [1.563, 2.038, 8.587]
  radius: 0.8595
- type: cylinder
  base: [6.303, 3.202, 0.582]
  radius: 1.009
  height: 3.044
- type: box
  min: [7.05, 4.5945, 8.1115]
  max: [8.018, 6.1915, 9.5825]
- type: sphere
  center: [3.826, 5.733, 2.882]
  radius: 1.022
- type: cylinder
  base: [4.737, 3.217, 0.799]
  radius: 1.1065
  height: 1.732
- type: box
  min: [5.8915, 2.288, 7.7305]
  max: [6.8825, 2.948, 8.6915]
- type: sphere
  center: [3.766, 4.751, 8.249]
  radius: 0.9275
- type: cylinder
  base: [2.279, 8.971, 4.017]
  radius: 0.922
  height: 1.322
- type: box
  min: [7.1815, 5.3225, 3.0145]
  max: [8.3525, 6.0835, 3.9255]
- type: sphere
  center: [1.197, 7.713, 4.73]
  radius: 0.4145
- type: cylinder
  base: [1.495, 5.787, 7.224]
  radius: 0.324
  height: 1.884
