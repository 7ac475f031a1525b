name: random_30_014
description: 30 random obstacles, seed 14 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [6.574, 3.011, 5.8285]
  max: [8.722, 4.765, 7.4155]
- type: sphere
  center: [7.099, 6.731, 4.737]
  radius: 0.815
- type: cylinder
  base: [6.175, 6.888, 2.42]
  radius: 0.7565
  height: 3.54
- type: box
  min: [7.6675, 2.5935, 4.0235]
  max: [9.8725, 4.1865, 5.3825]
- type: sphere
  center: [6.346, 1.247, 2.23]
  radius: 1.084
- type: cylinder
  base: [8.411, 7.022, 7.599]
  radius: 0.9835
  height: 2.44
- type: box
  min: [6.078, 1.843, 7.1255]
  max: [7.996, 2.787, 8.0565]
- type: sphere
  center: [2.35, 7.551, 6.315]
  radius: 0.5525
- type: cylinder
  base: [6.511, 8.968, 6.749]
  radius: 0.687
  height: 2.022
- type: box
  min: [1.105, 6.1225, 6.756]
  max: [2.091, 8.4295, 7.938]
- type: sphere
  center: [4.727, 5.648, 8.984]
  radius: 1.107
- type: cylinder
  base: [2.626, 7.424, 4.099]
  radius: 0.4365
  height: 4.546
- type: box
  min: [0.1115, 1.373, 8.0875]
  max: [1.9665, 2.989, 9.5045]
- type: sphere
  center: [5.578, 4.702, 1.529]
  radius: 0.5075
- type: cylinder
  base: [4.148, 6.773, 6.12]
  radius: 0.9915
  height: 2.612
- type: box
  min: [0.5715, 3.2705, 6.8495]
  max: [1.8005, 4.3855, 7.7425]
- type: sphere
  center: [6.065, 5.006, 1.369]
  radius: 0.5175
- type: cylinder
  base: [3.061, 1.602, 7.367]
  radius: 0.8705
  height: 3.092
- type: box
  min: [3.364, 2.1605, 3.145]
  max: [4.984, 2.9395, 5.463]
- type: sphere
  center: [4.97, 1.618, 6.484]
  radius: 1.153
- type: cylinder
  base: [7.71, 4.565, 0.462]
  radius: 0.9815
  height: 2.29
- type: box
  min: [6.044, 0.596, 2.606]
  max: [8.276, 1.482, 3.336]
- type: sphere
  center: [1.747, 5.157, 3.993]
  radius: 0.762
- type: cylinder
  base: [7.149, 5.646, 5.14]
  radius: 0.325
  height: 1.746
- type: box
  min: [3.457, 3.116, 2.786]
  max: [5.615, 4.736, 3.992]
- type: sphere
  center: [5.87, 7.961, 2.552]
  radius: 0.66
- type: cylinder
  base: [2.052, 3.72, 7.739]
  radius: 1.1275
  height: 2.452
- type: box
  min: [6.612, 6.717, 2.85]
  max: [8.398, 8.691, 4.176]
- type: sphere
  center: [1.916, 7.283, 6.878]
  radius: 0.8055
- type: cylinder
  base: [2.766, 1.051, 4.03]
  radius: 0.471
  height: 3.936
