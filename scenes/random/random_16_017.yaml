name: random_16_017
description: 16 random obstacles, seed 17 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [7.1295, 1.7945, 4.815]
  max: [8.3925, 2.7815, 6.109]
- type: sphere
  center: [4.425, 5.891, 6.891]
  radius: 0.314
- type: cylinder
  base: [1.67, 8.982, 5.962]
  radius: 0.333
  height: 3.394
- type: box
  min: [0.339, 1.6225, 1.6125]
  max: [1.771, 3.2435, 3.0255]
- type: sphere
  center: [8.358, 7.519, 4.209]
  radius: 0.483
- type: cylinder
  base: [3.791, 8.929, 3.738]
  radius: 0.513
  height: 3.576
- type: box
  min: [4.3855, 2.345, 5.251]
  max: [5.8485, 4.121, 6.827]
- type: sphere
  center: [1.97, 8.27, 1.138]
  radius: 0.5795
- type: cylinder
  base: [5.94, 5.407, 5.503]
  radius: 0.7405
  height: 2.452
- type: box
  min: [4.879, 4.6605, 0.652]
  max: [5.889, 5.4115, 1.7]
- type: sphere
  center: [1.053, 3.346, 3.991]
  radius: 0.882
- type: cylinder
  base: [6.053, 5.158, 0.816]
  radius: 0.479
  height: 4.06
- type: box
  min: [4.887, 6.075, 6.1445]
  max: [6.605, 7.115, 7.5395]
- type: sphere
  center: [5.109, 1.089, 3.364]
  radius: 0.6235
- type: cylinder
  base: [5.391, 1.716, 1.925]
  radius: 1.114
  height: 2.138
- type: box
  min: [6.7875, 3.8545, 5.561]
  max: [9.0145, 5.4355, 6.445]
