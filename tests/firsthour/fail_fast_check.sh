#!/usr/bin/env bash
# fail_fast_check.sh UAVM SOURCE_DIR — `uavm sim --max-mission-errors N`: a mission that
# errors every tick from 3 s on finishes with failure N ticks later, the summary saying
# why; without the option it hovers on to the time limit.
set -euo pipefail
uavm=$1
src=$2
fail() { echo "FAIL: $*"; exit 1; }
mission=$src/tests/missions/error_midflight.lua
world=$src/examples/worlds/desert_hut.lua
set +e
out=$("$uavm" sim "$mission" --world "$world" --max-mission-errors 50 --quiet 2>/dev/null)
rc=$?
set -e
[ "$rc" = 1 ] || fail "exit $rc, expected 1 (failed): $out"
echo "$out" | grep -q '"message": "the mission failed 50 ticks in a row (max_mission_errors 50), last error: .*attempt to index a nil value' \
  || fail "the summary does not say why: $out"
echo "$out" | grep -q '"sim_time_s": 4\.0[0-9,]' || fail "not 50 ticks (1 s) after the first error at 3 s: $out"
set +e
out=$("$uavm" sim "$mission" --world "$world" --time-limit 20 --quiet 2>/dev/null)
set -e
echo "$out" | grep -q '"message": "time limit reached, the mission abandoned: mission abandoned after 250 failed ticks' || fail "without the option: $out"
set +e
"$uavm" sim "$mission" --world "$world" --max-mission-errors -1 > /dev/null 2>&1
rc=$?
set -e
[ "$rc" = 2 ] || fail "--max-mission-errors -1: exit $rc, expected 2"
echo "fail-fast ok"
