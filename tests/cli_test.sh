#!/usr/bin/env bash
# CLI contract: exit codes, messages naming file and field, and no output files on bad input.
# Usage: cli_test.sh TRACKDYN_BINARY SOURCE_DIR
set -u
bin="$1"; src="$2"; data="$src/tests/data"; veh="$src/examples/vehicles/cvrt.yaml"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/cli_lib.sh"  # check, run, contains, empty_dir

# A good sweep writes CSV + JSON and a table.
check "good run" run 0 steady "$veh" --steer-ratio 1.3:7.5:0.1 --gradient 5% --out "$work/good"
check "table printed" contains "$out" "C/L = 0.6550"
check "csv written" test -s "$work/good/steady.csv"
check "json written" test -s "$work/good/steady.json"
check "63 rows" test "$(($(wc -l <"$work/good/steady.csv") - 1))" -eq 63
check "no temp files" test -z "$(ls "$work/good" | grep '\.tmp$')"

# Bad vehicle files: exit 2, message names file and field, nothing written.
for case in "vehicle_missing_field.yaml:track.gauge_m:missing required field" \
            "vehicle_extra_field.yaml:colour:unknown field" \
            "vehicle_mistyped.yaml:mass_kg:expected a number" \
            "vehicle_negative_length.yaml:track.contact_length_m:expected a finite number > 0"; do
  file="${case%%:*}"; rest="${case#*:}"; field="${rest%%:*}"; words="${rest#*:}"
  check "$file exit 2" run 2 steady "$data/$file" -n 2 --out "$work/bad_$file"
  check "$file names file" contains "$err" "$data/$file"
  check "$file names field" contains "$err" "field '$field'"
  check "$file says what" contains "$err" "$words"
  check "$file writes nothing" empty_dir "$work/bad_$file"
done
check "mu <= 0 (flag)" run 2 steady "$veh" -n 2 --mu 0 --out "$work/bad_mu"
check "mu names field" contains "$err" "terrain.friction_coefficient"
check "mu writes nothing" empty_dir "$work/bad_mu"
check "mu <= 0 (file)" run 2 steady "$veh" -n 2 --terrain "$data/terrain_zero_mu.yaml" --out "$work/bad_mu2"
check "mu file named" contains "$err" "terrain_zero_mu.yaml"
check "mu file writes nothing" empty_dir "$work/bad_mu2"
check "steer ratio <= 1" run 2 steady "$veh" -n 0.9,2 --out "$work/bad_n"
check "steer ratio named" contains "$err" "steer_ratio"
check "steer ratio writes nothing" empty_dir "$work/bad_n"
check "steer ratio == 1" run 2 steady "$veh" -n 1 --out "$work/bad_n1"
check "bad range" run 2 steady "$veh" -n 3:2:0.1
check "bad gradient" run 2 steady "$veh" -n 2 --gradient steep
check "missing vehicle file" run 2 steady "$work/none.yaml" -n 2
check "bad --set" run 2 steady "$veh" -n 2 --set vehicle.track.gauge=2
check "bad --set named" contains "$err" "track.gauge"
check "no subcommand" run 2

# Physically impossible results: reported per case, exit 3, never NaN.
check "not steerable exit 3" run 3 steady "$veh" -n 2,3 --gradient 40deg --out "$work/steep"
check "not steerable reported" contains "$out" "not_steerable"
check "not steerable in csv" contains "$(cat "$work/steep/steady.csv")" "not_steerable"
check "no nan in csv" test -z "$(grep -i nan "$work/steep/steady.csv")"
check "unreachable radius" run 3 steady "$veh" -R 0.5
check "unreachable reported" contains "$out" "radius_unreachable"

# Overrides and the schema table.
check "--set applies" run 0 steady "$veh" -n 2 --set vehicle.track.gauge_m=2.62
check "--set changes C/L" contains "$out" "C/L = 1.0000"
check "schema table" run 0 schema vehicle
check "schema lists field" contains "$out" "track.contact_length_m"

# Plots (needs Debian's python3-matplotlib).
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  check "plot run" run 0 steady "$veh" --steer-ratio 1.3:7.5:0.1 --out "$work/plots" --plot -q
  for png in track_characteristics track_forces level_ground_force steering_limit \
             radius_vs_steer_ratio torque_power_vs_curvature; do
    check "$png" test -s "$work/plots/$png.png"
  done
fi

# Transient runs.
scen="$src/examples/scenarios"
check "run brake turn" run 0 run "$scen/brake_turn_kb1.3.yaml" --out "$work/bt"
check "run reports lock" contains "$out" "brake locked"
check "timeseries written" test -s "$work/bt/timeseries.csv"
check "summary written" contains "$(cat "$work/bt/summary.json")" '"what": "brake locked"'
check "1001 rows + the lock event" test "$(($(wc -l <"$work/bt/timeseries.csv") - 1))" -eq 1002
# --columns: those columns only, in the order given, each cell as in the full table.
check "run with columns" run 0 run "$scen/brake_turn_kb1.3.yaml" --out "$work/btc" -q \
  --columns side_slip_deg,drive_mode --columns left_force_long_N
check "columns header" test "$(head -1 "$work/btc/timeseries.csv")" = "t_s,side_slip_deg,drive_mode,left_force_long_N"
full_cols() {  # the named columns of the full table, by header name
  awk -F, -v want="t_s,side_slip_deg,drive_mode,left_force_long_N" 'NR == 1 { n = split(want, w, ","); for (i = 1; i <= NF; i++) c[$i] = i }
    { line = ""; for (j = 1; j <= n; j++) line = line (j > 1 ? "," : "") (NR == 1 ? w[j] : $(c[w[j]])); print line }' "$1"
}
check "columns as in the full table" test "$(full_cols "$work/bt/timeseries.csv")" = "$(cat "$work/btc/timeseries.csv")"
check "columns in summary" test "$(/usr/bin/python3 -c 'import json, sys; print(",".join(c["name"] for c in json.load(open(sys.argv[1]))["columns"]))' "$work/btc/summary.json")" = "t_s,side_slip_deg,drive_mode,left_force_long_N"
check "unknown column" run 2 run "$scen/brake_turn_kb1.3.yaml" --out "$work/btc_bad" --columns nope
check "unknown column named" contains "$err" "no output column 'nope'"
check "unknown column writes nothing" empty_dir "$work/btc_bad"
check "columns need --out" run 2 run "$scen/brake_turn_kb1.3.yaml" --columns yaw_rate_radps
check "columns refuse --plot" run 2 run "$scen/brake_turn_kb1.3.yaml" --out "$work/btc_plot" --plot --columns yaw_rate_radps
# Provenance and the self-contained echo: re-running the echoed scenario from the output folder alone
# (copied elsewhere) repeats the time series byte for byte.
check "version" run 0 --version
check "version names trackdyn" contains "$out" "trackdyn 0."
check "summary has provenance" contains "$(cat "$work/bt/summary.json")" '"command_line": "trackdyn run '
check "summary has utc time" contains "$(cat "$work/bt/summary.json")" '"utc_time": "20'
check "run with override" run 0 run "$scen/brake_turn_kb1.3.yaml" --set drive.cletrac.brake_factor=1.45 --out "$work/bto" -q
check "override recorded" contains "$(cat "$work/bto/summary.json")" '"drive.cletrac.brake_factor=1.45"'
mkdir -p "$work/moved" && cp "$work/bto/scenario.yaml" "$work/bto/vehicle.yaml" "$work/bto/terrain.yaml" "$work/moved/"
check "echo re-runs" run 0 run "$work/moved/scenario.yaml" --out "$work/rerun" -q
check "echo repeats the run" cmp -s "$work/bto/timeseries.csv" "$work/rerun/timeseries.csv"
check "steady json has provenance" contains "$(cat "$work/good/steady.json")" '"trackdyn_version"'
check "run spin-out exit 3" run 3 run "$scen/speed_study_7mps.yaml" --out "$work/spin"
check "spin-out reported" contains "$(cat "$work/spin/summary.json")" '"status": "unstable"'
check "table not monotonic" run 2 run "$data/scenario_bad_table.yaml" --out "$work/bad_table"
check "table field named" contains "$err" "drive.prescribed_speeds.left_belt_speed_mps"
check "table file named" contains "$err" "scenario_bad_table.yaml"
check "table writes nothing" empty_dir "$work/bad_table"
check "brake factor <= 0" run 2 run "$scen/brake_turn_kb1.3.yaml" --set drive.cletrac.brake_factor=0 --out "$work/bad_kb"
check "brake factor named" contains "$err" "brake_factor"
check "brake factor writes nothing" empty_dir "$work/bad_kb"
check "inertia <= 0" run 2 run "$scen/brake_turn_kb1.3.yaml" --set drive.cletrac.brake_inertia_kgm2=0
check "inertia named" contains "$err" "brake_inertia_kgm2"
check "slope >= 90" run 2 run "$scen/slope_spiral_cog_central.yaml" --set slope.angle_deg=90 --out "$work/bad_slope"
check "slope named" contains "$err" "slope.angle_deg"
check "slope writes nothing" empty_dir "$work/bad_slope"
check "no yaw inertia" run 2 run "$data/scenario_missing_inertia.yaml"
check "no yaw inertia named" contains "$err" "yaw_radius_of_gyration_m"
check "stationary" run 0 stationary "$scen/brake_turn_kb1.3.yaml"
check "stationary brake torque" contains "$out" "stationary_brake_torque_Nm"
# No stationary circle is a physical status (exit 3 with the reason), not bad input (exit 2).
check "stationary 5.54 m/s" run 0 stationary "$scen/stationary_circle_4mps.yaml" --set stationary_calibration.speed_mps=5.54
check "stationary cog fore, mu 0.6" run 0 stationary "$scen/stationary_circle_4mps.yaml" --set vehicle.cog.x_m=0.2 \
  --set terrain.friction_coefficient=0.6
check "stationary beyond the friction limit" run 3 stationary "$scen/stationary_circle_4mps.yaml" \
  --set stationary_calibration.speed_mps=6 --out "$work/st6"
check "friction limit reason" contains "$out" "beyond the friction limit"
check "friction limit json" contains "$(cat "$work/st6/stationary.json")" "beyond_friction_limit"
check "run beyond the friction limit" run 3 run "$scen/brake_turn_kb1.3.yaml" --set stationary_calibration.speed_mps=6
check "run says why" contains "$out" "beyond the friction limit"
check "timestep study" run 0 study timestep "$scen/brake_turn_kb1.3.yaml" --steps 0.01,0.003 --out "$work/ts"
check "timestep csv" test "$(wc -l <"$work/ts/timestep_study.csv")" -eq 4
# A run without a drive event: "-" in the table (the CSV cell stays empty), never "nan".
check "timestep study without an event" run 0 study timestep "$scen/shear_cells_step_steer_10mps.yaml" --steps 0.01 \
  --set duration_s=0.05 --out "$work/ts_none"
check "no event shown as -" contains "$out" "0.01              -                  -"
check "no event: no nan in the table" lacks "$out" "nan"
check "no event: empty CSV cells" contains "$(cat "$work/ts_none/timestep_study.csv")" "fixed_rk4,0.01,,,"
# stationary and study timestep need a planar scenario: another model is named, not a missing field.
ride="$scen/ride_grade_e_sandy_loam_60kmh.yaml"
check "ride run writes its rut profile" run 0 run "$ride" --set duration_s=1 --out "$work/ride_rut" -q
check "rut profile header" contains "$(head -1 "$work/ride_rut/rut_profile.csv")" "x_m,road_height_m,rut_depth_m"
check "rut profile listed" contains "$(cat "$work/ride_rut/summary.json")" '"rut_profile.csv"'
check "memory-map columns of the ride model" run 0 columns "$ride" --memory-maps
check "memory-map columns name the rut depth" contains "$out" "rut_depth_m"
check "no memory maps on hard ground" run 2 columns "$scen/brake_turn_kb1.3.yaml" --memory-maps
check "no memory maps named" contains "$err" "no memory maps"
check "stationary on a ride scenario exit 2" run 2 stationary "$ride" --out "$work/st_ride"
check "stationary names the model" contains "$err" "ride_grade_e_sandy_loam_60kmh.yaml: field 'model': \`trackdyn stationary\` needs a scenario of the planar model (model: planar), this scenario's model is 'ride'"
check "stationary: not a missing terrain" lacks "$err" "missing required field"
check "stationary on ride writes nothing" empty_dir "$work/st_ride"
check "timestep on a ride scenario exit 2" run 2 study timestep "$ride" --out "$work/ts_ride"
check "timestep names the model" contains "$err" "field 'model': \`trackdyn study timestep\` needs a scenario of the planar model (model: planar), this scenario's model is 'ride'"
check "timestep: not a missing terrain" lacks "$err" "missing required field"
check "timestep on ride writes nothing" empty_dir "$work/ts_ride"
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  check "run plots" run 0 run "$scen/brake_turn_kb1.3.yaml" "$scen/brake_turn_kb1.5.yaml" --out "$work/cmp" --plot -q
  for png in brake_turn_kb1.3/trajectory brake_turn_kb1.3/yaw_rate brake_turn_kb1.3/forces brake_turn_kb1.5/drive \
             comparison_trajectories comparison_yaw_rate; do
    check "$png" test -s "$work/cmp/$png.png"
  done
  check "timestep plots" run 0 study timestep "$scen/brake_turn_kb1.3.yaml" --steps 0.01,0.003 --out "$work/tsp" --plot
  check "yaw rate vs step" test -s "$work/tsp/yaw_rate_vs_step.png"
  check "cpu vs step" test -s "$work/tsp/cpu_vs_step.png"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
