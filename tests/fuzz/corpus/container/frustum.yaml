name: frustum
profile:
  - [0.028, 0.0]
  - [0.045, 0.1]
wall_thickness: 0.003
base_thickness: 0.004
