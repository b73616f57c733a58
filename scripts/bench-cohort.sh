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
# One comparison: the subjects of cohort file $2 (folders $3/NAME, names $4 + 1..$5) as bare
# runs one after the other, then through the workflow; prints round $1's line, labelled $6.
compare() {
  local round=$1 csv=$2 data=$3 prefix=$4 n=$5 label=$6 start bare flow ok
  rm -rf "$work/bare_$prefix" "$work/out_$prefix"
  start=$(date +%s.%N)
  for s in $(seq 1 "$n"); do
    "$cli" run "$data/$prefix$s" -o "$work/bare_$prefix/$prefix$s" -j 2 -q
  done
  bare=$(echo "$(date +%s.%N) - $start" | bc -l)
  start=$(date +%s.%N)
  snakemake -s workflow/Snakefile --cores 2 --quiet --config cohort="$csv" \
    out="$work/out_$prefix" rvmedial="$cli" threads=2 >/dev/null 2>&1
  flow=$(echo "$(date +%s.%N) - $start" | bc -l)
  ok=$(awk -F, 'NR > 1 && $3 == 1' "$work/out_$prefix/cohort.csv" | wc -l)
  printf "round %d: %d %s: bare runs %.2f s, workflow %.2f s (%d ok): overhead %.3f s per subject\n" \
    "$round" "$n" "$label" "$bare" "$flow" "$ok" "$(echo "($flow - $bare) / $n" | bc -l)"
}
for r in $(seq 1 "$rounds"); do
  compare "$r" "$work/small.csv" "$work/tiny" t "$small" "small subjects x 3 phases"
  compare "$r" "$work/cohort.csv" "$work/data" s "$subjects" "subjects x $phases phases"
done
