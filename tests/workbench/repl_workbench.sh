# The workbench on a terminal, driven through tmux: load the canonical
# case (a coarse mesh), set incidence 3, compare the methods, sweep the
# incidence, open the explorer, change the incidence and the floor there,
# save its settings, quit it, save the session, quit; then replay both
# saved scripts headless and check that the numbers equal those on the
# screen.
. "$top_srcdir/tests/tap.sh"
. "$top_srcdir/tests/tmux.sh"
T=${TTAIL:-./ttail}
tmux_need "the workbench on a terminal"
tmux_tmp bench
mkdir "$tmp/home"

tm new-session -d -x 220 -y 80 \
    "env HOME='$tmp/home' TTAIL_PATH='$top_srcdir/cases' TERM=xterm INPUTRC=/dev/null '$T'; echo EXITED \$?; sleep 30"
screen() { tm capture-pane -p -J -S - 2>/dev/null; }
# wait_for PATTERN [TENTHS]: poll the screen (default 30 s).
wait_for() {
    i=0
    while [ $i -lt "${2:-300}" ]; do
        screen | grep -q -e "$1" && return 0
        sleep 0.1
        i=$((i + 1))
    done
    return 1
}

wait_for '^ttail\[' 100; ok $? "the workbench starts"
type_line 'load canonical_ttail nspan=4 nchord=3 htp_nspan=8'
wait_for "^ttail.model 'canonical_ttail'"; ok $? "load prints the model and runs nothing"
wait_for '^ttail\[canonical_ttail dlm pk\]> '; ok $? "the prompt shows the case"
type_line 'incidence 3'
wait_for '^ttail\[canonical_ttail dlm pk inc=3\]> '; ok $? "the prompt shows the incidence"
type_line 'compare'
wait_for '^  uvlm '; ok $? "compare shows every method"
type_line 'sweep incidence -9 9 3'
wait_for '^           9 '; ok $? "sweep shows its table"
# the explorer, opened on the session: incidence up a step, floor on, saved
escreen() { tm capture-pane -p 2>/dev/null; }
idle() {
    i=0
    while [ $i -lt 600 ]; do
        e=$(escreen)
        if printf '%s\n' "$e" | grep -q '^ttail explore' && ! printf '%s\n' "$e" | grep -q 'computing' &&
           ! printf '%s\n' "$e" | grep -q '\.\.\.'; then return 0; fi
        sleep 0.1
        i=$((i + 1))
    done
    return 1
}
speeds() { escreen | grep 'V_F m/s' | sed 's/.*V_F m\/s//' | tr -s ' ' '\n' | grep -v '^$'; }
type_line 'explore'
wait_for '^ttail explore: canonical_ttail'; ok $? "explore opens the explorer on the session's model"
idle
escreen | grep -q '^>incidence *3 deg'; ok $? "the explorer starts from the session's incidence"
tm send-keys Right
wait_for '^>incidence *3.5 deg' 50
tm send-keys Down Down Space
wait_for '^>floor *on' 50; ok $? "incidence and floor changed in the explorer"
idle; ok $? "every method's result comes in"
onscreen=$(speeds)
is "$(printf '%s\n' "$onscreen" | grep -c '^[0-9][0-9.]*$')" 4 "the explorer shows a flutter speed for each of the 4 methods"
tm send-keys s
wait_for '^save to' 50
tm send-keys -l "$tmp/explore.lua"
tm send-keys Enter
wait_for "saved $tmp/explore.lua" 50; ok $? "s saves the explorer's settings"
tm send-keys q
wait_for '^keep the edits in the session?' 50
tm send-keys y
wait_for '^ttail\[canonical_ttail ' 100; ok $? "q, y (keep the edits) returns to the workbench"
"$T" "$tmp/explore.lua" > "$tmp/explore.out" 2>&1
ok $? "the explorer's saved script runs headless"
got=$(sed 's/.*V_F \([0-9.]*\) m\/s.*/\1/; s/.*: stable$/stable/' "$tmp/explore.out")
is "$got" "$onscreen" "the explorer's replayed numbers equal those on its screen"
type_line 'incidence 3'
type_line 'floor off'

type_line 'hlep'
wait_for "^ttail: no command 'hlep'; did you mean 'help'?"; ok $? "hlep: one line with a suggestion"
type_line "save $tmp/session.lua"
wait_for "^save: wrote $tmp/session.lua"; ok $? "save writes the session"
type_line 'quit'
wait_for '^EXITED 0$'; ok $? "quit leaves with status 0"

# The rows as shown: compare's method rows and the sweep's table.
screen > "$tmp/screen.txt"
rows() { grep -E '^  (dlm|aim|csir|uvlm) |^ +-?[0-9]+ +[0-9.]+ +[0-9.]+ +[0-9]+$' "$1"; }
rows "$tmp/screen.txt" > "$tmp/screen.rows"
n=$(wc -l < "$tmp/screen.rows")
is "$n" 11 "the screen has 4 compare rows and 7 sweep rows"

"$T" -e "run $tmp/session.lua" -e compare -e 'sweep incidence -9 9 3' > "$tmp/replay.txt" 2>&1
ok $? "the saved session replays headless"
rows "$tmp/replay.txt" > "$tmp/replay.rows"
cmp -s "$tmp/screen.rows" "$tmp/replay.rows"; ok $? "the replayed numbers equal those on the screen"
[ $? -eq 0 ] || diff "$tmp/screen.rows" "$tmp/replay.rows" | sed 's/^/# /'
grep -q '^  aim    pk .* htp=3deg' "$tmp/replay.rows"; ok $? "the replay ran at incidence 3"

tap_done
