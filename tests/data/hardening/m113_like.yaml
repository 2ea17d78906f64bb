# An M113-like armoured personnel carrier, for the engine-power limit of the steady model.
name: M113-like
source: >-
  Combat mass 12.3 t, 215 hp (160 kW) engine, track contact length about 2.67 m, track centres about
  2.16 m: published M113A1 data (public encyclopaedias). ASSUMED: sprocket pitch radius 0.3 m, CoG.
mass_kg: 12300
yaw_radius_of_gyration_m: 1.3     # assumed
cog:
  height_m: 1.0                    # assumed
track:
  contact_length_m: 2.67
  gauge_m: 2.16
  sprocket_radius_m: 0.3           # assumed
driveline:
  steering: non_regenerative       # controlled differential with steering brakes (assumed: dissipative)
  engine_power_kW: 160
