name: no yaw inertia
mass_kg: 5000
track:
  contact_length_m: 1.6
  gauge_m: 1.6
  sprocket_radius_m: 0.275
