name: random_08_000
description: 8 random obstacles, seed 0 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [5.781, 2.126, 0.2065]
  max: [6.411, 4.19, 2.4495]
- type: sphere
  center: [5.853, 6.836, 5.349]
  radius: 1.1415
- type: cylinder
  base: [7.859, 1.269, 5.262]
  radius: 0.458
  height: 3.15
- type: box
  min: [2.986, 3.4775, 0.3445]
  max: [3.81, 5.2845, 2.1095]
- type: sphere
  center: [5.923, 4.069, 8.978]
  radius: 1.183
- type: cylinder
  base: [6.508, 4.111, 0.923]
  radius: 0.9495
  height: 2.316
- type: box
  min: [4.265, 7.3015, 7.8825]
  max: [5.509, 8.9305, 9.0615]
- type: sphere
  center: [5.754, 3.703, 4.133]
  radius: 1.101
