#!/usr/bin/env bash
# Medial stage against bare CGAL Delaunay, and the scaffold stage against the medial stage, at
# about 20k, 50k, 100k, 200k samples, each size
# in a process of its own (so that peak_rss_MiB belongs to that size), then the ratios.
set -euo pipefail
cd "$(dirname "$0")/.."
bench=build/bench/bench_medial
[[ -x $bench ]] || { echo "build first: make" >&2; exit 1; }
out=$(mktemp)
for n in 20000 50000 100000 200000; do
  "$bench" --benchmark_filter="/$n\$" --benchmark_min_time=3 2>/dev/null | grep -E "^BM_" | tee -a "$out"
done
awk '/^BM_BareDelaunay/ {split($1, a, "/"); d[a[2]] = $2}
     /^BM_MedialStage/  {split($1, a, "/"); m[a[2]] = $2}
     /^BM_Scaffold/     {split($1, a, "/"); s[a[2]] = $2}
     END {for (n in m) printf "samples ~%s: medial %s ms, Delaunay %s ms, ratio %.2f; scaffold %s ms (%.0f %% of medial)\n", n, m[n], d[n], m[n] / d[n], s[n], 100 * s[n] / m[n]}' "$out" | sort -t~ -k2 -n
rm -f "$out"
