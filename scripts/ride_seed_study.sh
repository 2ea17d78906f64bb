#!/usr/bin/env bash
# Li & Tang 2015 case over many random grade E roads (docs/ride.md, "Validation"):
#   scripts/ride_seed_study.sh [trackdyn binary] [first seed] [last seed] [--set key=value ...]
# Prints per-seed peak / RMS vertical CoG acceleration (t >= 6 s), mean tractive force and slip, the
# largest force in the travel stops and the largest jounce / rebound travel of any wheel, then mean,
# standard deviation, min and max over the seeds.
set -euo pipefail
BIN=${1:-build/trackdyn}
FIRST=${2:-1}
LAST=${3:-20}
shift $(( $# < 3 ? $# : 3 ))
ROOT=$(cd "$(dirname "$0")/.." && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
for s in $(seq "$FIRST" "$LAST"); do
  "$BIN" run "$ROOT/examples/scenarios/ride_grade_e_sandy_loam_60kmh.yaml" -q --set ground.iso8608.seed="$s" "$@" \
    --out "$TMP/$s" >/dev/null 2>&1 || true
done
/usr/bin/python3 - "$TMP" "$FIRST" "$LAST" <<'PY'
import csv, json, sys, statistics as st
d, a, b = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rows = []
print("seed  peak_mps2  rms_mps2  tractive_N  slip     stop_kN  jounce_m  rebound_m  status")
for s in range(a, b + 1):
    try:
        j = json.load(open(f"{d}/{s}/summary.json"))
    except OSError:
        print(f"{s:4d}  (no summary.json: the run failed to start)")
        continue
    m = j.get("summary")
    if not m:
        print(f"{s:4d}  {j['status']}: {j.get('message', '')}")
        continue
    stop, up, down = 0.0, 0.0, 0.0
    with open(f"{d}/{s}/timeseries.csv") as f:
        r = csv.reader(f)
        head = next(r)
        ks = head.index("stop_force_N") if "stop_force_N" in head else None
        kt = [i for i, h in enumerate(head) if h.endswith("_travel_m")]
        for row in r:
            if ks is not None: stop = max(stop, float(row[ks]))
            for i in kt:
                up, down = max(up, float(row[i])), max(down, -float(row[i]))
    row = (s, m["hull_vertical_acceleration_mps2_max_abs"], m["hull_vertical_acceleration_mps2_rms"],
           m["tractive_force_N_mean"], m["slip_mean"], stop / 1e3, up, down, j["status"])
    rows.append(row)
    print(f"{row[0]:4d}  {row[1]:9.3f}  {row[2]:8.3f}  {row[3]:10.0f}  {row[4]:.5f}  {row[5]:7.1f}  {row[6]:8.3f}  "
          f"{row[7]:9.3f}  {row[8]}")
for name, k in (("peak", 1), ("rms", 2), ("tractive", 3)):
    v = [r[k] for r in rows]
    if len(v) > 1:
        print(f"{name:9s} mean {st.mean(v):.3f}  std {st.stdev(v):.3f}  min {min(v):.3f}  max {max(v):.3f}")
PY
