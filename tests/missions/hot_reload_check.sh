#!/usr/bin/env bash
# hot_reload_check.sh UAVM SOURCE_DIR — a mission edited while it flies: a broken edit is
# refused with its file:line and the old version flies on; a good edit is taken at a tick
# boundary with the mission's state carried over; the flight succeeds.
set -euo pipefail
uavm=$1
src=$2
dir=$(mktemp -d)
trap 'kill "$sim" 2>/dev/null || true; rm -rf "$dir"' EXIT
cp "$src/missions/search_and_flythrough.lua" "$dir/mission.lua"
"$uavm" sim "$dir/mission.lua" --world "$src/examples/worlds/mbzirc_building.lua" --speed 4 --socket "$dir/s" \
  --param x=-2.5 --param y=-12 --param z=2.2 --param heading=1.5708 --report "$dir/report" \
  > "$dir/out" 2> "$dir/err" &
sim=$!
for _ in $(seq 100); do [ -S "$dir/s" ] && break; sleep 0.1; done
sleep 1
# A broken edit: refused, the running version keeps flying.
printf 'this is not lua (\n' >> "$dir/mission.lua"
touch -d '+2 seconds' "$dir/mission.lua"
sleep 1
grep -q "reload refused" "$dir/err" || { echo "broken edit not refused"; cat "$dir/err"; exit 1; }
grep -q "mission.lua:[0-9]*:" "$dir/err" || { echo "no file:line for the broken edit"; cat "$dir/err"; exit 1; }
# A good edit: the original plus a marker the REPL can see.
{ cat "$src/missions/search_and_flythrough.lua" | sed 's/^return M$/M.edited = true\nreturn M/'; } > "$dir/mission.lua"
touch -d '+4 seconds' "$dir/mission.lua"
sleep 1
grep -q "mission.lua reloaded" "$dir/err" || { echo "good edit not reloaded"; cat "$dir/err"; exit 1; }
out=$(printf 'mission.edited\nstatus().reloads\n' | "$uavm" attach "$dir/s")
[ "$(printf '%s\n' "$out" | head -1)" = "true" ] || { echo "the new version is not the one flying: $out"; exit 1; }
wait "$sim" || { echo "the mission did not succeed after the reload"; tail -1 "$dir/out"; exit 1; }
tail -1 "$dir/out" | grep -q '"success": true' || { echo "no success"; tail -1 "$dir/out"; exit 1; }
echo "hot reload ok"
