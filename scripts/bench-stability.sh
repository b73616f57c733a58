#!/usr/bin/env bash
# Issue 19's figures on the example heart: the whole cycle (25 phases) from labels and from
# meshes, with the default cycle partition and with --partition per-phase; for each run the
# tracked ids against the median pieces per phase, the ids present in every phase and their
# share of the surface, events, non-disk pieces, pieces without a region and the smallest
# sheet and piece (scripts/stability.py).
set -euo pipefail
cd "$(dirname "$0")/.."
cli=build/rvmedial
[[ -x $cli ]] || { echo "build first: make" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for input in labels_0p39x0p39x5mm meshes_closed; do
  for mode in cycle per-phase; do
    /usr/bin/time -f "%e" -o "$work/t" "$cli" run "examples/biv-me-patient1/$input" \
      -o "$work/$input-$mode" -q --partition "$mode"
    echo "== $input, --partition $mode ($(cat "$work/t") s)"
    python3 scripts/stability.py "$work/$input-$mode"
  done
done
