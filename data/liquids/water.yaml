name: water
density: 1000      # kg/m^3
viscosity: 0.001  # Pa s
