#!/usr/bin/env bash
# Whole-process wall time of `dualgrasp snapshot FILE --view real` and `--view both` against
# f3d (`f3d --output X.png --resolution W,H FILE`) on the same file and image size: median of
# N alternating rounds (the order of the three commands flips every round), for the corpus
# meshes (../shared/corpus/MANIFEST.tsv) and a generated UV sphere of 99 224 triangles (OBJ, the
# sphere of bench_render's BM_Process/100000). Then one `--timings` run of each view per file.
#
#   bench/snapshot_vs_f3d.sh [--binary PATH] [--rounds N] [--size WxH] [--no-sphere] [FILES...]
#
# Installs nothing: without f3d on PATH it says so and exits 0. f3d needs an X display, so the
# script runs under one Xvfb for all commands (started here with xvfb-run when DISPLAY is unset),
# and neither tool pays a server start. Output: a Markdown table on stdout (ratio = median
# dualgrasp ÷ median f3d), the --timings lines after it.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
binary="$here/../build/bin/dualgrasp"
corpus="$here/../../shared/corpus"
rounds=5
size=1600x800
sphere=1
files=()
while (($#)); do
  case "$1" in
    --binary) binary=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --no-sphere) sphere=0; shift ;;
    -h|--help) sed -n '2,14p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "snapshot_vs_f3d: unknown option $1" >&2; exit 2 ;;
    *) files+=("$1"); shift ;;
  esac
done

if ! command -v f3d > /dev/null; then
  echo "snapshot_vs_f3d: skipped: f3d is not on PATH (Debian: apt-get install f3d; measurement only)"
  exit 0
fi
[[ -x "$binary" ]] || { echo "snapshot_vs_f3d: $binary is not an executable (build the dualgrasp target)" >&2; exit 2; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "snapshot_vs_f3d: --rounds must be a positive integer" >&2; exit 2; }
[[ "$size" =~ ^([0-9]+)x([0-9]+)$ ]] || { echo "snapshot_vs_f3d: --size must be WxH" >&2; exit 2; }
resolution="${BASH_REMATCH[1]},${BASH_REMATCH[2]}"

if [[ -z "${DISPLAY:-}" ]]; then
  command -v xvfb-run > /dev/null || { echo "snapshot_vs_f3d: no DISPLAY and no xvfb-run" >&2; exit 2; }
  args=(--binary "$binary" --rounds "$rounds" --size "$size")
  ((sphere)) || args+=(--no-sphere)
  exec xvfb-run -a -s "-screen 0 1920x1080x24" "${BASH_SOURCE[0]}" "${args[@]}" "${files[@]}"
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/snapshot_vs_f3d.XXXXXX")
trap 'rm -rf "$work"' EXIT

if ((${#files[@]} == 0)); then
  [[ -f "$corpus/MANIFEST.tsv" ]] || { echo "snapshot_vs_f3d: no FILES and no $corpus/MANIFEST.tsv" >&2; exit 2; }
  while IFS=$'\t' read -r path _; do files+=("$corpus/$path"); done < <(tail -n +2 "$corpus/MANIFEST.tsv")
fi
if ((sphere)); then
  # bench_render's sphere(100000): 158 rings × 316 segments, radius 50, outward, 6 digits.
  awk -v rings=158 -v segs=316 'BEGIN {
    pi = atan2(0, -1); print "v 0 50 0"
    for (r = 1; r < rings; ++r) for (s = 0; s < segs; ++s) {
      th = pi * r / rings; ph = 2 * pi * s / segs
      printf "v %.6g %.6g %.6g\n", 50 * sin(th) * cos(ph), 50 * cos(th), 50 * sin(th) * sin(ph)
    }
    print "v 0 -50 0"; south = 1 + (rings - 1) * segs + 1
    for (s = 0; s < segs; ++s) printf "f 1 %d %d\n", 2 + (s + 1) % segs, 2 + s
    for (r = 1; r + 1 < rings; ++r) for (s = 0; s < segs; ++s) {
      a = 2 + (r - 1) * segs + s; b = 2 + (r - 1) * segs + (s + 1) % segs
      c = 2 + r * segs + (s + 1) % segs; d = 2 + r * segs + s
      printf "f %d %d %d\nf %d %d %d\n", a, b, c, a, c, d
    }
    for (s = 0; s < segs; ++s) printf "f %d %d %d\n", south, 2 + (rings - 2) * segs + s, 2 + (rings - 2) * segs + (s + 1) % segs
  }' > "$work/sphere100k.obj"
  files+=("$work/sphere100k.obj")
fi

now_ms() { local t=$EPOCHREALTIME; echo "${t/./}" | awk '{ printf "%.1f", $1 / 1000 }'; }
# Runs a command, prints its wall milliseconds; fails loudly when it fails or writes no PNG.
timed() {
  local png=$1; shift
  rm -f "$png"
  local t0 t1
  t0=$(now_ms)
  if ! "$@" > "$work/log" 2>&1 || [[ ! -s "$png" ]]; then
    echo "snapshot_vs_f3d: failed: $* ($(tail -1 "$work/log"))" >&2
    echo "nan"; return
  fi
  t1=$(now_ms)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }'
}
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { if (v[1] == "nan" || v[NR] == "nan") print "nan"; else print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "nan" || b == "nan" || b <= 0) print "nan"; else printf "%.2f", a / b }'; }

echo "snapshot vs f3d: $size, median of $rounds alternating rounds, $(f3d --version 2>&1 | head -1), $("$binary" --version 2>/dev/null | head -1 || true)"
echo
echo "| file | f3d ms | real ms | both ms | real ÷ f3d | both ÷ f3d |"
echo "|---|---:|---:|---:|---:|---:|"
timing_lines=()
for file in "${files[@]}"; do
  f=() r=() b=()
  run_f3d() { f+=("$(timed "$work/f.png" f3d --output "$work/f.png" --resolution "$resolution" "$file")"); }
  run_real() { r+=("$(timed "$work/r.png" "$binary" snapshot "$file" -o "$work/r.png" --size "$size" --view real)"); }
  run_both() { b+=("$(timed "$work/b.png" "$binary" snapshot "$file" -o "$work/b.png" --size "$size" --view both)"); }
  for ((i = 0; i < rounds; ++i)); do
    if ((i % 2 == 0)); then run_f3d; run_real; run_both; else run_both; run_real; run_f3d; fi
  done
  mf=$(median "${f[@]}") mr=$(median "${r[@]}") mb=$(median "${b[@]}")
  name=${file#"$corpus/"}
  [[ "$file" == "$work/"* ]] && name="generated sphere, 99 224 triangles (OBJ)"
  echo "| $name | $mf | $mr | $mb | $(ratio "$mr" "$mf") | $(ratio "$mb" "$mf") |"
  for view in real both; do
    line=$("$binary" snapshot "$file" -o "$work/t.png" --size "$size" --view "$view" --timings 2>&1 > /dev/null |
           grep '^timings ms:' || echo "timings ms: (failed)")
    timing_lines+=("$name --view $view: $line")
  done
done
echo
printf '%s\n' "${timing_lines[@]}"
