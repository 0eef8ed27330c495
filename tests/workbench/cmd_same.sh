# Commands outside the REPL: the same command file gives the same output
# piped, with -e, and through ttail.command from a script; errors stop the
# run with one line and exit 1. Headless, on a coarse mesh.
. "$top_srcdir/tests/tap.sh"
T=${TTAIL:-./ttail}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ttail-cmd.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
export TTAIL_PATH="$top_srcdir/cases"

cat > "$tmp/session.cmd" <<'EOF'
-- a session: commands and Lua lines mixed
load canonical_ttail nspan=4 nchord=3 htp_nspan=8
floor on
incidence 3
aoa 1
speeds 100 300 20
local n = 0
for _, c in ipairs({ "dlm", "aim" }) do
  n = n + 1
end
print("lua lines ran", n)
method aim
flutter
compare
sweep incidence -3 3 3
options
EOF

piped=$("$T" < "$tmp/session.cmd" 2>&1); rc=$?
is "$rc" 0 "the command file runs piped"
like "$piped" "^flutter: V_F = [0-9.]* m/s" "flutter prints its summary line"
like "$piped" "^  aim    pk  *[0-9.]*  *[0-9.]*  *1 " "compare has the aim row"
like "$piped" "^  *-3  *[0-9.]*  *[0-9.]*  *1\$" "sweep has its table"
like "$piped" "^lua lines ran	2\$" "a multi-line Lua chunk between commands keeps its locals"
like "$piped" "^floor on\$" "floor on works piped (no 'syntax error near on')"

e=$("$T" -e "$(cat "$tmp/session.cmd")" 2>&1); rc=$?
is "$rc" 0 "the command file runs with -e"
is "$e" "$piped" "-e gives the same output as piped input"

cat > "$tmp/script.lua" <<EOF
local f = assert(io.open("$tmp/session.cmd"))
local text = f:read("a")
f:close()
ttail.command(text)
EOF
s=$("$T" "$tmp/script.lua" 2>&1); rc=$?
is "$rc" 0 "the command file runs through ttail.command"
is "$s" "$piped" "ttail.command gives the same output as piped input"

# line by line through -e and ttail.command give the same as well
args=
while IFS= read -r line; do
    case $line in load*|floor*|incidence*|flutter) args="$args
$line";;
    esac
done < "$tmp/session.cmd"
one=$(printf '%s\n' "$args" | "$T" 2>&1)
many=$("$T" -e 'load canonical_ttail nspan=4 nchord=3 htp_nspan=8' -e 'floor on' -e 'incidence 3' -e 'flutter' 2>&1)
is "$many" "$one" "one command per -e is the same as the lines piped"

out=$(printf '#!/usr/bin/env ttail\nprint(2)\nfloor on\n' | "$T" 2>&1); rc=$?
is "$rc:$out" "$(printf '0:2\nfloor on')" "a #! first line is skipped, as lua does"

# errors: one line, exit 1, the run stops there
out=$(printf 'floor yes\nprint("not reached")\n' | "$T" 2>&1); rc=$?
is "$rc:$out" "1:ttail: floor: expected on or off (got 'yes')" "a bad command stops a piped run with one line"
out=$("$T" -e 'hlep' 2>&1); rc=$?
is "$rc:$out" "1:ttail: no command 'hlep'; did you mean 'help'? (help lists them)" "hlep suggests help"
out=$("$T" -e 'load nosuch' 2>&1); rc=$?
like "$rc:$out" "^1:ttail: load: no case 'nosuch' (available: [a-z_, ]*canonical_ttail" "load nosuch lists the cases"
out=$("$T" -e 'load demo' 2>&1); rc=$?
like "$rc:$out" "^1:ttail: load: 'demo' is a study, not a case: it runs analyses (run .*cases/demo.lua runs it)" \
    "load demo: a study is refused, run points to it"
out=$("$T" -e 'ttail.command("incidence fin 3")' 2>&1); rc=$?
like "$rc:$out" "^1:ttail: incidence: no model loaded" "ttail.command raises the command's error"
out=$("$T" -e 'load canonical_ttail nspan=4 nchord=3 htp_nspan=8' -e 'incidence fin 3' 2>&1 | tail -n 1)
is "$out" "ttail: incidence: no surface 'fin' with a pivot (surfaces with a pivot: htp)" \
    "a surface without a pivot: the choices listed"
out=$("$T" -e 'load canonical_ttail nspan=4 nchord=3 htp_nspan=8' -e 'sweep nosuch 1 2 1' 2>&1 | tail -n 1)
like "$out" "^ttail: sweep: unknown parameter 'nosuch' (choices: incidence, aoa, mach, rho, altitude, [a-z_, ]*nspan" \
    "sweep: an unknown parameter lists the choices"
out=$("$T" -e 'method vlm' 2>&1)
is "$out" "ttail: method: expected dlm, aim, csir, uvlm (got 'vlm')" "an unknown method lists the methods"
out=$(echo 'print(1 +)' | "$T" 2>&1); rc=$?
like "$rc:$out" "^1:ttail: stdin:1: unexpected symbol" "a Lua syntax error names the line"

# the per-surface incidence and the session it leaves
out=$("$T" -e 'load canonical_ttail nspan=4 nchord=3 htp_nspan=8' -e 'incidence htp 2' \
    -e 'print(ttail.options.incidence.htp)' 2>&1 | tail -n 2 | tr '\n' ' ')
is "$out" "incidence htp 2 deg 2 " "incidence SURFACE DEG sets that surface"
out=$("$T" -e 'altitude 3000' -e 'print(ttail.options.rho, ttail.options.altitude)' 2>&1 | tail -n 1)
is "$out" "nil	3000" "altitude clears rho"

# write and save
out=$("$T" -e 'load canonical_ttail nspan=4 nchord=3 htp_nspan=8' -e 'speeds 100 300 20' -e flutter \
    -e "write $tmp/r.f06" -e "write $tmp/r.csv" -e "save $tmp/s.lua" 2>&1 | tail -n 3)
is "$out" "$(printf 'write: wrote %s\nwrite: wrote %s\nsave: wrote %s' "$tmp/r.f06" "$tmp/r.csv" "$tmp/s.lua")" \
    "write FILE.f06, FILE.csv and save FILE"
grep -q '^# case=canonical_ttail htp_nspan=8 nchord=3 nspan=4$' "$tmp/r.csv"; ok $? "the CSV names the case"
grep -q 'FLUTTER  SUMMARY' "$tmp/r.f06"; ok $? "the f06 has its summary"
a=$("$T" -e "run $tmp/s.lua" -e flutter 2>&1 | grep '^flutter: V_F')
b=$("$T" -e 'load canonical_ttail nspan=4 nchord=3 htp_nspan=8' -e 'speeds 100 300 20' -e flutter 2>&1 | grep '^flutter: V_F')
is "$a" "$b" "the saved session replays to the same flutter point"

err=$("$T" -e 'load canonical_ttail nspan=4 nchord=3 htp_nspan=8' -e 'speeds 100 300 50' -e compare \
    -e 'sweep aoa 0 1 1' 2>&1 >/dev/null)
is "$err" "" "no progress when stderr is not a terminal"
out=$("$T" -e 'load canonical_ttail nspan=4 nchord=3 htp_nspan=8' -e "write $tmp/m.bdf" 2>&1 | tail -n 1)
is "$out" "write: wrote $tmp/m.bdf" "write FILE.bdf writes the model"
out=$("$T" -e "m = ttail.read_bdf('$tmp/m.bdf')" -e 'print(m)' 2>&1)
like "$out" "^ttail.model" "the .bdf reads back"
out=$("$T" -e 'write x.txt' 2>&1)
is "$out" "ttail: write: FILE must end in .f06, .csv or .bdf (got 'x.txt')" "write: an unknown extension"

# modes, gaf, nmodes, plot
out=$("$T" -e 'load canonical_ttail nspan=4 nchord=3 htp_nspan=8' -e 'modes 3' 2>&1 | sed -n '2,5p')
like "$out" "^    1  *1.635" "modes N prints the modes (fin torsion 1.635 Hz)"
out=$("$T" -e 'load canonical_ttail nspan=4 nchord=3 htp_nspan=8' -e 'nmodes 3' -e 'gaf 0.1' 2>&1)
is "$(printf '%s\n' "$out" | sed -n '3p')" "Q(k = 0.1), canonical_ttail, method dlm, 3 modes (kept in Q)" \
    "gaf K with the session's nmodes: a labelled table"
want=$("$T" -e 'm = ttail.case("canonical_ttail", { nspan = 4, nchord = 3, htp_nspan = 8 })
  local q = m:gaf { k = 0.1, nmodes = 3 } local a, b = q:get(2, 3) print(("%.4e %.4e"):format(a, b))')
got=$(printf '%s\n' "$out" | awk '/^  2   Re/ { re = $5 } /^  2   Re/ { getline; im = $4 } END { print re, im }')
is "$got" "$want" "gaf: row 2, column 3 is Q[2][3] (Re on one line, Im below)"
printf '%s\n' "$out" | grep -q '^  mode 1: [0-9.]* Hz, fin torsion$'; ok $? "gaf names the modes"
w=$(printf '%s\n' "$out" | tail -n +2 | awk '{ if (length($0) > w) w = length($0) } END { print w + 0 }')
[ "$w" -le 80 ]; ok $? "gaf fits 80 columns off a terminal (widest line $w)"
out=$("$T" -e 'nmodes 2.5' 2>&1); is "$out" "ttail: nmodes: N must be a whole number (got '2.5')" "nmodes checks N"
out=$("$T" -e 'junction exact' -e 'junction default' 2>&1 | tr '\n' '|')
is "$out" "junction exact (no effect on method dlm: uvlm only)|junction default (the method's own)|" \
    "junction sets and clears; the method that ignores it is named"
out=$("$T" -e 'plot' 2>&1); is "$out" "ttail: plot: no flutter result yet (run flutter first)" "plot before flutter"
if [ -n "$GNUPLOT" ] && [ "$GNUPLOT" != no ] && command -v "$GNUPLOT" >/dev/null 2>&1; then
    "$T" -e 'load canonical_ttail nspan=4 nchord=3 htp_nspan=8' -e 'speeds 100 300 50' -e flutter \
        -e "plot vg $tmp/vg.png" -e 'sweep aoa 0 2 2' -e "plot sweep $tmp/sw.png" >/dev/null 2>&1
    [ "$(head -c 4 "$tmp/vg.png" | tail -c 3)" = PNG ] && [ "$(head -c 4 "$tmp/sw.png" | tail -c 3)" = PNG ]
    ok $? "plot vg FILE and plot sweep FILE write PNGs"
else
    skip "plot vg FILE and plot sweep FILE write PNGs" "gnuplot not installed"
fi

tap_done
