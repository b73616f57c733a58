#!/usr/bin/env bash
# The cohort workflow's overhead per subject over a bare `rvmedial run`: SUBJECTS (default 8)
# subjects, each the example heart's first PHASES (default 10) label phases, run one after
# the other with 2 threads each, first as bare `rvmedial run`s, then through
# `snakemake --cores 2` (workflow/Snakefile, 2 threads per subject, so again one subject at a
# time). Prints both totals and (workflow - bare) / subjects. ROUNDS=N (default 2) repeats
# both back to back and prints each round. This VM's speed drifts by 10-20 % within a minute,
# more than the overhead on heart-sized subjects; the overhead is per subject, not per
# phase, so the same comparison on SMALL (default 16) small subjects (an ellipsoid phantom,
# 3 phases, about 0.1 s a run) measures it with an error of a few hundredths of a second.
set -euo pipefail
cd "$(dirname "$0")/.."
cli=$PWD/build/rvmedial
subjects=${SUBJECTS:-8}
phases=${PHASES:-10}
rounds=${ROUNDS:-2}
[[ -x $cli ]] || { echo "build first: make" >&2; exit 1; }
command -v snakemake >/dev/null || { echo "snakemake is missing: make (install-deps)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "subject,group,path" > "$work/cohort.csv"
for s in $(seq 1 "$subjects"); do
  mkdir -p "$work/data/s$s"
  for f in $(ls examples/biv-me-patient1/labels_0p39x0p39x5mm/*.nii.gz | head -"$phases"); do
    ln -s "$PWD/$f" "$work/data/s$s/"
  done
  echo "s$s,g$((s % 2)),data/s$s" >> "$work/cohort.csv"
done
small=${SMALL:-16}
echo "subject,group,path" > "$work/small.csv"
for s in $(seq 1 "$small"); do
  mkdir -p "$work/tiny/t$s"
  for p in 0 1 2; do
    "$cli" phantom --size $((14 - p)) 10 8 --spacing 1 1 1 -o "$work/tiny/t$s/phase_$p.nii.gz" >/dev/null
  done
  echo "t$s,g$((s % 2)),tiny/t$s" >> "$work/small.csv"
done
for r in $(seq 1 "$rounds"); do
  rm -rf "$work/bare" "$work/out" "$work/small_bare" "$work/small_out"
  start=$(date +%s.%N)
  for s in $(seq 1 "$small"); do
    "$cli" run "$work/tiny/t$s" -o "$work/small_bare/t$s" -j 2 -q
  done
  bare=$(echo "$(date +%s.%N) - $start" | bc -l)
  start=$(date +%s.%N)
  snakemake -s workflow/Snakefile --cores 2 --quiet --config cohort="$work/small.csv" \
    out="$work/small_out" rvmedial="$cli" threads=2 >/dev/null 2>&1
  flow=$(echo "$(date +%s.%N) - $start" | bc -l)
  printf "round %d: %d small subjects x 3 phases: bare runs %.2f s, workflow %.2f s: overhead %.3f s per subject\n" \
    "$r" "$small" "$bare" "$flow" "$(echo "($flow - $bare) / $small" | bc -l)"
  start=$(date +%s.%N)
  for s in $(seq 1 "$subjects"); do
    "$cli" run "$work/data/s$s" -o "$work/bare/s$s" -j 2 -q
  done
  bare=$(echo "$(date +%s.%N) - $start" | bc -l)
  start=$(date +%s.%N)
  snakemake -s workflow/Snakefile --cores 2 --quiet --config cohort="$work/cohort.csv" \
    out="$work/out" rvmedial="$cli" threads=2 >/dev/null 2>&1
  flow=$(echo "$(date +%s.%N) - $start" | bc -l)
  ok=$(awk -F, 'NR > 1 && $3 == 1' "$work/out/cohort.csv" | wc -l)
  printf "round %d: %d subjects x %d phases: bare runs %.1f s, workflow %.1f s (%d ok): overhead %.2f s per subject\n" \
    "$r" "$subjects" "$phases" "$bare" "$flow" "$ok" "$(echo "($flow - $bare) / $subjects" | bc -l)"
done
