#!/usr/bin/env bash
# End to end: the first 10 phases of the example heart from labels (0.39 x 0.39 x 5 mm), every
# stage, with 1 and with 2 threads: wall time and peak memory; then CGAL's bare Delaunay of
# each phase's samples, and the time per phase against it.
set -euo pipefail
cd "$(dirname "$0")/.."
cli=build/rvmedial
bench=build/bench/bench_phase_delaunay
[[ -x $cli && -x $bench ]] || { echo "build first: make" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/in"
for f in $(ls examples/biv-me-patient1/labels_0p39x0p39x5mm/*.nii.gz | head -10); do
  ln -s "$PWD/$f" "$work/in/"
done
declare -A wall
for t in 1 2; do
  /usr/bin/time -f "%e %M" -o "$work/time_$t" "$cli" run "$work/in" -o "$work/out_$t" -q -j "$t"
  read -r w kb < "$work/time_$t"
  wall[$t]=$w
  printf "10 phases, %d thread(s): %.2f s wall, peak %.0f MiB\n" "$t" "$w" "$(echo "$kb / 1024" | bc -l)"
done
"$bench" "$work/out_2" --benchmark_min_time=0.5 2>/dev/null | grep -E "^BM_" > "$work/dt"
awk -v w1="${wall[1]}" -v w2="${wall[2]}" '{ sum += $2; n++ }
  END { d = sum / n;
        printf "bare Delaunay per phase: %.1f ms (mean of %d phases)\n", d, n;
        printf "per phase: %.0f ms with 1 thread (%.1fx Delaunay), %.0f ms with 2 threads (%.1fx)\n",
               1000 * w1 / n, 1000 * w1 / n / d, 1000 * w2 / n, 1000 * w2 / n / d }' "$work/dt"
