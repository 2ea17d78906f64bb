# Sandy loam, 15 % moisture (Land Locomotion Laboratory), Li & Tang's soil type (Li & Tang 2015 give only
# the name and a 0.2 m maximum sinkage; their numbers were lost in the text).
name: Sandy loam (LLL, 15 % moisture)
source: >-
  Bekker n, k_c, k_phi, c, phi: J. Y. Wong, Theory of Ground Vehicles (Wiley, 4th ed. 2008), table of
  terrain values (sandy loam, LLL, 15 % moisture). ASSUMED: shear deformation modulus K = 0.025 m
  (typical of loams in Wong's tables), unloading slope A_u = 503e6 N/m^4 with k_0 = 0 (the value Wong
  reports for LETE sand, used for want of a sandy-loam measurement).
n: 0.7
k_c: 5270            # N/m^(n+1)  (5.27 kN/m^(n+1))
k_phi: 1515040       # N/m^(n+2)  (1515.04 kN/m^(n+2))
cohesion_Pa: 1720
friction_angle_deg: 29
shear_deformation_modulus_m: 0.025   # assumed
unloading_k0_N_per_m3: 0
unloading_Au_N_per_m4: 503.0e6       # assumed (LETE sand value)
bulk_density_kg_per_m3: 1600          # assumed: typical of a moist loam (bulldozing resistance of soft_soil only)
