#!/usr/bin/env bash
# End to end: the first 10 phases of the example heart from labels (0.39 x 0.39 x 5 mm), every
# stage, with 1 and with 2 threads: wall time and peak memory; then CGAL's bare Delaunay of
# each phase's samples, and the time per phase against it. PHASES=25 runs the whole cycle
# (issue 20's criterion) instead of the first 10 (issue 19's).
# ROUNDS=N (default 3) repeats the three measurements back to back and also prints the median
# ratios, and the ratios of the fastest times of all rounds: this VM's speed drifts by 30 %
# within minutes, so one round's ratio can be off by as much; within a round the pipeline and
# its Delaunay run seconds apart.
set -euo pipefail
cd "$(dirname "$0")/.."
cli=build/rvmedial
bench=build/bench/bench_phase_delaunay
rounds=${ROUNDS:-3}
phases=${PHASES:-10}
[[ -x $cli && -x $bench ]] || { echo "build first: make" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/in"
for f in $(ls examples/biv-me-patient1/labels_0p39x0p39x5mm/*.nii.gz | head -"$phases"); do
  ln -s "$PWD/$f" "$work/in/"
done
: > "$work/ratios"
for r in $(seq 1 "$rounds"); do
  declare -A wall
  for t in 1 2; do
    rm -rf "$work/out_$t"
    /usr/bin/time -f "%e %M" -o "$work/time_$t" "$cli" run "$work/in" -o "$work/out_$t" -q -j "$t"
    read -r w kb < "$work/time_$t"
    wall[$t]=$w
    printf "round %d: %d phases, %d thread(s): %.2f s wall, peak %.0f MiB\n" "$r" "$phases" "$t" "$w" \
      "$(echo "$kb / 1024" | bc -l)"
  done
  "$bench" "$work/out_2" --benchmark_min_time=0.5 2>/dev/null | grep -E "^BM_" > "$work/dt"
  awk -v r="$r" -v w1="${wall[1]}" -v w2="${wall[2]}" -v out="$work/ratios" '
    { sum += $2; n++ }
    END { d = sum / n;
          printf "round %d: bare Delaunay per phase: %.1f ms (mean of %d phases)\n", r, d, n;
          printf "round %d: per phase: %.0f ms with 1 thread (%.2fx Delaunay), %.0f ms with 2 threads (%.2fx)\n",
                 r, 1000 * w1 / n, 1000 * w1 / n / d, 1000 * w2 / n, 1000 * w2 / n / d;
          printf "%.3f %.3f %.3f %.3f %.3f\n", 1000 * w1 / n / d, 1000 * w2 / n / d,
                 1000 * w1 / n, 1000 * w2 / n, d >> out }' "$work/dt"
done
if ((rounds > 1)); then
  sort -n -k1 "$work/ratios" | awk '{ a[NR] = $1 } END { printf "median over %d rounds: %.2fx Delaunay with 1 thread, ", NR, a[int((NR + 1) / 2)] }'
  sort -n -k2 "$work/ratios" | awk '{ a[NR] = $2 } END { printf "%.2fx with 2 threads\n", a[int((NR + 1) / 2)] }'
  # The fastest of each measurement over all rounds, as if the machine had kept its best speed.
  awk 'NR == 1 || $3 < t1 { t1 = $3 } NR == 1 || $4 < t2 { t2 = $4 } NR == 1 || $5 < d { d = $5 }
       END { printf "fastest of %d rounds: %.0f ms (1 thread), %.0f ms (2 threads), bare Delaunay %.1f ms: %.2fx and %.2fx\n", NR, t1, t2, d, t1 / d, t2 / d }' "$work/ratios"
fi
