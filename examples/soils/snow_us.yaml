name: Snow (U.S.)
source: >-
  J. Y. Wong, Theory of Ground Vehicles (Wiley, 4th ed. 2008), table of terrain values (snow, U.S.:
  n 1.6, k_c 4.37 kN/m^(n+1), k_phi 196.72 kN/m^(n+2), c 1.03 kPa, phi 19.7 deg).
  ASSUMED: K = 0.03 m, unloading A_u = 100e6 N/m^4, k_0 = 0.
n: 1.6
k_c: 4370
k_phi: 196720
cohesion_Pa: 1030
friction_angle_deg: 19.7
shear_deformation_modulus_m: 0.03    # assumed
unloading_k0_N_per_m3: 0
unloading_Au_N_per_m4: 100.0e6       # assumed
bulk_density_kg_per_m3: 350          # assumed: typical of settled snow (bulldozing resistance of soft_soil only)
