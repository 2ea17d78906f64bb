#!/usr/bin/env bash
# CLI of the soft_soil contact model: a run writes the per-track soil columns, a bogged-down vehicle is
# exit 3 with the reason and its output, bad soil input is exit 2 naming the file and field with
# nothing written, the bundled soft-soil scenarios all run.
# Usage: cli_soft_soil_test.sh TRACKDYN_BINARY SOURCE_DIR
set -u
bin="$1"; src="$2"; scen="$src/examples/scenarios"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
run_timeout=60
. "$(dirname "$0")/cli_lib.sh"  # check, run, contains, lacks
absent() { [ ! -e "$1" ] || { echo "  $1 exists: $(ls "$1")"; return 1; }; }

turn="$scen/soft_m113_lete_sand_steady_turn.yaml"
check "soft turn" run 0 run "$turn" --set duration_s=3 --out "$work/turn" -q
check "soil columns" contains "$(head -1 "$work/turn/timeseries.csv")" "left_sinkage_mean_m"
check "drawbar pull column" contains "$(head -1 "$work/turn/timeseries.csv")" "right_drawbar_pull_N"
check "soil echoed" test -s "$work/turn/soil.yaml"
check "soil in the summary" contains "$(cat "$work/turn/summary.json")" '"LETE sand"'
check "rut map written" test -s "$work/turn/rut_map.csv"
check "rut map header" contains "$(head -1 "$work/turn/rut_map.csv")" "X_m,Y_m,rut_depth_m,max_pressure_Pa"
check "rut map listed" contains "$(cat "$work/turn/summary.json")" '"rut_map.csv"'
check "rut map rows counted" test "$(($(wc -l < "$work/turn/rut_map.csv") - 1))" -gt 100
check "rut map too large" run 2 run "$turn" --set duration_s=3 --out "$work/big" --max-csv-bytes 3e6
check "rut map budget named" contains "$err" "max_grid_tiles"
check "rut map refusal writes nothing" absent "$work/big"
check "smaller grid budget fits" run 0 run "$turn" --set duration_s=3 --set contact.soft_soil.max_grid_tiles=16 --out "$work/small" -q --max-csv-bytes 3e6
check "hard ground has no rut map" run 0 run "$scen/m113_steady_turn.yaml" --set duration_s=1 --out "$work/hard" -q
check "no rut map on hard ground" absent "$work/hard/rut_map.csv"
check "columns listed" run 0 columns "$turn"
check "columns have units" contains "$out" "left_compaction_resistance_N"
check "bogged down" run 3 run "$turn" --set soil=../soils/snow_us.yaml --out "$work/snow" -q
check "reason named" contains "$err" "immobilised"
check "clearance named" contains "$err" "ground clearance 0.430 m"
check "bogged-down output kept" test -s "$work/snow/timeseries.csv"
check "bad soil value" run 2 run "$turn" --set soil.n=-3 --out "$work/bad"
check "bad soil names file" contains "$err" "lete_sand.yaml"
check "bad soil names field" contains "$err" "field 'n'"
check "bad soil writes nothing" absent "$work/bad"
check "no soil" run 2 run "$scen/m113_steady_turn.yaml" --set contact.model=soft_soil --out "$work/nosoil"
check "no soil named" contains "$err" "soil"
check "no soil writes nothing" absent "$work/nosoil"
check "missing soil file" run 2 run "$turn" --set soil=../soils/none.yaml --out "$work/missing"
check "missing soil named" contains "$err" "none.yaml"
check "unknown soft_soil field" run 2 run "$turn" --set contact.soft_soil.cells_alng=2 --out "$work/typo"
for f in "$scen"/soft_m113_*.yaml; do
  check "$(basename "$f")" run 0 run "$f" --set duration_s=2 -q
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
