#!/bin/sh
# Runs the Lua-API fuzz driver (tests/fuzz/api.lua) in chunks, each in a
# child process under a time and memory limit, in a temporary directory
# that is the only place it writes. A chunk that crashes or hangs is taken
# up again one case at a time from the case it was running, to name and
# confirm the case; then the chunk goes on after it. Prints every finding
# and the totals.
#
#   tests/fuzz/run.sh [--seed S] [--cases N] [--first F] [--budget MS]
#                     [--chunk C] [--ttail PATH] [--case N]
#
# --case N runs case N alone and shows the call. Exit status 1 when there
# was any finding. FUZZ_SLACK (s, default 60) is the time a chunk may take
# beyond its cases' budgets before it counts as a hang; FUZZ_PLANT (see
# api.lua) plants a finding.
set -u
here=$(cd "$(dirname "$0")" && pwd)
seed=1 cases=2000 first=1 budget=2000 chunk=250 single= ttail=${TTAIL:-./ttail} slack=${FUZZ_SLACK:-60}
while [ $# -gt 0 ]; do
    case $1 in
        --seed) seed=$2; shift 2 ;;
        --cases) cases=$2; shift 2 ;;
        --first) first=$2; shift 2 ;;
        --budget) budget=$2; shift 2 ;;
        --chunk) chunk=$2; shift 2 ;;
        --ttail) ttail=$2; shift 2 ;;
        --case) single=$2; shift 2 ;;
        *) echo "usage: $0 [--seed S] [--cases N] [--first F] [--budget MS] [--chunk C] [--ttail PATH] [--case N]" >&2
           exit 2 ;;
    esac
done
case $ttail in /*) ;; *) ttail=$(pwd)/$ttail ;; esac
[ -x "$ttail" ] || { echo "$0: no program $ttail (build first)" >&2; exit 2; }

dir=$(mktemp -d "${TMPDIR:-/tmp}/ttail-fuzz.XXXXXX") || exit 2
trap 'rm -rf "$dir"' EXIT INT TERM
log=$dir/.log
# One thread, no display, no case path from the environment, stdin closed;
# a huge allocation fails instead of taking the shared machine's memory
# (AddressSanitizer reserves address space, so it gets its own limits).
export OMP_NUM_THREADS=1 TTAIL_PATH=
unset DISPLAY
ASAN_OPTIONS=${ASAN_OPTIONS:-allocator_may_return_null=1:max_allocation_size_mb=2048:hard_rss_limit_mb=4096:detect_leaks=0}
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
export ASAN_OPTIONS UBSAN_OPTIONS
if ldd "$ttail" 2>/dev/null | grep -q libasan; then vlimit=unlimited; else vlimit=4000000; fi

# The log may hold NUL bytes (a call's output): grep -a reads it as text.
# run FIRST COUNT TIMEOUT: the driver's protocol lines in $log, status in $rc.
run() {
    ( cd "$dir" && ulimit -v $vlimit && exec nice -n 10 timeout -k 5 "$3" "$ttail" "$here/api.lua" \
        "$seed" "$1" "$2" "$budget" "$dir" </dev/null ) >"$log" 2>"$dir/.err"
    rc=$?
}

if [ -n "$single" ]; then
    run "$single" 1 "$slack"
    cat "$log" "$dir/.err"
    echo "exit status $rc"
    exit 0
fi

ncases=0 clean=0 ok=0 crashes=0 hangs=0 nonfinite=0 unclear=0 slow=0 implausible=0
findings=$dir/.findings
: >"$findings"
add_totals() {
    t=$(grep -a '^@@totals' "$log") || return 0
    for kv in $t; do
        case $kv in
            cases=*) ncases=$((ncases + ${kv#*=})) ;;
            clean=*) clean=$((clean + ${kv#*=})) ;;
            ok=*) ok=$((ok + ${kv#*=})) ;;
            nonfinite=*) nonfinite=$((nonfinite + ${kv#*=})) ;;
            unclear=*) unclear=$((unclear + ${kv#*=})) ;;
            slow=*) slow=$((slow + ${kv#*=})) ;;
            implausible=*) implausible=$((implausible + ${kv#*=})) ;;
            crash=*) crashes=$((crashes + ${kv#*=})) ;;   # a study's worker lost
        esac
    done
}
# A crash or hang of case N: its one-line cause from the sanitizer report,
# the signal or the timeout.
report_fail() {
    n=$1 kind=$2
    # The sanitizer's kind of error, the first frame in ttail's own code,
    # and where a freed block was freed.
    cause=$(grep -m1 -E 'ERROR: (Address|Leak)Sanitizer|runtime error|PANIC|Segmentation|Aborted' "$dir/.err" |
        sed -E 's/^==[0-9]+==ERROR: //; s/ on address.*//; s/ 0x[0-9a-f]+//g' | cut -c1-200)
    where=$(grep -m1 -E '^ +#[0-9]+ 0x[0-9a-f]+ in [a-z_]+ src/' "$dir/.err" | sed -E 's/^ +#[0-9]+ 0x[0-9a-f]+ in //')
    freed=$(sed -n '/^freed by/,/^previously/p' "$dir/.err" | grep -m1 -E ' in [a-z_]+ src/' |
        sed -E 's/^ +#[0-9]+ 0x[0-9a-f]+ in //')
    [ -n "$cause" ] || cause="exit status $rc"
    [ -n "$where" ] && cause="$cause in $where"
    [ -n "$freed" ] && cause="$cause (freed in $freed)"
    call=$(grep -a -m1 '^@@call' "$log" | cut -c8-400)
    echo "@@finding $kind seed=$seed case=$n :: $cause" >>"$findings"
    echo "@@repro tests/fuzz/run.sh --seed $seed --case $n   # $call" >>"$findings"
    if [ "$kind" = crash ]; then crashes=$((crashes + 1)); else hangs=$((hangs + 1)); fi
    ncases=$((ncases + 1))
}

at=$first end=$((first + cases))
while [ "$at" -lt "$end" ]; do
    n=$chunk
    [ $((at + n)) -gt "$end" ] && n=$((end - at))
    run "$at" "$n" $((n * budget / 1000 + slack))
    grep -a -E '^@@(finding|repro)' "$log" >>"$findings"
    if [ "$rc" -eq 0 ]; then add_totals; at=$((at + n)); continue; fi
    # The case it was in; the ones before it finished, so count them.
    last=$(grep -a '^@@begin' "$log" | tail -n1 | cut -d' ' -f2)
    [ -n "$last" ] || last=$at
    if [ "$last" -gt "$at" ]; then run "$at" $((last - at)) $(((last - at) * budget / 1000 + slack)); add_totals; fi
    run "$last" 1 "$slack"
    if [ "$rc" -eq 0 ]; then
        # Not reproducible alone: it needs the cases before it.
        add_totals
        echo "@@finding crash seed=$seed case=$last :: only after cases $at..$((last - 1)) in one process" >>"$findings"
        crashes=$((crashes + 1))
    elif [ "$rc" -eq 124 ] || [ "$rc" -eq 137 ]; then report_fail "$last" hang
    else report_fail "$last" crash
    fi
    at=$((last + 1))
done

sed 's/^@@//' "$findings"
grep -a -h '^@@note' "$log" 2>/dev/null | sed 's/^@@//' | sort -u
echo "totals: cases $ncases, clean errors $clean, ok $ok, crashes $crashes, hangs $hangs," \
     "non-finite $nonfinite, unclear $unclear, implausible $implausible, slow $slow (seed $seed, budget $budget ms)"
[ $((crashes + hangs + nonfinite + unclear + implausible + slow)) -eq 0 ]
