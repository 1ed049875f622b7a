#!/usr/bin/env bash
# check_report_firsthour.sh UAVM SOURCE_DIR PNG_INK — issue 16's report points on a real
# flight (the shipped mission in the MBZIRC building, LiDAR only): flight.csv beside the
# report, start/end in the legend, stray returns drawn apart, state colours apart from
# the window and estimate colours, titles instead of file names, no empty depth rows,
# passages by direction, events without repeated times; --report to a directory that
# cannot be made is refused before flying; then the page in headless Chromium (when
# installed): no console errors, not blank.
set -euo pipefail
uavm=$1
src=$2
png_ink=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# Refused before flying: exit 2 at once, the path named, no summary line.
set +e
"$uavm" sim "$src/missions/enter_explore_exit.lua" --world "$src/examples/worlds/mbzirc_building.lua" \
  --report /proc/uavm-no/such > "$dir/bad.out" 2> "$dir/bad.err"
rc=$?
set -e
[ "$rc" = 2 ] || fail "--report into /proc: exit $rc, expected 2"
grep -q "/proc/uavm-no" "$dir/bad.err" || fail "the error does not name the path: $(cat "$dir/bad.err")"
[ ! -s "$dir/bad.out" ] || fail "it flew anyway: $(cat "$dir/bad.out")"
"$uavm" sim "$src/missions/enter_explore_exit.lua" --world "$src/examples/worlds/mbzirc_building.lua" --seed 1 \
  --report "$dir/r" > "$dir/out" 2> "$dir/err" || fail "the flight failed: $(tail -1 "$dir/out")"
r=$dir/r
# flight.csv: a header of 15 columns, a row per 0.1 s, every row 15 fields.
[ -s "$r/flight.csv" ] || fail "no flight.csv"
head -1 "$r/flight.csv" | grep -qx 't,x,y,z,yaw,estimate_x,estimate_y,estimate_z,reference_x,reference_y,reference_z,command,state,altitude,lidar_mode' \
  || fail "flight.csv header: $(head -1 "$r/flight.csv")"
rows=$(($(wc -l < "$r/flight.csv") - 1))
[ "$rows" -gt 1000 ] || fail "flight.csv has $rows rows for a 135 s flight"
awk -F, 'NR > 1 && NF != 15 { print "row " NR ": " NF " fields"; bad = 1 } END { exit bad }' "$r/flight.csv" \
  || fail "flight.csv rows of the wrong width"
grep -q ',trajectory,"explore:follow",' "$r/flight.csv" || fail "flight.csv has no wall-following rows with a reference"
# The map's legend names the start and the end markers; the stray returns have their own.
grep -q '>start</text>' "$r/map.svg" || fail "no start in the map's legend"
grep -q '>end</text>' "$r/map.svg" || fail "no end in the map's legend"
grep -q 'LiDAR returns off the walls' "$r/map.svg" || fail "stray returns are not told apart"
# Path colours: none is the open window's green or the estimates' reds.
if grep -o '<polyline[^>]*stroke="#[0-9a-f]*"' "$r/map.svg" | grep -q 'stroke="#2ca02c"\|stroke="#d62728"\|stroke="#ff9896"'; then
  fail "a path state is drawn in the window or estimate colour"
fi
# Titles, not file names, head the sections.
grep -q '<h2 id="map">The flight from above' "$r/report.html" || fail "the map's heading is not a title"
! grep -q '<h2 id="[a-z_0-9]*">[a-z_0-9]*\.svg</h2>' "$r/report.html" || fail "a heading is a file name"
# LiDAR only: no depth rows.
! grep -q 'depth top' "$r/valid_edges.svg" || fail "empty depth rows in a LiDAR-only run"
# One way in and one way out, said so.
grep -q '<th>windows_entered</th><td>2 passages: 1 in, 1 out</td>' "$r/report.html" || fail "passages not by direction"
grep -q 'passages: 1 in, 1 out' "$dir/out" || fail "the summary lines do not count passages by direction"
# Events: a time is not repeated in consecutive rows.
grep -o '<tr><td>[0-9.]*</td><td>[a-z]*</td>' "$r/report.html" | sed 's/<tr><td>\([0-9.]*\)<.*/\1/' | uniq -d | grep -q . \
  && fail "the events table repeats a time"
grep -q '<tr><td></td><td>' "$r/report.html" || fail "no events share a time cell (expected at the passages)"
echo "report points ok"
chromium=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chromium" ]; then
  echo "chromium not installed: the page was not rendered"
  exit 0
fi
timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking \
  --disable-component-update --disable-sync --user-data-dir="$dir/profile" --enable-logging=stderr --v=0 \
  --window-size=1280,4000 --screenshot="$dir/shot.png" "file://$r/report.html" > "$dir/chromium.out" 2> "$dir/chromium.err" \
  || { cat "$dir/chromium.err"; fail "chromium failed"; }
if grep -E "CONSOLE|Uncaught|Failed to load|ERR_FILE_NOT_FOUND|net::ERR" "$dir/chromium.err"; then fail "console errors"; fi
stats=$("$png_ink" "$dir/shot.png") || fail "cannot read the screenshot"
ink=$(echo "$stats" | sed 's/.*ink \([0-9.]*\).*/\1/')
colours=$(echo "$stats" | sed 's/.*colours \([0-9]*\).*/\1/')
awk -v i="$ink" -v c="$colours" 'BEGIN { exit !(i > 0.03 && c > 50) }' || fail "the page looks blank ($stats)"
echo "report renders ok: $stats"
