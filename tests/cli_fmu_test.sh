#!/bin/bash
# `trackdyn fmu`: the archive holds what FMI 2.0 asks (modelDescription.xml, binaries/linux64/NAME.so, the
# scenario in resources/), the model description declares the scenario's inputs and outputs with units,
# and bad input is exit 2 with a message and no file left behind.
# Usage: cli_fmu_test.sh TRACKDYN_EXE SOURCE_DIR
set -u
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
check() { if eval "$2"; then :; else echo "FAIL: $1"; fail=1; fi; }

"$exe" fmu "$src/examples/scenarios/brake_turn_kb1.4.yaml" --out "$work/brake_turn.fmu" > "$work/out.txt" 2> "$work/err.txt"
check "exit 0" "[ $? -eq 0 ]"
check "summary line" "grep -q '2 inputs' '$work/out.txt'"
list=$(unzip -Z1 "$work/brake_turn.fmu")
for f in modelDescription.xml binaries/linux64/brake_turn.so resources/scenario.yaml resources/vehicle.yaml \
         resources/terrain.yaml resources/guid.txt; do
  check "archive holds $f" "grep -qx '$f' <<< \"\$list\""
done
xml=$(unzip -p "$work/brake_turn.fmu" modelDescription.xml)
check "FMI 2.0" "grep -q 'fmiVersion=\"2.0\"' <<< \"\$xml\""
check "model identifier" "grep -q 'modelIdentifier=\"brake_turn\"' <<< \"\$xml\""
check "input with unit" "grep -A1 'name=\"inputs.engine_torque_Nm\"' <<< \"\$xml\" | grep -q 'unit=\"N m\"'"
check "input causality" "grep -q 'name=\"inputs.brake_torque_Nm\" valueReference=\"1\" causality=\"input\"' <<< \"\$xml\""
check "output" "grep -q 'name=\"outputs.yaw_rate_radps\" valueReference=\"[0-9]*\" causality=\"output\" variability=\"continuous\"' <<< \"\$xml\""
check "guid matches" "grep -q \"guid=\\\"\$(unzip -p '$work/brake_turn.fmu' resources/guid.txt)\\\"\" <<< \"\$xml\""
check "stop time" "grep -q 'stopTime=\"10\"' <<< \"\$xml\""
check "parameter with start value" "grep -A1 'name=\"parameters.drive.cletrac.brake_factor\" valueReference=\"[0-9]*\" causality=\"parameter\" variability=\"fixed\" initial=\"exact\"' <<< \"\$xml\" | grep -q 'start=\"1.4\"'"
check "parameter with unit" "grep -A1 'name=\"parameters.vehicle.mass_kg\"' <<< \"\$xml\" | grep -q 'unit=\"kg\"'"
check "summary counts parameters" "grep -q 'outputs, [0-9]* parameters, GUID' '$work/out.txt'"
# the packaged scenario runs by itself
mkdir "$work/res" && (cd "$work/res" && unzip -q "$work/brake_turn.fmu" 'resources/*')
"$exe" run "$work/res/resources/scenario.yaml" -q > /dev/null 2>&1
check "packaged scenario runs" "[ $? -eq 0 ]"

# FMI 3.0: the same scenario, its binary in binaries/x86_64-linux/, Float64 variables, an instantiation token
"$exe" fmu "$src/examples/scenarios/brake_turn_kb1.4.yaml" --fmi-version 3 --out "$work/v3/bt3.fmu" > "$work/out3.txt" 2>&1
check "FMI 3.0 into a missing folder: exit 2" "[ $? -eq 2 ]"
mkdir "$work/v3"
"$exe" fmu "$src/examples/scenarios/brake_turn_kb1.4.yaml" --fmi-version 3 --out "$work/v3/bt3.fmu" > "$work/out3.txt" 2>&1
check "FMI 3.0 exit 0" "[ $? -eq 0 ]"
check "FMI 3.0 summary" "grep -q 'FMI 3.0, 2 inputs, [0-9]* outputs, [0-9]* parameters, instantiation token {' '$work/out3.txt'"
list3=$(unzip -Z1 "$work/v3/bt3.fmu")
check "FMI 3.0 binary folder" "grep -qx 'binaries/x86_64-linux/bt3.so' <<< \"\$list3\""
xml3=$(unzip -p "$work/v3/bt3.fmu" modelDescription.xml)
check "fmiVersion 3.0" "grep -q 'fmiVersion=\"3.0\"' <<< \"\$xml3\""
check "instantiation token matches" "grep -q \"instantiationToken=\\\"\$(unzip -p '$work/v3/bt3.fmu' resources/guid.txt)\\\"\" <<< \"\$xml3\""
check "Float64 input" "grep -q '<Float64 name=\"inputs.brake_torque_Nm\" valueReference=\"1\" causality=\"input\" variability=\"continuous\" .*unit=\"N m\" start=' <<< \"\$xml3\""
check "Float64 parameter" "grep -q '<Float64 name=\"parameters.drive.cletrac.brake_factor\" .*causality=\"parameter\" variability=\"fixed\" .*start=\"1.4\"' <<< \"\$xml3\""
check "no FMI 2.0 elements" "! grep -q -e ScalarVariable -e '<Real' -e 'guid=' <<< \"\$xml3\""
check "outputs by value reference" "grep -q '<Output valueReference=\"2\"/>' <<< \"\$xml3\""
"$exe" fmu "$src/examples/scenarios/brake_turn_kb1.4.yaml" --fmi-version 4 --out "$work/v3/bad.fmu" 2> "$work/err.txt"
check "FMI version 4 refused" "[ $? -ne 0 ] && [ ! -e '$work/v3/bad.fmu' ]"
rm -rf "$work/v3" "$work/out3.txt"

"$exe" fmu "$src/examples/scenarios/brake_turn_kb1.4.yaml" --out "$work/bad-name.fmu" 2> "$work/err.txt"
check "bad name exit 2" "[ $? -eq 2 ]"
check "bad name message" "grep -q 'C identifier' '$work/err.txt'"
"$exe" fmu "$src/examples/scenarios/brake_turn_kb1.4.yaml" --set drive.cletrac.brake_factor=-1 --out "$work/x.fmu" 2> "$work/err.txt"
check "bad field exit 2" "[ $? -eq 2 ]"
check "bad field named" "grep -q 'drive.cletrac.brake_factor' '$work/err.txt'"
"$exe" fmu "$work/missing.yaml" --out "$work/y.fmu" 2> "$work/err.txt"
check "missing file exit 2" "[ $? -eq 2 ]"
check "nothing left behind" "[ -z \"\$(ls '$work' | grep -v -e '^brake_turn.fmu$' -e '^out.txt$' -e '^err.txt$' -e '^res$')\" ]"
exit $fail
