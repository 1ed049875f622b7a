#!/usr/bin/env bash
# attach_check.sh UAVM SOURCE_DIR — the REPL end to end: `uavm sim --speed` serving its
# socket (mode 0600) and `uavm attach` evaluating piped input in the running mission;
# then `uavm repl` with a request to the interactive mission.
set -euo pipefail
uavm=$1
src=$2
dir=$(mktemp -d)
trap 'kill "$sim" 2>/dev/null || true; rm -rf "$dir"' EXIT
sock=$dir/engine.sock
"$uavm" sim "$src/missions/enter_explore_exit.lua" --world "$src/examples/worlds/mbzirc_building.lua" \
  --speed 10 --socket "$sock" --quiet > "$dir/sim.out" 2> "$dir/sim.err" &
sim=$!
for _ in $(seq 100); do [ -S "$sock" ] && break; sleep 0.1; done
[ -S "$sock" ] || { echo "no socket"; cat "$dir/sim.err"; exit 1; }
mode=$(stat -c %a "$sock")
[ "$mode" = 600 ] || { echo "socket mode $mode, expected 600"; exit 1; }
out=$(printf 'status().mission\nctx.t > 0\nn = 0\nfor i = 1, 3 do\n  n = n + i\nend\nreturn n\n' | "$uavm" attach "$sock")
echo "$out"
grep -q 'enter_explore_exit.lua"' <<< "$out" || { echo "status() did not name the mission"; exit 1; }
grep -qx 'true' <<< "$out" || { echo "ctx.t > 0 did not print true"; exit 1; }
grep -qx '6' <<< "$out" || { echo "the multi-line chunk did not print 6"; exit 1; }
# An error at the prompt: exit code 1, the engine flies on.
if printf 'error("typo")\n' | "$uavm" attach "$sock" 2> "$dir/err"; then echo "error chunk exited 0"; exit 1; fi
grep -q 'repl:1: typo' "$dir/err" || { echo "no file:line in the error"; cat "$dir/err"; exit 1; }
t1=$(printf 'ctx.t\n' | "$uavm" attach "$sock")
sleep 0.3
t2=$(printf 'ctx.t\n' | "$uavm" attach "$sock")
awk -v a="$t1" -v b="$t2" 'BEGIN { exit !(b > a) }' || { echo "the engine stopped ticking ($t1, $t2)"; exit 1; }
kill "$sim"
# uavm repl: the interactive mission does what it is asked.
out=$(printf 'request("goto", 0, 0, 2.5)\nstatus().state\n' | "$uavm" repl --world "$src/examples/worlds/desert_hut.lua" --speed 5)
echo "$out"
grep -qx '"goto"' <<< "$out" || { echo "uavm repl: goto request not taken"; exit 1; }
echo "attach ok"
