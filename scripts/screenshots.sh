#!/usr/bin/env bash
# Regenerates everything in screenshots/: the thesis figures (`dualgrasp figures`) and the viewer
# screenshots (the scripts in screenshots/scripts/, run in a real window at 1600x1000, under a
# virtual X display when none is set). Run after scripts/build.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/bin/dualgrasp
"$bin" figures --out screenshots
run() {
  if [ -z "${DISPLAY:-}" ] && command -v xvfb-run > /dev/null; then
    xvfb-run -a -s "-screen 0 1920x1080x24" "$@"
  else
    "$@"
  fi
}
for s in screenshots/scripts/*.txt; do
  run "$bin" view --no-settings --size 1600x1000 --script "$s"
  echo "wrote screenshots/$(basename "${s%.txt}").png"
done
