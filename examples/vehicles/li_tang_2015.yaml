# The tracked vehicle of Li & Tang 2015, "Dynamic model of tracked vehicles on soft random terrain"
# (Mathematical Problems in Engineering), Table 1, as one vehicle file for every model: the ride model
# (model: ride) derives its half vehicle from it (docs/ride.md, "One vehicle file"); steady state and the
# planar model read it as any other vehicle.
name: Li & Tang 2015, Table 1
source: >-
  Table 1 of Li & Tang 2015 gives half the vehicle: mass 20 t per side (40 t vehicle), pitch inertia
  115680.6 kg m^2 per side, suspension 5 kN s/m and 170 kN/m per road wheel, pretension 40 kN, road-wheel
  axles 0.3 m below and idler/sprocket axles 0.1 m above the CoG, shoe width 0.464 m and pitch 0.153 m,
  road-wheel radius 0.30 m, sprocket pitch radius 0.25 m, idler radius 0.2 m, road-wheel spacing 0.92 m;
  six road wheels centred on the CoG; maximum sinkage 0.2 m. DERIVED here: CoG height 0.6 m (axles 0.3 m
  below it, wheel radius 0.3 m), heave rates = 6 x the per-wheel values, pitch rates = sum of k x^2 over
  the wheels, pitch radius of gyration sqrt(115680.6 / 20000) m, track angles from the idler and sprocket
  geometry. ASSUMED (lost in the text or not given): road-wheel mass 150 kg, idler and sprocket 3.15 m
  ahead of / behind the CoG, rear sprocket, jounce travel 0.30 m and rebound travel 0.20 m, contact
  length = wheel span + one shoe pitch, gauge 2.8 m, yaw and roll radii of gyration, ground clearance.
mass_kg: 40000
yaw_radius_of_gyration_m: 2.1        # assumed
ground_clearance_m: 0.45             # assumed
cog:
  x_m: 0.0
  y_m: 0.0
  height_m: 0.60                     # derived: axles 0.3 m below the CoG, wheel radius 0.3 m
track:
  contact_length_m: 4.753            # assumed: 5 x 0.92 + 0.153
  gauge_m: 2.8                       # assumed
  sprocket_radius_m: 0.25
  shoe_width_m: 0.464
  front_track_angle_deg: 31.312      # derived: free span from the front road wheel to the idler
  rear_track_angle_deg: 28.252       # derived: from the rear road wheel to the sprocket
  road_wheels:
    count: 6
    positions_m: [-2.30, -1.38, -0.46, 0.46, 1.38, 2.30]
  running_gear:
    sprocket: rear                   # assumed
    shoe_pitch_m: 0.153
    pretension_N: 40000
suspension:
  heave_stiffness_N_per_m: 1020000   # 6 x 170 kN/m
  heave_damping_Ns_per_m: 30000      # 6 x 5 kN s/m
  pitch_stiffness_Nm_per_rad: 2518040  # 170 kN/m x sum of x^2 (14.812 m^2)
  pitch_damping_Nms_per_rad: 74060     # 5 kN s/m x 14.812 m^2
  roll_radius_of_gyration_m: 1.2     # assumed
  pitch_radius_of_gyration_m: 2.405001039500815  # sqrt(115680.6 kg m^2 / 20000 kg)
ride:
  road_wheel_mass_kg: 150            # assumed
  road_wheel_radius_m: 0.30
  jounce_travel_m: 0.30              # assumed
  rebound_travel_m: 0.20             # assumed (0.5 m total travel)
  max_sinkage_m: 0.20                # Li & Tang's maximum sinkage
  idler:
    x_m: 3.15                        # assumed
    axle_height_m: 0.70
    radius_m: 0.20
  sprocket:
    x_m: -3.15                       # assumed
    axle_height_m: 0.70
