#!/usr/bin/env bash
# Configures and builds Sextant. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# SEXTANT_SANITIZE=1 builds with ASan+UBSan; extra cmake args come last and win.
# Optimised, without debug information, sources compiled in batches (SEXTANT_UNITY_BUILD): a
# full build on two cores is what CI and a fresh machine pay for. To debug, set
# CMAKE_BUILD_TYPE=RelWithDebInfo (or Debug) and SEXTANT_UNITY_BUILD=OFF.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/setup.sh"
build="${1:-$root/build}"; shift || true
args=(-G Ninja -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-Release}"
  # -O2, not CMake's -O3: it compiles as fast and runs our tests as fast, and GCC 12 at -O3 inside a batch reports false -Wrestrict
  # errors in libstdc++'s string concatenation (GCC bug 105329).
  "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG"
  -DSEXTANT_UNITY_BUILD="${SEXTANT_UNITY_BUILD:-ON}")
[ "${SEXTANT_SANITIZE:-0}" = 1 ] && args+=(-DSEXTANT_SANITIZE=ON)
cmake "${args[@]}" "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
