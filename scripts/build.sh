#!/usr/bin/env bash
# Configures and builds Sextant. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# SEXTANT_SANITIZE=1 builds with ASan+UBSan.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/setup.sh"
build="${1:-$root/build}"; shift || true
args=(-G Ninja -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-RelWithDebInfo}")
[ "${SEXTANT_SANITIZE:-0}" = 1 ] && args+=(-DSEXTANT_SANITIZE=ON)
cmake "${args[@]}" "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
