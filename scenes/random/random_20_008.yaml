name: random_20_008
description: 20 random obstacles, seed 8 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [2.6065, 7.815, 2.898]
  max: [4.6255, 9.981, 4.202]
- type: sphere
  center: [4.503, 3.982, 1.856]
  radius: 0.731
- type: cylinder
  base: [2.478, 2.551, 5.847]
  radius: 0.6805
  height: 3.328
- type: box
  min: [5.399, 5.541, 7.735]
  max: [6.269, 6.809, 8.847]
- type: sphere
  center: [1.134, 2.452, 4.157]
  radius: 0.654
- type: cylinder
  base: [5.859, 2.784, 0.813]
  radius: 0.5965
  height: 2.518
- type: box
  min: [4.3345, 5.5915, 6.988]
  max: [5.0275, 7.9125, 8.884]
- type: sphere
  center: [8.91, 1.95, 4.0]
  radius: 0.752
- type: cylinder
  base: [4.599, 3.209, 2.725]
  radius: 0.759
  height: 3.736
- type: box
  min: [2.085, 5.331, 1.2995]
  max: [3.785, 6.757, 2.1425]
- type: sphere
  center: [3.054, 1.519, 3.979]
  radius: 0.6635
- type: cylinder
  base: [6.725, 3.551, 1.468]
  radius: 1.102
  height: 3.572
- type: box
  min: [4.7855, 2.1235, 1.754]
  max: [5.7165, 3.3365, 2.66]
- type: sphere
  center: [4.822, 8.739, 6.917]
  radius: 0.58
- type: cylinder
  base: [8.796, 5.916, 1.671]
  radius: 0.7045
  height: 2.764
- type: box
  min: [7.254, 1.4675, 3.6675]
  max: [8.992, 3.7745, 5.4005]
- type: sphere
  center: [4.545, 6.227, 3.357]
  radius: 0.389
- type: cylinder
  base: [8.414, 2.503, 0.0]
  radius: 0.7635
  height: 4.762
- type: box
  min: [5.4555, 1.2695, 4.431]
  max: [6.7505, 2.2025, 6.505]
- type: sphere
  center: [6.715, 7.468, 5.882]
  radius: 0.928
