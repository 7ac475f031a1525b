name: random_20_018
description: 20 random obstacles, seed 18 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [3.8195, 5.566, 2.4395]
  max: [4.5685, 7.912, 4.0545]
- type: sphere
  center: [6.155, 5.615, 4.803]
  radius: 0.41
- type: cylinder
  base: [8.259, 8.109, 6.776]
  radius: 0.323
  height: 3.622
- type: box
  min: [5.1385, 5.0925, 1.7035]
  max: [6.8655, 7.1095, 2.3165]
- type: sphere
  center: [8.368, 2.045, 4.006]
  radius: 0.7955
- type: cylinder
  base: [4.102, 8.043, 2.447]
  radius: 1.086
  height: 3.452
- type: box
  min: [6.8435, 1.546, 2.0515]
  max: [8.7545, 2.372, 2.6825]
- type: sphere
  center: [2.525, 4.158, 6.621]
  radius: 0.93
- type: cylinder
  base: [1.415, 1.18, 0.851]
  radius: 0.9765
  height: 2.454
- type: box
  min: [2.616, 1.786, 7.583]
  max: [4.91, 4.064, 9.479]
- type: sphere
  center: [6.212, 5.594, 4.275]
  radius: 0.9275
- type: cylinder
  base: [6.872, 5.946, 3.019]
  radius: 0.9535
  height: 3.758
- type: box
  min: [1.327, 2.1865, 5.478]
  max: [3.161, 3.8515, 7.272]
- type: sphere
  center: [8.385, 1.574, 5.084]
  radius: 0.599
- type: cylinder
  base: [1.386, 1.314, 2.475]
  radius: 0.3745
  height: 1.218
- type: box
  min: [5.3685, 2.786, 7.7815]
  max: [7.0075, 4.588, 9.9285]
- type: sphere
  center: [2.787, 2.916, 7.432]
  radius: 1.1985
- type: cylinder
  base: [8.895, 2.036, 0.54]
  radius: 0.9805
  height: 2.55
- type: box
  min: [3.1325, 4.349, 7.7585]
  max: [4.2615, 5.919, 8.5195]
- type: sphere
  center: [6.198, 4.234, 2.627]
  radius: 1.052
