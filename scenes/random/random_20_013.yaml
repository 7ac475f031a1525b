name: random_20_013
description: 20 random obstacles, seed 13 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [7.3825, 7.4725, 6.336]
  max: [8.4535, 8.2115, 8.64]
- type: sphere
  center: [5.91, 1.021, 8.283]
  radius: 1.1865
- type: cylinder
  base: [1.659, 4.506, 6.731]
  radius: 0.668
  height: 1.622
- type: box
  min: [6.513, 3.8015, 2.2015]
  max: [8.511, 6.1645, 3.7705]
- type: sphere
  center: [6.897, 8.942, 1.241]
  radius: 0.839
- type: cylinder
  base: [2.785, 5.402, 6.086]
  radius: 0.7975
  height: 1.386
- type: box
  min: [5.7515, 2.6725, 0.882]
  max: [8.0765, 4.4595, 2.302]
- type: sphere
  center: [6.861, 4.823, 1.998]
  radius: 0.844
- type: cylinder
  base: [5.413, 8.428, 7.484]
  radius: 1.0875
  height: 2.164
- type: box
  min: [4.4345, 5.539, 1.9835]
  max: [6.0415, 6.929, 2.5865]
- type: sphere
  center: [4.351, 4.199, 8.707]
  radius: 0.349
- type: cylinder
  base: [5.798, 2.498, 5.53]
  radius: 0.4455
  height: 3.6
- type: box
  min: [4.0685, 4.0625, 2.381]
  max: [4.7355, 5.3115, 4.469]
- type: sphere
  center: [7.641, 1.648, 5.424]
  radius: 0.6185
- type: cylinder
  base: [7.474, 5.056, 3.053]
  radius: 1.1255
  height: 4.014
- type: box
  min: [5.92, 5.8455, 4.079]
  max: [7.754, 7.9525, 5.211]
- type: sphere
  center: [7.105, 4.856, 5.275]
  radius: 0.7185
- type: cylinder
  base: [4.135, 2.45, 4.934]
  radius: 0.6595
  height: 4.736
- type: box
  min: [5.243, 4.0305, 2.3325]
  max: [7.119, 6.3595, 4.2075]
- type: sphere
  center: [7.159, 3.545, 3.506]
  radius: 0.622
