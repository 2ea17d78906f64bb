#!/usr/bin/env bash
# Regenerates docs/parameters.md (from the parameter schemas) and docs/columns.md (from the models'
# declared outputs): the single sources of truth. Tests fail when a page and the code disagree.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$here/build/trackdyn}"
{
  echo "# Parameters"
  echo
  echo "Generated from the schemas in \`include/trackdyn/\` by \`scripts/gen_docs.sh\` (also: \`trackdyn schema NAME\`)."
  echo "A test fails when this page and the code disagree."
  for s in vehicle terrain steady-case scenario; do
    echo
    echo "## $s"
    echo
    "$bin" schema "$s"
  done
  echo
  echo "## scenario (model: ride)"
  echo
  "$bin" schema scenario --model ride
  echo
  echo "## half-vehicle (model: ride, the older format; a vehicle file with its \`ride\` group replaces it)"
  echo
  "$bin" schema half-vehicle
  echo
  echo "## soil (model: ride)"
  echo
  "$bin" schema soil
  echo
  echo "## study (trackdyn sweep, docs/sweep.md)"
  echo
  "$bin" schema study
} > "$here/docs/parameters.md"
{
  echo "# Output columns"
  echo
  echo "Every column of \`timeseries.csv\` (and every array of the Python \`run()\` result) comes from the"
  echo "model's declared outputs; this page is generated from them by \`scripts/gen_docs.sh\` (also:"
  echo "\`trackdyn columns SCENARIO\`). Empty CSV cells mean \"not defined here\" (a spin pole at infinity,"
  echo "an engine torque of a drive without engine); modes are written as names. A test fails when this page"
  echo "and the code disagree. The columns depend on the configuration: per-wheel columns follow the"
  echo "number of road wheels, suspension columns exist only with \`load_transfer: suspension\`, drive-state"
  echo "columns follow the drive."
  for s in "brake_turn_kb1.3.yaml|planar model, Cletrac drive, 6 road wheels (examples/scenarios/brake_turn_kb1.3.yaml)|" \
           "brake_turn_kb1.3.yaml|planar model with load_transfer: suspension and the bristle contact|--set load_transfer=suspension --set contact.model=bristle" \
           "soft_m113_lete_sand_steady_turn.yaml|planar model, soft_soil contact (examples/scenarios/soft_m113_lete_sand_steady_turn.yaml)|" \
           "ride_grade_e_sandy_loam_60kmh.yaml|ride model (examples/scenarios/ride_grade_e_sandy_loam_60kmh.yaml)|"; do
    IFS='|' read -r file title sets <<< "$s"
    echo
    echo "## $title"
    echo
    # shellcheck disable=SC2086
    "$bin" columns "$here/examples/scenarios/$file" $sets
  done
  echo
  echo "## cell maps: cells_t<T>.csv of \`trackdyn run --cell-maps T1,T2,...\` (contact model shear_cells)"
  echo
  echo "One row per contact cell of both tracks at time T (track axes: origin at the contact centre)."
  echo
  "$bin" columns "$here/examples/scenarios/shear_cells_step_steer_10mps.yaml" --cell-maps
  echo
  echo "## memory maps: rut_map.csv of \`trackdyn run --out\` (contact model soft_soil)"
  echo
  echo "The terrain memory where the run ended, one row per grid node a track pressed (ground axes),"
  echo "ordered by X then Y; its largest size is set by \`contact.soft_soil.max_grid_tiles\`."
  echo
  "$bin" columns "$here/examples/scenarios/soft_m113_lete_sand_steady_turn.yaml" --memory-maps
  echo
  echo "## memory maps: rut_profile.csv of \`trackdyn run --out\` (ride model)"
  echo
  echo "The ride model's terrain memory where the run ended, one row per road grid point the track pressed."
  echo
  "$bin" columns "$here/examples/scenarios/ride_grade_e_sandy_loam_60kmh.yaml" --memory-maps
} > "$here/docs/columns.md"
