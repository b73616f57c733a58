#!/usr/bin/env bash
# Surface-stage benchmark on phase 000 of the example heart: time per step (Google
# Benchmark) and peak memory, each whole-stage case in a process of its own.
set -euo pipefail
cd "$(dirname "$0")/.."
bench=build/bench/bench_surface
[[ -x $bench ]] || { echo "build first: make" >&2; exit 1; }
for filter in BM_SurfaceFromLabels BM_SurfaceFromMesh 'BM_Step'; do
  "$bench" --benchmark_filter="$filter" --benchmark_min_time=2 2>/dev/null | grep -E "^BM_"
done
