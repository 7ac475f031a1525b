name: random_30_009
description: 30 random obstacles, seed 9 (sds_ompl.scene.random_scenes)
units: m
bounds:
  low: [0.0, 0.0, 0.0]
  high: [10.0, 10.0, 10.0]
start: [0.5, 0.5, 0.5]
goal: [9.5, 9.5, 9.5]
obstacles:
- type: box
  min: [6.962, 2.3505, 4.701]
  max: [8.962, 4.2395, 6.949]
- type: sphere
  center: [7.883, 8.346, 1.213]
  radius: 0.6935
- type: cylinder
  base: [1.045, 7.645, 6.996]
  radius: 1.006
  height: 3.74
- type: box
  min: [2.3885, 5.737, 2.0505]
  max: [4.3975, 8.115, 4.4255]
- type: sphere
  center: [8.063, 8.302, 6.666]
  radius: 0.799
- type: cylinder
  base: [3.961, 5.848, 4.11]
  radius: 1.0135
  height: 1.424
- type: box
  min: [1.5085, 8.0625, 1.201]
  max: [2.5155, 9.3415, 2.923]
- type: sphere
  center: [7.257, 1.629, 8.45]
  radius: 0.9865
- type: cylinder
  base: [5.768, 5.758, 1.329]
  radius: 0.4525
  height: 3.622
- type: box
  min: [7.035, 2.4505, 6.3245]
  max: [7.769, 3.0635, 7.2475]
- type: sphere
  center: [7.256, 5.321, 5.934]
  radius: 0.8335
- type: cylinder
  base: [6.765, 1.117, 1.79]
  radius: 0.349
  height: 4.456
- type: box
  min: [5.0055, 6.3115, 4.985]
  max: [6.6345, 8.3425, 6.707]
- type: sphere
  center: [5.083, 5.452, 5.551]
  radius: 0.608
- type: cylinder
  base: [6.236, 4.878, 4.979]
  radius: 0.924
  height: 4.016
- type: box
  min: [7.112, 2.899, 6.447]
  max: [9.234, 4.397, 7.279]
- type: sphere
  center: [6.852, 7.71, 3.492]
  radius: 0.4965
- type: cylinder
  base: [1.12, 2.565, 1.208]
  radius: 0.8235
  height: 3.062
- type: box
  min: [2.916, 3.3305, 4.059]
  max: [4.54, 4.9475, 5.947]
- type: sphere
  center: [8.953, 6.991, 4.924]
  radius: 1.1795
- type: cylinder
  base: [5.007, 4.867, 6.529]
  radius: 0.848
  height: 2.528
- type: box
  min: [4.4415, 5.751, 2.47]
  max: [6.4165, 6.631, 3.31]
- type: sphere
  center: [3.157, 7.479, 4.804]
  radius: 0.3315
- type: cylinder
  base: [1.487, 3.529, 1.425]
  radius: 0.9205
  height: 2.534
- type: box
  min: [4.1735, 7.5325, 3.5975]
  max: [5.0185, 8.8915, 4.8665]
- type: sphere
  center: [5.541, 2.0, 4.379]
  radius: 0.8885
- type: cylinder
  base: [3.91, 7.984, 2.096]
  radius: 0.66
  height: 3.14
- type: box
  min: [7.863, 7.2055, 2.2625]
  max: [9.045, 8.9665, 4.2895]
- type: sphere
  center: [1.895, 8.249, 3.836]
  radius: 0.429
- type: cylinder
  base: [3.047, 1.941, 4.258]
  radius: 1.1215
  height: 3.038
