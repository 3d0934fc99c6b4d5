#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14, ASan + UBSan) into build-fuzz/ and runs each one,
# seeded with fuzz/seeds/<target> (and, for meshes, the shared corpus read in place). New
# inputs go to a temporary folder; the input of a crash, leak, timeout or out-of-memory is kept
# as fuzz-findings/<target>-*, and the script fails.
#   scripts/fuzz.sh                 bounded run: 100000 executions per target (CI)
#   scripts/fuzz.sh --runs N        N executions per target
#   scripts/fuzz.sh --time S        S seconds per target (the longer run: e.g. --time 3600)
set -euo pipefail
cd "$(dirname "$0")/.."
limit=(-runs=100000)
case "${1:-}" in
  --runs) limit=(-runs="$2") ;;
  --time) limit=(-max_total_time="$2") ;;
  "") ;;
  *) echo "usage: scripts/fuzz.sh [--runs N | --time SECONDS]" >&2; exit 2 ;;
esac
scripts/install-deps.sh --fuzz
if [ ! -f build-fuzz/CMakeCache.txt ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDUALGRASP_CORE_ONLY=ON \
    -DDUALGRASP_FUZZ=ON -DDUALGRASP_TESTS=OFF ${DUALGRASP_FUZZ_CMAKE_ARGS:-} > build-fuzz.log 2>&1 || { cat build-fuzz.log; exit 1; }
fi
cmake --build build-fuzz -j"$(nproc)" --target fuzz_mesh fuzz_gripper fuzz_script >> build-fuzz.log 2>&1 ||
  { tail -50 build-fuzz.log; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p fuzz-findings
status=0
for t in mesh gripper script; do
  seeds=("fuzz/seeds/$t")
  if [ "$t" = mesh ] && [ -d ../shared/corpus ]; then seeds+=(../shared/corpus); fi
  case "$t" in mesh) max_len=8192 ;; gripper) max_len=4096 ;; *) max_len=8192 ;; esac
  mkdir "$work/$t"
  # The first folder receives new inputs; the seed folders are only read.
  if ! ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions="$PWD/fuzz/lsan.supp" UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "build-fuzz/bin/fuzz_$t" "$work/$t" "${seeds[@]}" "${limit[@]}" -max_len=$max_len -timeout=10 \
      -rss_limit_mb=2048 -malloc_limit_mb=2048 -artifact_prefix="fuzz-findings/$t-" -print_final_stats=1 \
      > "$work/$t.log" 2>&1; then
    status=1
    echo "== fuzz_$t: FAILED"
    grep -E "ERROR|SUMMARY|Test unit written|==[0-9]+==" "$work/$t.log" | head -20
  fi
  runs=$(grep -oE "stat::number_of_executed_units: [0-9]+" "$work/$t.log" | grep -oE "[0-9]+$" || echo 0)
  last=$(grep -E "^#[0-9]+" "$work/$t.log" | tail -1)
  cov=$(echo "$last" | grep -oE "cov: [0-9]+" || true)
  ft=$(echo "$last" | grep -oE "ft: [0-9]+" || true)
  secs=$(grep -oE "Done [0-9]+ runs in [0-9]+ second" "$work/$t.log" | grep -oE "in [0-9]+" | grep -oE "[0-9]+" || echo "?")
  echo "fuzz_$t: $runs executions in ${secs} s, $cov, $ft, corpus $(ls "$work/$t" | wc -l) new inputs"
done
exit $status
