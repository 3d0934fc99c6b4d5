#!/usr/bin/env bash
# Per-image cost of `dualgrasp snapshot --jobs` against one `dualgrasp snapshot` process per
# image, on the corpus parts (../shared/corpus/MANIFEST.tsv), measured side by side in one run;
# then `dualgrasp animate` per frame against a single snapshot of the same scene.
#
#   bench/snapshot_batch.sh [--binary PATH] [--views N] [--size WxH] [--rounds N] [--frames N] [FILES...]
#
# Each mesh is drawn from N cameras (default 4: azimuth 0, 90, 180, 270, elevation 20), both
# views. "single" is the wall time of every image as its own process; "batch" one --jobs process
# for all of them (all meshes in one file); rounds alternate which goes first and the medians
# are compared. A mesh whose single snapshot fails (an open mesh) is left out and named. The
# animation part renders `--orbit 360` and `--pair 0 --roll-sweep` of the Fig. 1 object and a
# 3-frame `--origin-path`, per frame against one snapshot process of the first frame's scene.
# Installs nothing; without the binary or the corpus it says so and exits 0. Output: Markdown.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
binary="$here/../build/bin/dualgrasp"
corpus="$here/../../shared/corpus"
views=4
size=1600x800
rounds=3
frames=36
files=()
while (($#)); do
  case "$1" in
    --binary) binary=$2; shift 2 ;;
    --views) views=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    -h|--help) sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "snapshot_batch: unknown option $1" >&2; exit 2 ;;
    *) files+=("$1"); shift ;;
  esac
done
[[ -x "$binary" ]] || { echo "snapshot_batch: skipped: $binary is not built (cmake --build build --target dualgrasp)"; exit 0; }
for v in "$views" "$rounds" "$frames"; do
  [[ "$v" =~ ^[1-9][0-9]*$ ]] || { echo "snapshot_batch: --views, --rounds and --frames take positive integers" >&2; exit 2; }
done
[[ "$size" =~ ^[0-9]+x[0-9]+$ ]] || { echo "snapshot_batch: --size must be WxH" >&2; exit 2; }
if ((${#files[@]} == 0)); then
  [[ -f "$corpus/MANIFEST.tsv" ]] || { echo "snapshot_batch: skipped: no FILES and no $corpus/MANIFEST.tsv"; exit 0; }
  while IFS=$'\t' read -r path _; do files+=("$corpus/$path"); done < <(tail -n +2 "$corpus/MANIFEST.tsv")
fi
fig1="$here/../assets/fig1-offcentre-notch.obj"

work=$(mktemp -d "${TMPDIR:-/tmp}/snapshot_batch.XXXXXX")
trap 'rm -rf "$work"' EXIT
now_ms() { local t=$EPOCHREALTIME; echo "${t/./}" | awk '{ printf "%.1f", $1 / 1000 }'; }
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }
json_str() { printf '"%s"' "$(printf '%s' "$1" | sed 's/\\/\\\\/g; s/"/\\"/g')"; }

# The jobs: every usable mesh from every camera; a mesh whose first snapshot fails is left out.
jobs="$work/jobs.jsonl"
: > "$jobs"
singles=()  # "FILE|AZ|OUT"
used=0 left_out=()
for file in "${files[@]}"; do
  if ! "$binary" snapshot "$file" -o "$work/probe.png" --size "$size" > /dev/null 2> "$work/probe.err"; then
    left_out+=("${file#"$corpus/"} ($(tail -1 "$work/probe.err" | sed 's/^dualgrasp: //' | cut -c1-90))")
    continue
  fi
  used=$((used + 1))
  for ((v = 0; v < views; ++v)); do
    az=$((v * 360 / views))
    out="$work/img-$used-$v.png"
    printf '{"mesh": %s, "output": %s, "size": "%s", "camera": "%d,20"}\n' \
      "$(json_str "$file")" "$(json_str "$out")" "$size" "$az" >> "$jobs"
    singles+=("$file|$az|$out")
  done
done
images=${#singles[@]}
((images > 0)) || { echo "snapshot_batch: no mesh gave a snapshot" >&2; exit 2; }

run_singles() {
  local t0 t1 entry file az out
  t0=$(now_ms)
  for entry in "${singles[@]}"; do
    IFS='|' read -r file az out <<< "$entry"
    "$binary" snapshot "$file" -o "$out" --size "$size" --camera "$az,20" > /dev/null
  done
  t1=$(now_ms)
  awk -v a="$t0" -v b="$t1" -v n="$images" 'BEGIN { printf "%.1f", (b - a) / n }'
}
run_batch() {
  local t0 t1
  t0=$(now_ms)
  "$binary" snapshot --jobs "$jobs" > /dev/null
  t1=$(now_ms)
  awk -v a="$t0" -v b="$t1" -v n="$images" 'BEGIN { printf "%.1f", (b - a) / n }'
}
s=() b=()
for ((i = 0; i < rounds; ++i)); do
  if ((i % 2 == 0)); then s+=("$(run_singles)"); b+=("$(run_batch)"); else b+=("$(run_batch)"); s+=("$(run_singles)"); fi
done
# The first image through --jobs and alone: the same bytes?
IFS='|' read -r file az out <<< "${singles[0]}"
printf '{"mesh": %s, "output": %s, "size": "%s", "camera": "%d,20"}\n' \
  "$(json_str "$file")" "$(json_str "$work/from-batch.png")" "$size" "$az" > "$work/one.jsonl"
"$binary" snapshot --jobs "$work/one.jsonl" > /dev/null
"$binary" snapshot "$file" -o "$work/from-single.png" --size "$size" --camera "$az,20" > /dev/null
same=$(cmp -s "$work/from-single.png" "$work/from-batch.png" && echo yes || echo no)

ms=$(median "${s[@]}") mb=$(median "${b[@]}")
echo "snapshot --jobs vs one process per image: $size, both views, $used meshes x $views cameras = $images images, median of $rounds alternating rounds, $("$binary" --version | head -1), $(nproc) cores"
echo
echo "| per image | single process ms | --jobs ms | --jobs ÷ single |"
echo "|---|---:|---:|---:|"
echo "| corpus, $images images | $ms | $mb | $(awk -v a="$mb" -v b="$ms" 'BEGIN { printf "%.3f", a / b }') |"
echo
echo "rounds (single / batch ms per image): ${s[*]} / ${b[*]}; first image byte-identical to its single snapshot: $same"
((${#left_out[@]})) && printf 'left out: %s\n' "${left_out[@]}"
echo

# Animation: per frame against one snapshot process of the same scene.
[[ -f "$fig1" ]] || { echo "snapshot_batch: no $fig1: animation part skipped"; exit 0; }
timed() { local t0 t1; t0=$(now_ms); "$@" > /dev/null; t1=$(now_ms); awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }'; }
echo "| animation (Fig. 1 object, $size) | frames | ms a frame | single snapshot ms | frame ÷ snapshot |"
echo "|---|---:|---:|---:|---:|"
anim_row() {
  local name=$1 n=$2 single_args=$3; shift 3
  local a=() one=() k
  for ((k = 0; k < rounds; ++k)); do
    rm -rf "$work/anim"
    a+=("$(timed "$binary" animate "$fig1" --size "$size" --frames "$n" -o "$work/anim" "$@")")
    # shellcheck disable=SC2086
    one+=("$(timed "$binary" snapshot "$fig1" --size "$size" -o "$work/one.png" $single_args)")
  done
  local ma mo
  ma=$(median "${a[@]}") mo=$(median "${one[@]}")
  awk -v name="$name" -v n="$n" -v a="$ma" -v o="$mo" \
    'BEGIN { printf "| %s | %d | %.1f | %.1f | %.3f |\n", name, n, a / n, o, a / n / o }'
}
anim_row "--orbit 360" "$frames" "" --orbit 360
anim_row "--pair 0 --roll-sweep (valid arc)" "$frames" "--pair 0" --pair 0 --roll-sweep
anim_row "--origin-path (a model per frame)" "$frames" "--origin -20,0,-5" --origin-path -20,0,-5:-10,0,5
