#!/usr/bin/env bash
# Fuzzes the mesh and image readers with AFL++ for FUZZ_SECONDS each (default 600; both at
# once, one core each) on the sanitizer build (make asan-build: gcc with AddressSanitizer,
# UndefinedBehaviorSanitizer and AFL++'s coverage plugin). Seeds: one small valid file per
# format (fuzz_seeds) and fuzz/corpus/. Afterwards the queue is minimised (afl-cmin) into
# fuzz/corpus/{mesh,image}, which tests/io/test_fuzz_corpus.cpp replays in `make test`.
# Exits non-zero if any crash or hang was found (kept in fuzz-out/).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${ASAN_BUILD:-build-asan}
SECONDS_EACH=${FUZZ_SECONDS:-600}
[[ -x "$BUILD/fuzz/fuzz_mesh" ]] || { echo "fuzz: run 'make asan-build' first" >&2; exit 2; }
work=fuzz-out
rm -rf "$work"
mkdir -p "$work"
ASAN_OPTIONS=detect_leaks=0 "$BUILD/fuzz/fuzz_seeds" "$work/seeds"
export AFL_SKIP_CPUFREQ=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_NO_UI=1 AFL_QUIET=1
export AFL_NO_AFFINITY=1 AFL_SKIP_CRASHES=1
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:symbolize=0
export UBSAN_OPTIONS=halt_on_error=1:abort_on_error=1
for kind in mesh image; do
  mkdir -p "$work/in-$kind" "fuzz/corpus/$kind"
  cp "$work/seeds/$kind"/* "$work/in-$kind/"
  cp fuzz/corpus/"$kind"/* "$work/in-$kind/" 2>/dev/null || true
  afl-fuzz -i "$work/in-$kind" -o "$work/$kind" -m none -t 5000 -V "$SECONDS_EACH" \
    -- "$BUILD/fuzz/fuzz_$kind" @@ >"$work/$kind.log" 2>&1 &
done
status=0
for job in $(jobs -p); do wait "$job" || status=1; done
crashes=0
for kind in mesh image; do
  dir="$work/$kind/default"
  stats="$dir/fuzzer_stats"
  if [[ -f "$stats" ]]; then
    grep -E "^(execs_done|execs_per_sec|corpus_count|saved_crashes|saved_hangs|run_time)" "$stats" |
      tr -s ' ' | sed "s/^/fuzz_$kind: /"
  else
    echo "fuzz_$kind: afl-fuzz did not run; see $work/$kind.log" >&2
    status=1
  fi
  n=$(find "$dir/crashes" "$dir/hangs" -type f ! -name README.txt 2>/dev/null | wc -l)
  crashes=$((crashes + n))
  # The queue, minimised, becomes the regression corpus (names: content hashes).
  if [[ -d "$dir/queue" ]]; then
    afl-cmin -i "$dir/queue" -o "$work/min-$kind" -m none -t 5000 -- "$BUILD/fuzz/fuzz_$kind" @@ \
      >"$work/cmin-$kind.log" 2>&1 || true
    rm -f fuzz/corpus/"$kind"/*
    for f in "$work/min-$kind"/*; do
      [[ -f "$f" ]] && cp "$f" "fuzz/corpus/$kind/$(sha1sum "$f" | cut -c1-16)"
    done
    echo "fuzz_$kind: corpus $(ls "fuzz/corpus/$kind" | wc -l) files"
  fi
done
echo "fuzz: $crashes crash(es) or hang(s)"
[[ $crashes -eq 0 && $status -eq 0 ]]
