# Benchmark scene (c), a high block (docs/validation.md): a 50 cm wall stands between the
# cup's start and the bowl, so the arm must lift the cup over it before pouring.
# Source: the cylinder cup, half full of liquid with viscosity 0.001 Pa s (the shipped model
# data/models/cylinder_water.yaml). Schema: docs/scene.md. Paths are relative to this file.
version: 1
name: block_cylinder_water
robot:
  urdf: ../../robots/panda_like.urdf
  base_link: panda_link0
  end_effector: panda_flange
  start_joints: [0.0, -0.4, 0.0, -2.2, 0.0, 3.37, 0.785]
source:
  container: cylinder
  grasp: {xyz: [-0.0424264, 0.0424264, 0.06], rpy: [0.0, 1.5707963, -0.7853982]}
  fill: {fraction: 0.5}
target:
  container: bowl
  pose: {xyz: [0.45, 0.36, 0.0]}
liquid:
  density: 1000.0
  viscosity: 0.001
table:
  height: 0.0
  center: [0.4, 0.0]
  size: [1.2, 1.2]
obstacles:
  - {name: high_block, type: box, size: [0.40, 0.05, 0.50], pose: {xyz: [0.45, 0.17, 0.25]}}
planner:
  waypoints: 100
  duration_s: 8.0
  theta_final_deg: 120.0
  collision_margin_m: 0.01
validation:
  dx_m: 0.006
  settle_s: 1.5
