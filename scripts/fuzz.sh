#!/usr/bin/env bash
# Runs every libFuzzer target in BUILD/tests/fuzz for SECONDS each, JOBS at a time (`make
# fuzz`). Each starts from its committed seeds (tests/fuzz/corpus/LOADER/: small hand-made
# files and every input that ever found something, kept as regression tests) and the built-in
# data; what it learns goes to BUILD/fuzz/corpus/LOADER/, a finding to BUILD/fuzz/artifacts/
# and the run's log to BUILD/fuzz/LOADER.log. Exits 1 when any target found something.
set -euo pipefail
BUILD=${1:-build-fuzz}
SECONDS_EACH=${2:-600}
JOBS=${3:-2}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT="$BUILD/fuzz"
mkdir -p "$OUT/artifacts"

LOADERS=(container scene pose tilt model samples plan urdf)
run_one() {
  local loader=$1 extra=""
  case $loader in
    container) extra="$ROOT/data/containers" ;;
    scene) extra="$ROOT/data/scenes" ;;
    model) extra="$ROOT/data/models" ;;
    urdf) extra="$ROOT/data/robots" ;;
  esac
  mkdir -p "$OUT/corpus/$loader"
  # Only the first folder is written to; the seeds and the built-in data are only read.
  local seeds=""
  [ -d "$ROOT/tests/fuzz/corpus/$loader" ] && seeds="$ROOT/tests/fuzz/corpus/$loader"
  # -timeout: an input taking 10 s is a hang; -rss_limit_mb: one taking 4 GB is unbounded.
  "$BUILD/tests/fuzz/fuzz_$loader" "$OUT/corpus/$loader" $seeds $extra \
    -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$OUT/artifacts/$loader-" > "$OUT/$loader.log" 2>&1 || true
}
export -f run_one
export BUILD ROOT OUT SECONDS_EACH
printf '%s\n' "${LOADERS[@]}" | xargs -P "$JOBS" -I{} bash -c 'run_one {}'

found=0
for loader in "${LOADERS[@]}"; do
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$OUT/$loader.log" | grep -o '[0-9]*$' || echo "?")
  artifacts=$(ls "$OUT/artifacts" | grep -c "^$loader-" || true)
  if [ "$artifacts" -gt 0 ]; then
    found=1
    echo "fuzz_$loader: $runs inputs, FOUND $artifacts (see $OUT/artifacts/$loader-*, $OUT/$loader.log)"
  else
    echo "fuzz_$loader: $runs inputs in ${SECONDS_EACH} s, nothing found"
  fi
done
exit $found
