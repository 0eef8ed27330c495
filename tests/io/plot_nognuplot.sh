#!/bin/sh
# ttail without gnuplot: GNUPLOT pointing nowhere gives a clear error,
# never a crash or a hang, and a script that catches it carries on.
TTAIL=${TTAIL:-./ttail}
n=0
fail=0
ok() { n=$((n + 1)); if [ "$1" = 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; fail=1; fi; }
diag() { printf '%s\n' "$1" | sed 's/^/# /'; }
run() {
    if command -v timeout >/dev/null 2>&1; then timeout 20 "$@"; else "$@"; fi
}
tmp=${TMPDIR:-/tmp}/ttail-plot-$$
trap 'rm -f "$tmp".*' EXIT

GNUPLOT=/nonexistent/gnuplot run "$TTAIL" -e '
local ok, err = pcall(ttail.plot, { series = { { y = { 1, 2, 3 } } } })
print(ok, err)
print("alive")' >"$tmp.out" 2>"$tmp.err"
st=$?
ok $([ $st = 0 ] && echo 0 || echo 1) "caught error: ttail exits 0 (status $st)"
grep -q 'ttail.plot: gnuplot not found: install gnuplot or set GNUPLOT' "$tmp.out"
ok $? "the message says gnuplot is missing and how to fix it"
grep -q '^alive$' "$tmp.out"
ok $? "the script carries on after the error"
[ -s "$tmp.out" ] || diag "$(cat "$tmp.err")"

GNUPLOT=/nonexistent/gnuplot run "$TTAIL" -e 'ttail.plot{ series = { { y = { 1, 2 } } } }' >"$tmp.out" 2>"$tmp.err"
st=$?
ok $([ $st = 1 ] && echo 0 || echo 1) "uncaught error: exit status 1 (got $st), no crash"
grep -q '^ttail: (command line):1: ttail.plot: gnuplot not found' "$tmp.err"
ok $? "uncaught error: reported with the line of the call"
diag "$(head -1 "$tmp.err")"

# A window asked for without a display falls back to text.
if GNUPLOT=${GNUPLOT:-gnuplot} "$TTAIL" -e 'os.exit(ttail.gnuplot() and 0 or 1)' 2>/dev/null; then
    GNUPLOT=${GNUPLOT:-gnuplot} run env -u DISPLAY -u WAYLAND_DISPLAY "$TTAIL" -e '
local s = ttail.plot{ term = "window", print = false, title = "fallback", series = { { y = { 1, 2, 3 } } } }
io.write(type(s), "\n", s, "\n")' >"$tmp.out" 2>"$tmp.err"
    head -1 "$tmp.out" | grep -q '^string$' && grep -q fallback "$tmp.out"
    ok $? "term = window without a display gives dumb text"
    [ -s "$tmp.err" ] && diag "$(cat "$tmp.err")"
else
    n=$((n + 1)); echo "ok $n - term = window without a display gives dumb text # SKIP gnuplot not installed"
fi

echo "1..$n"
exit $fail
