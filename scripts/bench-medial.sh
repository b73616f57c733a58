#!/usr/bin/env bash
# Medial stage against bare CGAL Delaunay (timed side by side, BM_MedialOverDelaunay), and the
# scaffold stage against the medial stage, at about 20k, 50k, 100k, 200k samples, each size
# in a process of its own (so that peak_rss_MiB belongs to that size), then the ratios.
set -euo pipefail
cd "$(dirname "$0")/.."
bench=build/bench/bench_medial
[[ -x $bench ]] || { echo "build first: make" >&2; exit 1; }
out=$(mktemp)
for n in 20000 50000 100000 200000; do
  "$bench" --benchmark_filter="^BM_(MedialOverDelaunay|Scaffold)/$n(/manual_time)?\$" \
    --benchmark_min_time=5 2>/dev/null | grep -E "^BM_" | tee -a "$out"
done
# The ratio of the side-by-side run (bare Delaunay and medial stage in every iteration).
# Google Benchmark writes counters with SI suffixes (1.36k, 54.2m).
awk 'function si(v) { if (v ~ /k$/) return 1000 * substr(v, 1, length(v) - 1); if (v ~ /m$/) return substr(v, 1, length(v) - 1) / 1000; return v + 0 }
     function field(name,   i, kv) { for (i = 1; i <= NF; ++i) { split($i, kv, "="); if (kv[1] == name) return si(kv[2]) } }
     /^BM_MedialOverDelaunay/ {split($1, a, "/"); n = a[2]; m[n] = field("medial_ms"); d[n] = field("delaunay_ms"); r[n] = field("ratio"); p[n] = field("peak_rss_MiB")}
     /^BM_Scaffold/ {split($1, a, "/"); s[a[2]] = $2}
     END {for (n in m) printf "samples ~%s: medial %.0f ms, Delaunay %.0f ms, ratio %.2f, peak %.0f MiB; scaffold %s ms (%.0f %% of medial)\n", n, m[n], d[n], r[n], p[n], s[n], 100 * s[n] / m[n]}' "$out" | sort -t~ -k2 -n
rm -f "$out"
