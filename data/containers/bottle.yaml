# A bottle: straight body, a shoulder, and a narrow neck. Not convex: tilted past 90 degrees
# its shoulder holds liquid below the neck's entry.
name: bottle
profile:
  - [0.035, 0.000]
  - [0.035, 0.110]
  - [0.030, 0.125]
  - [0.020, 0.140]
  - [0.013, 0.150]
  - [0.012, 0.160]
  - [0.012, 0.190]
wall_thickness: 0.002
base_thickness: 0.003
