#!/usr/bin/env bash
# Installs what is missing, builds, and runs DualGrasp on the bundled default model
# (assets/fig1-offcentre-notch.obj): the object model and its signed dual.
set -euo pipefail
cd "$(dirname "$0")/.."
# Only what the default job needs: the executable's packages and the executable itself.
scripts/install-deps.sh --run
scripts/build.sh --app
model=assets/fig1-offcentre-notch.obj
if [ -n "${DISPLAY:-}" ] && build/bin/dualgrasp --help 2>/dev/null | grep -q '^ *view'; then
  exec build/bin/dualgrasp view "$model"
fi
echo "(no display or no viewer: running the headless path)"
build/bin/dualgrasp model "$model"
if build/bin/dualgrasp --help 2>/dev/null | grep -q '^ *plan'; then build/bin/dualgrasp plan "$model"; fi
if build/bin/dualgrasp --help 2>/dev/null | grep -q '^ *snapshot'; then
  build/bin/dualgrasp snapshot "$model" -o dualgrasp-default.png
fi
