name: random_12_006
description: 12 random obstacles, seed 6 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [4.668, 2.5575, 3.0835]
  max: [5.942, 4.9345, 4.8225]
- type: sphere
  center: [6.395, 3.64, 6.439]
  radius: 0.4105
- type: cylinder
  base: [1.071, 8.83, 6.643]
  radius: 1.0065
  height: 1.946
- type: box
  min: [7.389, 3.9925, 5.2725]
  max: [8.209, 4.9275, 6.7675]
- type: sphere
  center: [7.076, 5.319, 1.855]
  radius: 1.0795
- type: cylinder
  base: [5.695, 3.553, 2.773]
  radius: 1.0985
  height: 3.142
- type: box
  min: [8.1385, 2.627, 7.065]
  max: [9.3895, 3.789, 9.251]
- type: sphere
  center: [1.524, 7.933, 7.622]
  radius: 1.105
- type: cylinder
  base: [7.201, 4.495, 0.0]
  radius: 0.9235
  height: 4.706
- type: box
  min: [1.8225, 2.469, 7.0245]
  max: [2.5875, 3.563, 8.4375]
- type: sphere
  center: [4.347, 5.342, 7.949]
  radius: 0.868
- type: cylinder
  base: [2.687, 4.597, 7.339]
  radius: 1.1185
  height: 3.122
