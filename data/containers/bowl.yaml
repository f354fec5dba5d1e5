# A wide, shallow bowl for targets: opening radius 10 cm, 7 cm deep.
name: bowl
profile:
  - [0.050, 0.000]
  - [0.075, 0.020]
  - [0.090, 0.045]
  - [0.100, 0.070]
wall_thickness: 0.004
base_thickness: 0.006
