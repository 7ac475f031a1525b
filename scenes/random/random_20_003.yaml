name: random_20_003
description: 20 random obstacles, seed 3 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [0.861, 2.5095, 6.72]
  max: [2.509, 3.2785, 8.1]
- type: sphere
  center: [4.832, 2.278, 6.877]
  radius: 0.4025
- type: cylinder
  base: [4.445, 5.694, 5.136]
  radius: 1.1605
  height: 3.534
- type: box
  min: [5.394, 2.7735, 0.4295]
  max: [7.746, 3.9105, 1.5945]
- type: sphere
  center: [8.134, 5.681, 4.77]
  radius: 0.996
- type: cylinder
  base: [3.994, 1.727, 4.55]
  radius: 1.1385
  height: 3.468
- type: box
  min: [2.888, 5.887, 5.885]
  max: [3.882, 7.981, 7.669]
- type: sphere
  center: [6.462, 7.561, 4.429]
  radius: 0.983
- type: cylinder
  base: [7.798, 4.151, 3.711]
  radius: 0.4315
  height: 2.252
- type: box
  min: [7.3095, 2.3515, 5.017]
  max: [8.6285, 4.0545, 5.971]
- type: sphere
  center: [2.442, 6.975, 7.018]
  radius: 0.8105
- type: cylinder
  base: [7.807, 2.352, 6.368]
  radius: 0.8615
  height: 4.694
- type: box
  min: [6.6635, 6.9425, 0.959]
  max: [7.9285, 7.6955, 1.907]
- type: sphere
  center: [2.711, 7.869, 2.014]
  radius: 0.567
- type: cylinder
  base: [8.722, 6.665, 2.016]
  radius: 0.7905
  height: 1.386
- type: box
  min: [5.5365, 3.044, 4.9475]
  max: [7.3415, 4.848, 6.4885]
- type: sphere
  center: [5.438, 2.585, 4.961]
  radius: 0.413
- type: cylinder
  base: [7.193, 4.149, 0.0]
  radius: 0.775
  height: 3.868
- type: box
  min: [3.4565, 3.43, 7.663]
  max: [4.7635, 4.658, 8.889]
- type: sphere
  center: [4.846, 1.746, 5.374]
  radius: 1.1295
