#!/usr/bin/env bash
# The Python module's overhead over the C++ call it makes: one heart phase (the example
# heart's phase_000 labels, file read included) by pipeline::run_phase in C++
# (build/bench/bench_pipeline) and by rvmedial.run_phase_file in Python (arrays converted to
# numpy, the report to dicts). Each process times one call after a warm-up call; the two
# alternate ROUNDS times (default 9), so that this VM's drift from minute to minute falls on
# both alike. Prints the medians and the median of the rounds' ratios; and, within the Python
# process, the call's time against the library's own time for it (PhaseResult.seconds): the
# binding's cost alone, apart from what differs between two processes.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${ROUNDS:-9}
bench=build/bench/bench_pipeline
[[ -x $bench && -d build/python/rvmedial ]] || { echo "build first: make" >&2; exit 1; }
phase=examples/biv-me-patient1/labels_0p39x0p39x5mm/phase_000.nii.gz
results=$(mktemp)
trap 'rm -f "$results"' EXIT
for r in $(seq 1 "$rounds"); do
  cpp=$("$bench" --benchmark_repetitions=1 --benchmark_format=json 2>/dev/null |
        /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["benchmarks"][0]["real_time"] / 1000)')
  py=$(PYTHONPATH=build/python /usr/bin/python3 - "$phase" <<'PY'
import sys, time
import rvmedial
rvmedial.run_phase_file(sys.argv[1])  # warm-up, as the C++ benchmark's
start = time.perf_counter()
r = rvmedial.run_phase_file(sys.argv[1])
print(time.perf_counter() - start, r.seconds)
PY
)
  echo "$cpp $py" >> "$results"
  read -r py_wall py_lib <<< "$py"
  printf "round %d: C++ %.3f s, Python %.3f s (of which the library %.3f s)\n" "$r" "$cpp" \
    "$py_wall" "$py_lib"
done
/usr/bin/python3 - "$results" <<'PY'
import statistics, sys
rows = [tuple(map(float, l.split())) for l in open(sys.argv[1])]
c, p = statistics.median(r[0] for r in rows), statistics.median(r[1] for r in rows)
ratio = statistics.median(r[1] / r[0] for r in rows)
own = statistics.median(r[1] / r[2] for r in rows)
print(f"median C++ run_phase {c:.3f} s, Python run_phase_file {p:.3f} s; "
      f"median ratio {ratio:.3f} (overhead {100 * (ratio - 1):+.1f} % across processes)")
print(f"in the Python process: the call against the library's time for it, median ratio "
      f"{own:.4f} (the binding's own cost {100 * (own - 1):+.2f} %)")
PY
