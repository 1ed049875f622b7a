#!/usr/bin/env bash
# multiprocess_check.sh UAVM SOURCE_DIR — the engine and the simulator as separate
# processes on LCM, inside a network namespace of this test's own (loopback only, with a
# multicast route; nothing leaves it). `uavm sim --lcm --external` supplies the sensors,
# `uavm run --lcm` flies a flythrough through LCM, the real lcm-logger records it all;
# `uavm replay` of that log reproduces the recorded window estimates, and the real
# lcm-logplayer plays the log into a second `uavm run`, which finds the same window.
# Exit 77 (skipped) where a network namespace cannot be made.
set -uo pipefail
uavm=$1
src=$2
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
# Only loopback exists in here: the test's multicast cannot reach any other network.
[ "$(ip -o link show | awk -F": " '{print $2}')" = "lo" ] || { echo "FAIL: interfaces other than lo in the namespace"; exit 1; }
url='udpm://239.255.76.67:7667?ttl=0'
dir=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$dir"/*.out "$dir"/*.err; do echo "== $f"; tail -5 "$f"; done; exit 1; }
world="$src/examples/worlds/mbzirc_building.lua"
mission=(--mission "$src/missions/search_and_flythrough.lua" --param x=-2.5 --param y=-12 --param z=2.2 --param heading=1.5708)

lcm-logger --lcm-url="$url&recv_buf_size=4194304" -f "$dir/mission.lcmlog" > "$dir/logger.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -e "$dir/mission.lcmlog" ] && break; sleep 0.05; done
"$uavm" run --lcm "$url" "${mission[@]}" --world "$world" --time-limit 120 --socket "$dir/run.sock" > "$dir/run.out" 2> "$dir/run.err" &
run=$!
pids+=($run)
# uavm run is up (subscribed) once its attach socket exists.
wait_for() { for _ in $(seq 200); do [ -S "$1" ] && return 0; sleep 0.05; done; return 1; }
# lcm-logger writes from a queue: stop it once its file has stopped growing (a busy
# machine's logger can be seconds behind, and SIGINT drops what it has not written).
stop_logger() {
  local pid=$1 file=$2 last=-1 now
  for _ in $(seq 60); do
    now=$(stat -c %s "$file" 2>/dev/null || echo 0)
    [ "$now" = "$last" ] && break
    last=$now
    sleep 0.3
  done
  kill -INT "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
}
wait_for "$dir/run.sock" || fail "uavm run did not start"
sleep 0.3
"$uavm" sim --world "$world" --lcm "$url" --external --speed 4 --time-limit 60 > "$dir/sim.out" 2> "$dir/sim.err" &
sim=$!
# Attached to the live engine mid-flight: the REPL answers from its mission.
state=""
for _ in $(seq 40); do
  state=$(printf 'status().t > 0\n' | "$uavm" attach "$dir/run.sock" 2>&1)
  [ "$state" = "true" ] && break
  sleep 0.1
done
[ "$state" = "true" ] || fail "uavm attach to uavm run: '$state'"
wait "$sim" || fail "the simulation did not end in success"
wait "$run" || fail "uavm run did not end in success"
stop_logger "${pids[0]}" "$dir/mission.lcmlog"
echo "sim: $(tail -1 "$dir/sim.out")"
echo "run: $(tail -1 "$dir/run.out" | cut -c1-300)"
grep -q '"success": true' "$dir/sim.out" || fail "sim summary"
grep -q '"collisions": 0' "$dir/sim.out" || fail "collisions"
grep -q '"windows_entered": 1' "$dir/sim.out" || fail "the window was not passed"
[ -s "$dir/mission.lcmlog" ] || fail "lcm-logger wrote nothing"

# The log, replayed as fast as it reads, gives the estimates the live engine published.
"$uavm" replay "$dir/mission.lcmlog" "${mission[@]}" --world "$world" --report "$dir/replay_report" > "$dir/replay.out" 2> "$dir/replay.err" || fail "replay"
[ -s "$dir/replay_report/report.html" ] || fail "replay wrote no report"
for f in "$dir"/replay_report/*.svg; do xmllint --noout "$f" || fail "replay report: $(basename "$f") is not well-formed"; done
summary=$(tail -1 "$dir/replay.out")
echo "replay: $(echo "$summary" | cut -c1-400)"
diff=$(echo "$summary" | sed -n 's/.*"max_estimate_difference_m": \([0-9.e+-]*\).*/\1/p')
compared=$(echo "$summary" | sed -n 's/.*"estimates_compared": \([0-9]*\).*/\1/p')
[ -n "$diff" ] && [ "${compared:-0}" -ge 1 ] || fail "no recorded estimates compared"
awk -v d="$diff" 'BEGIN { exit !(d < 0.02) }' || fail "replayed estimates differ from the recorded by $diff m"

# The real lcm-logplayer plays the same log into a live engine (the same mission, so the
# same inside/outside for the detector): the same estimates as the replay.
"$uavm" run --lcm "$url" "${mission[@]}" --world "$world" --time-limit 12 --socket "$dir/run2.sock" > "$dir/run2.out" 2> "$dir/run2.err" &
run2=$!
pids+=($run2)
wait_for "$dir/run2.sock" || fail "the second uavm run did not start"
sleep 0.3
lcm-logplayer --lcm-url="$url" -s 4 -e '^UAVM_(LASER_SCAN|RANGEFINDERS|ODOMETRY|DEPTH_IMAGE)$' "$dir/mission.lcmlog" > "$dir/player.out" 2>&1
wait "$run2" || true  # the interactive mission never finishes: it ends at the time limit
played=$(tail -1 "$dir/run2.out")
echo "played: $(echo "$played" | cut -c1-300)"
echo "$played" | grep -q '"best_id": 0' || fail "the engine fed by lcm-logplayer found no best window"
first() { echo "$1" | sed -n 's/.*"estimates": \[{"id": 0, "x": \([-0-9.e]*\), "y": \([-0-9.e]*\).*/\1 \2/p'; }
read -r px py <<< "$(first "$played")"
read -r rx ry <<< "$(first "$summary")"
awk -v a="$px" -v b="$py" -v c="$rx" -v d="$ry" 'BEGIN { e = sqrt((a-c)^2 + (b-d)^2); print "played vs replayed estimate 0: " e " m"; exit !(e < 0.02) }' \
  || fail "the played log gave other estimates ($px $py vs $rx $ry)"

# The simulator sped up 10 times on its own (engine in process), recorded by lcm-logger
# with a 4 MB receive buffer and ahead of the others for the CPU. UDP multicast may still
# lose a datagram in the receiving path when the machine is loaded (at 20 times with the
# test suite beside it on a 2-vCPU machine, 1 run in 4 lost 6 of 2300; at 10 times under
# a load average of 10, 1 of 2307: docs/lcm.md): what must hold is that losses are rare
# (at most 1 %) and that the engine reading the log sees every gap as `dropped`.
nice -n -10 lcm-logger --lcm-url="$url&recv_buf_size=4194304" -f "$dir/fast.lcmlog" > "$dir/logger2.out" 2>&1 &
logger2=$!
pids+=($logger2)
for _ in $(seq 100); do [ -e "$dir/fast.lcmlog" ] && break; sleep 0.05; done  # subscribed once it opened the file
sleep 0.5
"$uavm" sim "$src/missions/search_and_flythrough.lua" --world "$world" --param x=-2.5 --param y=-12 --param z=2.2 \
  --param heading=1.5708 --lcm "$url" --speed 10 > "$dir/fast.out" 2> "$dir/fast.err" || fail "sim --speed 10"
stop_logger "$logger2" "$dir/fast.lcmlog"
published=$(tail -1 "$dir/fast.out" | sed -n 's/.*"messages_published": \([0-9]*\).*/\1/p')
"$uavm" replay "$dir/fast.lcmlog" "${mission[@]}" --world "$world" > "$dir/fast_replay.out" 2>&1 || fail "replay of the fast log"
fast=$(tail -1 "$dir/fast_replay.out")
received=$(echo "$fast" | sed -n 's/.*"messages": \([0-9]*\).*/\1/p')
echo "speed 10: $published sensor messages published, $received in the log"
lost=$((published - received))
dropped=$(echo "$fast" | sed -n 's/.*"dropped": \([0-9]*\).*/\1/p')
faults="$(echo "$fast" | grep -o '"faults": {[^}]*}'); logger: $(tail -2 "$dir/logger2.out")"
[ "$lost" -ge 0 ] && [ $((lost * 100)) -le "$published" ] ||
  fail "messages lost at --speed 10 ($published published, $received logged, more than 1 %): $faults"
if [ "$lost" -gt 0 ]; then
  [ "${dropped:-0}" -ge 1 ] || fail "$lost messages lost at --speed 10 and the engine saw no gap: $faults"
  echo "speed 10: $lost lost in the receiving path, $dropped counted dropped by the engine"
else
  [ "${dropped:-0}" = 0 ] || fail "nothing lost but the engine counted $dropped dropped: $faults"
fi
echo "lcm multiprocess ok (replay difference $diff m over $compared estimates)"
