#!/usr/bin/env bash
# The report page: its size and load time in headless Chromium for the example heart's 25
# phases from labels, and its size for a 40-phase cycle (the 25 phases and the first 15
# again). ROUNDS=N (default 3) page loads; the load time is the page's own: from navigation
# to the plots drawn and the first phase shown (web/src/report.js, #selftest).
set -euo pipefail
cd "$(dirname "$0")/.."
cli=build/rvmedial
rounds=${ROUNDS:-3}
[[ -x $cli ]] || { echo "build first: make" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
heart=examples/biv-me-patient1/labels_0p39x0p39x5mm
"$cli" run "$heart" -o "$work/25" -q --frame-time 32
mkdir "$work/in40"
k=0
for f in $(ls "$heart"/*.nii.gz) $(ls "$heart"/*.nii.gz | head -15); do
  ln -s "$PWD/$f" "$work/in40/$(printf 'phase_%03d.nii.gz' $k)"
  k=$((k + 1))
done
"$cli" run "$work/in40" -o "$work/40" -q --frame-time 20
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
       --disable-background-networking --disable-component-update --disable-sync
       --hide-scrollbars --window-size=1400,1000)
for n in 25 40; do
  printf "%d phases: report.html %.1f MB\n" "$n" "$(echo "$(stat -c %s "$work/$n/report.html") / 1000000" | bc -l)"
done
for r in $(seq 1 "$rounds"); do
  rm -rf "$work/profile"
  /usr/bin/time -f "%e" -o "$work/wall" chromium "${flags[@]}" --user-data-dir="$work/profile" \
    --dump-dom "file://$work/25/report.html#selftest" 2>/dev/null |
    grep -o '"script_ms.*}' | tr -d '}' |
    awk -F'[:,]' -v r="$r" -v wall="$(cat "$work/wall" 2>/dev/null || echo 0)" \
      '{ printf "round %d: page ready %.0f ms after navigation (script starts at %.0f ms, data parsed %.0f, plots %.0f)\n", r, $8, $2, $4, $6 }'
  printf "round %d: chromium start to exit %.1f s\n" "$r" "$(cat "$work/wall")"
done
