name: paper_rv2f_cylinder
description: >-
  Section 4: the RV-2F-D end-effector from (150,-50,170) to (350,150,370) mm in the robot base frame,
  around one vertical cylinder with base centre (250,50,0), r = 20, h = 290. The paper gives no energy
  parameters for this scene; length_scale 20 (mm per model unit) maps the cylinder to radius 1, the size of
  the Section 3.4 cylinder that T = 0.2 was calibrated beside. The paper names no tool either: with the
  tool point at the flange the wrist and hand flange (the maker's meshes) pass through the cylinder beside
  most planners' paths, so the robot block assumes a 100 mm tool pointing down, as a line (tool_radius 0:
  SDS keeps the tool point only about 3 mm from the cylinder; see the README's Section 4).
units: mm
bounds: {low: [50, -150, 0], high: [450, 250, 450]}
start: [150, -50, 170]
goal: [350, 150, 370]
energy: {length_scale: 20}
robot: {model: rv2f, tool: [0, 0, 100], orientation: down}
obstacles:
  - {type: cylinder, base: [250, 50, 0], radius: 20, height: 290}
