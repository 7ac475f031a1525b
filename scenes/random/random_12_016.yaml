name: random_12_016
description: 12 random obstacles, seed 16 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [4.9215, 3.5865, 1.4335]
  max: [6.1485, 5.3055, 2.0725]
- type: sphere
  center: [7.997, 7.832, 1.354]
  radius: 1.022
- type: cylinder
  base: [2.24, 6.533, 7.775]
  radius: 1.1865
  height: 1.788
- type: box
  min: [3.5895, 2.419, 7.9785]
  max: [4.7285, 4.029, 9.3115]
- type: sphere
  center: [2.11, 4.078, 7.155]
  radius: 0.672
- type: cylinder
  base: [1.612, 6.839, 4.038]
  radius: 1.0215
  height: 4.708
- type: box
  min: [7.082, 7.591, 8.344]
  max: [8.8, 8.859, 9.048]
- type: sphere
  center: [6.589, 6.053, 6.192]
  radius: 0.306
- type: cylinder
  base: [1.562, 8.914, 4.841]
  radius: 0.771
  height: 4.09
- type: box
  min: [5.4305, 3.3805, 3.072]
  max: [7.2355, 4.2395, 4.034]
- type: sphere
  center: [2.575, 4.682, 5.915]
  radius: 0.753
- type: cylinder
  base: [1.709, 2.287, 6.316]
  radius: 0.6175
  height: 1.472
