#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang-14 + libclang-rt-14-dev) and runs each for SECONDS
# (default 60), with seed corpora from examples/ and a dictionary generated from the schemas.
# Prints the number of inputs each target ran and the total; exit 1 on any finding (crash, sanitizer
# report, leak, timeout of one input > 10 s, out of memory). Findings are left in build-fuzz/findings/.
# Usage: scripts/fuzz.sh [SECONDS] [JOBS]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
secs="${1:-60}"; jobs="${2:-1}"
bd="$here/build-fuzz"
cxx="$(command -v clang++-14 || command -v clang++)"
cmake -S "$here" -B "$bd" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DTRACKDYN_FUZZ=ON -DTRACKDYN_BUILD_TESTS=OFF -DTRACKDYN_BUILD_BENCH=OFF -DTRACKDYN_BUILD_PYTHON=OFF >/dev/null
targets=(fuzz_yaml_vehicle fuzz_yaml_terrain fuzz_yaml_scenario fuzz_track_module fuzz_steady fuzz_soft_soil fuzz_scenario_run)
if ! ninja -C "$bd" -j"$jobs" fuzz_gen_dict "${targets[@]}" >"$bd/build.log" 2>&1; then
  grep -E "error|FAILED" -A5 "$bd/build.log" | head -40; echo "fuzz: build failed ($bd/build.log)"; exit 1
fi
"$bd/fuzz/fuzz_gen_dict" > "$bd/trackdyn.dict"
mkdir -p "$bd/findings"
total=0; status=0
for t in "${targets[@]}"; do
  seeds=()
  case "$t" in
    fuzz_yaml_vehicle) seeds=("$here/examples/vehicles" "$here/tests/data") ;;
    fuzz_yaml_terrain) seeds=("$here/examples/terrain") ;;
    fuzz_yaml_scenario) seeds=("$here/examples/scenarios" "$here/examples/drives") ;;
    fuzz_scenario_run) seeds=("$here/examples/scenarios") ;;
  esac
  work="$bd/corpus/$t"; mkdir -p "$work"   # new inputs go here, never into examples/
  log="$bd/$t.log"
  set +e
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$bd/fuzz/$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
    -dict="$bd/trackdyn.dict" -artifact_prefix="$bd/findings/$t-" -print_final_stats=1 \
    "$work" "${seeds[@]}" >"$log" 2>&1
  rc=$?
  set -e
  runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)"
  total=$((total + ${runs:-0}))
  if [ "$rc" -ne 0 ]; then
    status=1
    echo "$t: FINDING (exit $rc) after ${runs:-?} inputs; see $log and $bd/findings/"
    grep -m5 -E "ERROR|SUMMARY|runtime error|deadly" "$log" || true
  else
    echo "$t: ${runs} inputs in ${secs} s, no finding"
  fi
done
echo "fuzz: $total inputs in total"
exit "$status"
