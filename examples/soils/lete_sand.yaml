name: LETE sand
source: >-
  J. Y. Wong, Theory of Ground Vehicles (Wiley, 4th ed. 2008), table of terrain values (LETE sand:
  n 0.79, k_c 102 kN/m^(n+1), k_phi 5301 kN/m^(n+2), c 1.3 kPa, phi 31.1 deg) and its repetitive-loading
  parameters (k_0 = 0, A_u = 503 000 kN/m^4). ASSUMED: K = 0.012 m.
n: 0.79
k_c: 102000
k_phi: 5301000
cohesion_Pa: 1300
friction_angle_deg: 31.1
shear_deformation_modulus_m: 0.012   # assumed
unloading_k0_N_per_m3: 0
unloading_Au_N_per_m4: 503.0e6
bulk_density_kg_per_m3: 1600          # assumed: typical of dry sand (bulldozing resistance of soft_soil only)
