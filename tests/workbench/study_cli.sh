# ttail --shard I/N and ttail --merge DIR [OUT]: three shards run from the
# command line and merged give the serial CSV; the usage errors exit 2, a
# merge with a point missing exits 1 and names it.
. "$top_srcdir/tests/tap.sh"
T=${TTAIL:-./ttail}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ttail-studycli.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
case $T in /*) ;; *) T=$(pwd)/$T ;; esac    # absolute before the cd
cd "$tmp" || exit 1

cat > s.lua <<'LUA'
local s = ttail.study { name = "cli", output = ..., grid = { a = { 1, 2, 3, 4 } },
  random = { x = { "uniform", lo = 0, hi = 1 } }, samples = 5, seed = 3,
  run = function(p) return { y = p.a + p.x } end }
s:run()
LUA
"$T" s.lua serial.csv; ok $? "the serial run"
for i in 0 1 2; do "$T" --shard $i/3 s.lua c.csv || echo "shard $i failed"; done > log 2>&1
is "$(cat log)" "" "three shards from the command line"
is "$(ls c.shards | tr '\n' ' ')" "0-of-3.csv 1-of-3.csv 2-of-3.csv " "one file per shard"
"$T" --merge c.shards; ok $? "ttail --merge c.shards"
cmp -s c.csv serial.csv; ok $? "writes c.csv, the serial CSV"
"$T" --merge c.shards/ other.csv; ok $? "ttail --merge DIR/ OUT"
cmp -s other.csv serial.csv; ok $? "writes OUT"

out=$("$T" --shard 3/3 s.lua x.csv 2>&1); rc=$?
is "$rc:$out" "2:ttail: ttail.study: shard must be I/N with 0 <= I < N (got 3/3)" "--shard 3/3: usage error"
out=$("$T" --shard 2>&1); rc=$?
like "$rc:$out" "^2:ttail: option '--shard' needs an argument" "--shard without I/N"
out=$("$T" --merge a b c 2>&1); rc=$?
like "$rc:$out" "^2:ttail: --merge takes DIR and an optional OUT.csv" "--merge with too many arguments"
sed -i '/^7,/d' c.shards/0-of-3.csv
out=$("$T" --merge c.shards 2>&1); rc=$?
is "$rc:$out" "1:ttail: --merge: 1 of 20 points missing in c.shards: 7" "a missing point: exit 1, named"
cmp -s c.csv serial.csv; ok $? "a failed merge leaves the old output alone"
tap_done
