# A straight cup: inner radius 4 cm, inner height 12 cm (603 ml), the paper's cylinder.
name: cylinder
profile:
  - [0.040, 0.000]
  - [0.040, 0.120]
wall_thickness: 0.003
base_thickness: 0.004
