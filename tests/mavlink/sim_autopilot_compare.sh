#!/usr/bin/env bash
# sim_autopilot_compare.sh UAVM SOURCE_DIR SEED — the thesis mission flown through the MAVLink
# bridge (`uavm sim --autopilot mavlink`: the simulator behind a PX4-like autopilot on
# loopback UDP) has the outcome it has flown directly: success and windows entered, from the
# JSON summaries (the last line of stdout). Fails when either run fails or they differ.
set -euo pipefail
uavm=$1 src=$2 seed=$3
cd "$src"
run() {
  "$uavm" sim missions/enter_explore_exit.lua --world examples/worlds/mbzirc_building.lua --seed "$seed" --quiet "$@" \
    2>/dev/null | tail -n 1 || true
}
direct=$(run)
bridged=$(run --autopilot mavlink)
python3 - "$direct" "$bridged" <<'PY'
import json, sys
d, b = (json.loads(s) for s in sys.argv[1:3])
keys = ("success", "windows_entered", "collisions")
print("direct:  ", {k: d[k] for k in keys}, "sim_time_s", d["sim_time_s"])
print("mavlink: ", {k: b[k] for k in keys}, "sim_time_s", b["sim_time_s"])
if not d["success"]:
    sys.exit("FAIL: the direct flight did not succeed")
if any(d[k] != b[k] for k in keys):
    sys.exit("FAIL: the flight through the MAVLink bridge differs")
print("same outcome through the MAVLink bridge")
PY
