#!/usr/bin/env bash
# Writes the outputs that a refactoring must leave byte-identical into OUT:
# `model --json` and `plan --json` for every bundled asset and every corpus mesh
# (when ../shared/corpus is present), and the `figures` PNGs.
# Compare two trees with `diff -r OUT_A OUT_B`.
#   scripts/reference-outputs.sh OUT [path/to/dualgrasp]
set -euo pipefail
out=${1:?usage: scripts/reference-outputs.sh OUT [dualgrasp]}
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${2:-$root/build/bin/dualgrasp}
mkdir -p "$out/model" "$out/plan" "$out/figures"
mkdir -p "$out" && out=$(cd "$out" && pwd)
case $bin in /*) ;; *) bin=$(pwd)/$bin ;; esac
# Paths relative to the checkout, so two checkouts produce the same bytes.
cd "$root"
meshes=(assets/*.obj)
corpus=../shared/corpus
if [ -d "$corpus" ]; then
  while IFS= read -r f; do meshes+=("$f"); done < <(find "$corpus" -type f \
    \( -iname '*.obj' -o -iname '*.off' -o -iname '*.stl' -o -iname '*.ply' -o -iname '*.glb' -o -iname '*.gltf' \) | sort)
fi
for m in "${meshes[@]}"; do
  name=$(basename "$(dirname "$m")")__$(basename "$m")
  # A mesh the tool refuses still has a reference: its message and exit code.
  for cmd in model plan; do
    rc=0
    "$bin" $cmd "$m" --json "$out/$cmd/$name.json" >/dev/null 2>"$out/$cmd/$name.err" || rc=$?
    echo $rc >"$out/$cmd/$name.rc"
  done
done
"$bin" figures --out "$out/figures" >/dev/null
echo "wrote $out"
