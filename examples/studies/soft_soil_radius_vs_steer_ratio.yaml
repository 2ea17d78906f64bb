# Radius of turn against steer ratio (outer / inner sprocket speed), hard ground against each bundled
# soil, the M113 at an outer sprocket speed of 12.875 rad/s (belt 3.206 m/s): the steady-turn table of
# docs/soft_soil.md. Each case runs 20 s from rest; `trackdyn sweep ... --out DIR --plot`.
name: "M113 steady turns: radius vs steer ratio on hard ground and soft soils"
scenario: ../scenarios/soft_m113_lete_sand_steady_turn.yaml
sampling: list
parameters:
  - path: contact.model
  - path: soil
  - path: drive.prescribed_speeds.left_belt_speed_mps.to
cases:
  - values: [shear_cells, ../soils/lete_sand.yaml, 1.602938]
  - values: [shear_cells, ../soils/lete_sand.yaml, 0.801469]
  - values: [shear_cells, ../soils/lete_sand.yaml, 0.466128]
  - values: [soft_soil, ../soils/lete_sand.yaml, 1.602938]
  - values: [soft_soil, ../soils/lete_sand.yaml, 0.801469]
  - values: [soft_soil, ../soils/lete_sand.yaml, 0.466128]
  - values: [soft_soil, ../soils/sandy_loam.yaml, 1.602938]
  - values: [soft_soil, ../soils/sandy_loam.yaml, 0.801469]
  - values: [soft_soil, ../soils/sandy_loam.yaml, 0.466128]
  - values: [soft_soil, ../soils/snow_us.yaml, 1.602938]
  - values: [soft_soil, ../soils/snow_us.yaml, 0.801469]
  - values: [soft_soil, ../soils/snow_us.yaml, 0.466128]
