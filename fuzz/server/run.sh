#!/usr/bin/env bash
# Builds the server fuzz targets with clang-14 (libFuzzer + ASan + UBSan) in their own build
# directory and runs each for N seconds (default 30) on a copy of its seed corpus.
#   fuzz/server/run.sh [SECONDS]        env: SEXTANT_FUZZ_SERVER_BUILD (default <repo>/build-fuzz-server)
set -euo pipefail
seconds="${1:-30}"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${SEXTANT_FUZZ_SERVER_BUILD:-$root/build-fuzz-server}"
cmake -G Ninja -S "$here" -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -gline-tables-only" \
  -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=8 >/dev/null
cmake --build "$build" --target request_fuzz config_fuzz -j2
# The generated protobuf code leaks its descriptor pool by design at exit; the targets
# themselves are checked for leaks per input.
for target in request_fuzz config_fuzz; do
  corpus="$here/corpus/${target%_fuzz}"
  mkdir -p "$build/corpus-$target"
  # New inputs go to the first corpus directory: keep the checked-in seeds untouched.
  "$build/$target" -max_total_time="$seconds" -max_len=4096 -timeout=20 -rss_limit_mb=2048 \
    -artifact_prefix="$build/$target-" "$build/corpus-$target" "$corpus"
done
