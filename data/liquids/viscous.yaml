# the paper's second liquid: ten times the viscosity of water
name: viscous
density: 1000      # kg/m^3
viscosity: 0.01   # Pa s
