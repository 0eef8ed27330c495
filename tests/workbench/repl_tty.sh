# An interactive REPL session on a terminal, driven through tmux: an
# expression printed, a multi-line function defined and called, tab
# completion, Ctrl-C in an endless loop and at the prompt, a command, the
# history file.
. "$top_srcdir/tests/tap.sh"
. "$top_srcdir/tests/tmux.sh"
T=${TTAIL:-./ttail}
tmux_need "REPL on a terminal"
tmux_tmp repl
mkdir "$tmp/home"

tm new-session -d -x 100 -y 50 \
    "env HOME='$tmp/home' TTAIL_PATH='$top_srcdir/cases' TERM=xterm INPUTRC=/dev/null '$T'; echo EXITED \$?; sleep 30"
screen() { tm capture-pane -p -J -S - 2>/dev/null; }
# wait_for PATTERN: poll the screen for up to 10 s.
wait_for() {
    i=0
    while [ $i -lt 100 ]; do
        screen | grep -q -e "$1" && return 0
        sleep 0.1
        i=$((i + 1))
    done
    return 1
}

wait_for '^ttail\[dlm pk\]> '; ok $? "the REPL starts with a prompt on a terminal"

type_line '1000 + 234'
wait_for '^1234$'; ok $? "an expression is printed"

type_line 'function sq(x)'
wait_for '^>> '; ok $? "unfinished input continues on the second prompt"
type_line 'return x * x'
type_line 'end'
type_line 'sq(111)'
wait_for '^12321$'; ok $? "a multi-line function is defined and called"

if grep -q '^#define HAVE_READLINE 1' "$top_builddir/config.h" 2>/dev/null; then
    tm send-keys -l 'ttail.ver'
    tm send-keys Tab
    sleep 0.3
    tm send-keys Enter
    wait_for "^$("$T" -e 'io.write(ttail.version)')\$"; ok $? "ttail.ver<Tab> completes to ttail.version"
    tm send-keys -l 'case canon'
    tm send-keys Tab
    sleep 0.3
    tm send-keys Enter
    wait_for "^ttail.model 'canonical_ttail'"; ok $? "case canon<Tab> completes the case name"
else
    skip "ttail.ver<Tab> completes to ttail.version" "built without readline"
    skip "case canon<Tab> completes the case name" "built without readline"
fi

type_line 'print("spin" .. "ning") while true do end'
wait_for '^spinning$'
tm send-keys C-c
wait_for 'interrupted'; ok $? "Ctrl-C interrupts an endless loop"
screen | grep -q '^stack traceback:'; [ $? -ne 0 ]; ok $? "errors typed at the prompt are one line, no traceback"
type_line '6000 + 7'
wait_for '^6007$'; ok $? "the REPL still answers after Ctrl-C"

# An engine loop in C (the subspace iteration of m:modes, told never to
# converge): only the engine's interrupt flag can stop it.
endless="mm:modes{ n = 4, method = 'subspace', tol = 1e-300, maxiter = 2000000000 }"
if "$T" -e "local mm = ttail.case('canonical_ttail', { fin_elements = 40 })
            mm:modes{ n = 4, method = 'subspace', tol = 1e-300, maxiter = 1 }" >/dev/null 2>&1; then
    type_line "mm = ttail.case('canonical_ttail', { fin_elements = 200 })"
    type_line "print('engine' .. 'loop') $endless"
    wait_for '^engineloop$'
    sleep 0.5
    tm send-keys C-c
    i=0
    while [ "$(screen | grep -c 'interrupted')" -lt 2 ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
    [ $i -lt 100 ]; ok $? "Ctrl-C stops an engine loop in C (TT_CHECK_INTERRUPT)"
    type_line '7000 + 8'
    wait_for '^7008$'; ok $? "the REPL still answers after interrupting the engine"
else
    skip "Ctrl-C stops an engine loop in C (TT_CHECK_INTERRUPT)" "m:modes or the canonical case missing"
    skip "the REPL still answers after interrupting the engine" "m:modes or the canonical case missing"
fi

tm send-keys -l 'discarded_line('
wait_for 'discarded_line($'
tm send-keys C-c
sleep 0.2
type_line '300 + 5'
wait_for '^305$'; ok $? "Ctrl-C at the prompt discards the line"

type_line 'local lv = 1'
wait_for "note: 'lv' is local to this line"; ok $? "a local on a line gets a note"

type_line 'floor on'
wait_for '^ttail\[[a-z_ ]*dlm pk floor\]> '; ok $? "a command changes the toggle shown in the prompt"

type_line 'quit'
wait_for '^EXITED 0$'; ok $? "quit leaves with status 0"
if grep -q '^#define HAVE_READLINE 1' "$top_builddir/config.h" 2>/dev/null; then
    grep -q 'sq(111)' "$tmp/home/.ttail_history"; ok $? "history saved in ~/.ttail_history"
else
    skip "history saved in ~/.ttail_history" "built without readline"
fi
screen | grep -q 'stdin:.*error\|attempt to' && { ok 1 "no unexpected errors"; screen | sed 's/^/# /'; } \
    || ok 0 "no unexpected errors"

tap_done
