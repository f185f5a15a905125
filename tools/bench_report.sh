#!/usr/bin/env bash
# Runs every benchmark of the project (every *_bench target under bench/) in a Release build and
# writes docs/benchmarks.md: each benchmark's figures, the machine, the commands, and the
# side-by-side ratios (incremental STN against full recomputation, cached against paper).
#
#   tools/bench_report.sh [BUILD_DIR] [--min-time SECONDS] [--timeout SECONDS] [--only A,B,...]
#
# BUILD_DIR: default build-release (configured in Release here). --min-time (default 0.05) is
# passed to every benchmark as --benchmark_min_time (benchmarks that fix their own time or
# iterations keep them); --timeout (default 300) bounds each benchmark binary: one that runs
# longer is reported as not finished. --only A,B runs only those binaries (the report then
# covers what the last runs left in BUILD_DIR/bench-json, and names the ones never run).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-release"
min_time=0.05
timeout_s=300
only=""
while [ $# -gt 0 ]; do
  case "$1" in
    --min-time) min_time="$2"; shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    -*) echo "bench_report.sh: unknown option $1" >&2; exit 2 ;;
    *) build="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; shift ;;
  esac
done
cmake -G Ninja -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
mapfile -t targets < <(ninja -C "$build" -t targets all | sed -n 's/^\([A-Za-z0-9_]*_bench\): .*/\1/p' | grep -v '^cmake_' | sort -u)
all_targets=("${targets[@]}")
if [ -n "$only" ]; then IFS=, read -r -a targets <<< "$only"; fi
[ ${#targets[@]} -gt 0 ] || { echo "bench_report.sh: no *_bench targets in $build" >&2; exit 1; }
cmake --build "$build" --target "${targets[@]}" -j2
out="$build/bench-json"
mkdir -p "$out"
for t in "${targets[@]}"; do
  bin="$build/bench/$t"
  [ -x "$bin" ] || { echo "bench_report.sh: $bin was not built" >&2; exit 1; }
  echo "== $t"
  cmd=("$bin" --benchmark_format=json --benchmark_min_time="$min_time")
  printf '%q ' "${cmd[@]/#$build/BUILD_DIR}" > "$out/$t.cmd"
  rc=0
  timeout "$timeout_s" "${cmd[@]}" > "$out/$t.json.tmp" 2> "$out/$t.err" || rc=$?
  if [ "$rc" = 0 ]; then
    mv "$out/$t.json.tmp" "$out/$t.json"
    rm -f "$out/$t.failed"
  else
    echo "$rc $timeout_s" > "$out/$t.failed"
    mv "$out/$t.json.tmp" "$out/$t.json.partial"
    echo "   (exit status $rc; timeout is $timeout_s s)"
  fi
done
printf '%s\n' "${all_targets[@]}" > "$out/ALL_TARGETS"
/usr/bin/python3 "$root/tools/bench_report.py" "$out" "$root/docs/benchmarks.md" "$min_time" "$timeout_s"
echo "wrote docs/benchmarks.md"
