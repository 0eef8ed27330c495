# Ctrl-C during a fine-mesh UVLM flutter run (canonical_ttail, 36 fin and
# 72 HTP strips of 20 boxes: 2160 rings) returns to the prompt before the
# run would have finished, whichever stage it lands in (assembly, the
# inversions, the geometric terms, the speed sweep): sent 1, 3 and 6 s into
# a run (about 6 s on an idle machine, longer on a loaded one), it gives
# "interrupted" and no result. No time limit but a guard against a hang
# (100 s); the latency is printed.
. "$top_srcdir/tests/tap.sh"
. "$top_srcdir/tests/tmux.sh"
T=${TTAIL:-./ttail}
tmux_need "Ctrl-C in a fine-mesh UVLM run"
if [ -n "$TT_SANITIZERS" ]; then
    skip "Ctrl-C in a fine-mesh UVLM run" "a sanitizer build: the fine mesh takes too long"
    tap_done
fi
tmux_tmp uvlmint
mkdir "$tmp/home"
tm new-session -d -x 160 -y 50 \
    "env HOME='$tmp/home' TTAIL_PATH='$top_srcdir/cases' TERM=xterm INPUTRC=/dev/null '$T'; echo EXITED \$?; sleep 30"
screen() { tm capture-pane -p -J -S - 2>/dev/null; }
count() { screen | grep -c -e "$1"; }
# wait_for PATTERN [N]: until the screen shows PATTERN N times (100 s at
# most: a guard against a hang)
wait_for() {
    i=0
    while [ $i -lt 2000 ]; do
        [ "$(count "$1")" -ge "${2:-1}" ] && return 0
        sleep 0.05
        i=$((i + 1))
    done
    return 1
}
now() { date +%s.%N; }

wait_for '> '; ok $? "the REPL starts"
type_line 'm = ttail.case("canonical_ttail", { nspan = 36, nchord = 20, htp_nspan = 72 }) print("LOADED")'
wait_for '^LOADED$'; ok $? "the fine mesh is loaded"
n=0
for delay in 1 3 6; do
    type_line 'r, e = nil; r, e = m:flutter{ method = "uvlm", V = { from = 60, to = 340, step = 10 }, progress = false }'
    sleep "$delay"
    n=$((n + 1))
    t0=$(now)
    tm send-keys C-c
    if wait_for 'interrupted' "$n"; then
        t1=$(now)
        lat=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
        type_line "print('NORESULT$n' .. tostring(r == nil))"
        wait_for "^NORESULT$n"
        [ "$(count "^NORESULT${n}true$")" -ge 1 ]
        ok $? "Ctrl-C $delay s into the run: interrupted, no result (returned in $lat s)"
    else
        ok 1 "Ctrl-C $delay s into the run: interrupted, no result (no 'interrupted' within 100 s)"
    fi
done
type_line 'print(6000 + 7)'
wait_for '^6007$'; ok $? "the REPL still answers afterwards"
tap_done
