# The test vehicle of Gerbert & Olsson (1982) as given in seed 000 (Thuvesen 1997), Table 6.1.
name: Gerbert & Olsson test vehicle, CoG aft (-0.3 m)
source: >-
  Seed 000, Table 6.1: mass 5000 kg, track contact length 1.6 m, distance between tracks 1.6 m, CoG
  central (C_G = 1) at 0.6 m height, 6 support wheels, chassis radius of gyration L/3 = 0.533 m,
  fictitious drive-wheel radius 0.275 m. Track span angles are not given: no wheel-lift term (0 deg).
mass_kg: 5000
yaw_radius_of_gyration_m: 0.5333333333   # L/3, L = 1.6 m
cog:
  x_m: -0.3
  y_m: 0.0
  height_m: 0.6
track:
  contact_length_m: 1.6
  gauge_m: 1.6
  sprocket_radius_m: 0.275
  road_wheels:
    count: 6
driveline:
  steering: regenerative
