name: random_30_019
description: 30 random obstacles, seed 19 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [4.009, 7.8275, 2.2445]
  max: [4.717, 8.9865, 4.1375]
- type: sphere
  center: [7.248, 5.31, 3.493]
  radius: 1.1245
- type: cylinder
  base: [4.278, 5.906, 5.314]
  radius: 0.858
  height: 2.79
- type: box
  min: [5.7875, 7.3575, 0.6705]
  max: [6.5485, 9.3285, 2.0975]
- type: sphere
  center: [7.217, 5.315, 4.695]
  radius: 1.159
- type: cylinder
  base: [5.348, 1.888, 0.519]
  radius: 1.0355
  height: 3.644
- type: box
  min: [3.9435, 7.382, 6.768]
  max: [5.3185, 8.214, 8.864]
- type: sphere
  center: [4.992, 5.453, 5.066]
  radius: 0.333
- type: cylinder
  base: [1.502, 7.62, 0.634]
  radius: 0.9495
  height: 3.01
- type: box
  min: [4.192, 1.9455, 1.1515]
  max: [5.94, 2.7305, 1.8685]
- type: sphere
  center: [1.363, 5.828, 8.565]
  radius: 0.7865
- type: cylinder
  base: [4.825, 6.501, 0.952]
  radius: 0.9065
  height: 1.984
- type: box
  min: [8.119, 5.184, 6.668]
  max: [9.093, 6.482, 8.838]
- type: sphere
  center: [7.654, 5.708, 6.911]
  radius: 0.8125
- type: cylinder
  base: [4.983, 5.139, 2.478]
  radius: 0.3095
  height: 4.766
- type: box
  min: [6.1705, 2.135, 7.53]
  max: [7.2215, 2.803, 8.462]
- type: sphere
  center: [7.312, 7.96, 8.705]
  radius: 1.024
- type: cylinder
  base: [6.602, 1.444, 0.917]
  radius: 0.9425
  height: 1.534
- type: box
  min: [4.641, 0.554, 5.3355]
  max: [5.393, 2.91, 7.4165]
- type: sphere
  center: [2.628, 2.227, 6.684]
  radius: 0.5115
- type: cylinder
  base: [7.427, 4.062, 6.367]
  radius: 1.1285
  height: 2.23
- type: box
  min: [1.7125, 1.219, 2.0255]
  max: [3.4055, 2.375, 3.4805]
- type: sphere
  center: [8.176, 5.685, 4.413]
  radius: 0.3855
- type: cylinder
  base: [2.165, 5.864, 5.0]
  radius: 1.1415
  height: 1.69
- type: box
  min: [3.2515, 1.4915, 0.9315]
  max: [3.9985, 3.1225, 2.4345]
- type: sphere
  center: [1.873, 2.586, 2.508]
  radius: 0.7455
- type: cylinder
  base: [6.437, 8.2, 1.768]
  radius: 0.429
  height: 4.758
- type: box
  min: [2.4565, 5.339, 2.923]
  max: [3.6795, 6.675, 3.819]
- type: sphere
  center: [3.231, 5.927, 7.002]
  radius: 0.915
- type: cylinder
  base: [6.593, 2.95, 0.469]
  radius: 0.856
  height: 1.664
