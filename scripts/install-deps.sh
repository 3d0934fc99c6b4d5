#!/usr/bin/env bash
# Installs the Debian 12 packages DualGrasp builds and tests with (only those missing);
# with --run, only what the dualgrasp executable needs (scripts/run-default.sh);
# with --fuzz, only what the fuzz targets need (clang-14 and its libFuzzer runtime).
set -euo pipefail
pkgs=(
  build-essential cmake pkg-config
  libeigen3-dev libassimp-dev libqhull-dev libboost-dev
  libimgui-dev libglfw3-dev libegl-dev libepoxy-dev libgl-dev libstb-dev
  libwebp-dev  # animated WebP (dualgrasp animate)
  fonts-dejavu-core  # the snapshot text (render/font.h; without it a bitmap font stands in)
  libgtest-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev
  libegl-mesa0 libgl1-mesa-dri
  # test-only: oracles and the virtual display
  libfcl-dev qhull-bin python3 xvfb xauth
)
if [ "${1:-}" = --run ]; then
  pkgs=(build-essential cmake pkg-config
        libeigen3-dev libassimp-dev libqhull-dev libboost-dev
        libimgui-dev libglfw3-dev libegl-dev libepoxy-dev libgl-dev libstb-dev libwebp-dev
        libcli11-dev nlohmann-json3-dev libegl-mesa0 libgl1-mesa-dri)
fi
if [ "${1:-}" = --fuzz ]; then
  pkgs=(build-essential cmake clang-14 libclang-rt-14-dev libeigen3-dev libassimp-dev libqhull-dev libboost-dev
        libcli11-dev nlohmann-json3-dev)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "installing: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
