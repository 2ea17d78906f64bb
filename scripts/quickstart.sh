#!/usr/bin/env bash
# Fresh Debian 12 machine -> dependencies, Release build, and the main job on the bundled example:
# the CVR(T) steady-state turning sweep (table on stdout; CSV, JSON and PNG plots in results/cvrt/).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cd "$here"
bash scripts/install_deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target trackdyn_cli
./build/trackdyn steady examples/vehicles/cvrt.yaml --steer-ratio 1.3:7.5:0.1 --out results/cvrt --plot
echo "results in $here/results/cvrt/"
