#!/usr/bin/env bash
# long_run.sh TARGET SECONDS [BUILD_DIR] — one long libFuzzer run of uavm_fuzz_TARGET (one
# job, nice), the repository's seeds copied to a scratch corpus first so that the
# repository keeps only its seeds; prints the row of docs/fuzzing.md's table from
# libFuzzer's final statistics. Artifacts (crash-*, leak-*, timeout-*) land in the
# scratch directory, named in the output.
set -euo pipefail
target="$1"
seconds="$2"
build="${3:-build-fuzz}"
src="$(cd "$(dirname "$0")/../.." && pwd)"
seeds="$src/tests/fuzz/corpus/$target"
[ "$target" = world_loader ] && seeds="$src/tests/fuzz/corpus/world"
scratch="${UAVM_FUZZ_SCRATCH:-/tmp/uavm-fuzz}/$target"
mkdir -p "$scratch/corpus"
cp -n "$seeds"/* "$scratch/corpus/" 2>/dev/null || true
bin="$(cd "$build" && pwd)/bin/uavm_fuzz_$target"
cd "$scratch"
rm -f fuzz-0.log
nice "$bin" -jobs=1 -max_total_time="$seconds" -timeout=10 -rss_limit_mb=3072 -print_final_stats=1 \
  -artifact_prefix="$scratch/" corpus >/dev/null 2>&1 || true
log="$scratch/fuzz-0.log"
stat() { grep -m1 "stat::$1:" "$log" | awk '{print $2}'; }
runs=$(stat number_of_executed_units)
rate=$(stat average_exec_per_sec)
units=$(stat new_units_added)
rss=$(stat peak_rss_mb)
time=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | awk '{print $5}' | tail -1)
artifacts=$(ls "$scratch" | grep -E '^(crash|leak|timeout|oom|slow-unit)-' || true)
echo "| \`uavm_fuzz_$target\` | ${runs:-?} | ${time:-?} s | ${rate:-?} | ${units:-?} | ${rss:-?} MB | ${artifacts:-0} |"
grep -E 'ERROR|SUMMARY|deadly|crash-|leak-|timeout-' "$log" | head -20 || true
