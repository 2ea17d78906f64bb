#!/usr/bin/env bash
# CLI of the shear_cells diagnostics: `trackdyn run --cell-maps` and `trackdyn study classic-divergence`:
# files and columns written, bad options exit 2 before any output, plots when matplotlib is there.
# Usage: cli_shear_cells_test.sh TRACKDYN_BINARY SOURCE_DIR
set -u
bin="$1"; src="$2"; scen="$src/examples/scenarios"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/cli_lib.sh"  # check, run, contains, lacks
absent() { [ ! -e "$1" ] || { echo "  $1 exists: $(ls "$1")"; return 1; }; }

steer="$scen/shear_cells_step_steer_10mps.yaml"
check "cell maps" run 0 run "$steer" --out "$work/maps" --cell-maps 0,1.5,10 -q
for t in 0 1.5 10; do check "cells_t$t.csv" test -s "$work/maps/cells_t$t.csv"; done
check "header" test "$(head -1 "$work/maps/cells_t1.5.csv")" = "track,shoe,cell,x_m,y_m,jx_m,jy_m,pressure_Pa,tau_x_Pa,tau_y_Pa"
# 18 shoes x 1 x 2 cells per track, both tracks, plus the header
check "rows" test "$(wc -l <"$work/maps/cells_t1.5.csv")" -eq 73
check "summary lists maps" contains "$(cat "$work/maps/summary.json")" '"cells_t1.5.csv"'
check "summary columns" contains "$(cat "$work/maps/summary.json")" '"tau_y_Pa"'
check "time beyond the run" run 2 run "$steer" --out "$work/late" --cell-maps 1,11
check "time named" contains "$err" "11 s is outside the run"
check "late writes nothing" absent "$work/late"
check "negative time" run 2 run "$steer" --out "$work/neg" --cell-maps -1
check "negative writes nothing" absent "$work/neg"
check "not a number" run 2 run "$steer" --out "$work/nan" --cell-maps one
check "not shear_cells" run 2 run "$steer" --set contact.model=track_module --out "$work/tm" --cell-maps 1
check "model named" contains "$err" "contact.model: shear_cells"
check "track_module writes nothing" absent "$work/tm"
check "ride model" run 2 run "$scen/ride_grade_e_sandy_loam_60kmh.yaml" --out "$work/ride" --cell-maps 1
check "ride writes nothing" absent "$work/ride"
check "no --out" run 2 run "$steer" --cell-maps 1
check "several scenarios checked first" run 2 run "$steer" "$scen/brake_turn_kb1.3.yaml" --out "$work/multi" --cell-maps 1
check "multi writes nothing" absent "$work/multi"
# The cell maps count in the --max-csv-bytes guard (before any output); their time count has its own
# limit, whose message names what run offers (run has no --max-cases).
check "cell maps over the byte guard" run 2 run "$steer" --set contact.shear_cells.cells_along=16 \
  --set contact.shear_cells.cells_across=16 --set duration_s=0.2 --cell-maps 0:0.2:0.02 --max-csv-bytes 1000000 --out "$work/big"
check "byte guard counts the maps" contains "$err" "--cell-maps 0:0.2:0.02 gives 11 maps of 9216 cells each, about 12.2 MB of CSV"
check "byte guard names the limit" contains "$err" "more than --max-csv-bytes = 1 MB"
check "byte guard writes nothing" absent "$work/big"
check "maps within the guard" run 0 run "$steer" --set duration_s=0.2 --cell-maps 0:0.2:0.1 --max-csv-bytes 1000000 --out "$work/small" -q
check "maps within the guard written" test -s "$work/small/cells_t0.2.csv"
check "too many map times" run 2 run "$steer" --cell-maps 0:10:1e-6 --out "$work/many"
check "map time limit" contains "$err" "'0:10:1e-6' gives 10000001 map times, above the limit of 100000 (one cells_t<T>.csv each: use a larger STEP)"
check "no --max-cases for run" lacks "$err" "--max-cases"
check "too many writes nothing" absent "$work/many"
check "columns" run 0 columns "$steer" --cell-maps
check "columns table" contains "$out" '| `jx_m` | m |'

check "divergence study" run 0 study classic-divergence "$scen/m113_steady_turn.yaml" --out "$work/cd"
check "divergence csv" test "$(wc -l <"$work/cd/classic_divergence.csv")" -eq 14
check "divergence bad speed" run 2 study classic-divergence "$scen/m113_steady_turn.yaml" --belt-speeds 1,0 --out "$work/cd0"
check "divergence bad speed writes nothing" absent "$work/cd0"
check "divergence not shear_cells" run 2 study classic-divergence "$scen/brake_turn_kb1.3.yaml" --out "$work/cd1"
check "divergence names file" contains "$err" "brake_turn_kb1.3.yaml"
check "divergence not shear_cells writes nothing" absent "$work/cd1"
check "divergence names the study" contains "$err" "field 'contact.model': the classic-divergence study needs contact.model: shear_cells, this scenario's contact model is 'track_module'"
check "divergence not about cell maps" lacks "$err" "cell maps"
check "divergence ride model" run 2 study classic-divergence "$scen/ride_grade_e_sandy_loam_60kmh.yaml" --out "$work/cd2"
check "divergence ride named" contains "$err" "field 'model': the classic-divergence study needs the planar model with contact.model: shear_cells, this scenario's model is 'ride'"
check "divergence ride writes nothing" absent "$work/cd2"
# --time and --slide-speed: finite, in range, named; the work estimated before any output.
m113="$scen/m113_steady_turn.yaml"
for opt in "--time 1e308:(0, 1e+06] s" "--time 0:(0, 1e+06] s" "--slide-speed 1e308:(0, 1000] m/s" "--slide-speed nan:(0, 1000] m/s"; do
  args="${opt%%:*}"; range="${opt#*:}"
  # shellcheck disable=SC2086  # "--time 1e308": option and value
  check "divergence $args exit 2" run 2 study classic-divergence "$m113" $args --out "$work/cd3"
  check "divergence $args named" contains "$err" "${args%% *}: expected a finite number in $range, got '${args#* }'"
  check "divergence $args writes nothing" absent "$work/cd3"
done
check "divergence too much work" run 2 study classic-divergence "$m113" --time 1e5 --out "$work/cd4"
check "divergence work named" contains "$err" "options --time 100000 s, --slide-speed 0.001 m/s: the transport formulation needs about"
check "divergence work remedy" contains "$err" "use a shorter --time"
check "divergence work writes nothing" absent "$work/cd4"
check "divergence too many speeds" run 2 study classic-divergence "$m113" --belt-speeds 1:2:1e-7
check "divergence speeds limit" contains "$err" "gives 10000001 belt speeds, above the limit of 100000 (give fewer belt speeds)"

if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  check "cell map plots" run 0 run "$steer" --out "$work/mapsp" --cell-maps 2,4 --plot -q
  for png in cells_t2 cells_t4 yaw_rate; do check "$png.png" test -s "$work/mapsp/$png.png"; done
  check "divergence plot" run 0 study classic-divergence "$scen/m113_steady_turn.yaml" --out "$work/cdp" --plot
  check "classic_divergence.png" test -s "$work/cdp/classic_divergence.png"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
