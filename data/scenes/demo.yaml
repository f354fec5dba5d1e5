# The built-in demo scene: a Panda-like arm on a table pours water from the cylinder cup into
# a bowl beside it. Schema: docs/scene.md. Paths are relative to this file.
version: 1
name: demo
robot:
  urdf: ../robots/panda_like.urdf
  base_link: panda_link0
  end_effector: panda_flange
  base_pose: {xyz: [0.0, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}
  start_joints: [0.0, -0.4, 0.0, -2.2, 0.0, 3.37, 0.785]
source:
  container: ../containers/cylinder.yaml
  # Container frame in the flange frame: a side grasp, the cup's axis 6 cm in front of the
  # flange and upright at the start pose (the flange then points forward, world up is
  # (0.707, -0.707, 0) in its frame); the grasp is at the cup's mid-height.
  grasp: {xyz: [-0.0424264, 0.0424264, 0.06], rpy: [0.0, 1.5707963, -0.7853982]}
  fill: {millilitres: 300}
target:
  container: ../containers/bowl.yaml
  pose: {xyz: [0.55, 0.25, 0.0], rpy: [0.0, 0.0, 0.0]}
liquid:
  density: 1000.0
  viscosity: 0.001
table:
  height: 0.0
  center: [0.4, 0.0]
  size: [1.2, 1.2]
obstacles:
  - {name: block, type: box, size: [0.08, 0.30, 0.22], pose: {xyz: [0.45, -0.05, 0.11]}}
planner:
  waypoints: 100
  duration_s: 8.0
  theta_final_deg: 90.0
  collision_margin_m: 0.01
  collision_penalty: l1
validation:
  dx_m: 0.006       # the demo validates at 6 mm: about 45 s here (docs/validation.md)
  settle_s: 1.5
