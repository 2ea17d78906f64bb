#!/usr/bin/env bash
# Hostile inputs from issue 7 (input hygiene, plausibility, CLI guards): each case ends within 10 s in
# exit 0, 2 or 3 with a message naming the file and the field, and a bad input writes nothing.
# Usage: cli_hardening_test.sh TRACKDYN_BINARY SOURCE_DIR
set -u
bin="$1"; src="$2"; ex="$src/examples"; veh="$ex/vehicles/cvrt.yaml"; hd="$src/tests/data/hardening"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
run_timeout=10  # every case ends within 10 s
. "$(dirname "$0")/cli_lib.sh"  # check, run, contains, lacks, empty_dir
no_nonfinite() { ! grep -qiE 'nan|inf' "$1" || { echo "  inf/nan in $1"; return 1; }; }
# A copy of a file with one text replaced: edit SRC FROM TO DEST
edit() { python3 - "$@" <<'PY'
import sys
src, a, b, dst = sys.argv[1:5]
t = open(src).read()
assert a in t, (src, a)
open(dst, "w").write(t.replace(a, b, 1))
PY
}
# A scenario copy that lives in $work but points at the bundled vehicle and terrain.
scenario() {  # scenario SRC DEST [FROM TO]
  edit "$1" "../vehicles/" "$ex/vehicles/" "$2.tmp1"
  edit "$2.tmp1" "../terrain/" "$ex/terrain/" "$2"
  rm -f "$2.tmp1"
  if [ $# -ge 4 ]; then edit "$2" "$3" "$4" "$2.tmp2" && mv "$2.tmp2" "$2"; fi
}
bt="$ex/scenarios/brake_turn_kb1.3.yaml"

# ---- YAML input hygiene ----
edit "$veh" "mass_kg: 8074" $'mass_kg: 8074\nmass_kg: 80740' "$work/dup.yaml"
check "duplicate key exit 2" run 2 steady "$work/dup.yaml" -n 2 --out "$work/o_dup"
check "duplicate key named" contains "$err" "dup.yaml: field 'mass_kg': duplicate key: given on line 8 and again on line 9"
check "duplicate key writes nothing" empty_dir "$work/o_dup"
{ cat "$veh"; printf -- '---\nmass_kg: 1\n'; } >"$work/twodocs.yaml"
check "second document exit 2" run 2 steady "$work/twodocs.yaml" -n 2
check "second document named" contains "$err" "twodocs.yaml: a second YAML document starts on line 26"
edit "$veh" "name: CVR(T)" 'name: "CVR(T)' "$work/quote.yaml"
check "unterminated quote exit 2" run 2 steady "$work/quote.yaml" -n 2
check "unterminated quote is a syntax error" contains "$err" "quote.yaml: field 'name': not valid YAML (line 2, column 7): unterminated quoted string"
check "unterminated quote not 'missing'" lacks "$err" "missing required field"
{ cat "$veh"; printf 'junk:\n'; head -c 2000000 /dev/zero | tr '\0' 'x' | fold -w 70 | sed 's/^/  - /'; } >"$work/huge.yaml"
check "huge file exit 2" run 2 steady "$work/huge.yaml" -n 2
check "huge file refused unread" contains "$err" "huge.yaml: "
check "huge file size limit" contains "$err" "above the size limit of 1048576 bytes"
check "size limit settable" run 2 --max-yaml-bytes 100 steady "$veh" -n 2
check "size limit settable named" contains "$err" "cvrt.yaml: "
mkdir -p "$work/adir"
check "directory as vehicle (steady) exit 2" run 2 steady "$work/adir" -n 2
check "directory as vehicle (steady) named" contains "$err" "adir: is a directory"
check "directory not an internal error" lacks "$err" "internal error"
check "missing vehicle (steady)" run 2 steady "$work/none.yaml" -n 2
check "missing vehicle named" contains "$err" "none.yaml: no such file"
scenario "$bt" "$work/dir_vehicle.yaml" "$ex/vehicles/gerbert_olsson_1982.yaml" "$work/adir"
check "scenario vehicle is a directory exit 2" run 2 run "$work/dir_vehicle.yaml" --out "$work/o_dirv"
check "scenario vehicle dir names scenario and field" contains "$err" "dir_vehicle.yaml: field 'vehicle': cannot read '$work/adir': is a directory"
check "scenario vehicle dir writes nothing" empty_dir "$work/o_dirv"
scenario "$bt" "$work/miss_vehicle.yaml" "$ex/vehicles/gerbert_olsson_1982.yaml" "nothere.yaml"
check "scenario vehicle missing exit 2" run 2 run "$work/miss_vehicle.yaml"
check "scenario vehicle missing names scenario and field" contains "$err" "miss_vehicle.yaml: field 'vehicle': cannot read"
check "scenario vehicle missing says so" contains "$err" "no such file"
scenario "$bt" "$work/miss_terrain.yaml" "$ex/terrain/gerbert_olsson_1982.yaml" "nothere.yaml"
check "scenario terrain missing" run 2 run "$work/miss_terrain.yaml"
check "scenario terrain missing named" contains "$err" "miss_terrain.yaml: field 'terrain': cannot read"

# ---- values whose derived quantities overflow: bad input naming the full field path ----
scenario "$bt" "$work/heading.yaml" "  speed_mps: 4.0" $'  speed_mps: 4.0\n  heading_deg: 1e308'
check "heading 1e308 exit 2" run 2 run "$work/heading.yaml" --out "$work/o_heading"
check "heading 1e308 named" contains "$err" "heading.yaml: field 'initial.heading_deg': expected a finite number [-3600, 3600] deg"
check "heading writes nothing" empty_dir "$work/o_heading"
scenario "$bt" "$work/um.yaml" "engine_side_ratio: 2.5" "engine_side_ratio: 5e-324"
check "engine side ratio 5e-324 exit 2" run 2 run "$work/um.yaml"
check "engine side ratio full path" contains "$err" "um.yaml: field 'drive.cletrac.engine_side_ratio'"
check "not the schedule's 'value'" lacks "$err" "field 'value'"
scenario "$bt" "$work/calib.yaml" $'stationary_calibration:\n  speed_mps: 4.0' $'stationary_calibration:\n  speed_mps: 1e308'
check "calibration speed 1e308 exit 2" run 2 run "$work/calib.yaml"
check "calibration speed named" contains "$err" "calib.yaml: field 'stationary_calibration.speed_mps'"
check "brake factor 1.8e308 (stationary)" run 2 stationary "$bt" --set drive.cletrac.brake_factor=1.8e308
check "brake factor named" contains "$err" "drive.cletrac.brake_factor"
check "planetary ratio 5e-324" run 2 stationary "$bt" --set drive.cletrac.planetary_ratio=5e-324
check "planetary ratio named" contains "$err" "drive.cletrac.planetary_ratio"
check "track side ratio 0.00032" run 2 run "$bt" --set drive.cletrac.track_side_ratio=0.00032
check "track side ratio named" contains "$err" "drive.cletrac.track_side_ratio"
scenario "$bt" "$work/v0.yaml" "  speed_mps: 4.0" "  speed_mps: 4e8"
check "initial speed 4e8 exit 2" run 2 run "$work/v0.yaml"
check "initial speed named" contains "$err" "v0.yaml: field 'initial.speed_mps'"
cat >"$work/torque_table.yaml" <<YAML
vehicle: $ex/vehicles/gerbert_olsson_1982.yaml
terrain: $ex/terrain/gerbert_olsson_1982.yaml
duration_s: 1
drive:
  type: prescribed_torques
  prescribed_torques:
    wheel_inertia_kgm2: 12
    left_torque_Nm: {type: table, t_s: [0, 1], values: [0, 1e308]}
    right_torque_Nm: {type: constant, value: 100}
YAML
check "torque table 1e308 exit 2" run 2 run "$work/torque_table.yaml"
check "torque table named" contains "$err" "torque_table.yaml: field 'drive.prescribed_torques.left_torque_Nm.values[1]'"
check "mu 5e-324 (steady) exit 2" run 2 steady "$veh" -n 2 --mu 5e-324 --out "$work/o_mu"
check "mu 5e-324 named" contains "$err" "terrain.friction_coefficient"
check "mu 5e-324 writes nothing" empty_dir "$work/o_mu"
edit "$ex/terrain/dry_asphalt.yaml" "friction_coefficient: 0.8" $'friction_coefficient: 0.8\nlateral_friction_coefficient: 0.6' "$work/aniso.yaml"
check "lateral friction (steady) exit 2" run 2 steady "$veh" -n 2 --terrain "$work/aniso.yaml"
check "lateral friction blames the terrain file" contains "$err" "aniso.yaml: field 'terrain.lateral_friction_coefficient'"
check "lateral friction not 'command line'" lacks "$err" "command line"

# ---- plausibility: warnings naming file, field, value and range; --strict makes them errors ----
edit "$veh" "gauge_m: 1.716" "gauge_m: 1716" "$work/mm.yaml"
check "gauge 1716 warns, runs" run 0 steady "$work/mm.yaml" -n 2 --out "$work/o_mm"
check "gauge 1716 warning" contains "$err" "warning: $work/mm.yaml: field 'track.gauge_m': value 1716 m is outside the plausible range [0.3, 6] m"
check "gauge 1716 --strict exit 2" run 2 --strict steady "$work/mm.yaml" -n 2 --out "$work/o_mm_strict"
check "gauge 1716 --strict named" contains "$err" "error: $work/mm.yaml: field 'track.gauge_m'"
check "--strict writes nothing" empty_dir "$work/o_mm_strict"
check "--strict after the command" run 2 steady "$work/mm.yaml" -n 2 --strict
edit "$veh" "mass_kg: 8074" "mass_kg: 5e7" "$work/heavy.yaml"
check "mass 5e7 warns" run 0 steady "$work/heavy.yaml" -n 2 --set vehicle.driveline.engine_power_kW=0
check "mass 5e7 warning" contains "$err" "field 'mass_kg': value 5e+07 kg is outside the plausible range"
edit "$veh" "sprocket_radius_m: 0.25" "sprocket_radius_m: 2.5e-12" "$work/sprocket.yaml"
check "sprocket 2.5e-12 --strict" run 2 --strict steady "$work/sprocket.yaml" -n 2
check "sprocket named" contains "$err" "field 'track.sprocket_radius_m'"
check "--set is checked too" run 0 steady "$veh" -n 2 --set vehicle.track.gauge_m=1716
check "--set warning" contains "$err" "cvrt.yaml (--set): field 'track.gauge_m'"
check "speed 400 m/s warns" run 0 steady "$veh" -n 2 --speed 400 --set vehicle.driveline.engine_power_kW=0
check "speed warning" contains "$err" "field '--speed': value 400 m/s is outside the plausible range"
check "bundled examples: no warning" run 0 steady "$veh" -n 2
check "bundled examples: stderr empty" test -z "$err"

# ---- results beyond a stated limit are a status ----
check "M113-like at 8 m/s exit 3" run 3 steady "$hd/m113_like.yaml" -n 2 --speed 8 --out "$work/o_m113"
check "engine power exceeded" contains "$out" "engine_power_exceeded"
check "282 kW of 160 kW" contains "$out" "needs 282.2 kW at the sprockets, more than the engine's 160 kW"
check "status in csv" contains "$(cat "$work/o_m113/steady.csv")" "engine_power_exceeded"
check "no inf/nan in csv" no_nonfinite "$work/o_m113/steady.csv"

# ---- CLI ----
check "--gradient 5 exit 2" run 2 steady "$veh" -n 2 --gradient 5
check "--gradient hint" contains "$err" "'5' needs a unit: write 5% (rise over run) or 5deg"
check "--gradient 5% ok" run 0 steady "$veh" -n 2 --gradient 5%
check "--gradient 3deg ok" run 0 steady "$veh" -n 2 --gradient 3deg
check "unknown command exit 2" run 2 fly
check "unknown command named" contains "$err" "unknown command 'fly'"
check "commands listed" contains "$err" "steady, columns, run, stationary, study, sweep, fmu, schema"
check "--out '' (steady) exit 2" run 2 steady "$veh" -n 2 --out ""
check "--out '' named" contains "$err" "--out: expected a folder name"
check "--out '' (run) exit 2" run 2 run "$bt" --out ""
check "--out= (run) exit 2" run 2 run "$bt" --out=
check "-q still prints why exit 3" run 3 steady "$veh" -n 2,3 --gradient 40deg -q
check "-q message" contains "$err" "2 of 2 cases not ok (2 not_steerable)"
check "-q no table" test -z "$out"
check "-q prints errors" run 2 steady "$work/dup.yaml" -n 2 -q
check "-q error text" contains "$err" "duplicate key"
check "sweep of 10^6 cases refused" run 2 steady "$veh" --steer-ratio 1.1:10001.1:0.01 --out "$work/o_sweep"
check "sweep limit message" contains "$err" "'1.1:10001.1:0.01' gives 1000001 cases, above the limit of 100000 (raise it with --max-cases N)"
check "sweep writes nothing" empty_dir "$work/o_sweep"
check "sweep of 10^7 cases refused fast" run 2 steady "$veh" --steer-ratio 1.1:100001.1:0.01
check "case limit settable" run 2 steady "$veh" -n 1.5:2:0.1 --max-cases 3
check "case limit settable message" contains "$err" "gives 6 cases, above the limit of 3"

# ---- option values: never NaN, never a wrapped negative; limits printed readably ----
check "--max-csv-bytes nan exit 2" run 2 run "$bt" --max-csv-bytes nan --set duration_s=0.01 --out "$work/o_csvnan"
check "--max-csv-bytes nan named" contains "$err" "--max-csv-bytes: expected a finite number in (0, 1e+15] bytes, got 'nan'"
check "--max-csv-bytes nan writes nothing" empty_dir "$work/o_csvnan"
check "--max-csv-bytes 0 exit 2" run 2 run "$bt" --max-csv-bytes 0 --set duration_s=0.01
check "--max-csv-bytes 0 readable bound" contains "$err" "in (0, 1e+15] bytes, got '0'"
check "--max-csv-bytes 0 no DBL_MAX" lacks "$err" "1797693"
for opt in --mu --srr --speed --accel --power-kW; do
  check "steady $opt nan exit 2" run 2 steady "$veh" -n 2 "$opt" nan --out "$work/o_nan"
  check "steady $opt nan named" contains "$err" "$opt: expected a finite number"
  check "steady $opt nan: no warning printing nan" lacks "$err" "value nan"
done
check "steady --speed inf exit 2" run 2 steady "$veh" -n 2 --speed inf --out "$work/o_nan"
check "steady --speed inf: no warning printing inf" lacks "$err" "value inf"
check "steady nan/inf write nothing" empty_dir "$work/o_nan"
check "--max-yaml-bytes -1 exit 2" run 2 --max-yaml-bytes -1 steady "$veh" -n 2 --out "$work/o_yamlneg"
check "--max-yaml-bytes -1 named" contains "$err" "--max-yaml-bytes: expected an integer >= 1, got '-1'"
check "--max-yaml-bytes -1 writes nothing" empty_dir "$work/o_yamlneg"
check "--max-yaml-bytes -1 after the command" run 2 steady "$veh" -n 2 --max-yaml-bytes -1
check "steady --max-cases -1 exit 2" run 2 steady "$veh" -n 2 --max-cases -1
check "steady --max-cases -1 named" contains "$err" "--max-cases: expected an integer >= 1, got '-1'"
check "-n 1.5:2:1e-300 exit 2" run 2 steady "$veh" -n 1.5:2:1e-300
check "-n 1.5:2:1e-300 count in 3 digits" contains "$err" "'1.5:2:1e-300' gives 5e+299 cases, above the limit of 100000"
check "-n '' exit 2" run 2 steady "$veh" -n "" --out "$work/o_empty_n"
check "-n '' says empty" contains "$err" "--steer-ratio: expected N, N1,N2,... or FROM:TO:STEP, got an empty string"
check "-n '' writes nothing" empty_dir "$work/o_empty_n"
check "-R '' says empty" run 2 steady "$veh" -R ""
check "-R '' message" contains "$err" "--radius: expected R, R1,R2,... or FROM:TO:STEP (m), got an empty string"
# Options that contradict each other are refused, not one of them silently ignored.
check "--accel with --power-kW exit 2" run 2 steady "$veh" -n 2 --power-kW 50 --accel 1 --out "$work/o_accpow"
check "--accel with --power-kW named" contains "$err" "give at most one of --accel and --power-kW"
check "--accel with --power-kW writes nothing" empty_dir "$work/o_accpow"
check "--power-kW alone ok" run 0 steady "$veh" -n 2 --power-kW 50
check "--mu with --set friction exit 2" run 2 steady "$veh" -n 2 --mu 0.5 --set terrain.friction_coefficient=0.6
check "--mu with --set friction named" contains "$err" "--mu or --set terrain.friction_coefficient=..., not both"
check "--srr with --set srr exit 2" run 2 steady "$veh" -n 2 --srr 0.05 --set terrain.specific_rolling_resistance=0.06
check "--srr with --set srr named" contains "$err" "--srr or --set terrain.specific_rolling_resistance=..., not both"

# ---- an output folder that cannot be written: exit 2 "cannot write DIR: reason", before any work ----
if [ -d /proc/self ]; then  # nobody, not even root, may create files there
  check "steady unwritable --out exit 2" run 2 steady "$veh" -n 2 --out /proc/self
  check "steady unwritable named" contains "$err" "trackdyn: error: cannot write /proc/self: "
  check "steady unwritable: checked before the work" test -z "$out"
  check "run unwritable --out exit 2" run 2 run "$bt" --set duration_s=0.01 --out /proc/self/trackdyn_out
  check "run unwritable named" contains "$err" "trackdyn: error: cannot write /proc/self/trackdyn_out: "
  check "run unwritable: no internal file name" lacks "$err" ".tmp"
  check "stationary unwritable --out exit 2" run 2 stationary "$bt" --out /proc/self
  check "stationary unwritable named" contains "$err" "trackdyn: error: cannot write /proc/self: "
  check "stationary unwritable: checked before printing" test -z "$out"
  check "study timestep unwritable --out exit 2" run 2 study timestep "$bt" --steps 0.01 --out /proc/self
  check "study timestep unwritable named" contains "$err" "trackdyn: error: cannot write /proc/self: "
  check "study timestep unwritable: before the runs" test -z "$out"
fi
: >"$work/a_file"
check "--out under a file exit 2" run 2 steady "$veh" -n 2 --out "$work/a_file/sub"
check "--out under a file named" contains "$err" "cannot write $work/a_file/sub: $work/a_file is a file, not a folder"
check "--out is a file exit 2" run 2 run "$bt" --set duration_s=0.01 --out "$work/a_file"
check "--out is a file named" contains "$err" "cannot write $work/a_file: it is a file, not a folder"
check "--out probe leaves nothing" run 2 steady "$veh" -n 0.9 --out "$work/o_probe/a/b"
check "--out probe leaves no folder" empty_dir "$work/o_probe"

# ---- an interrupted write leaves no temporary file ----
leftovers=0
for delay in 0.3 0.6 1.0 1.5 2.5; do
  d="$work/o_sig_$delay"
  timeout 20 "$bin" steady "$veh" -n 1.1:10001.1:0.1 --max-cases 200000 -q --out "$d" >/dev/null 2>&1 &
  pid=$!
  sleep "$delay"; kill -TERM "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  [ -z "$(find "$d" -name '*.tmp' 2>/dev/null)" ] || { leftovers=$((leftovers + 1)); ls -la "$d"; }
done
check "SIGTERM removes *.tmp" test "$leftovers" -eq 0

# Work and output decided before starting (transient runs)
check "tiny output interval exit 2" run 2 run "$bt" --set output.interval_s=1e-9 --out "$work/o_rows"
check "tiny output interval named" contains "$err" "output.interval_s = 1e-09 s"
check "tiny output interval writes nothing" empty_dir "$work/o_rows"
check "1e6 s at 100 Hz exit 2" run 2 run "$bt" --set duration_s=1e6 --out "$work/o_long"
check "1e6 s writes nothing" empty_dir "$work/o_long"
check "fixed step budget exit 2" run 2 run "$bt" --set integrator.method=fixed_rk4 --set integrator.fixed_step_s=1e-6 --set duration_s=100
check "fixed step budget named" contains "$err" "integrator.fixed_step_s"
check "step budget below the least steps: refused before the run" run 2 run "$bt" --set integrator.max_steps=20
check "step budget refused with the estimate" contains "$err" "field 'integrator.max_steps': this run needs at least 200 steps"
check "step budget exhausted exit 1" run 1 run "$bt" --set integrator.max_steps=250
check "step budget names time and state" contains "$out" "state at t ="
check "RK4 blow-up is an integrator failure" run 1 run "$bt" --set integrator.method=fixed_rk4 --set integrator.fixed_step_s=1
check "study --steps 0 exit 2" run 2 study timestep "$bt" --steps 0 --out "$work/o_steps"
check "study --steps 0 writes nothing" empty_dir "$work/o_steps"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
