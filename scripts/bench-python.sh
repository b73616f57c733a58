#!/usr/bin/env bash
# The Python module's overhead over the C++ call it makes: one heart phase (the example
# heart's phase_000 labels, file read included) by pipeline::run_phase in C++ (build/
# bench_pipeline) and by rvmedial.run_phase_file in Python (arrays converted to numpy, the
# report to dicts), ROUNDS times each (default 5, after one warm-up), in turn, ROUNDS_OUTER
# times (default 2) so that a drift of the machine shows. Prints the medians and the ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${ROUNDS:-5}
outer=${ROUNDS_OUTER:-2}
[[ -x build/bench_pipeline && -d build/python/rvmedial ]] || { echo "build first: make" >&2; exit 1; }
phase=examples/biv-me-patient1/labels_0p39x0p39x5mm/phase_000.nii.gz
for o in $(seq 1 "$outer"); do
  cpp=$(build/bench_pipeline --benchmark_repetitions="$rounds" --benchmark_format=json 2>/dev/null |
        /usr/bin/python3 -c 'import json,sys; d=json.load(sys.stdin)["benchmarks"]; print(next(b["real_time"] for b in d if b.get("aggregate_name")=="median") / 1000)')
  py=$(PYTHONPATH=build/python /usr/bin/python3 - "$phase" "$rounds" <<'PY'
import statistics, sys, time
import rvmedial
path, rounds = sys.argv[1], int(sys.argv[2])
rvmedial.run_phase_file(path)  # warm-up
t = []
for _ in range(rounds):
    start = time.perf_counter()
    rvmedial.run_phase_file(path)
    t.append(time.perf_counter() - start)
print(statistics.median(t))
PY
)
  /usr/bin/python3 -c "c, p = $cpp, $py; print(f'round $o: C++ run_phase {c:.3f} s, Python run_phase_file {p:.3f} s (median of $rounds): overhead {100 * (p / c - 1):+.1f} %')"
done
