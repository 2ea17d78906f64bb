# Slippery ground: low friction, higher rolling resistance (assumed values for comparison studies).
name: wet grass
friction_coefficient: 0.45
specific_rolling_resistance: 0.08
