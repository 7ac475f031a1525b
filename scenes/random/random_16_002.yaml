name: random_16_002
description: 16 random obstacles, seed 2 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [2.7105, 2.548, 6.5585]
  max: [3.4755, 4.228, 8.4695]
- type: sphere
  center: [2.503, 1.441, 3.2]
  radius: 0.8915
- type: cylinder
  base: [4.461, 6.354, 2.552]
  radius: 0.87
  height: 3.66
- type: box
  min: [3.373, 1.396, 2.77]
  max: [4.893, 3.6, 4.766]
- type: sphere
  center: [3.545, 8.394, 4.767]
  radius: 0.9245
- type: cylinder
  base: [2.615, 8.076, 5.106]
  radius: 1.0645
  height: 2.664
- type: box
  min: [4.4385, 4.645, 7.0445]
  max: [5.8275, 6.851, 8.7495]
- type: sphere
  center: [7.635, 4.984, 6.54]
  radius: 0.605
- type: cylinder
  base: [1.806, 1.309, 4.513]
  radius: 0.711
  height: 4.206
- type: box
  min: [3.0915, 8.1225, 5.2595]
  max: [5.0705, 9.4555, 6.2125]
- type: sphere
  center: [2.374, 2.45, 5.83]
  radius: 0.4015
- type: cylinder
  base: [1.795, 4.605, 2.621]
  radius: 0.858
  height: 4.574
- type: box
  min: [6.247, 4.4275, 5.434]
  max: [7.759, 6.7645, 6.442]
- type: sphere
  center: [6.512, 5.441, 1.336]
  radius: 0.5665
- type: cylinder
  base: [1.103, 3.373, 0.375]
  radius: 1.0445
  height: 1.406
- type: box
  min: [8.511, 3.9165, 2.9175]
  max: [9.199, 5.2175, 4.1765]
