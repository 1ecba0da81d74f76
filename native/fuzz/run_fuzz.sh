#!/usr/bin/env bash
# Builds fuzz_medit_reader (clang, libFuzzer + ASan + UBSan) into native/build-fuzz and runs it
# for RUNS executions (default 100000) on a copy of the seed corpus. Exits non-zero on a crash,
# leak, UB report or untyped exception; the crashing input is left in native/build-fuzz/artifacts/.
# Usage: native/fuzz/run_fuzz.sh [RUNS] [extra libFuzzer flags, e.g. -jobs=2 -max_total_time=600]
set -euo pipefail
RUNS=${1:-100000}
shift || true
HERE=$(cd "$(dirname "$0")" && pwd)
NATIVE=$(dirname "$HERE")
BUILD=$NATIVE/build-fuzz

mkdir -p "$BUILD"
[ -f "$BUILD/.gitignore" ] || echo '*' > "$BUILD/.gitignore"   # never committed
cmake -S "$NATIVE" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DFCM_BUILD_FUZZER=ON > "$BUILD/configure.log"
cmake --build "$BUILD" --target fuzz_medit_reader -j"${FCM_FUZZ_BUILD_JOBS:-2}" > "$BUILD/build.log"

WORK=$BUILD/corpus-work
rm -rf "$WORK" && mkdir -p "$WORK" "$BUILD/artifacts"
cp -r "$HERE"/corpus/. "$WORK"/   # seeds and found/ (libFuzzer reads folders recursively)

set +e
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
"$BUILD/fuzz/fuzz_medit_reader" -runs="$RUNS" -dict="$HERE/medit.dict" -max_len=4096 -timeout=10 \
  -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$BUILD/artifacts/" "$@" "$WORK" \
  2>&1 | tee "$BUILD/fuzz.log"
STATUS=${PIPESTATUS[0]}
set -e
EXECS=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$BUILD/fuzz.log" | awk '{s+=$2} END {print s+0}')
echo "fuzz_medit_reader: $EXECS executions, exit status $STATUS"
exit "$STATUS"
