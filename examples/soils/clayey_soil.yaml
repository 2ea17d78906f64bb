name: Clayey soil (Thailand, 38 % moisture)
source: >-
  J. Y. Wong, Theory of Ground Vehicles (Wiley, 4th ed. 2008), table of terrain values (clayey soil,
  Thailand, 38 % moisture: n 0.5, k_c 13.19 kN/m^(n+1), k_phi 692.15 kN/m^(n+2), c 4.14 kPa, phi 13 deg).
  ASSUMED: K = 0.025 m, unloading A_u = 503e6 N/m^4, k_0 = 0.
n: 0.5
k_c: 13190
k_phi: 692150
cohesion_Pa: 4140
friction_angle_deg: 13
shear_deformation_modulus_m: 0.025   # assumed
unloading_k0_N_per_m3: 0
unloading_Au_N_per_m4: 503.0e6       # assumed
bulk_density_kg_per_m3: 1800          # assumed: typical of a moist clay (bulldozing resistance of soft_soil only)
