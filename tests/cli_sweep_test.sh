#!/usr/bin/env bash
# `trackdyn sweep` contract: outputs, per-case status, exit codes, no output on a bad study, the same
# table on any thread count, a case equal to `trackdyn run --set`, and (given MPIEXEC) the same table
# from two MPI ranks. Usage: cli_sweep_test.sh TRACKDYN_BINARY SOURCE_DIR [MPIEXEC]
set -u
bin="$1"; src="$2"; mpiexec="${3:-}"
scen="$src/examples/scenarios"; studies="$src/examples/studies"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/cli_lib.sh"  # check, run, contains, empty_dir
study() {  # study FILE BODY: a study of the bundled kb = 1.4 brake turn
  printf 'scenario: %s\n%s\n' "$scen/brake_turn_kb1.4.yaml" "$2" > "$work/$1"
}
study small.yaml 'name: small
parameters:
  - {path: drive.cletrac.brake_factor, values: [1.3, 1.5, -1]}
  - {path: initial.speed_mps, from: 4, to: 7, step: 3}'

if [ -n "$mpiexec" ]; then
  # Under AddressSanitizer, OpenMPI's own allocations (in components it unloads at MPI_Finalize) are
  # reported as leaks: leak checking of trackdyn itself is the job of the single-process tests.
  export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
  # Two ranks against one process: the same bytes (wall times are in sweep.json only).
  check "1 process" run 0 sweep "$work/small.yaml" --threads 1 --out "$work/p1" -q
  "$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$bin" sweep "$work/small.yaml" --out "$work/p2" \
    >"$work/out" 2>"$work/err"; rc=$?
  check "mpirun -np 2 exit 0" test "$rc" -eq 0
  [ "$rc" -eq 0 ] || cat "$work/err"
  check "2 ranks: same csv" cmp "$work/p1/sweep.csv" "$work/p2/sweep.csv"
  check "2 ranks recorded" contains "$(cat "$work/p2/sweep.json")" '"ranks": 2'
  check "one summary line" test "$(grep -c 'trackdyn sweep:' "$work/out")" -eq 1
  "$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$bin" sweep "$work/small.yaml" --threads 2 --out "$work/p3" -q \
    >"$work/out" 2>"$work/err"
  check "2 ranks x 2 threads: same csv" cmp "$work/p1/sweep.csv" "$work/p3/sweep.csv"
  # Enough cases for several chunks (at least 8 cases each), taken from the shared counter by three
  # ranks in whatever order they finish: still the single-process table, and every case run once.
  study many.yaml 'name: many
parameters:
  - {path: drive.cletrac.brake_factor, from: 1.2, to: 1.6, step: 0.1}
  - {path: initial.speed_mps, from: 3, to: 6, step: 0.5}'
  check "1 process, 35 cases" run 0 sweep "$work/many.yaml" --threads 1 --out "$work/m1" -q
  "$mpiexec" --allow-run-as-root --oversubscribe -np 3 "$bin" sweep "$work/many.yaml" --out "$work/m3" -q \
    >"$work/out" 2>"$work/err"; rc=$?
  check "mpirun -np 3 exit 0" test "$rc" -eq 0
  [ "$rc" -eq 0 ] || cat "$work/err"
  check "3 ranks, chunks: same csv" cmp "$work/m1/sweep.csv" "$work/m3/sweep.csv"
  check "3 ranks: every case counted once" test "$(/usr/bin/python3 -c 'import json,sys; print(sum(json.load(open(sys.argv[1]))["cases_per_rank"]))' "$work/m3/sweep.json")" -eq 35
  study bad.yaml 'parameters:
  - {path: cog.height_m, values: [1]}'
  "$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$bin" sweep "$work/bad.yaml" --out "$work/pbad" \
    >"$work/out" 2>"$work/err"; rc=$?
  check "bad study under mpirun: exit 2" test "$rc" -eq 2
  check "bad study under mpirun: one message" test "$(grep -c 'parameters\[0\].path' "$work/err")" -eq 1
  check "bad study under mpirun: nothing written" empty_dir "$work/pbad"
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
  exit
fi

# A small grid: 6 cases, one bad value in two of them.
check "sweep exit 0" run 0 sweep "$work/small.yaml" --out "$work/s1" --threads 1
check "summary line" contains "$out" "small: 6 cases in"
check "counts" contains "$out" "2 bad_input"
check "csv: header + 6 rows" test "$(wc -l <"$work/s1/sweep.csv")" -eq 7
check "csv: inputs first" contains "$(head -1 "$work/s1/sweep.csv")" "case,drive.cletrac.brake_factor,initial.speed_mps,status,message"
check "csv: bad value is a status" contains "$(cat "$work/s1/sweep.csv")" "bad_input"
check "csv: no nan" test -z "$(grep -i -E 'nan|inf' "$work/s1/sweep.csv")"
check "json: counts" contains "$(cat "$work/s1/sweep.json")" '"bad_input": 2'
check "json: units" contains "$(cat "$work/s1/sweep.json")" '"unit": "m/s"'
check "no temp files" test -z "$(ls "$work/s1" | grep '\.tmp$')"
check "json: provenance" contains "$(cat "$work/s1/sweep.json")" '"command_line": "trackdyn sweep'
check "echo: study" test -s "$work/s1/study.yaml"
check "echo: scenario" test -s "$work/s1/scenario/scenario.yaml"
check "echo re-runs" run 0 sweep "$work/s1/study.yaml" --out "$work/s1/again" -q
# (bad-input messages name the scenario file, which is now the echo)
check "echo: same results" test "$(grep -v bad_input "$work/s1/sweep.csv")" = "$(grep -v bad_input "$work/s1/again/sweep.csv")"
check "2 threads" run 0 sweep "$work/small.yaml" --out "$work/s2" --threads 2 -q
check "-q prints nothing" test -z "$out"
check "same csv on 2 threads" cmp "$work/s1/sweep.csv" "$work/s2/sweep.csv"

# A case equals `trackdyn run --set` with the same values (7 significant digits in the CSV).
check "the same run" run 3 run "$scen/brake_turn_kb1.4.yaml" --set drive.cletrac.brake_factor=1.5 \
  --set initial.speed_mps=7 --out "$work/r"
check "case = run" /usr/bin/python3 - "$work/s1/sweep.csv" "$work/r/summary.json" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
row = next(r for r in rows if r["drive.cletrac.brake_factor"] == "1.5" and r["initial.speed_mps"] == "7")
run = json.load(open(sys.argv[2]))
assert row["status"] == run["status"], (row["status"], run["status"])
for k, v in run["summary"].items():
    assert abs(float(row[k]) - v) <= 1e-6 * abs(v) + 1e-12, (k, row[k], v)
assert abs(float(row["first_brake_locked_t_s"]) - run["events"][0]["t_s"]) < 1e-6
assert abs(float(row["unstable_since_s"]) - run["verdict"]["since_s"]) < 1e-6
PY

# Bad study files: exit 2, the study file and field named, nothing written.
bad_study() {  # bad_study NAME BODY FIELD WORDS
  study "$1.yaml" "$2"
  check "$1: exit 2" run 2 sweep "$work/$1.yaml" --out "$work/out_$1"
  check "$1: file named" contains "$err" "$work/$1.yaml"
  check "$1: field named" contains "$err" "field '$3'"
  check "$1: says what" contains "$err" "$4"
  check "$1: writes nothing" empty_dir "$work/out_$1"
}
bad_study unknown_path 'parameters:
  - {path: vehicle.cog.heigth_m, values: [1]}' "parameters[0].path" "is not a parameter"
bad_study step_zero 'parameters:
  - {path: initial.speed_mps, from: 1, to: 2, step: 0}' "parameters[0].step" "> 0"
bad_study inverted 'parameters:
  - {path: initial.speed_mps, from: 2, to: 1, step: 0.1}' "parameters[0].to" "empty range"
bad_study lhs_zero 'sampling: lhs
parameters:
  - {path: initial.speed_mps, from: 1, to: 2}' "lhs.cases" "got 0"
bad_study huge 'parameters:
  - {path: initial.speed_mps, from: 0, to: 10, step: 1e-4}
  - {path: drive.cletrac.brake_factor, from: 1, to: 2, step: 1e-4}' "max_cases" "more than the limit of 100000"
check "--max-cases" run 2 sweep "$work/small.yaml" --max-cases 5 --out "$work/out_max"
check "--max-cases says" contains "$err" "6 cases, more than the limit of 5"
check "--max-cases writes nothing" empty_dir "$work/out_max"
check "missing study" run 2 sweep "$work/none.yaml"
check "--plot needs --out" run 2 sweep "$work/small.yaml" --plot
check "--set for every case" run 2 sweep "$work/small.yaml" --set drive.cletrac.brake_inertia_kgm2=0 --out "$work/out_set"
check "--set named" contains "$err" "brake_inertia_kgm2"
check "--set writes nothing" empty_dir "$work/out_set"
check "--threads abc exit 2" run 2 sweep "$work/small.yaml" --threads abc
check "--threads abc says integer" contains "$err" "--threads: expected an integer in [1, 4096], got 'abc'"
check "--max-cases -1 exit 2" run 2 sweep "$work/small.yaml" --max-cases -1
check "--max-cases -1 named" contains "$err" "--max-cases: expected an integer in [1, 1000000], got '-1'"
if [ -d /proc/self ]; then  # nobody, not even root, may create files there
  check "unwritable --out exit 2" run 2 sweep "$work/small.yaml" --out /proc/self -q
  check "unwritable --out named" contains "$err" "trackdyn: error: cannot write /proc/self: "
  check "unwritable --out not internal" lacks "$err" "internal error"
fi

# The schema table and the bundled studies.
check "schema study" run 0 schema study
check "schema lists item fields" contains "$out" "parameters[].from"
check "bundled list study" run 0 sweep "$studies/entry_cases.yaml" --out "$work/list" -q
check "list: 6 rows" test "$(wc -l <"$work/list/sweep.csv")" -eq 7
check "list: 7 m/s spins out" contains "$(grep '^5,' "$work/list/sweep.csv")" ",unstable,"
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  check "plots" run 0 sweep "$work/small.yaml" --out "$work/plots" --plot -q
  check "stability map" test -s "$work/plots/stability_map.png"
  check "summary plot" test -s "$work/plots/summary.png"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
