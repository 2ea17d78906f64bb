# M113 armoured personnel carrier after Project Chrono's public M113 model (github.com/projectchrono/chrono,
# src/chrono_models/vehicle/m113/): used by the shear_cells contact model scenarios (docs/shear_cells.md).
name: M113 (Project Chrono model)
source: >-
  Project Chrono M113 model: total mass 11343 kg of the assembled vehicle; hull yaw inertia 28805.57 kg m^2
  (M113_Chassis.cpp); road wheels at x = -0.655, -1.322, -1.989, -2.656, -3.322 m behind the front
  sprocket (M113_TrackAssemblySinglePin.cpp: 0.667 m spacing, front sprocket, rear idler at -3.95 m);
  shoe pitch 0.154 m, pad bottom 0.19 m plus two side pads reaching 0.19 m either side: ~0.38 m width,
  pad-ground friction 0.8 (M113_TrackShoeSinglePin.cpp); sprocket with 10 teeth: pitch radius
  0.154 / (2 sin 18 deg) = 0.249 m (M113_SprocketSinglePin.cpp); track centre distance 2.159 m.
  ESTIMATED from those locations (not given as such): CoG 0.99 m above the ground (chassis COM 0.406 m
  above the chassis frame, road-wheel centres 0.215 m below it, wheel radius 0.305 m, shoe 0.06 m) and
  centred over the road wheels (the Chrono COM is 0.02 m from the wheel-span middle); free-span angles
  25 deg (sprocket to first wheel) and 15 deg (last wheel to idler). ASSUMED: contact length = wheel span +
  one shoe pitch (2.822 m), pretension 10 kN.
  Ride model (suspension and ride groups): road wheel 35.56 kg and radius 0.305 m (M113_RoadWheel.cpp),
  suspension arm 75.26 kg, torsion bar 2.5e4 N m/rad with 500 N m s/rad, arm 0.288 m long horizontally
  (M113_Suspension.cpp); idler radius 0.255 m (M113 idler data). DERIVED: per-wheel rate 2.5e4 / 0.288^2
  = 301 kN/m and damping 6.0 kN s/m at the wheel, unsprung mass = wheel + half the arm (73 kg); heave
  rates per track = 5 x those, pitch rates = per-wheel rate x sum of x^2 (4.449 m^2); pitch and roll radii
  of gyration from the Chrono chassis inertia ratios (Iyy/Izz 0.975, Ixx/Izz 0.167) applied to the yaw
  inertia; sprocket and idler axle heights from their Chrono positions (0.655 m ahead of the first, 0.628 m
  behind the last road wheel) and the track angles above. ASSUMED: jounce travel 0.18 m, rebound 0.10 m.
mass_kg: 11343
yaw_radius_of_gyration_m: 1.5936   # sqrt(28805.57 / 11343)
ground_clearance_m: 0.43           # assumed: published M113A2/A3 specification (17 in)
cog:
  x_m: 0.0
  y_m: 0.0
  height_m: 0.99                   # estimated, see source
track:
  contact_length_m: 2.822          # 4 x 0.667 + 0.154 (assumed)
  gauge_m: 2.159
  sprocket_radius_m: 0.249
  shoe_width_m: 0.38
  front_track_angle_deg: 25        # estimated
  rear_track_angle_deg: 15         # estimated
  road_wheels:
    count: 5
    positions_m: [-1.334, -0.667, 0.0, 0.667, 1.334]
  running_gear:
    sprocket: front
    shoe_pitch_m: 0.154
    pretension_N: 10000            # assumed
driveline:
  steering: regenerative
suspension:
  heave_stiffness_N_per_m: 1507000      # 5 x 301.4 kN/m (derived, see source)
  heave_damping_Ns_per_m: 30150         # 5 x 6.03 kN s/m
  pitch_stiffness_Nm_per_rad: 1341000   # 301.4 kN/m x 4.449 m^2
  pitch_damping_Nms_per_rad: 26830      # 6.03 kN s/m x 4.449 m^2
  roll_radius_of_gyration_m: 0.651      # estimated, see source
  pitch_radius_of_gyration_m: 1.573     # estimated, see source
ride:
  road_wheel_mass_kg: 73.2              # wheel 35.56 kg + half the arm's 75.26 kg
  road_wheel_radius_m: 0.305
  jounce_travel_m: 0.18                 # assumed
  rebound_travel_m: 0.10                # assumed
  idler:
    x_m: -1.962                         # 0.628 m behind the last road wheel (Chrono)
    axle_height_m: 0.42                 # from the 15 deg rear track angle
    radius_m: 0.255
  sprocket:
    x_m: 1.989                          # 0.655 m ahead of the first road wheel (Chrono)
    axle_height_m: 0.55                 # from the 25 deg front track angle
