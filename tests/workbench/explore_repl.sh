# The explorer opened from the REPL, driven through tmux at 80x24: a beam
# factor changed there and kept on leaving shows in the prompt, in
# r:describe() (the flutter line) and in save, and the saved session
# replayed headless gives the explorer's numbers; the explorer follows a
# resize to 120x40 and back to 80x24 (readline exports no COLUMNS/LINES
# that curses would trust); completion of case names after load and of
# file names after write; help fits the 80x24 screen.
. "$top_srcdir/tests/tap.sh"
. "$top_srcdir/tests/tmux.sh"
T=${TTAIL:-./ttail}
case $T in /*) ;; *) T=$PWD/$T ;; esac
tmux_need "the explorer from the REPL"
tmux_tmp xrepl
mkdir "$tmp/home" "$tmp/work"
: > "$tmp/work/r.f06"

tm new-session -d -x 80 -y 24 -c "$tmp/work" \
    "env -u DISPLAY -u WAYLAND_DISPLAY -u COLUMNS -u LINES HOME='$tmp/home' TTAIL_PATH='$top_srcdir/cases' TERM=xterm INPUTRC=/dev/null '$T'; echo EXITED \$?; sleep 30"
screen() { tm capture-pane -p 2>/dev/null; }
wait_for() {
    i=0
    while [ $i -lt "${2:-300}" ]; do
        screen | grep -q -e "$1" && return 0
        sleep 0.1
        i=$((i + 1))
    done
    return 1
}
idle() {
    i=0
    while [ $i -lt 600 ]; do
        e=$(screen)
        if printf '%s\n' "$e" | grep -q '^ttail explore' && ! printf '%s\n' "$e" | grep -q 'computing' &&
           ! printf '%s\n' "$e" | grep -q '\.\.\.'; then return 0; fi
        sleep 0.1
        i=$((i + 1))
    done
    return 1
}
speeds() { screen | grep 'V_F m/s' | sed 's/.*V_F m\/s//' | tr -s ' ' '\n' | grep -v '^$'; }
widest() { screen | awk '{ if (length($0) > w) w = length($0) } END { print w + 0 }'; }

wait_for '^ttail\[' 100; ok $? "the workbench starts"
# completion: load canon<Tab>, write r.f0<Tab>
tm send-keys -l 'load canon'
tm send-keys Tab
wait_for '^ttail\[dlm pk\]> load canonical_ttail$' 50; ok $? "load canon<Tab> completes canonical_ttail"
tm send-keys -l ' nspan=6 nchord=4 htp_nspan=8'
tm send-keys Enter
wait_for "^ttail.model 'canonical_ttail'"; ok $? "the completed line loads the case"
tm send-keys -l 'write r.f0'
tm send-keys Tab
wait_for '> write r.f06$' 50; ok $? "write r.f0<Tab> completes the file r.f06"
tm send-keys C-u
# help on a cleared 80x24 screen: the head and the last line both visible
tm send-keys C-l
type_line 'help'
wait_for '^Anything else is Lua' 50
screen | grep -q '^Commands (help CMD' && [ "$(widest)" -le 80 ]
ok $? "help fits the 80x24 screen (head and tail visible, widest line $(widest))"

type_line 'speeds 100 300 20'
type_line 'explore'
wait_for '^ttail explore: canonical_ttail'; ok $? "explore opens on the session's model"
idle
for i in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do tm send-keys Down; done
tm send-keys Up Up
wait_for '^>fin stiffness *1 x' 50; ok $? "the fin stiffness factor is a row"
tm send-keys +
wait_for '^>fin stiffness *1.05 x' 50
idle; ok $? "the fin 5 % stiffer: every method's result comes in"
onscreen=$(speeds)
dlm=$(printf '%s\n' "$onscreen" | head -1)
screen | grep -q 'V_F(fin stiffness)'; ok $? "the V_F-against-parameter chart is beside the V-g chart"

# resize: 120x40, then back to 80x24
tm resize-window -x 120 -y 40
i=0
while [ $i -lt 50 ] && [ "$(screen | wc -l)" -ne 40 ]; do sleep 0.1; i=$((i + 1)); done
wait_for '^arrows select/change' 50
idle
title=$(screen | sed -n 1p | awk '{ print length($0) }')
[ "$(screen | sed -n 40p | cut -c1-6)" = arrows ] && [ "$title" -ge 116 ]
ok $? "from the REPL, a resize to 120x40 relayouts (status line on row 40, title $title wide)"
tm resize-window -x 80 -y 24
i=0
while [ $i -lt 50 ] && [ "$(screen | wc -l)" -ne 24 ]; do sleep 0.1; i=$((i + 1)); done
wait_for '^arrows select/change' 50
idle
[ "$(screen | sed -n 24p | cut -c1-6)" = arrows ] && [ "$(widest)" -le 80 ] && [ "$(screen | sed -n 1p | awk '{ print length($0) }')" -le 80 ]
ok $? "back at 80x24 it relayouts again (status line on row 24, widest line $(widest))"
is "$(speeds)" "$onscreen" "the numbers survive the resizes"

# two parameters at once: the fin stiffness as the second axis, rho across
tm send-keys x
wait_for '^second axis: fin stiffness' 50; ok $? "x makes the fin stiffness the second axis"
tm send-keys Up Up Up Up Up
wait_for '^>rho ' 50
wait_for 'V_F dlm: rho across, fin stiffness down' 50; ok $? "the response table replaces the V-g chart"
idle
mid=$(screen | cut -c30- | grep -A3 'V_F dlm: rho across' | sed -n 4p | awk '{ print $3 }')
head=$(screen | cut -c30- | grep -A1 'V_F dlm: rho across' | sed -n 2p | awk '{ print $1, $2, $3 }')
is "$head" "1.175 1.225 1.275" "the table's columns: rho one step down, unchanged, one step up"
is "$mid" "$dlm" "its middle cell is the flutter speed on the screen"
low=$(screen | cut -c30- | grep -A3 'V_F dlm: rho across' | sed -n 3p | awk '{ print $1 }')
is "$low" "1" "its rows: the fin stiffness one step down first (1)"
tm send-keys x Down Down Down Down Down
wait_for '^>fin stiffness *1.05 x' 50
tm send-keys q
wait_for '^keep the edits in the session? y keep, n drop' 50; ok $? "q asks whether to keep the edits"
tm send-keys y
wait_for '^explore: edits kept; m is now canonical_ttail fin.stiffness_scale=1.05$' 50
ok $? "y keeps them: m is the case with the factor"
wait_for '^ttail\[canonical_ttail fin.stiffness_scale=1.05 dlm pk\]>' 50
ok $? "the prompt shows the factor"
type_line 'flutter'
history() { tm capture-pane -p -J -S - 2>/dev/null; }
i=0
while [ $i -lt 300 ] && ! history | grep -q '^flutter: V_F = '; do sleep 0.1; i=$((i + 1)); done
line=$(history | grep '^flutter: V_F = ')
printf '%s\n' "$line" | grep -q 'canonical_ttail fin.stiffness_scale=1.05 htp_nspan=8 nchord=4 nspan=6; dlm pk'
ok $? "r:describe() in the flutter line names the factor"
v=$(printf '%s\n' "$line" | sed 's/^flutter: V_F = \([0-9.]*\) m\/s.*/\1/')
awk -v a="$v" -v b="$dlm" 'BEGIN { d = a - b; exit !(d < 0.006 && d > -0.006) }'
ok $? "the session's flutter speed equals the explorer's ($v and $dlm m/s)"
type_line "save $tmp/s.lua"
wait_for "^save: wrote $tmp/s.lua" 50
grep -q '\["fin.stiffness_scale"\] = 1.05' "$tmp/s.lua"; ok $? "save writes the factor"
# the explorer again, from the kept factor: an edit dropped on leaving
tm send-keys C-l
type_line 'explore'
wait_for '^ttail explore: canonical_ttail' 100
for i in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do tm send-keys Down; done
tm send-keys Up Up
wait_for '^>fin stiffness *1.05 x' 50; ok $? "the explorer starts from the session's factor (1.05)"
tm send-keys +
wait_for '^>fin stiffness *1.1 x' 50
tm send-keys q
wait_for '^keep the edits in the session?' 50
tm send-keys n
wait_for '^explore: edits dropped; the session is as it was$' 50; ok $? "n drops the edits"
wait_for '^ttail\[canonical_ttail fin.stiffness_scale=1.05 dlm pk\]>' 50
ok $? "after n the prompt still shows the session's factor (1.05)"
type_line 'quit'
wait_for '^EXITED 0$' 50; ok $? "quit leaves with status 0"

"$T" -e "run $tmp/s.lua" -e 'for _, e in ipairs(ttail.methods) do
  local r = m:flutter{ method = e.name } print(r.speed and ("%.2f"):format(r.speed) or "stable") end' \
  > "$tmp/replay" 2>&1
is "$(cat "$tmp/replay")" "$onscreen" "the saved session replayed headless gives the explorer's numbers"

tap_done
