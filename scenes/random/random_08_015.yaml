name: random_08_015
description: 8 random obstacles, seed 15 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [6.2015, 6.7125, 3.3235]
  max: [6.8825, 8.3415, 4.1865]
- type: sphere
  center: [6.75, 3.763, 4.656]
  radius: 1.1785
- type: cylinder
  base: [5.441, 8.533, 0.13]
  radius: 1.1005
  height: 2.034
- type: box
  min: [4.157, 7.8375, 2.4775]
  max: [6.393, 9.2785, 4.8185]
- type: sphere
  center: [7.114, 7.267, 3.892]
  radius: 0.829
- type: cylinder
  base: [3.068, 6.381, 0.693]
  radius: 0.522
  height: 1.82
- type: box
  min: [2.4735, 1.8925, 0.6425]
  max: [3.6905, 3.3355, 1.9935]
- type: sphere
  center: [8.196, 1.711, 5.992]
  radius: 0.614
