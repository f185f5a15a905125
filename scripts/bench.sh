#!/usr/bin/env bash
# Builds in Release and runs every benchmark under bench/. Extra arguments go to each benchmark
# (for example --benchmark_filter=Add).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
CMAKE_BUILD_TYPE=Release "$root/scripts/build.sh" "$root/build-release"
for b in "$root"/build-release/bench/*_bench; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b")"
  "$b" "$@"
done
