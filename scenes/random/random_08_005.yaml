name: random_08_005
description: 8 random obstacles, seed 5 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [6.883, 7.1155, 4.478]
  max: [7.997, 7.8125, 5.768]
- type: sphere
  center: [4.268, 1.362, 1.39]
  radius: 1.1995
- type: cylinder
  base: [4.48, 8.793, 6.694]
  radius: 1.06
  height: 2.974
- type: box
  min: [5.8695, 0.3945, 5.087]
  max: [6.9585, 2.5775, 5.803]
- type: sphere
  center: [6.433, 7.961, 2.819]
  radius: 1.106
- type: cylinder
  base: [6.66, 1.01, 3.842]
  radius: 0.693
  height: 2.37
- type: box
  min: [6.5215, 2.8285, 1.173]
  max: [8.3785, 4.2355, 3.211]
- type: sphere
  center: [2.884, 3.558, 7.399]
  radius: 0.7565
