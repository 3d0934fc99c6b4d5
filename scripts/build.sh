#!/usr/bin/env bash
# Configures and builds DualGrasp into build/ (Release with debug info).
#   scripts/build.sh            everything: the executable, tests and benchmarks
#   scripts/build.sh --app      only the dualgrasp executable (no test or benchmark packages needed)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = --app ]; then
  flags=(-DDUALGRASP_TESTS=OFF -DDUALGRASP_BENCH=OFF); targets=(--target dualgrasp)
else
  flags=(-DDUALGRASP_TESTS=ON -DDUALGRASP_BENCH=ON); targets=()
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo "${flags[@]}" > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$(nproc)" "${targets[@]}" >> build.log 2>&1 || { tail -50 build.log; exit 1; }
