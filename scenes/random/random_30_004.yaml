name: random_30_004
description: 30 random obstacles, seed 4 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [8.171, 4.2445, 8.171]
  max: [8.917, 5.9375, 9.449]
- type: sphere
  center: [7.415, 2.396, 7.973]
  radius: 0.7895
- type: cylinder
  base: [4.444, 7.312, 6.601]
  radius: 0.633
  height: 4.544
- type: box
  min: [1.2735, 4.972, 6.219]
  max: [3.5705, 6.77, 7.059]
- type: sphere
  center: [4.983, 4.949, 5.002]
  radius: 1.1625
- type: cylinder
  base: [5.177, 6.129, 6.239]
  radius: 0.824
  height: 4.548
- type: box
  min: [4.4385, 5.4825, 3.8145]
  max: [5.4295, 7.3295, 5.8015]
- type: sphere
  center: [2.526, 4.679, 3.895]
  radius: 0.4535
- type: cylinder
  base: [8.074, 4.058, 5.349]
  radius: 0.338
  height: 3.134
- type: box
  min: [6.949, 2.033, 3.3225]
  max: [8.175, 4.383, 4.6955]
- type: sphere
  center: [4.998, 8.648, 8.226]
  radius: 0.6555
- type: cylinder
  base: [1.86, 4.138, 7.269]
  radius: 1.126
  height: 1.484
- type: box
  min: [6.5465, 5.6095, 1.97]
  max: [8.0575, 6.3385, 3.83]
- type: sphere
  center: [5.214, 6.637, 1.705]
  radius: 0.8805
- type: cylinder
  base: [3.684, 6.073, 4.541]
  radius: 0.8555
  height: 2.01
- type: box
  min: [1.174, 3.165, 4.1095]
  max: [1.976, 4.967, 5.5865]
- type: sphere
  center: [5.003, 5.78, 8.479]
  radius: 0.83
- type: cylinder
  base: [6.551, 3.581, 5.111]
  radius: 0.7595
  height: 3.862
- type: box
  min: [1.79, 2.1625, 2.3045]
  max: [3.138, 4.3955, 4.3675]
- type: sphere
  center: [7.573, 6.049, 1.066]
  radius: 0.5575
- type: cylinder
  base: [3.91, 5.404, 6.117]
  radius: 0.6075
  height: 3.342
- type: box
  min: [4.8015, 4.931, 3.706]
  max: [5.6045, 7.145, 6.052]
- type: sphere
  center: [7.665, 3.83, 6.071]
  radius: 0.9935
- type: cylinder
  base: [1.679, 8.519, 1.368]
  radius: 1.167
  height: 3.128
- type: box
  min: [6.6005, 8.2475, 5.6705]
  max: [8.7035, 9.5525, 7.6215]
- type: sphere
  center: [4.077, 8.439, 7.188]
  radius: 0.6415
- type: cylinder
  base: [8.401, 6.545, 1.887]
  radius: 0.8825
  height: 3.462
- type: box
  min: [7.459, 3.7695, 2.829]
  max: [8.727, 4.8765, 4.291]
- type: sphere
  center: [7.059, 7.997, 6.062]
  radius: 1.007
- type: cylinder
  base: [1.677, 6.005, 0.0]
  radius: 0.91
  height: 2.958
