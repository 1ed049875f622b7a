#!/usr/bin/env bash
# live_attack_check.sh UAVM ATTACK_TESTS SOURCE_DIR — Issue 10, causes 6 and 7, live: the
# hostile log of LcmAttack.ReplayOfAHostileLogEndsCleanly (INT64_MAX and `1` stamped
# first, counts of -1 and 2^31-1, garbage under the right type hash) played by the real
# lcm-logplayer into `uavm run`, in a network namespace of its own (only loopback; the
# multicast cannot leave it). `uavm run` must keep to its time limit and exit by itself
# (0 or 1), with the refused messages counted: before, it aborted or ticked for ever.
set -uo pipefail
uavm=$1
attack_tests=$2
src=$3
if [ -z "${UAVM_IN_NETNS:-}" ]; then
  if ! unshare -n true 2>/dev/null; then
    echo "SKIPPED: cannot make a network namespace (unshare -n needs root or user namespaces)"
    exit 77
  fi
  exec unshare -n env UAVM_IN_NETNS=1 bash "$0" "$@"
fi
ip link set lo up
ip link set lo multicast on
ip route add 224.0.0.0/4 dev lo
[ "$(ip -o link show | awk -F": " '{print $2}')" = "lo" ] || { echo "FAIL: interfaces other than lo in the namespace"; exit 1; }
url='udpm://239.255.76.67:7667?ttl=0'
dir=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$dir"/*.out "$dir"/*.err; do echo "== $f"; tail -5 "$f"; done; exit 1; }
TEST_TMPDIR="$dir/" "$attack_tests" --gtest_filter=LcmAttack.ReplayOfAHostileLogEndsCleanly > "$dir/gen.out" 2>&1 ||
  fail "could not write the hostile log"
[ -s "$dir/hostile.lcmlog" ] || fail "no hostile log"
timeout -s KILL 40 "$uavm" run --lcm "$url" --mission "$src/missions/interactive.lua" --time-limit 8 \
  --socket "$dir/run.sock" > "$dir/run.out" 2> "$dir/run.err" &
run=$!
pids+=($run)
for _ in $(seq 200); do [ -e "$dir/run.sock" ] && break; sleep 0.05; done
[ -e "$dir/run.sock" ] || fail "uavm run did not start"
lcm-logplayer --lcm-url="$url" "$dir/hostile.lcmlog" > "$dir/player.out" 2>&1 || fail "lcm-logplayer"
wait "$run"
rc=$?
[ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || fail "uavm run exit code $rc (137: killed after 40 s; 134: abort; 139: segfault)"
summary=$(tail -1 "$dir/run.out")
echo "$summary" | grep -q '"bad_array_size": [1-9]' || fail "no bad_size faults in: $summary"
echo "run: rc=$rc $(echo "$summary" | cut -c1-200)"
echo "live attack ok"
