name: random_08_010
description: 8 random obstacles, seed 10 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [8.2135, 1.8995, 7.2055]
  max: [9.0825, 3.4225, 8.0505]
- type: sphere
  center: [6.512, 7.734, 4.404]
  radius: 1.161
- type: cylinder
  base: [5.606, 7.026, 5.675]
  radius: 1.14
  height: 3.884
- type: box
  min: [1.047, 7.6765, 1.636]
  max: [3.183, 8.8275, 3.982]
- type: sphere
  center: [5.143, 3.58, 3.259]
  radius: 0.8455
- type: cylinder
  base: [2.235, 2.998, 7.09]
  radius: 0.8405
  height: 1.738
- type: box
  min: [1.21, 1.937, 3.0645]
  max: [2.978, 4.045, 5.0615]
- type: sphere
  center: [3.716, 2.189, 4.656]
  radius: 0.694
