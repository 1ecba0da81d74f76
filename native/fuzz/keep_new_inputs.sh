#!/usr/bin/env bash
# Adds to fuzz/corpus/found/ the inputs of the last run_fuzz.sh run (native/build-fuzz/corpus-work)
# that reach code the corpus does not, keeping only small ones (at most MAX_BYTES, default 512)
# so the corpus stays quick to replay and readable by eye. The hand-written seeds with names
# stay in fuzz/corpus/ itself. Prints what it added.
# Usage: native/fuzz/keep_new_inputs.sh [MAX_BYTES]
set -euo pipefail
MAX_BYTES=${1:-512}
HERE=$(cd "$(dirname "$0")" && pwd)
BUILD=$(dirname "$HERE")/build-fuzz
SMALL=$BUILD/small-new-inputs

rm -rf "$SMALL" && mkdir -p "$SMALL"
find "$BUILD/corpus-work" -type f -size -"$((MAX_BYTES + 1))"c -exec cp {} "$SMALL"/ \;
mkdir -p "$HERE/corpus/found"
before=$(ls "$HERE/corpus" | sort)
# libFuzzer's merge reads the first folder recursively and copies into it each input of the
# others that adds coverage.
"$BUILD/fuzz/fuzz_medit_reader" -merge=1 -max_len=4096 "$HERE/corpus" "$SMALL" > "$BUILD/merge.log" 2>&1
for added in $(comm -13 <(echo "$before") <(ls "$HERE/corpus" | sort)); do
  mv "$HERE/corpus/$added" "$HERE/corpus/found/$added"
  echo "added: found/$added"
done
