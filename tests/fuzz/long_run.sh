#!/usr/bin/env bash
# long_run.sh TARGET SECONDS [BUILD_DIR] — one long libFuzzer run of uavm_fuzz_TARGET (one
# job, nice -n 19), the repository's seeds copied to a scratch corpus first so that the
# repository keeps only its seeds; stops after SECONDS or UAVM_FUZZ_RUNS executions
# (default 1 000 000), whichever comes first. Prints the row of docs/fuzzing.md's table
# from libFuzzer's final statistics and the load average before and after. Artifacts
# (crash-*, leak-*, timeout-*) land in the scratch directory, named in the output.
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
runs_wanted="${UAVM_FUZZ_RUNS:-1000000}"
# The LiDAR target's cost grows with the square of the beams an input fills (candidate
# pairs times the beams between them); 2400 bytes fill up to about 1150 beams, more than
# an RPLIDAR A3 revolution (1067): docs/fuzzing.md, "Long runs to 10^6".
max_len=()
[ "$target" = lidar_detector ] && max_len=(-max_len=2400)
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
start=$(date +%s)
nice -n 19 "$bin" -jobs=1 "${max_len[@]}" -runs="$runs_wanted" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=3072 -print_final_stats=1 \
  -artifact_prefix="$scratch/" corpus >/dev/null 2>&1 || true
wall=$(( $(date +%s) - start ))
times > "$scratch/times.txt"  # not in $(...): a subshell has no children of its own
cpu=$(tail -1 "$scratch/times.txt")  # user and system time of the run (this shell's children)
log="$scratch/fuzz-0.log"
# (Every grep may find nothing, a run that stopped at a crash has no "Done" line: no exit.)
stat() { grep -m1 "stat::$1:" "$log" | awk '{print $2}' || true; }
runs=$(stat number_of_executed_units)
rate=$(stat average_exec_per_sec)
units=$(stat new_units_added)
rss=$(stat peak_rss_mb)
time=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | awk '{print $5}' | tail -1 || true)
artifacts=$(ls "$scratch" | grep -E '^(crash|leak|timeout|oom|slow-unit)-' || true)
echo "load average before: $load_before, after: $(cut -d' ' -f1-3 /proc/loadavg); wall $wall s; CPU (user, system) $cpu"
echo "| \`uavm_fuzz_$target\` | ${runs:-?} | ${time:-?} s | ${rate:-?} | ${units:-?} | ${rss:-?} MB | ${artifacts:-0} |"
grep -E 'ERROR|SUMMARY|deadly|crash-|leak-|timeout-' "$log" | head -20 || true
