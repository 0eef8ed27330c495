# GNU parallel running the recipe of s:parallel: 4 shards through -j 2,
# then ttail --merge, give the serial CSV of a small flutter study (csir
# at random incidence and GJ, on a coarse mesh). Skipped without parallel.
. "$top_srcdir/tests/tap.sh"
T=${TTAIL:-./ttail}
if ! command -v parallel >/dev/null 2>&1 || ! parallel --version 2>/dev/null | grep -q 'GNU parallel'; then
    skip "GNU parallel: 4 shards, -j 2, merged" "GNU parallel is not installed (Debian package parallel)"
    tap_done; exit 0
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ttail-studypar.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
case $T in /*) ;; *) T=$(pwd)/$T ;; esac    # absolute before the cd
cd "$tmp" || exit 1
export PARALLEL_HOME="$tmp/.parallel"     # parallel's own files stay in here

cat > study.lua <<'LUA'
local s = ttail.study { name = "par", output = os.getenv("STUDY_OUT"),
  case = "canonical_ttail", case_opts = { nchord = 2, nspan = 4, htp_nspan = 4 },
  flutter = { method = "csir", V = { from = 100, to = 300, step = 20 }, rho = 1.225, nmodes = 3 },
  random = { incidence = { "uniform", lo = -3, hi = 3 }, GJ_scale = { "uniform", lo = 0.95, hi = 1.05 } },
  samples = 18, seed = 2013 }
if arg[1] == "recipe" then s:parallel { jobs = 2, shards = 4 } else s:run() end
LUA

STUDY_OUT=serial.csv "$T" study.lua; ok $? "the serial run"
cmd=$(STUDY_OUT=par.csv "$T" study.lua recipe); ok $? "s:parallel prints the command line"
like "$cmd" "^parallel -j 2 .* --shard {}/4 .*::: \$(seq 0 3) && .* --merge par.shards par.csv\$" "the command: -j 2, 4 shards, the merge"
STUDY_OUT=par.csv sh -c "$cmd" > out 2>&1; rc=$?
is "$rc" 0 "GNU parallel runs the 4 shards and the merge"
[ "$rc" -eq 0 ] || sed 's/^/# /' out
is "$(ls par.shards)" "$(printf '0-of-4.csv\n1-of-4.csv\n2-of-4.csv\n3-of-4.csv')" "one file per shard"
is "$(grep -c '^[0-9]' par.csv)" 18 "18 rows merged"
cmp -s par.csv serial.csv; ok $? "merged shards: the serial CSV"
tap_done
