#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14, ASan + UBSan) into build-fuzz/ and runs each one,
# seeded with fuzz/seeds/<target> (and, for meshes, the shared corpus read in place). New
# inputs go to a temporary folder; the input of a crash, leak, timeout or out-of-memory is kept
# as fuzz-findings/<target>-*, and the script fails. Each target runs as one process per core
# (different seeds), the executions adding up to the total asked for.
#   scripts/fuzz.sh                 bounded run: 100000 executions per target (CI), at most
#                                   FUZZ_MAX_SECONDS (default 1200) per target
#   scripts/fuzz.sh --runs N        N executions per target
#   scripts/fuzz.sh --time S        S seconds per target (the longer run: e.g. --time 3600)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=100000
max_time=${FUZZ_MAX_SECONDS:-1200}
case "${1:-}" in
  --runs) runs=$2 ;;
  --time) runs=-1; max_time=$2 ;;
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
jobs=$(nproc)
status=0
for t in mesh gripper script; do
  seeds=("fuzz/seeds/$t")
  if [ "$t" = mesh ] && [ -d ../shared/corpus ]; then seeds+=(../shared/corpus); fi
  case "$t" in mesh) max_len=8192 ;; gripper) max_len=4096 ;; *) max_len=8192 ;; esac
  per=$(( runs < 0 ? -1 : (runs + jobs - 1) / jobs ))
  mkdir "$work/$t"
  pids=()
  for k in $(seq 1 "$jobs"); do
    # The first folder receives new inputs; the seed folders are only read.
    ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions="$PWD/fuzz/lsan.supp" \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "build-fuzz/bin/fuzz_$t" "$work/$t" "${seeds[@]}" -runs="$per" -max_total_time="$max_time" -seed="$k" \
      -max_len=$max_len -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -artifact_prefix="fuzz-findings/$t-" \
      -print_final_stats=1 > "$work/$t.$k.log" 2>&1 &
    pids+=($!)
  done
  failed=0
  for p in "${pids[@]}"; do wait "$p" || failed=1; done
  total=0 cov=0 ft=0
  for k in $(seq 1 "$jobs"); do
    n=$(grep -oE "stat::number_of_executed_units: [0-9]+" "$work/$t.$k.log" | grep -oE "[0-9]+$" || echo 0)
    total=$((total + n))
    last=$(grep -E "^#[0-9]+" "$work/$t.$k.log" | tail -1)
    c=$(echo "$last" | grep -oE "cov: [0-9]+" | grep -oE "[0-9]+" || echo 0)
    f=$(echo "$last" | grep -oE "ft: [0-9]+" | grep -oE "[0-9]+" || echo 0)
    [ "$c" -gt "$cov" ] && cov=$c
    [ "$f" -gt "$ft" ] && ft=$f
  done
  echo "fuzz_$t: $total executions in $jobs processes, cov: $cov ft: $ft (largest of the processes), $(ls "$work/$t" | wc -l) new inputs"
  if [ "$failed" -ne 0 ]; then
    status=1
    echo "== fuzz_$t: FAILED"
    cat "$work"/$t.*.log | grep -E "ERROR|SUMMARY|Test unit written" | head -20
  elif [ "$runs" -gt 0 ] && [ "$total" -lt "$runs" ]; then
    echo "   (stopped by the ${max_time} s limit before $runs executions)"
  fi
done
exit $status
