# A real Slurm job array: a one-node cluster started here (munged,
# slurmctld, slurmd as root, with a generated slurm.conf and every file in
# a temporary directory), the scripts of s:slurm{ array = 3 } submitted,
# the array and its dependent merge waited for, and the merged CSV compared
# with the serial one. The daemons are stopped at the end. Skipped when not
# root or when slurm-wlm or munge is missing.
. "$top_srcdir/tests/tap.sh"
T=${TTAIL:-./ttail}
why=
if [ "$(id -u)" != 0 ]; then why="not root (the test starts slurmctld, slurmd and munged)"
else
    for p in munged slurmctld slurmd sbatch squeue scontrol; do
        command -v $p >/dev/null 2>&1 || why="$why $p"
    done
    [ -n "$why" ] && why="missing$why (Debian packages slurm-wlm and munge)"
fi
if [ -n "$why" ]; then
    skip "a Slurm job array gives the serial CSV" "$why"
    tap_done; exit 0
fi
case $T in /*) ;; *) T=$(pwd)/$T ;; esac
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ttail-slurm.XXXXXX")
chmod 755 "$tmp"
pids=
jobs=
stop() {
    [ -n "$jobs" ] && scancel $jobs 2>/dev/null
    for p in $pids; do kill "$p" 2>/dev/null; done
    for p in $pids; do
        i=0; while kill -0 "$p" 2>/dev/null && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
        kill -9 "$p" 2>/dev/null
    done
    rm -rf "$tmp"
}
trap stop EXIT
trap 'exit 1' INT TERM
cd "$tmp" || exit 1

# munge: its own key, socket, pid, log and seed files
mkdir -m 700 munge
dd if=/dev/urandom of=munge/key bs=1024 count=1 2>/dev/null && chmod 400 munge/key
munged --force --key-file="$tmp/munge/key" --socket="$tmp/munge/socket" --pid-file="$tmp/munge/pid" \
    --log-file="$tmp/munge/log" --seed-file="$tmp/munge/seed"
ok $? "munged starts"
pids="$(cat munge/pid 2>/dev/null)"

host=$(hostname -s)
ncpu=$(nproc)
# ports of this run only: other runs of the test may be up at the same time
port=$((20000 + $$ % 20000))
mkdir state spool
cat > slurm.conf <<CONF
ClusterName=ttailtest
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SchedulerParameters=kill_invalid_depend
PlugStackConfig=$tmp/plugstack.conf
NodeName=$host CPUs=$ncpu State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
: > plugstack.conf
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -f "$SLURM_CONF" -i; ok $? "slurmctld starts"
slurmd -f "$SLURM_CONF"; ok $? "slurmd starts"
sleep 0.5
pids="$pids $(cat slurmctld.pid 2>/dev/null) $(cat slurmd.pid 2>/dev/null)"

# the node comes up
i=0
until scontrol show node "$host" 2>/dev/null | grep -q 'State=IDLE' || [ $i -ge 100 ]; do sleep 0.2; i=$((i + 1)); done
scontrol show node "$host" 2>/dev/null | grep -q 'State=IDLE'; ok $? "the node is idle"

cat > study.lua <<'LUA'
local s = ttail.study { name = "arr", output = os.getenv("STUDY_OUT"),
  case = "canonical_ttail", case_opts = { nchord = 2, nspan = 4, htp_nspan = 4 },
  flutter = { method = "csir", V = { from = 100, to = 300, step = 20 }, rho = 1.225, nmodes = 3 },
  grid = { incidence = { -2, 0, 2 } }, random = { GJ_scale = { "uniform", lo = 0.95, hi = 1.05 } },
  samples = 4, seed = 7 }
if arg[1] == "slurm" then
  local p = s:slurm { array = 3, time = "00:05:00", ttail = os.getenv("TTAIL_PROG") }
  print(p.submit)
else s:run() end
LUA
STUDY_OUT=serial.csv "$T" study.lua; ok $? "the serial run"
STUDY_OUT=arr.csv TTAIL_PROG="$T" "$T" study.lua slurm > slurm.out; ok $? "s:slurm writes the scripts"
submit=$(tail -n 1 slurm.out)
[ "$(grep -c '^s:slurm: wrote .*\.\(array\|merge\|submit\)\.sh$' slurm.out)" = 3 ]
ok $? "s:slurm prints the three paths it writes"
grep -q '^#SBATCH --array=0-2$' arr.array.sh; ok $? "#SBATCH --array=0-2"
jobs=$(sh "$submit" 2>&1); rc=$?
is "$rc" 0 "the array and its merge are submitted"
echo "$jobs" | sed 's/^/# job /'
merge=$(echo "$jobs" | tail -n 1)
# until the merge job has left the queue (at most 60 s)
i=0
while [ -n "$(squeue -h -j "$merge" 2>/dev/null)" ] && [ $i -lt 300 ]; do sleep 0.2; i=$((i + 1)); done
[ -z "$(squeue -h 2>/dev/null)" ]; ok $? "the jobs ran to their end"
is "$(ls arr.shards | grep -c 'csv$')" 3 "3 shard files"
cmp -s arr.csv serial.csv; ok $? "the job array, merged: the serial CSV"
[ -f arr.csv ] || { sed 's/^/# /' arr.shards/slurm-* slurmctld.log 2>/dev/null | tail -n 30; }
tap_done
