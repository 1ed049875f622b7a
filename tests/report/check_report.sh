#!/usr/bin/env bash
# check_report.sh UAVM SOURCE_DIR PNG_INK files|browser — the mission report of a short
# flight: `files` checks it is all there and well-formed (each SVG parses as XML, the HTML
# refers to nothing outside itself); `browser` renders report.html in headless Chromium
# and checks for console errors and a page that is not blank (exit 77 = skipped, when
# Chromium is not installed).
set -euo pipefail
uavm=$1
src=$2
png_ink=$3
what=$4
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$uavm" sim "$src/missions/search_and_flythrough.lua" --world "$src/examples/worlds/mbzirc_building.lua" \
  --param x=-2.5 --param y=-12 --param z=2.2 --param heading=1.5708 --report "$dir/r" --quiet > "$dir/out" 2> "$dir/err"
fail() { echo "FAIL: $*"; exit 1; }
if [ "$what" = files ]; then
  for f in report.html summary.json mission.log map.svg window.svg estimates.svg valid_edges.svg altitude.svg timeline.svg; do
    [ -s "$dir/r/$f" ] || fail "$f missing or empty"
  done
  for f in "$dir"/r/*.svg; do
    xmllint --noout "$f" || fail "$(basename "$f") is not well-formed XML"
    grep -q '<svg xmlns="http://www.w3.org/2000/svg"' "$f" || fail "$(basename "$f") has no SVG root"
  done
  html="$dir/r/report.html"
  # HTML5 is no XML (and libxml2's HTML parser knows no HTML5), so its structure is
  # checked by hand: one document, every inlined SVG closed (each was parsed above).
  [ "$(grep -c '<html lang="en">' "$html")" = 1 ] && grep -q '</body>' "$html" && grep -q '</html>' "$html" \
    || fail "report.html is not one whole document"
  [ "$(grep -o '<svg ' "$html" | wc -l)" = "$(grep -o '</svg>' "$html" | wc -l)" ] || fail "an inlined SVG is not closed"
  [ "$(grep -o '<svg ' "$html" | wc -l)" -ge 6 ] || fail "fewer than six plots in report.html"
  # Nothing external: no scripts, no links, no src/href, no imports, no url() but to ids.
  ! grep -qi '<script\|<link\|<img\|<iframe\|@import\|src=\|href=' "$html" || fail "report.html refers to something"
  ! grep -o 'url([^)]*)' "$html" | grep -qv '^url(#' || fail "report.html has a url() that is not a fragment"
  ! grep -o 'https\?://[^" ]*' "$html" | grep -qv '^http://www.w3.org/2000/svg$' || fail "report.html names an address"
  # Every inlined SVG's ids are its own.
  dups=$(grep -o 'id="[^"]*"' "$html" | sort | uniq -d)
  [ -z "$dups" ] || fail "duplicate ids in report.html: $dups"
  grep -q '"success": true' "$dir/r/summary.json" || fail "the flight did not succeed"
  grep -q '<th>success</th><td class="ok">true</td>' "$html" || fail "the summary table does not open the report"
  # A flight that goes wrong is reported too: a crash (bumper off) is on the map and in
  # the events.
  "$uavm" sim "$src/tests/missions/fly_into_wall.lua" --world "$src/tests/worlds/room.lua" --no-bumper \
    --report "$dir/crash" --quiet > /dev/null 2>&1 || true
  for f in "$dir"/crash/*.svg; do xmllint --noout "$f" || fail "crash report: $(basename "$f") is not well-formed"; done
  grep -q '<td>collision</td>' "$dir/crash/report.html" || fail "the collision is not in the events"
  grep -q '>collision</text>' "$dir/crash/map.svg" || fail "the collision is not on the map"
  grep -q '<th>success</th><td class="bad">false</td>' "$dir/crash/report.html" || fail "the failure is not in the summary"
  # The whole mission explores: the report's map shows the exploration's map (from the
  # mission log) under the truth, with its legend entry, and the summary the explored rooms.
  "$uavm" sim "$src/missions/enter_explore_exit.lua" --world "$src/tests/worlds/explore_two_rooms.lua" \
    --report "$dir/explore" --quiet > /dev/null 2>&1 || fail "the exploration flight failed"
  xmllint --noout "$dir/explore/map.svg" || fail "explore report: map.svg is not well-formed"
  grep -q 'class="exploration-map"' "$dir/explore/map.svg" || fail "the exploration's map is not on the report's map"
  grep -q "map: free (its frame)</text>" "$dir/explore/map.svg" || fail "the exploration's map has no legend entry"
  [ "$(grep -c '<rect' "$dir/explore/map.svg")" -gt 40 ] || fail "the exploration's map is (nearly) empty"
  ! grep -q 'class="exploration-map"' "$dir/r/map.svg" || fail "a flight without exploration shows a map"
  grep -q '"reachable_m2":' "$dir/explore/summary.json" || fail "the summary has no explored rooms"
  echo "report files ok"
  exit 0
fi
chromium=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chromium" ]; then
  echo "SKIPPED: chromium is not installed (scripts/setup installs it where Debian has it)"
  exit 77
fi
timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking \
  --disable-component-update --disable-sync --user-data-dir="$dir/profile" --enable-logging=stderr --v=0 \
  --window-size=1280,4000 --screenshot="$dir/shot.png" "file://$dir/r/report.html" > "$dir/chromium.out" 2> "$dir/chromium.err" \
  || { cat "$dir/chromium.err"; fail "chromium failed"; }
if grep -E "CONSOLE|Uncaught|Failed to load|ERR_FILE_NOT_FOUND|net::ERR" "$dir/chromium.err"; then fail "console errors"; fi
stats=$("$png_ink" "$dir/shot.png") || fail "cannot read the screenshot"
echo "screenshot: $stats"
ink=$(echo "$stats" | sed 's/.*ink \([0-9.]*\).*/\1/')
colours=$(echo "$stats" | sed 's/.*colours \([0-9]*\).*/\1/')
awk -v i="$ink" -v c="$colours" 'BEGIN { exit !(i > 0.03 && c > 50) }' || fail "the page looks blank ($stats)"
echo "report renders ok"
