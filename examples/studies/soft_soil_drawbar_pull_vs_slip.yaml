# Drawbar pull against slip per soil: the M113 climbs slopes of 0 to 25 deg with its belts at 3 m/s.
# In the steady climb the drawbar pull of both tracks balances m g sin(slope) (plus the compaction
# resistance, which the drawbar pull already has subtracted); the table's final slip and drawbar pull per
# track trace the curve. A slope the soil cannot carry ends `immobilised` (no headway). Every soil lies
# 0.25 m deep over firm ground (on deep snow of Wong's table the M113 sinks past its belly at once; the
# sand and the loam sink less than 0.25 m anyway). docs/soft_soil.md.
name: "M113 drawbar pull vs slip on LETE sand, sandy loam and a 0.25 m snow cover"
scenario: ../scenarios/soft_m113_sandy_loam_drawbar_slope.yaml
sampling: grid
parameters:
  - path: soil
    values: [../soils/lete_sand.yaml, ../soils/sandy_loam.yaml, ../soils/snow_us.yaml]
  - path: slope.angle_deg
    values: [0, 5, 10, 15, 20, 25]
  - path: contact.soft_soil.layer_depth_m
    values: [0.25]
