#!/usr/bin/env bash
# Builds everything and runs every test. SEXTANT_SANITIZE=1 does it under ASan+UBSan
# in a separate build directory.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
if [ "${SEXTANT_SANITIZE:-0}" = 1 ]; then
  build="$root/build-asan"
  # Benchmarks are not tests: skip them under the sanitizers. -O1 with line tables only: the
  # sanitizers' reports name file:line, and it compiles in about half the time of -O2 -g.
  extra=(-DSEXTANT_BUILD_BENCH=OFF "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -g1")
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  build="$root/build"
  extra=()
fi
"$root/scripts/build.sh" "$build" "${extra[@]}"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
