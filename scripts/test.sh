#!/usr/bin/env bash
# Builds and runs the whole test suite twice: optimised with warnings as errors, then under
# AddressSanitizer + UndefinedBehaviorSanitizer. Installs missing Debian packages first.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cd "$here"
bash scripts/install_deps.sh
jobs="$(nproc)"

cmake -S . -B build-ci -G Ninja -DCMAKE_BUILD_TYPE=Release -DTRACKDYN_WERROR=ON >/dev/null
cmake --build build-ci -j"$jobs"
(cd build-ci && ctest --output-on-failure -j"$jobs")

cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS=-O1 -DTRACKDYN_WERROR=ON \
  -DTRACKDYN_SANITIZE=ON -DTRACKDYN_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j"$jobs"
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --output-on-failure -j"$jobs")

# Fuzzing: each libFuzzer target for 12 s (about 60 s in total, plus the clang build).
if command -v clang++-14 >/dev/null || command -v clang++ >/dev/null; then
  bash scripts/fuzz.sh 12 "$jobs"
fi
