# Hard ground of the M113 runs: pad-ground friction 0.8 as in Project Chrono's M113 track shoe
# (M113_TrackShoeSinglePin.cpp), motion resistance neglected.
name: hard ground (M113, mu 0.8)
friction_coefficient: 0.8
specific_rolling_resistance: 0.0
