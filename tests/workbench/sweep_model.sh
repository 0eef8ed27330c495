# Sweeps over model parameters from the command line: a beam-property
# scale of ttail.scales (the canonical T-tail with csir, the issue's
# example: three rows, each equal to the case loaded with that factor), a
# case option the case was not loaded with, the lumped masses; the
# unknown ones refused with the choices; the sweep plot titled by what
# was swept with the frequency on the right-hand axis.
. "$top_srcdir/tests/tap.sh"
T=${TTAIL:-./ttail}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ttail-sweep.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
export TTAIL_PATH="$top_srcdir/cases"

"$T" -e 'load canonical_ttail' -e 'method csir' -e 'sweep fin.GJ_scale 0.8 1.2 0.2' > "$tmp/out" 2>&1
ok $? "sweep fin.GJ_scale 0.8 1.2 0.2 runs on the canonical case with csir"
rows=$(grep -E '^ +(0\.8|1|1\.2) +[0-9.]+ +[0-9.]+ +[0-9]+$' "$tmp/out")
is "$(printf '%s\n' "$rows" | grep -c .)" 3 "it prints three rows"
sed 's/^/# /' "$tmp/out"
grep -q '^sweep fin.GJ_scale from 0.8 to 1.2 step 0.2: canonical_ttail fin.GJ_scale swept; csir pk' "$tmp/out"
ok $? "the header names the swept scale and the method"
# each row equals the case loaded with that factor (the same model, the same run)
want=$("$T" -e 'for _, f in ipairs { 0.8, 1, 1.2 } do
  local m = ttail.case("canonical_ttail", { ["fin.GJ_scale"] = f })
  local r = m:flutter { method = "csir" }
  print(("%.5g"):format(r.speed)) end')
got=$(printf '%s\n' "$rows" | awk '{ print $2 }')
is "$got" "$want" "each row's V_F equals the case loaded with fin.GJ_scale at that value"
# a stiffer fin changes the flutter speed by more than the solver's tolerance
printf '%s\n' "$got" | awk 'NR == 1 { a = $1 } NR == 3 { b = $1 } END { d = a - b; exit !(d > 1 || d < -1) }'
ok $? "the fin's torsional stiffness moves V_F ($(printf '%s' "$got" | tr '\n' ' ')m/s)"

out=$("$T" -e 'load canonical_ttail nchord=2 htp_nspan=4' -e 'sweep nspan 4 8 4' 2>&1)
printf '%s\n' "$out" | grep -qE '^ +8 +[0-9.]+ +[0-9.]+ +[0-9]+$'
ok $? "sweep nspan on a case loaded without nspan"
out=$("$T" -e 'load canonical_ttail nspan=4 nchord=2 htp_nspan=4' -e 'sweep masses_scale 0.9 1.1 0.2' 2>&1)
printf '%s\n' "$out" | grep -qE '^ +1\.1 +[0-9.]+ +[0-9.]+ +[0-9]+$'
ok $? "sweep masses_scale (the lumped masses)"
out=$("$T" -e 'load canonical_ttail nspan=4 nchord=2' -e 'sweep tail.GJ_scale 1 2 1' 2>&1)
is "$out" "$(printf '%s\n' "ttail.model 'canonical_ttail' (13 nodes, 1 beam, 1 mass, 36 DOF; 2 surfaces, 56 boxes; bref 1.0 m)" \
  "ttail: sweep: tail.GJ_scale = 1: canonical_ttail: tail.GJ_scale: no beam 'tail' in the model")" \
  "a scale of a beam the model does not have"
out=$("$T" -e 'load canonical_ttail nspan=4 nchord=2' -e 'sweep GJ 1 2 1' 2>&1 | tail -n 1)
is "$out" "ttail: sweep: unknown parameter 'GJ' (choices: incidence, aoa, mach, rho, altitude, fin_elements, htp, htp_nspan, htp_yaw, nchord, nspan, or a scale [BEAM.]PROP_scale)" \
  "an unknown parameter: the choices, the case's options among them"
out=$("$T" -e 'sweep fin.GJ_scale 1 2 1' 2>&1)
is "$out" "ttail: sweep: no model loaded (load CASE first; e.g. load canonical_ttail)" "no case loaded"

if [ -n "$GNUPLOT" ] && [ "$GNUPLOT" != no ] && command -v "$GNUPLOT" >/dev/null 2>&1; then
    "$T" -e 'load canonical_ttail nspan=4 nchord=2 htp_nspan=4' -e 'sweep fin.GJ_scale 0.8 1.2 0.2' \
        -e "sw_text = require('ttail.commands').plot_sweep(sw, '$tmp/sw.txt')" > /dev/null 2>&1
    ok $? "plot sweep to a text file"
    grep -q 'flutter speed and frequency against fin.GJ_scale, 0.8 to 1.2' "$tmp/sw.txt"
    ok $? "the sweep plot is titled by what was swept"
    grep -q 'fin.GJ_scale \[factor on the case' "$tmp/sw.txt"; ok $? "its x axis says what the parameter is"
    grep -q 'f_F \[Hz\] (right axis)' "$tmp/sw.txt"; ok $? "the frequency is on the right-hand axis"
else
    skip "the sweep plot" "gnuplot not installed"
fi
tap_done
