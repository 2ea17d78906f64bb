#!/usr/bin/env bash
# Reproducers of the hostile-input campaign of issue 19 (shear-cell, ride and drive inputs, CLI
# options): each answers within 5 s, with exit 0 and a result, or exit 1, 2 or 3 naming the file and
# the parameter; a bad input (exit 2) leaves no file, and no table holds inf or nan.
# Usage: cli_hostile_test.sh TRACKDYN_BINARY SOURCE_DIR
set -u
bin="$1"; src="$(cd "$2" && pwd)"; ex="$src/examples"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
run_timeout=5  # every reproducer answers within 5 s
. "$(dirname "$0")/cli_lib.sh"  # check, run, contains, lacks, empty_dir
no_nonfinite() { ! grep -qiwE 'nan|inf|-inf' "$1" || { echo "  inf/nan in $1"; return 1; }; }
# Scenario copies that live in $work but point at the bundled files.
absolute() { sed -e "s#\.\./vehicles/#$ex/vehicles/#" -e "s#\.\./terrain/#$ex/terrain/#" -e "s#\.\./soils/#$ex/soils/#" "$1"; }
# The ride cases run on the older half-vehicle file (still read): its own fields and guards.
ride="$work/ride.yaml"; absolute "$ex/scenarios/ride_grade_e_sandy_loam_60kmh.yaml" | sed -e "s#li_tang_2015.yaml#li_tang_2015_half.yaml#" >"$ride"
ridefull="$work/ridefull.yaml"; absolute "$ex/scenarios/ride_grade_e_sandy_loam_60kmh.yaml" >"$ridefull"
cells="$work/cells.yaml"; absolute "$ex/scenarios/shear_cells_step_steer_10mps.yaml" >"$cells"
speed7="$work/speed7.yaml"; absolute "$ex/scenarios/speed_study_7mps.yaml" >"$speed7"
{ printf 'vehicle: %s\nterrain: %s\nduration_s: 6\ndrive:\n' "$ex/vehicles/gerbert_olsson_1982.yaml" \
    "$ex/terrain/gerbert_olsson_1982.yaml"; sed -n '3,$p' "$ex/drives/prescribed_torques_ramp.yaml" | sed 's/^/  /'; } >"$work/torque.yaml"

# ---- crashes: counts converted from out-of-range doubles ----
check "shear_cells pitch 1e-300 exit 2" run 2 run "$cells" --set vehicle.track.running_gear.shoe_pitch_m=1e-300 --out "$work/o1"
check "shear_cells pitch named" contains "$err" "shoe_pitch_m': a contact length of 2.822 m in shoes of 1e-300 m gives 2.82e+300 shoes per track"
check "shear_cells pitch writes nothing" empty_dir "$work/o1"
check "ride sprocket speed 1e308 exit 2" run 2 run "$ride" --set drive.max_sprocket_speed_radps=1e308 --out "$work/o2"
check "ride sprocket speed named" contains "$err" "ride.yaml (--set): field 'drive.max_sprocket_speed_radps': expected a finite number [0, 10000] rad/s"
check "ride sprocket speed writes nothing" empty_dir "$work/o2"
check "ride ramp 1e308 exit 2" run 2 run "$ride" --set drive.ramp_time_s=1e308 --out "$work/o3"
check "ride ramp named" contains "$err" "field 'drive.ramp_time_s'"
check "ride ramp does not blame the grid" lacks "$err" "sample_spacing_m"
check "ride ramp 1e5 s is a valid run (no NaN grid)" run 0 run "$ride" --set drive.ramp_time_s=1e5 --set duration_s=0.2 -q
check "ride sprocket far behind exit 2" run 2 run "$ride" --set vehicle.sprocket_x_m=-1e300 --out "$work/o8"
check "ride sprocket far behind named" contains "$err" "li_tang_2015_half.yaml (--set): field 'sprocket_x_m'"
check "ride sprocket far behind does not blame the grid" lacks "$err" "sample_spacing_m"
# ---- internal error: terabyte allocation ----
check "ride pitch 1.53e-12 exit 2" run 2 run "$ride" --set vehicle.shoe_pitch_m=1.53e-12 --out "$work/o4"
check "ride pitch named" contains "$err" "field 'shoe_pitch_m': a track of 6.3 m from sprocket to idler in shoes of 1.53e-12 m gives 4.12e+12 shoes, more than 10000"
check "ride pitch not internal" lacks "$err" "internal error"
# ---- exit 2 leaving files, internal names ----
check "ride mass 1e308 exit 2" run 2 run "$ride" --set vehicle.half_vehicle_mass_kg=1e308 --out "$work/o5"
check "ride mass named" contains "$err" "field 'half_vehicle_mass_kg': expected a finite number (0, 1e+08] kg"
check "ride mass no internal field" lacks "$err" "initial_state"
check "ride mass writes nothing" empty_dir "$work/o5"
r_tiny="--set drive.prescribed_torques.drive_wheel_radius_m=2.2e-308"
check "torque drive r 2.2e-308 warns" run 0 run "$work/torque.yaml" $r_tiny --out "$work/o6"
check "torque drive r named in the warning" contains "$err" "field 'drive.prescribed_torques.drive_wheel_radius_m': value 2.2e-308 m is outside the plausible range"
check "torque drive r: no inf" no_nonfinite "$work/o6/timeseries.csv"
check "torque drive r from 1.25 m/s: a status" run 1 run "$work/torque.yaml" $r_tiny --set initial.speed_mps=1.25 --out "$work/o7"
check "torque drive r from 1.25 m/s: no inf in the CSV" no_nonfinite "$work/o7/timeseries.csv"
check "torque drive r from 1.25 m/s: says why" contains "$out" "became infinite"
# ---- absurd results are a status, not "completed" ----
check "ride suspension 1e11 answers" run 2 run "$ride" --set vehicle.suspension_stiffness_N_per_m=1e11 --out "$work/o16"
check "ride suspension 1e11 names the parameter" contains "$err" "suspension_stiffness_N_per_m = 1e+11 N/m"
check "ride suspension 1e11 names the step" contains "$err" "integrator.fixed_step_s"
check "ride suspension 1e11 writes nothing" empty_dir "$work/o16"
check "ride suspension 1e11 with dopri5: a result" run 0 run "$ride" --set vehicle.suspension_stiffness_N_per_m=1e11 \
  --set integrator.method=dopri5 --set duration_s=2
check "steady sprocket 1e-7 m: a status" run 3 steady "$ex/vehicles/cvrt.yaml" -n 2 --speed 8 --set vehicle.track.sprocket_radius_m=1e-7
check "steady sprocket speed impossible" contains "$out" "physically_impossible"
# ---- messages that name the right thing ----
check "gauge 5e-324 exit 2" run 2 run "$cells" --set vehicle.track.gauge_m=5e-324
check "gauge 5e-324 names the gauge" contains "$err" "field 'track.gauge_m'"
check "gauge 5e-324 not cog.y_m" lacks "$err" "cog.y_m"
check "--columns , exit 2" run 2 run "$cells" --columns , --out "$work/o10" --set duration_s=0.1
check "--columns , says empty" contains "$err" "option --columns: expected output names separated by commas"
check "--columns , writes nothing" empty_dir "$work/o10"
sed -e "s#^model: ride##" "$ride" >"$work/nomodel.yaml"
check "ride without model: exit 2" run 2 run "$work/nomodel.yaml"
check "ride without model: names model" contains "$err" "nomodel.yaml: field 'model': missing"
check "ride without model: not terrain" lacks "$err" "field 'terrain'"
sed -e "s#sandy_loam.yaml#nothere.yaml#" "$ride" >"$work/nosoil.yaml"
check "ride missing soil exit 2" run 2 run "$work/nosoil.yaml"
check "ride missing soil names referrer and field" contains "$err" "nosoil.yaml: field 'ground.soil': cannot read '$ex/soils/nothere.yaml': no such file"
sed -e "s#li_tang_2015_half.yaml#nothere.yaml#" "$ride" >"$work/noveh.yaml"
# The same guards through the vehicle file every model reads (the ride model derives its half vehicle).
check "ride full mass 1e308 exit 2" run 2 run "$ridefull" --set vehicle.mass_kg=1e308 --out "$work/of1"
check "ride full mass named" contains "$err" "li_tang_2015.yaml (--set): field 'mass_kg': expected a finite number (0, 1e+08] kg"
check "ride full mass writes nothing" empty_dir "$work/of1"
check "ride full sprocket far behind exit 2" run 2 run "$ridefull" --set vehicle.ride.sprocket.x_m=-1e300 --out "$work/of2"
check "ride full sprocket named" contains "$err" "field 'ride.sprocket.x_m'"
check "ride full stiff suspension exit 2" run 2 run "$ridefull" --set vehicle.suspension.heave_stiffness_N_per_m=6e11 --out "$work/of3"
check "ride full stiff suspension names the file's field" contains "$err" "suspension.heave_stiffness_N_per_m = 6e+11 N/m"
check "ride full without ride group exit 2" run 2 run "$ridefull" --set vehicle=$ex/vehicles/gerbert_olsson_1982.yaml
check "ride full without ride group names it" contains "$err" "gerbert_olsson_1982.yaml: field 'ride': missing"
check "ride missing vehicle exit 2" run 2 run "$work/noveh.yaml"
check "ride missing vehicle names referrer and field" contains "$err" "noveh.yaml: field 'vehicle': cannot read"
mkdir -p "$work/adir"
sed -e "s#road: iso8608#road: csv\n  road_csv: $work/adir#" "$ride" >"$work/csvdir.yaml"
check "road CSV directory exit 2" run 2 run "$work/csvdir.yaml"
check "road CSV directory says so" contains "$err" "csvdir.yaml: field 'ground.road_csv': cannot read '$work/adir': is a directory"
# ---- unbounded reads ----
sed -e "s#road: iso8608#road: csv\n  road_csv: /dev/zero#" "$ride" >"$work/zero.yaml"
check "road CSV /dev/zero exit 2 at once" run 2 run "$work/zero.yaml"
check "road CSV /dev/zero named" contains "$err" "zero.yaml: field 'ground.road_csv': cannot read '/dev/zero': is not a regular file"

# ---- stiff or costly valid inputs answer in seconds (integrator.method: auto, the running projection) ----
check "carrier inertia 7e-6 answers" run 0 run "$speed7" --set drive.cletrac.carrier_inertia_kgm2=7e-6 --out "$work/o17"
check "carrier inertia 7e-6 switched to cvode" contains "$out" "dopri5 from 0 s, cvode from"
check "carrier inertia 7e-6: methods in the JSON" contains "$(cat "$work/o17/summary.json")" '"method": "cvode"'
check "brake inertia 1e-9 answers" run 1 run "$speed7" --set drive.cletrac.brake_inertia_kgm2=1e-9 -q
check "brake inertia 1e-9 named in the warning" contains "$err" "field 'drive.cletrac.brake_inertia_kgm2': value 1e-09"
check "brake inertia 1e-9 says why" contains "$err" "too stiff"
check "brake inertia 1e-9: the failure names the fastest time scale" contains "$err" "fastest time scale the model knows is"
check "brake inertia 1e-9: the parameter in the time scale" contains "$err" "from drive.cletrac.brake_inertia_kgm2 = 1e-09 kg m^2"
check "shear modulus 1e-7 m answers" run 1 run "$cells" --set contact.shear_cells.shear_modulus_m=1e-7 -q
check "shear modulus 1e-7 m says why" contains "$err" "shear moduli"
check "shear modulus 1e-7 m: the parameter in the time scale" contains "$err" "from contact shear_modulus_m = 1e-07 m against a belt speed of"
check "64 x 64 cells per shoe: projected" run 1 run "$cells" --set contact.shear_cells.cells_along=64 \
  --set contact.shear_cells.cells_across=64 --set integrator.max_wall_time_s=1
check "64 x 64 cells: the projection" contains "$out" "projected to need"
check "64 x 64 cells: the budget option" contains "$out" "integrator.max_wall_time_s; raise it"
check "start from rest picks cvode itself" run 0 run "$ex/scenarios/start_from_rest_then_turn.yaml"
check "start from rest: cvode" contains "$out" "cvode from"
for kb in 1.3:336 1.4:297 1.5:284; do  # the bundled brake turns stay on dopri5 with their step counts
  check "brake turn kb ${kb%%:*}: dopri5 throughout" run 0 run "$ex/scenarios/brake_turn_kb${kb%%:*}.yaml"
  check "brake turn kb ${kb%%:*}: ${kb##*:} steps" contains "$out" "  ${kb##*:} steps, "
  check "brake turn kb ${kb%%:*}: no switch" lacks "$out" "cvode"
done

# ---- the cost is estimated before a run (and a sweep) starts: refused beyond the budget with the estimate ----
bt="$ex/scenarios/brake_turn_kb1.3.yaml"
check "1e5 s in 1 ms steps: refused at once" run 2 run "$bt" --set duration_s=1e5 --set integrator.max_step_s=1e-3 --out "$work/o20"
check "1e5 s in 1 ms steps: the estimate" contains "$err" "field 'integrator.max_steps': this run needs at least 1e+08 steps (duration_s = 100000 s / integrator.max_step_s = 0.001 s)"
check "1e5 s in 1 ms steps: writes nothing" empty_dir "$work/o20"
check "1e5 s, max_steps raised: refused on wall time" run 2 run "$bt" --set duration_s=1e5 --set integrator.max_step_s=1e-3 \
  --set integrator.max_steps=1000000000
check "1e5 s, max_steps raised: names the budget" contains "$err" "more than twice integrator.max_wall_time_s = 20 s (raise it to run anyway)"
spin="$work/spin.yaml"; sed -e "s#\.\./scenarios/#$ex/scenarios/#" "$ex/studies/spin_out_map.yaml" >"$spin"
check "sweep beyond --max-wall-time: refused" run 2 sweep "$spin" --max-wall-time 0.01 --out "$work/o21"
check "sweep beyond --max-wall-time: the estimate" contains "$err" "110 cases on"
check "sweep beyond --max-wall-time: from the pilot cases" contains "$err" "ms per case on average over 8 cases spread over the study"
check "sweep beyond --max-wall-time: the option" contains "$err" "more than --max-wall-time = 0.01 s"
check "sweep beyond --max-wall-time: writes nothing" empty_dir "$work/o21"
check "sweep within the default budget runs" run 0 sweep "$spin" --out "$work/o22"
check "sweep: the estimate before starting" contains "$err" "sweep: 110 cases on"
check "sweep: every case in the table" contains "$(wc -l <"$work/o22/sweep.csv")" "111"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
