#!/usr/bin/env bash
# Per-frame cost of `dualgrasp animate LESSON` (the viewer playing a lesson headless) against a
# single snapshot of the same scene, measured side by side in one run.
#
#   bench/lesson_animation.sh [--binary PATH] [--lesson FILE] [--size WxH] [--fps F] [--rounds N]
#
# "animation" is the wall time of `animate LESSON --hold 0` divided by its frames (every frame a
# render: the steps' transitions at --fps and one frame of each step's own state). "one-frame
# lesson" is `animate` of the lesson's first step alone (one frame, the same scene: process
# start, EGL context, fonts, the model, one render); "snapshot" is `dualgrasp snapshot` of that
# step's mesh from its camera (the scene without the viewer's panels). Rounds alternate which
# goes first; medians are compared. Default: lesson 2 (origin moves and camera turns), 1920x1080,
# 10 fps, 3 rounds. Installs nothing; without the binary it says so and exits 0. Output: Markdown.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
binary="$here/../build/bin/dualgrasp"
lesson="$here/../assets/lessons/02-moving-the-origin.lesson"
size=1920x1080
fps=10
rounds=3
while (($#)); do
  case "$1" in
    --binary) binary=$2; shift 2 ;;
    --lesson) lesson=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --fps) fps=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "lesson_animation: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -x "$binary" ]] || { echo "lesson_animation: skipped: $binary is not built (cmake --build build --target dualgrasp)"; exit 0; }
[[ -f "$lesson" ]] || { echo "lesson_animation: no lesson $lesson" >&2; exit 2; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "lesson_animation: --rounds takes a positive integer" >&2; exit 2; }
[[ "$size" =~ ^[0-9]+x[0-9]+$ ]] || { echo "lesson_animation: --size must be WxH" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/lesson_animation.XXXXXX")
trap 'rm -rf "$work"' EXIT
now_ms() { local t=$EPOCHREALTIME; echo "${t/./}" | awk '{ printf "%.1f", $1 / 1000 }'; }
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }
timed() { local t0 t1; t0=$(now_ms); "$@" > /dev/null; t1=$(now_ms); awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }'; }

# The first step alone, its `open` made absolute (relative paths are the lesson folder's).
dir=$(cd "$(dirname "$lesson")" && pwd)
first="$work/first.lesson"
awk -v dir="$dir" '
  /^[ \t]*step([ \t]|$)/ { if (++steps > 1) exit }
  /^[ \t]*open[ \t]/ { sub(/^[ \t]*open[ \t]+/, ""); if ($0 !~ /^\//) $0 = dir "/" $0; print "open " $0; next }
  /^[ \t]*animate[ \t]/ { next }
  { print }' "$lesson" > "$first"
mesh=$(awk '/^open /{ sub(/^open /, ""); print; exit }' "$first")
camera=$(awk '/^[ \t]*camera[ \t]/{ print $2 "," $3; exit }' "$first")
[[ -n "$mesh" ]] || { echo "lesson_animation: the lesson's first step opens no model" >&2; exit 2; }
snap_args=(--size "$size")
[[ -n "$camera" ]] && snap_args+=(--camera "$camera")

frames=$("$binary" animate "$lesson" --size "$size" --fps "$fps" --hold 0 -o "$work/a" | awk '/^wrote/{ print $2 }')
a=() one=() s=()
for ((i = 0; i < rounds; ++i)); do
  rm -rf "$work/a" "$work/one"
  if ((i % 2 == 0)); then
    a+=("$(timed "$binary" animate "$lesson" --size "$size" --fps "$fps" --hold 0 -o "$work/a")")
    one+=("$(timed "$binary" animate "$first" --size "$size" --fps "$fps" --hold 0 -o "$work/one")")
    s+=("$(timed "$binary" snapshot "$mesh" "${snap_args[@]}" -o "$work/s.png")")
  else
    s+=("$(timed "$binary" snapshot "$mesh" "${snap_args[@]}" -o "$work/s.png")")
    one+=("$(timed "$binary" animate "$first" --size "$size" --fps "$fps" --hold 0 -o "$work/one")")
    a+=("$(timed "$binary" animate "$lesson" --size "$size" --fps "$fps" --hold 0 -o "$work/a")")
  fi
done
ma=$(median "${a[@]}") mo=$(median "${one[@]}") ms=$(median "${s[@]}")
echo "lesson animation vs one snapshot: $(basename "$lesson"), $size, $fps fps, --hold 0, $frames frames, median of $rounds alternating rounds, $("$binary" --version | head -1), $(nproc) cores"
echo
echo "| per frame | ms | frame ÷ it |"
echo "|---|---:|---:|"
awk -v a="$ma" -v n="$frames" -v o="$mo" -v s="$ms" 'BEGIN {
  f = a / n
  printf "| animation, a frame (%d frames in %.0f ms) | %.1f | 1 |\n", n, a, f
  printf "| one-frame lesson (its first step alone) | %.1f | %.3f |\n", o, f / o
  printf "| snapshot of that step'"'"'s mesh and camera | %.1f | %.3f |\n", s, f / s }'
echo
echo "rounds (animation / one-frame lesson / snapshot ms): ${a[*]} / ${one[*]} / ${s[*]}"
