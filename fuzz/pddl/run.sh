#!/usr/bin/env bash
# Builds the PDDL fuzz target with clang-14 (libFuzzer + ASan + UBSan) in its own build
# directory and runs it for N seconds (default 30) on a copy of the seed corpus.
#   fuzz/pddl/run.sh [SECONDS]          env: SEXTANT_FUZZ_BUILD (default <repo>/build-fuzz)
set -euo pipefail
seconds="${1:-30}"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${SEXTANT_FUZZ_BUILD:-$root/build-fuzz}"
cmake -G Ninja -S "$here" -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Release \
  "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -gline-tables-only" \
  -DSEXTANT_PDDL_FUZZ=ON >/dev/null
cmake --build "$build" --target pddl_fuzz -j2
# New inputs go to the first corpus directory: keep the checked-in seeds untouched.
mkdir -p "$build/corpus"
"$build/pddl_fuzz" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -dict="$here/pddl.dict" -artifact_prefix="$build/" "$build/corpus" "$here/corpus"
