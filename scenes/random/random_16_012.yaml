name: random_16_012
description: 16 random obstacles, seed 12 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [2.5455, 7.959, 2.0075]
  max: [3.4685, 9.189, 3.0225]
- type: sphere
  center: [6.364, 1.921, 8.17]
  radius: 1.0725
- type: cylinder
  base: [1.855, 3.064, 2.065]
  radius: 0.7085
  height: 4.54
- type: box
  min: [1.918, 1.3725, 5.272]
  max: [4.222, 3.6335, 7.456]
- type: sphere
  center: [1.515, 8.494, 6.194]
  radius: 1.0845
- type: cylinder
  base: [7.344, 6.293, 5.256]
  radius: 0.481
  height: 3.95
- type: box
  min: [0.322, 7.888, 1.4895]
  max: [2.002, 9.242, 2.6725]
- type: sphere
  center: [2.362, 7.243, 8.316]
  radius: 0.956
- type: cylinder
  base: [5.289, 5.466, 5.944]
  radius: 0.5545
  height: 4.61
- type: box
  min: [7.576, 3.6535, 7.0325]
  max: [9.514, 5.9625, 7.7795]
- type: sphere
  center: [8.185, 5.001, 4.592]
  radius: 0.918
- type: cylinder
  base: [3.329, 8.349, 5.576]
  radius: 0.392
  height: 3.948
- type: box
  min: [6.9295, 7.7725, 2.5645]
  max: [9.1345, 9.6235, 3.2875]
- type: sphere
  center: [2.685, 2.51, 1.619]
  radius: 0.9185
- type: cylinder
  base: [1.654, 7.97, 5.141]
  radius: 1.004
  height: 2.848
- type: box
  min: [1.775, 8.1295, 1.7665]
  max: [3.313, 8.9485, 2.5615]
