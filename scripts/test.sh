#!/usr/bin/env bash
# Sets everything up, builds with warnings as errors, and runs the whole test suite.
# Usage: bash scripts/test.sh [--sanitizers]   (also runs the asan and tsan presets)
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
bash scripts/check-self-contained.sh
cmake --preset ci
cmake --build --preset ci
ctest --preset ci
# libFuzzer targets in their own clang build (build/fuzz), 60 s each by default.
fuzz_seconds="${AUVPLAN_FUZZ_SECONDS:-60}"
if [ "$fuzz_seconds" != 0 ]; then bash scripts/fuzz.sh "$fuzz_seconds"; fi

if [ "${1:-}" = "--sanitizers" ]; then
  # Open MPI's own start-up trips both sanitizers, so the mpi-labelled tests
  # run in the plain build only.
  for preset in asan tsan; do
    cmake --preset "$preset" -DAUVPLAN_WARNINGS_AS_ERRORS=ON
    cmake --build --preset "$preset"
    ctest --preset "$preset" -LE mpi
  done
fi
