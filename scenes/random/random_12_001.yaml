name: random_12_001
description: 12 random obstacles, seed 1 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [3.941, 8.0235, 1.472]
  max: [6.249, 9.1845, 2.834]
- type: sphere
  center: [7.622, 4.274, 5.397]
  radius: 0.325
- type: cylinder
  base: [3.638, 7.307, 2.1]
  radius: 0.708
  height: 2.652
- type: box
  min: [2.0755, 2.3625, 5.8205]
  max: [3.1805, 3.8355, 8.1855]
- type: sphere
  center: [8.693, 6.798, 5.33]
  radius: 0.549
- type: cylinder
  base: [5.129, 1.927, 3.737]
  radius: 0.999
  height: 4.502
- type: box
  min: [0.961, 4.352, 3.6075]
  max: [1.673, 6.106, 5.7425]
- type: sphere
  center: [5.744, 3.081, 7.719]
  radius: 0.7585
- type: cylinder
  base: [2.183, 7.557, 4.422]
  radius: 1.0085
  height: 4.088
- type: box
  min: [1.456, 0.563, 7.1175]
  max: [3.606, 2.741, 8.5665]
- type: sphere
  center: [3.192, 1.057, 6.166]
  radius: 0.948
- type: cylinder
  base: [2.722, 6.115, 5.972]
  radius: 1.1675
  height: 2.936
