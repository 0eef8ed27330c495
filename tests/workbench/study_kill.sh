# ttail.study after a crash: a run whose parent is killed with SIGKILL
# halfway leaves no worker behind and resumes to the serial CSV; a worker
# killed mid-run is reported with its point, the run goes on, names the
# point it lost and exits 1, and running it again gives the serial CSV;
# Ctrl-C stops the workers, and the run again gives the serial CSV too.
. "$top_srcdir/tests/tap.sh"
T=${TTAIL:-./ttail}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ttail-studykill.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
case $T in /*) ;; *) T=$(pwd)/$T ;; esac    # absolute before the cd
cd "$tmp" || exit 1

# 36 points of about 40 ms of CPU each: long enough to be killed halfway.
cat > s.lua <<'LUA'
local function busy(p)
  local t0 = os.clock()
  local x = 0
  while os.clock() - t0 < 0.04 do x = x + 1 end
  return { y = p.a * 10 + p.b, z = math.sin(p.a + p.b) }
end
local s = ttail.study { name = "kill", grid = { a = { from = 1, to = 6, step = 1 }, b = { 1, 2, 3, 4, 5, 6 } },
  run = busy }
s:run { output = arg[1], workers = tonumber(arg[2]) }
LUA

"$T" s.lua ref.csv 1; ok $? "the serial run"

rows() { cat "$1" 2>/dev/null | grep -c '^[0-9]'; }
# wait_rows FILE N: until FILE has N rows (at most 20 s)
wait_rows() {
    i=0
    while [ "$(rows "$1")" -lt "$2" ] && [ $i -lt 200 ]; do sleep 0.1; i=$((i + 1)); done
}
gone() {   # the pids given are no longer running (waits up to 10 s)
    i=0
    for p in "$@"; do
        while kill -0 "$p" 2>/dev/null && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
        kill -0 "$p" 2>/dev/null && return 1
    done
    return 0
}

"$T" s.lua a.csv 2 & parent=$!
wait_rows a.csv 10
workers=$(ps -o pid= --ppid "$parent")
kill -9 "$parent"; wait "$parent" 2>/dev/null
n=$(rows a.csv)
[ "$n" -ge 10 ] && [ "$n" -lt 36 ]; ok $? "the parent killed halfway ($n of 36 rows written)"
is "$(echo $workers | wc -w)" 2 "it had 2 workers"
gone $workers; ok $? "its workers end with it"
"$T" s.lua a.csv 2; ok $? "the resumed run succeeds"
cmp -s a.csv ref.csv; ok $? "killed and resumed: the serial CSV"

"$T" s.lua b.csv 2 2> err & parent=$!
wait_rows b.csv 8
victim=$(ps -o pid= --ppid "$parent" | head -n 1 | tr -d ' ')
kill -9 "$victim"
wait "$parent"; rc=$?
is "$rc" 1 "a run that lost a point exits 1"
like "$(cat err)" "worker [12] (pid $victim) was killed by signal 9 at point [0-9]*; the point is not recorded" \
    "the dead worker is reported with its point"
like "$(cat err)" "1 point not done ([0-9]*): run the study again to resume" "the lost point is named at the end"
is "$(rows b.csv)" 35 "the run went on: 35 rows"
"$T" s.lua b.csv 1; ok $? "running it again succeeds"
cmp -s b.csv ref.csv; ok $? "a worker killed, the run again: the serial CSV"
"$T" s.lua c.csv 2 2> err & parent=$!
wait_rows c.csv 6
workers=$(ps -o pid= --ppid "$parent")
kill -INT "$parent"
wait "$parent"; rc=$?
like "$rc:$(head -n 1 err)" "^1:ttail: interrupted$" "Ctrl-C (SIGINT to the parent): exit 1, interrupted"
gone $workers; ok $? "the workers are stopped"
"$T" s.lua c.csv 2; ok $? "the run again succeeds"
cmp -s c.csv ref.csv; ok $? "interrupted, the run again: the serial CSV"
tap_done
