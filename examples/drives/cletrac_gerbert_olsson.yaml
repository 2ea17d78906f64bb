# Cletrac controlled-differential transmission of Gerbert & Olsson (1982), Table 6.1 of seed 000
# (Thuvesen 1997): Jc = 70, Jb = 0.7 kg m^2, Up = 0.2, Um = 2.5, Ut = 3.2, drive wheel radius 0.275 m.
# Manoeuvre of ch. 6: straight running at 4 m/s, then at t = 0 the left steering brake with
# Mb = kb * Mbs and the engine torque of the stationary circle (brake locked, U = 1.5).
#
# ESTIMATED (not published): Mbs = 313 N m and Mm = 125 N m come from trackdyn's steady RMCS model
# (uniform track load, no centrifugal load transfer) for the Table 6.1 vehicle at U = 1.5 and 4 m/s:
# F_Lu = -F_Li = 9093 N, Mbs = (Up/Ut)(Mu - Mi), Mm = [Mbs + (Mu + Mi)/Ut]/Um. A transient scenario
# should replace both by CletracDrive::stationary_torques() of its own stationary solution.
type: cletrac
cletrac:
  turn: left
  carrier_inertia_kgm2: 70
  brake_inertia_kgm2: 0.7
  planetary_ratio: 0.2
  engine_side_ratio: 2.5
  track_side_ratio: 3.2
  drive_wheel_radius_m: 0.275      # fictitious drive-wheel radius
  brake_factor: 1.3                # kb = 1.3, 1.4, 1.5 in Fig. 6.2
  engine_torque_Nm:
    type: constant
    value: 125                     # estimated Mm (see above)
  brake_torque_Nm:
    type: constant
    value: 313                     # estimated Mbs (see above); applied torque = brake_factor * 313
  brake_law: lock_event
