#!/usr/bin/env bash
# Configures and builds Sextant. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# SEXTANT_SANITIZE=1 builds with ASan+UBSan. Optimised, without debug information, sources
# compiled in batches (SEXTANT_UNITY_BUILD): a full build on two cores is what CI and a fresh
# machine pay for; set CMAKE_BUILD_TYPE=RelWithDebInfo (or Debug) and SEXTANT_UNITY_BUILD=OFF
# to debug.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/setup.sh"
build="${1:-$root/build}"; shift || true
args=(-G Ninja -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-Release}"
  -DSEXTANT_UNITY_BUILD="${SEXTANT_UNITY_BUILD:-ON}")
[ "${SEXTANT_SANITIZE:-0}" = 1 ] && args+=(-DSEXTANT_SANITIZE=ON)
cmake "${args[@]}" "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
