# Benchmark scene (a), pouring from afar (docs/validation.md): a keep-out box hangs over the
# middle of the bowl, 10 x 10 cm, from 10 cm above its rim up, so the cup (8.6 cm wide or more,
# 11-12 cm tall) cannot be brought above the target's opening: the plan pours from its edge,
# the lip over the rim's inner ring, and the stream's arc carries the liquid in under the box.
# Source: the oval cup, half full of liquid with viscosity 0.001 Pa s (the shipped model
# data/models/oval_water.yaml). Schema: docs/scene.md. Paths are relative to this file.
version: 1
name: afar_oval_water
robot:
  urdf: ../../robots/panda_like.urdf
  base_link: panda_link0
  end_effector: panda_flange
  start_joints: [0.0, -0.4, 0.0, -2.2, 0.0, 3.37, 0.785]
source:
  container: oval
  grasp: {xyz: [-0.0424264, 0.0424264, 0.055], rpy: [0.0, 1.5707963, -0.7853982]}
  fill: {fraction: 0.5}
target:
  container: bowl
  pose: {xyz: [0.50, 0.30, 0.0]}
liquid:
  density: 1000.0
  viscosity: 0.001
table:
  height: 0.0
  center: [0.4, 0.0]
  size: [1.2, 1.2]
obstacles:
  # Over the middle of the bowl's opening (radius 0.10 m), 0.17 to 0.60 m above the table.
  - {name: keep_out, type: box, size: [0.10, 0.10, 0.43], pose: {xyz: [0.50, 0.30, 0.385]}}
planner:
  waypoints: 100
  duration_s: 8.0
  theta_final_deg: 120.0
  collision_margin_m: 0.01
validation:
  dx_m: 0.006
  settle_s: 1.5
