name: extra field
mass_kg: 5000
colour: green
track:
  contact_length_m: 1.6
  gauge_m: 1.6
  sprocket_radius_m: 0.275
