#!/usr/bin/env bash
# check_campaign.sh UAVM SOURCE_DIR PNG_INK local|parallel|slurm|browser — uavm campaign on
# tests/campaign/small.lua (4 generated buildings, 1 seed, lidar mode, 120 s):
#   local     -j 2; a rerun flies nothing; a torn results file resumes to the same results;
#             3 shards gathered equal the local run; a bad manifest is refused naming the key;
#             the report's figures (Wilson interval) and the comparison of two campaigns
#   parallel  the GNU parallel task list (--emit parallel), run by parallel, gathered: equal
#   slurm     a single-node Slurm (munged on a private socket and key; slurmctld and slurmd
#             as root, bound to 127.0.0.1 only — NoCtldInAddrAny,NoInAddrAny — on private
#             ports and config), the job array of --emit slurm through sbatch, gathered:
#             equal; the daemons are stopped after
#   browser   campaign.html and compare.html render in headless Chromium without console errors
#             and are not blank; with a 5th argument CAMPAIGN_DIR (a campaign already flown,
#             read only) those of that campaign instead of the small one's, e.g. the
#             1008-mission campaign of docs/performance.md
# Equal means the same result lines but for "timing" and "report" (jq, sorted by key).
# Exit 77 = skipped: parallel, chromium or Slurm missing (the CMake guard fails that under
# CI=true), or Slurm's daemons cannot start here (no root, no munge): that skip says why and
# is a skip under CI too (exit 77 from the Slurm test's own check, see tests/CMakeLists.txt).
set -euo pipefail
uavm=$1
src=$2
png_ink=$3
what=$4
given=${5:-}
manifest="$src/tests/campaign/small.lua"
dir=$(mktemp -d)
cleanup() { :; }
trap 'cleanup; rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
canon() { jq -c 'del(.timing, .report)' "$1" | sort; }
same() { diff <(canon "$1") <(canon "$2") > "$dir/diff" || { head -c 3000 "$dir/diff"; fail "$3"; }; }
command -v jq > /dev/null || { echo "SKIPPED: jq is not installed (scripts/setup installs it)"; exit 77; }
if [ "$what" = slurm ]; then
  for t in munged slurmctld slurmd sbatch sinfo; do
    command -v "$t" > /dev/null || { echo "SKIPPED: $t is not installed (scripts/setup installs slurm-wlm and munge)"; exit 77; }
  done
  # From here on a skip is about this machine, not a missing tool: exit 78 (see tests/CMakeLists.txt).
  [ "$(id -u)" = 0 ] || { echo "SKIPPED: the single-node Slurm needs root (slurmd runs jobs as their users)"; exit 78; }
fi

# The reference: the campaign flown here on two processes (not needed to look at a given one).
if [ "$what" = browser ] && [ -n "$given" ]; then
  [ -s "$given/campaign.html" ] && [ -s "$given/results.jsonl" ] || fail "$given has no campaign.html and results.jsonl"
  ln -s "$(cd "$given" && pwd)" "$dir/local"
else
  "$uavm" campaign "$manifest" -j 2 --out "$dir/local" > "$dir/local.out" 2> "$dir/local.err" ||
    { cat "$dir/local.out" "$dir/local.err"; fail "the local campaign failed"; }
  [ "$(wc -l < "$dir/local/results.jsonl")" = 4 ] || fail "expected 4 results, got $(wc -l < "$dir/local/results.jsonl")"
fi

if [ "$what" = local ]; then
  grep -q 'campaign: 4/4 done' "$dir/local.err" || fail "no progress line with 4/4 done: $(cat "$dir/local.err")"
  grep -q 'left' "$dir/local.err" || fail "the progress line gives no time left"
  [ "$(jq -r .key "$dir/local/results.jsonl" | sort -u | wc -l)" = 4 ] || fail "keys are not unique"
  jq -e 'select(.flown != true)' "$dir/local/results.jsonl" > /dev/null && fail "a run was not flown"
  # Failures keep their report, successes do not.
  fails=0
  while read -r ok report id; do
    if [ "$ok" = true ]; then
      [ "$report" = null ] && [ ! -e "$dir/local/reports/$id" ] || fail "success $id kept a report"
    else
      fails=$((fails + 1))
      [ -s "$dir/local/$report" ] || fail "failure $id has no report ($report)"
    fi
  done < <(jq -r '"\(.success) \(.report) \(.id)"' "$dir/local/results.jsonl")
  [ "$fails" -ge 1 ] || fail "the small campaign has no failure: the failure path is not tested"
  # A rerun flies nothing and leaves the results as they are.
  cp "$dir/local/results.jsonl" "$dir/before"
  "$uavm" campaign "$manifest" -j 2 --out "$dir/local" > "$dir/rerun.out" 2>&1 || fail "the rerun failed"
  grep -q '4 already done, 0 flown now' "$dir/rerun.out" || fail "the rerun flew again: $(cat "$dir/rerun.out")"
  cmp -s "$dir/before" "$dir/local/results.jsonl" || fail "the rerun changed results.jsonl"
  # Killed mid-way: two results kept and a torn line; the resume flies the other two.
  mkdir "$dir/resumed"
  head -2 "$dir/before" > "$dir/resumed/results.jsonl"
  printf '{"key": "torn' >> "$dir/resumed/results.jsonl"
  "$uavm" campaign "$manifest" -j 2 --out "$dir/resumed" > "$dir/resume.out" 2>&1 || fail "the resume failed"
  grep -q '2 already done, 2 flown now' "$dir/resume.out" || fail "the resume did not fly exactly two: $(cat "$dir/resume.out")"
  same "$dir/local/results.jsonl" "$dir/resumed/results.jsonl" "the resumed campaign differs from the local one"
  # Three shards, gathered.
  for i in 0 1 2; do
    "$uavm" campaign "$manifest" --shard "$i/3" --out "$dir/sharded/shard-$i" --quiet || fail "shard $i failed"
  done
  "$uavm" campaign --gather "$dir/sharded" "$manifest" > "$dir/gather.out" || fail "gather: $(cat "$dir/gather.out")"
  same "$dir/local/results.jsonl" "$dir/sharded/results.jsonl" "the gathered shards differ from the local run"
  jq -r 'select(.report != null) | .report' "$dir/sharded/results.jsonl" | while read -r r; do
    [ -s "$dir/sharded/$r" ] || fail "gathered report link $r points nowhere"
  done
  # A gather that misses a shard says so (exit 1).
  rm -rf "$dir/sharded/shard-2" "$dir/sharded/results.jsonl"
  if "$uavm" campaign --gather "$dir/sharded" "$manifest" > "$dir/gather2.out"; then fail "a missing shard went unnoticed"; fi
  grep -q 'runs of the manifest missing' "$dir/gather2.out" || fail "no word of the missing runs"
  # The report: the figures of 4 runs; the overall interval is Wilson's.
  n=$(jq '.overall.runs' "$dir/local/campaign.json")
  s=$(jq '.overall.successes' "$dir/local/campaign.json")
  [ "$n" = 4 ] || fail "campaign.json counts $n runs"
  want=$(awk -v s="$s" -v n="$n" 'BEGIN { z = 1.959963984540054; p = s / n;
    c = (p + z*z/(2*n)) / (1 + z*z/n); h = z * sqrt(p*(1-p)/n + z*z/(4*n*n)) / (1 + z*z/n);
    lo = c - h; if (lo < 0) lo = 0; printf "%.4f", lo }')
  got=$(jq -r '.overall.low * 10000 | round / 10000 | tostring' "$dir/local/campaign.json")
  awk -v a="$want" -v b="$got" 'BEGIN { exit !((a - b) < 0.0002 && (b - a) < 0.0002) }' ||
    fail "Wilson low bound $got, expected $want"
  [ "$(jq '.groups.world_class | length' "$dir/local/campaign.json")" = 2 ] || fail "not two world classes"
  [ "$(jq '.failures | length' "$dir/local/campaign.json")" = "$fails" ] || fail "the failures table misses some"
  grep -q '<h2>By world class</h2>' "$dir/local/campaign.html" || fail "no per-class table in campaign.html"
  grep -q 'href="reports/' "$dir/local/campaign.html" || fail "no link to a failure's report"
  # The comparison: the same campaign twice changes nothing; one flipped result is listed.
  "$uavm" campaign --compare "$dir/local" "$dir/resumed" --out "$dir/cmp" > /dev/null || fail "compare failed"
  [ "$(jq '.changed | length' "$dir/cmp/compare.json")" = 0 ] || fail "the same campaign compares as changed"
  [ "$(jq '.common_runs' "$dir/cmp/compare.json")" = 4 ] || fail "compare did not match the 4 runs"
  jq -c 'if .success then .success = false else . end' "$dir/before" > "$dir/flipped.jsonl"
  "$uavm" campaign --compare "$dir/local" "$dir/flipped.jsonl" --out "$dir/cmp2" > /dev/null || fail "compare 2 failed"
  [ "$(jq '.changed | length' "$dir/cmp2/compare.json")" = "$((4 - fails))" ] || fail "the flipped runs are not listed"
  # A misspelt key is refused with its path, nothing flown (exit 2).
  set +e
  "$uavm" campaign "$src/tests/campaign/bad_key.lua" --out "$dir/bad" > "$dir/bad.out" 2>&1
  rc=$?
  set -e
  [ "$rc" = 2 ] || fail "a bad manifest gave exit code $rc"
  grep -q 'worlds\[1\].seed: unknown key' "$dir/bad.out" || fail "the bad key is not named: $(cat "$dir/bad.out")"
  [ ! -e "$dir/bad" ] || fail "a bad manifest made its directory"
  # A run that cannot fly: its error recorded, exit 1, tried again by the next run.
  set +e
  "$uavm" campaign "$src/tests/campaign/missing_world.lua" --out "$dir/missing" > "$dir/missing.out" 2>&1
  rc=$?
  set -e
  [ "$rc" = 1 ] || fail "a run that could not fly gave exit code $rc"
  jq -e 'select(.flown == false and (.error | test("no_such_world")))' "$dir/missing/results.jsonl" > /dev/null ||
    fail "the error of the run that could not fly is not recorded: $(cat "$dir/missing/results.jsonl")"
  "$uavm" campaign "$src/tests/campaign/missing_world.lua" --out "$dir/missing" > "$dir/missing2.out" 2>&1 || true
  grep -q '0 already done, 1 flown now' "$dir/missing2.out" || fail "the run that could not fly was not tried again"
  [ "$(wc -l < "$dir/missing/results.jsonl")" = 1 ] || fail "the retried run left two lines"
  # A run that hangs is killed by --run-timeout, recorded as not flown, exit 1.
  set +e
  "$uavm" campaign "$manifest" --shard 0/4 --run-timeout 0.05 --out "$dir/timeout" > "$dir/timeout.out" 2>&1
  rc=$?
  set -e
  [ "$rc" = 1 ] || fail "a run killed by --run-timeout gave exit code $rc"
  jq -e 'select(.flown == false and (.error | test("killed after 0.05 s")))' "$dir/timeout/results.jsonl" > /dev/null ||
    fail "the killed run is not recorded: $(cat "$dir/timeout/results.jsonl" "$dir/timeout.out")"
  # Generated worlds carry their features; the report groups by footprint.
  jq -e 'select(.world_features.footprint == null)' "$dir/local/results.jsonl" > /dev/null && fail "a result has no world features"
  [ "$(jq '.groups.footprint | length' "$dir/local/campaign.json")" -ge 1 ] || fail "no footprint groups"
  echo "campaign local ok"
  exit 0
fi

if [ "$what" = parallel ]; then
  command -v parallel > /dev/null || { echo "SKIPPED: GNU parallel is not installed (scripts/setup installs it)"; exit 77; }
  "$uavm" campaign "$manifest" --emit parallel --shards 3 --out "$dir/par" > "$dir/tasks.txt"
  [ "$(wc -l < "$dir/tasks.txt")" = 3 ] || fail "expected 3 tasks: $(cat "$dir/tasks.txt")"
  grep -q -- '--shard 2/3' "$dir/tasks.txt" || fail "no shard 2/3 in the tasks"
  (cd / && parallel --will-cite -j 2 --halt now,fail=1 < "$dir/tasks.txt") || fail "a parallel task failed"
  "$uavm" campaign --gather "$dir/par" "$manifest" > /dev/null || fail "gather failed"
  same "$dir/local/results.jsonl" "$dir/par/results.jsonl" "GNU parallel's results differ from the local run"
  echo "campaign parallel ok"
  exit 0
fi

if [ "$what" = slurm ]; then
  s="$dir/slurm"
  mkdir -p "$s/state" "$s/spool" "$s/munge"
  chmod 700 "$s/munge"
  head -c 1024 /dev/urandom > "$s/munge/key"
  chmod 400 "$s/munge/key"
  port=$((20000 + ($$ % 10000) * 2))
  cat > "$s/slurm.conf" <<EOF
ClusterName=uavmtest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$s/munge/sock
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
StateSaveLocation=$s/state
SlurmdSpoolDir=$s/spool
SlurmctldPidFile=$s/slurmctld.pid
SlurmdPidFile=$s/slurmd.pid
SlurmctldLogFile=$s/slurmctld.log
SlurmdLogFile=$s/slurmd.log
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=uavm Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$s/slurm.conf"
  cleanup() {
    for p in "$s/slurmd.pid" "$s/slurmctld.pid" "$s/munge/pid"; do
      [ -s "$p" ] && kill "$(cat "$p")" 2> /dev/null || true
    done
    sleep 1
  }
  skip_daemons() { echo "SKIPPED: $1"; tail -5 "$2" 2> /dev/null || true; exit 78; }
  munged --force --socket="$s/munge/sock" --key-file="$s/munge/key" --log-file="$s/munge/log" \
    --pid-file="$s/munge/pid" --seed-file="$s/munge/seed" || skip_daemons "munged cannot start here" "$s/munge/log"
  slurmctld -f "$s/slurm.conf" || skip_daemons "slurmctld cannot start here" "$s/slurmctld.log"
  slurmd -f "$s/slurm.conf" -N localhost || skip_daemons "slurmd cannot start here" "$s/slurmd.log"
  for _ in $(seq 60); do
    timeout 5 sinfo -h -o %t 2> /dev/null | grep -q idle && break
    sleep 0.5
  done
  timeout 5 sinfo -h -o %t 2> /dev/null | grep -q idle || skip_daemons "the Slurm node did not come up" "$s/slurmd.log"
  "$uavm" campaign "$manifest" --emit slurm --shards 3 --out "$dir/slurm-out" > "$dir/job.sbatch"
  grep -q '^#SBATCH --array=0-2$' "$dir/job.sbatch" || fail "no job array 0-2: $(cat "$dir/job.sbatch")"
  (cd / && timeout 300 sbatch --wait --quiet "$dir/job.sbatch") || { cat "$dir"/slurm-out/slurm-*.out 2> /dev/null; fail "the job array failed"; }
  [ "$(ls -d "$dir"/slurm-out/shard-* | wc -l)" = 3 ] || fail "not three shards"
  "$uavm" campaign --gather "$dir/slurm-out" "$manifest" > /dev/null || fail "gather failed"
  same "$dir/local/results.jsonl" "$dir/slurm-out/results.jsonl" "Slurm's results differ from the local run"
  echo "campaign slurm ok"
  exit 0
fi

# browser
chromium=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chromium" ] || { echo "SKIPPED: chromium is not installed (scripts/setup installs it)"; exit 77; }
"$uavm" campaign --compare "$dir/local" "$dir/local" --out "$dir/cmp" > /dev/null || fail "compare failed"
for page in local/campaign.html cmp/compare.html; do
  rm -rf "$dir/profile"
  started=$SECONDS
  timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$dir/profile" --enable-logging=stderr --v=0 \
    --window-size=1280,2000 --screenshot="$dir/shot.png" "file://$dir/$page" > "$dir/chromium.out" 2> "$dir/chromium.err" \
    || { cat "$dir/chromium.err"; fail "chromium failed on $page"; }
  [ -z "$given" ] || echo "$page: $(wc -c < "$dir/$page") bytes, rendered in $((SECONDS - started)) s"
  if grep -E "CONSOLE|Uncaught|Failed to load|ERR_FILE_NOT_FOUND|net::ERR" "$dir/chromium.err"; then fail "console errors in $page"; fi
  stats=$("$png_ink" "$dir/shot.png") || fail "cannot read the screenshot of $page"
  echo "$page: $stats"
  ink=$(echo "$stats" | sed 's/.*ink \([0-9.]*\).*/\1/')
  awk -v i="$ink" 'BEGIN { exit !(i > 0.01) }' || fail "$page looks blank ($stats)"
done
if [ -n "$given" ]; then
  # The whole of a big report is in the page Chromium built: one failures row each, and
  # every failure's report link points at a file of the campaign.
  rm -rf "$dir/profile"
  timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$dir/profile" --dump-dom "file://$dir/local/campaign.html" \
    > "$dir/dom.html" 2> /dev/null || fail "chromium could not dump the DOM of campaign.html"
  want=$(jq '.failures | length' "$given/campaign.json")
  rows=$(tr -d '\n' < "$dir/dom.html" | sed 's/.*<h2>Failures//' | grep -o '<tr>' | wc -l || true)
  [ "$rows" = "$((want + 1))" ] || fail "the failures table has $rows rows in the DOM, campaign.json lists $want failures"
  links=0
  for r in $(grep -o 'href="reports/[^"]*"' "$given/campaign.html" | sed 's/^href="//; s/"$//'); do
    [ -s "$given/$r" ] || fail "report link $r points nowhere"
    links=$((links + 1))
  done
  echo "campaign.html: $(jq .overall.runs "$given/campaign.json") runs, $want failures in the DOM, $links report links resolve"
fi
echo "campaign report renders ok"
