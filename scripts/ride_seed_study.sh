#!/usr/bin/env bash
# Li & Tang 2015 case over many random grade E roads (docs/ride.md, "Validation"):
#   scripts/ride_seed_study.sh [trackdyn binary] [first seed] [last seed]
# Prints per-seed peak / RMS vertical CoG acceleration (t >= 6 s), mean tractive force and slip, then
# mean, standard deviation, min and max over the seeds.
set -euo pipefail
BIN=${1:-build/trackdyn}
FIRST=${2:-1}
LAST=${3:-20}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
for s in $(seq "$FIRST" "$LAST"); do
  "$BIN" run "$ROOT/examples/scenarios/ride_grade_e_sandy_loam_60kmh.yaml" -q --set ground.iso8608.seed="$s" \
    --out "$TMP/$s" >/dev/null || true
done
python3 - "$TMP" "$FIRST" "$LAST" <<'PY'
import json, sys, statistics as st
d, a, b = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rows = []
for s in range(a, b + 1):
    j = json.load(open(f"{d}/{s}/summary.json"))
    m = j["summary"]
    rows.append((s, m["hull_vertical_acceleration_mps2_max_abs"], m["hull_vertical_acceleration_mps2_rms"],
                 m["tractive_force_N_mean"], m["slip_mean"], j["status"]))
print("seed  peak_mps2  rms_mps2  tractive_N  slip     status")
for r in rows:
    print(f"{r[0]:4d}  {r[1]:9.3f}  {r[2]:8.3f}  {r[3]:10.0f}  {r[4]:.5f}  {r[5]}")
for name, k in (("peak", 1), ("rms", 2), ("tractive", 3)):
    v = [r[k] for r in rows]
    print(f"{name:9s} mean {st.mean(v):.3f}  std {st.stdev(v):.3f}  min {min(v):.3f}  max {max(v):.3f}")
PY
