name: Upland sandy loam (51 % moisture)
source: >-
  J. Y. Wong, Theory of Ground Vehicles (Wiley, 4th ed. 2008), table of terrain values (Upland sandy loam,
  51 % moisture: n 1.10, k_c 74.6 kN/m^(n+1), k_phi 2080 kN/m^(n+2), c 3.3 kPa, phi 33.7 deg).
  ASSUMED: K = 0.025 m, unloading A_u = 503e6 N/m^4 (LETE sand value), k_0 = 0.
n: 1.10
k_c: 74600
k_phi: 2080000
cohesion_Pa: 3300
friction_angle_deg: 33.7
shear_deformation_modulus_m: 0.025   # assumed
unloading_k0_N_per_m3: 0
unloading_Au_N_per_m4: 503.0e6       # assumed
bulk_density_kg_per_m3: 1600          # assumed: typical of a moist loam (bulldozing resistance of soft_soil only)
