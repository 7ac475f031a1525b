name: random_16_007
description: 16 random obstacles, seed 7 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [5.4985, 7.608, 6.119]
  max: [6.5035, 8.748, 8.291]
- type: sphere
  center: [1.042, 7.57, 7.377]
  radius: 0.721
- type: cylinder
  base: [3.039, 4.561, 3.009]
  radius: 0.798
  height: 4.054
- type: box
  min: [5.533, 8.0605, 2.3825]
  max: [6.421, 9.7635, 3.0615]
- type: sphere
  center: [1.285, 5.119, 4.73]
  radius: 1.1255
- type: cylinder
  base: [4.975, 2.98, 0.133]
  radius: 0.473
  height: 1.922
- type: box
  min: [3.517, 0.489, 6.5475]
  max: [4.395, 1.571, 8.7325]
- type: sphere
  center: [5.078, 7.777, 6.118]
  radius: 0.9675
- type: cylinder
  base: [5.062, 7.971, 2.592]
  radius: 0.8385
  height: 2.596
- type: box
  min: [2.9425, 1.021, 6.7]
  max: [4.2255, 3.383, 8.362]
- type: sphere
  center: [5.84, 6.104, 6.412]
  radius: 0.4355
- type: cylinder
  base: [4.22, 1.774, 7.602]
  radius: 0.4935
  height: 2.282
- type: box
  min: [6.9325, 5.1475, 0.9395]
  max: [9.0535, 7.4485, 3.1665]
- type: sphere
  center: [5.558, 2.164, 2.54]
  radius: 1.135
- type: cylinder
  base: [8.072, 6.133, 4.527]
  radius: 0.6385
  height: 2.062
- type: box
  min: [0.511, 7.42, 3.766]
  max: [2.097, 8.6, 5.718]
