# A bulging cup like the paper's oval container: narrow foot, wide belly, narrower lip.
name: oval
profile:
  - [0.0300, 0.000]
  - [0.0360, 0.010]
  - [0.0410, 0.025]
  - [0.0440, 0.045]
  - [0.0445, 0.060]
  - [0.0430, 0.075]
  - [0.0390, 0.090]
  - [0.0340, 0.105]
  - [0.0320, 0.110]
wall_thickness: 0.003
base_thickness: 0.004
