#!/usr/bin/env bash
# run_autopilot_check.sh UAVM ENDPOINT SOURCE_DIR — `uavm run --autopilot mavlink` against a
# PX4-like autopilot on loopback UDP (uavm_mavlink_endpoint): the engine waits paused in the
# autopilot's hold, the operator's `offboard` on stdin is asked for and accepted, the
# set-points are flown, `status` answers. Fails on any of these missing.
set -euo pipefail
uavm=$1 endpoint=$2 src=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$src"
"$endpoint" 7 >"$dir/endpoint.out" &
ep=$!
for _ in $(seq 50); do grep -q '^port ' "$dir/endpoint.out" && break; sleep 0.1; done
port=$(sed -n 's/^port //p' "$dir/endpoint.out")
{ sleep 2.5; echo offboard; sleep 2; echo status; sleep 3; } |
  "$uavm" run --autopilot mavlink --mavlink "udp://127.0.0.1:0@127.0.0.1:$port" --mission missions/interactive.lua \
    --apriori 2:2:2.2 --time-limit 5.5 --socket "$dir/u.sock" >"$dir/run.out" 2>"$dir/run.err" || true
wait "$ep"
cat "$dir/run.err"
echo "endpoint: $(tail -n 1 "$dir/endpoint.out")"
fail() { echo "FAIL: $*"; exit 1; }
grep -q 'paused: the autopilot is in AUTO.LOITER' "$dir/run.err" || fail "not paused in the autopilot's hold"
grep -q '\[operator\]: offboard: asked the autopilot for' "$dir/run.err" || fail "offboard not asked for"
grep -q 'flying; autopilot: px4 OFFBOARD armed' "$dir/run.err" || fail "never flying in OFFBOARD"
grep -q '\[operator\]: status: autopilot: px4 OFFBOARD armed' "$dir/run.err" || fail "no status"
grep -q '^mode AUTO.LOITER setpoints [1-9][0-9][0-9]' "$dir/endpoint.out" || fail "the autopilot did not fly our set-points, then hold when they stopped"
python3 - "$(tail -n 1 "$dir/run.out")" <<'PY'
import json, sys
m = json.loads(sys.argv[1])["mavlink"]
print("summary:", m)
if m["setpoints_sent"] < 60: sys.exit("FAIL: too few set-points")
if m["held_ticks"] < 50: sys.exit("FAIL: the mission was not held before OFFBOARD")
PY
echo "uavm run --autopilot mavlink ok"
