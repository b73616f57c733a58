#!/usr/bin/env bash
# The cohort workflow's overhead per subject over a bare `rvmedial run`: SUBJECTS (default 8)
# subjects, each the example heart's first PHASES (default 10) label phases, run one after
# the other with 2 threads each, first as bare `rvmedial run`s, then through
# `snakemake --cores 2` (workflow/Snakefile, 2 threads per subject, so again one subject at a
# time). Prints both totals and (workflow - bare) / subjects. ROUNDS=N (default 2) repeats
# both back to back (this VM's speed drifts) and prints each round.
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
for r in $(seq 1 "$rounds"); do
  rm -rf "$work/bare" "$work/out"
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
