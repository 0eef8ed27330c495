# The explorer (ttail.explore, ttail.curses) driven through tmux on a
# coarse canonical T-tail: the numbers on the screen equal m:flutter with
# the same settings, before and after changing incidence and floor and
# typing a density; the change row; the sensitivity of the floor; the help
# page; a resize; the saved script replayed headless gives the screen's
# numbers; q keeps the settings in ttail.options; a key during a long run
# is answered at once. Without a terminal the explorer refuses to start.
. "$top_srcdir/tests/tap.sh"
. "$top_srcdir/tests/tmux.sh"
T=${TTAIL:-./ttail}
diag() { printf "%s\n" "$1" | sed "s/^/# /"; }
tmux_tmp explore

MESH='{ nspan = 6, nchord = 4, htp_nspan = 8 }'
VR='{ from = 100, to = 300, step = 20 }'

"$T" -e "m = ttail.case('canonical_ttail', $MESH) require('ttail.explore').run()" \
    </dev/null >"$tmp/out" 2>"$tmp/err"
st=$?
[ $st = 1 ] && grep -q 'explore: needs a terminal' "$tmp/err"
ok $? "without a terminal: 'explore: needs a terminal', status 1 (got $st)"

tmux_need "the explorer on a terminal"

cat >"$tmp/session.lua" <<EOF
m = ttail.case('canonical_ttail', $MESH)
ttail.options.incidence, ttail.options.floor = 0, false
require('ttail.explore').run { case_opts = $MESH, V = $VR, rho = 1.225,
  save = '$tmp/saved.lua', plot_output = '$tmp/vg.png' }
print(('BACK incidence=%s floor=%s rho=%s'):format(tostring(ttail.options.incidence),
  tostring(ttail.options.floor), tostring(ttail.options.rho)))
EOF
tm new-session -d -x 80 -y 24 \
    "env -u DISPLAY -u WAYLAND_DISPLAY TTAIL_PATH='$top_srcdir/cases' TERM=xterm '$T' '$tmp/session.lua' 2>'$tmp/stderr'; echo EXITED \$?; sleep 30"
screen() { tm capture-pane -p 2>/dev/null; }
# wait_for PATTERN [SECONDS]: poll the screen. The waits guard against a
# hang only: 10x or more of the time on an idle machine.
wait_for() {
    i=0
    n=$(( ${2:-200} * 10 ))
    while [ $i -lt $n ]; do
        screen | grep -q -e "$1" && return 0
        sleep 0.1
        i=$((i + 1))
    done
    return 1
}
# idle: every result in (no "computing" in the title, no "..." left).
idle() {
    i=0
    while [ $i -lt 3000 ]; do
        s=$(screen)
        if printf '%s\n' "$s" | grep -q '^ttail explore' && ! printf '%s\n' "$s" | grep -q 'computing' &&
           ! printf '%s\n' "$s" | grep -q '\.\.\.'; then return 0; fi
        sleep 0.1
        i=$((i + 1))
    done
    return 1
}
# The speeds of the V_F row, one per line.
speeds() { screen | grep 'V_F m/s' | sed 's/.*V_F m\/s//' | tr -s ' ' '\n' | grep -v '^$'; }
# What m:flutter says for the same settings, in the panel's words.
headless() {
    "$T" -e "local E = require('ttail.explore')
      local m = ${4:-ttail.case('canonical_ttail', $MESH)}
      for _, e in ipairs(ttail.methods) do
        local s = { incidence = $1, aoa = 0, floor = $2, quadratic = true, chordwise = true,
          solver = 'pk', rho = $3, V = $VR, scale = {}, masses = 1 }
        local r = m:flutter(E.flutter_opts(s, e.name))
        print(r.speed and ('%.2f'):format(r.speed) or 'stable')
      end"
}

wait_for '^ttail explore: canonical_ttail'; ok $? "the explorer starts"
idle; ok $? "every method's result comes in"
screen | grep -q 'dlm *aim *csir *uvlm'; ok $? "the result panel has the methods side by side"
got=$(speeds); want=$(headless 0 false 1.225)
is "$got" "$want" "incidence 0: the screen's V_F equal m:flutter's"
maxw=$(screen | awk '{ if (length($0) > w) w = length($0) } END { print w + 0 }')
[ "$maxw" -le 80 ] && screen | grep -q '^arrows select/change'
ok $? "80x24: the screen fits, status line at the bottom (widest line $maxw)"
screen | grep -q 'V-g dlm pk  - g = 0  X [0-9]' && screen | grep -q 'V_F(incidence) dlm'
ok $? "the V-g chart shows the flutter marker and the g = 0 legend, the V_F curve beside it"
before=$(speeds | head -1)

tm send-keys Right
wait_for '^>incidence *0.5 deg' 50; ok $? "right arrow steps the incidence to 0.5 deg"
idle
got=$(speeds); want=$(headless 0.5 false 1.225)
is "$got" "$want" "incidence 0.5: the screen's V_F equal m:flutter's"
after=$(speeds | head -1)
chg=$(screen | grep '^ *change\|  change' | sed 's/.*change//' | awk '{ print $1 }')
exp=$(awk -v a="$after" -v b="$before" 'BEGIN { printf "%+.2f", a - b }')
is "$chg" "$exp" "the change row gives the difference from the previous setting"

tm send-keys Down Down Space
wait_for '^>floor *on' 50; ok $? "space turns the floor on"
idle
got=$(speeds); want=$(headless 0.5 true 1.225)
is "$got" "$want" "floor on: the screen's V_F equal m:flutter's"
off=$(headless 0.5 false 1.225 | head -1); on=$(speeds | head -1)
dv=$(screen | grep 'dV off' | sed 's/.*dV off//' | awk '{ print $1 }')
exp=$(awk -v a="$off" -v b="$on" 'BEGIN { printf "%+.2f", a - b }')
is "$dv" "$exp" "sensitivity line: dV if the floor were off"

# Type a density: rho is four rows below floor.
tm send-keys Down Down Down Down Down
wait_for '^>rho' 50
tm send-keys e
wait_for '^rho = _' 50; ok $? "e opens the value prompt"
tm send-keys -l '1.1'
tm send-keys Enter
wait_for '^>rho *1.1 kg/m3' 50; ok $? "a typed value is set"
idle
got=$(speeds); want=$(headless 0.5 true 1.1)
is "$got" "$want" "rho 1.1: the screen's V_F equal m:flutter's"
screen | grep -q 'dV/dp' && screen | grep -q 'm/s per kg/m3'
ok $? "sensitivity line dV/dp of the density"
onscreen=$(speeds)

# A beam factor: the case rebuilt with the fin 5 % stiffer.
# Down past the end stays on the last row (the lumped masses).
for i in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do tm send-keys Down; done
tm send-keys Up Up
wait_for '^>fin stiffness *1 x' 50; ok $? "the beam factors are in the panel"
tm send-keys +
wait_for '^>fin stiffness *1.05 x' 50; ok $? "+ steps the fin stiffness factor to 1.05"
idle
got=$(speeds)
want=$(headless 0.5 true 1.1 "ttail.case('canonical_ttail', { nspan = 6, nchord = 4, htp_nspan = 8, ['fin.stiffness_scale'] = 1.05 })")
is "$got" "$want" "fin stiffness x1.05: the screen's V_F equal m:flutter's on the rebuilt case"
stiff1=$(printf '%s\n' "$onscreen" | head -1); stiff2=$(printf '%s\n' "$got" | head -1)
awk -v a="$stiff1" -v b="$stiff2" 'BEGIN { exit !(b > a) }'
ok $? "a stiffer fin flutters later ($stiff1 -> $stiff2 m/s)"
onscreen=$got

# A failing run: the speed range upside down, then back.
for i in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do tm send-keys Up; done
tm send-keys Down Down Down Down Down Down Down Down Down
wait_for '^>V to' 50
tm send-keys e
tm send-keys -l 50
tm send-keys Enter
idle
screen | grep 'V_F m/s' | grep -q 'error' && screen | tail -1 | grep -q '^dlm: '
ok $? "a failing run shows error in the panel and its message in the status line"
diag "$(screen | tail -1)"
tm send-keys e
tm send-keys -l 300
tm send-keys Enter
wait_for '^>V to *300 m/s' 50
idle
is "$(speeds)" "$onscreen" "back to the earlier setting: its results again"

tm send-keys '?'
wait_for 'ttail explore: keys' 50; ok $? "? shows the help"
tm send-keys x
wait_for 'V_F m/s' 50; ok $? "any key closes the help"

tm resize-window -x 100 -y 32
i=0
while [ $i -lt 500 ] && [ "$(screen | wc -l)" -ne 32 ]; do sleep 0.1; i=$((i + 1)); done
wait_for '^arrows select/change' 50
idle
r=$(screen | sed -n 1p | awk '{ print length($0) }')
[ "$(screen | sed -n 32p | cut -c1-6)" = arrows ] && [ "$r" -ge 96 ]
ok $? "after a resize to 100x32 the screen is redrawn to the new size"
is "$(speeds)" "$onscreen" "after the resize the numbers are unchanged"
tm resize-window -x 80 -y 24
wait_for '^arrows select/change' 50
idle
screen | grep -q 'V_F m/s'; ok $? "back at 80x24 the result panel is there"

tm send-keys p
if wait_for "plot written to $tmp/vg.png" 200; then
    sig=$(head -c 4 "$tmp/vg.png" | od -An -c | tr -d ' ')
    is "$sig" '211PNG' "p writes the V-g of the selected method to a PNG (no display)"
elif screen | grep -q 'plot: .*gnuplot'; then
    skip "p writes the V-g of the selected method to a PNG (no display)" "gnuplot not installed"
else
    ok 1 "p writes the V-g of the selected method to a PNG (no display)"
    diag "$(screen | tail -1)"
fi

tm send-keys s
wait_for '^save to' 50; ok $? "s asks where to save"
tm send-keys Enter
wait_for "saved $tmp/saved.lua" 50; ok $? "the settings are saved"
"$T" "$tmp/saved.lua" >"$tmp/replay" 2>"$tmp/replay.err"
ok $? "the saved script runs headless"
got=$(sed 's/.*V_F \([0-9.]*\) m\/s.*/\1/; s/.*: stable$/stable/' "$tmp/replay")
is "$got" "$onscreen" "the replayed numbers equal those on the screen"
[ -s "$tmp/replay.err" ] && diag "$(cat "$tmp/replay.err")"

tm send-keys u
wait_for '^>V to *50 m/s' 50; ok $? "u undoes the last change (V to back to 50)"
tm send-keys u
wait_for '^>V to *300 m/s' 50; ok $? "u again undoes the change before (V to 300)"
tm send-keys q
wait_for '^keep the edits in the session? y keep, n drop' 50; ok $? "q with edits asks whether to keep them"
tm send-keys y
wait_for '^EXITED 0$' 100; ok $? "y leaves the explorer and the script carries on"
screen | grep -q '^BACK incidence=0.5 floor=true rho=1.1$'
ok $? "q keeps the settings in ttail.options"
screen | grep -q '^explore: edits kept; m is now canonical_ttail fin.stiffness_scale=1.05$'
ok $? "y leaves the rebuilt model in m and names its factor"
grep -q '^local m = ttail.case("canonical_ttail", { \["fin.stiffness_scale"\] = 1.05, htp_nspan = 8, nchord = 4, nspan = 6 })$' "$tmp/saved.lua"
ok $? "the saved script rebuilds the case with the factors as case options"
[ -s "$tmp/stderr" ] && diag "$(cat "$tmp/stderr")"

# A long run (fine mesh): a key is answered at once, the run cancelled.
cat >"$tmp/long.lua" <<EOF
m = ttail.case('canonical_ttail', { nspan = 20, nchord = 12, htp_nspan = 40 })
require('ttail.explore').run { methods = { 'aim', 'csir', 'dlm' }, V = { from = 100, to = 300, step = 5 },
  rho = 1.225 }
print('LEFT')
EOF
tm kill-session 2>/dev/null
tm new-session -d -x 80 -y 24 \
    "env TTAIL_PATH='$top_srcdir/cases' TERM=xterm '$T' '$tmp/long.lua'; echo EXITED \$?; sleep 30"
wait_for 'computing aim' 300; ok $? "a long run shows the busy mark"
sleep 0.5
# Answered at once: before the run would have finished, whatever the
# machine's load. The key cancels the run and the explorer starts it again,
# so when the cursor has moved aim's run is still the one computing: had
# the key waited for the run, aim's result would be in and csir computing.
tm send-keys Down
wait_for '^>aoa' 300
s=$(screen)
printf '%s\n' "$s" | grep -q '^>aoa' && printf '%s\n' "$s" | grep -q 'computing aim'
ok $? "a key during the run is answered before the run ends (aim still computing)"
tm send-keys q
wait_for '^LEFT$' 300; ok $? "q during a run leaves before the run ends"

tap_done
