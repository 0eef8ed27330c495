# The program's command line: exit statuses, error format, stdin, -e, -i,
# Ctrl-C in a script. Headless.
. "$top_srcdir/tests/tap.sh"
T=${TTAIL:-./ttail}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ttail-program.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1

out=$("$T" -e 'print(ttail.version)'); rc=$?
is "$rc:$out" "0:$(sed -n 's/^AC_INIT(\[ttail\], \[\([^]]*\)\].*/\1/p' "$top_srcdir/configure.ac")" \
    "-e prints ttail.version (the configure.ac version)"
out=$("$T" --version); is "$?" 0 "--version exits 0"
like "$out" '^ttail [0-9][0-9]*\.[0-9][0-9]*\.[0-9][0-9]*$' "--version prints ttail MAJOR.MINOR.PATCH"
out=$("$T" --help 2>/dev/null); rc=$?
is "$rc" 0 "--help exits 0"
like "$out" '^usage: ttail' "--help prints the usage on stdout"

out=$(echo 'print(1+1)' | "$T" 2>&1); is "$?:$out" "0:2" "piped stdin runs as a script, no prompt"
out=$(printf 'x = 40\nprint(x + 2)\n' | "$T" - 2>&1); is "$?:$out" "0:42" "FILE - reads stdin"

err=$("$T" --bogus 2>&1 >/dev/null); rc=$?
is "$rc" 2 "unknown option exits 2"
like "$err" "^ttail: unknown option '--bogus'" "unknown option named on stderr"
like "$err" '^usage: ttail' "usage on stderr"
out=$("$T" --bogus 2>/dev/null); is "$out" "" "nothing on stdout for bad usage"
"$T" -e >/dev/null 2>&1; is "$?" 2 "-e without a chunk exits 2"

err=$("$T" no_such_script.lua 2>&1); rc=$?
is "$rc:$err" "1:ttail: cannot open no_such_script.lua" "missing script: message and exit 1"

printf 'local a = 1\nlocal b = 2\nerror("boom")\n' > err.lua
err=$("$T" err.lua 2>&1 >/dev/null); rc=$?
is "$rc" 1 "runtime error exits 1"
is "$(printf '%s\n' "$err" | head -n 1)" "ttail: err.lua:3: boom" "error as ttail: FILE:LINE: message"
printf 'local a = 1\n\nx = = 2\n' > syn.lua
err=$("$T" syn.lua 2>&1); rc=$?
is "$rc" 1 "syntax error exits 1"
like "$err" "^ttail: syn.lua:3: unexpected symbol near '='" "syntax error names file and line"
printf 'ttail.model{ bref = 1, colour = "red" }\n' > opt.lua
err=$("$T" opt.lua 2>&1); rc=$?
like "$rc:$err" "^1:ttail: opt.lua:1: ttail.model: unknown option 'colour'" \
    "error inside a C binding names the script line"
err=$("$T" -e 'error("in e")' 2>&1); is "$?:$(printf '%s\n' "$err" | head -n 1)" \
    "1:ttail: (command line):1: in e" "-e error names (command line)"
err=$(echo 'print(nil + 1)' | "$T" 2>&1); rc=$?
like "$rc:$err" "^1:ttail: stdin:1: attempt to perform arithmetic" "stdin script error names stdin:LINE"

printf 'print("file", a, select("#", ...), ...)\nprint(arg[0], arg[1], arg[2])\n' > args.lua
out=$("$T" -e 'a = 1' -e 'a = a * 10' args.lua x y 2>&1)
is "$out" "$(printf 'file\t10\t2\tx\ty\nargs.lua\tx\ty')" "-e chunks run in order before FILE, which gets its arguments"
out=$("$T" -e 'print(1)' -e 'print(2)' 2>&1 </dev/null); is "$?:$out" "$(printf '0:1\n2')" \
    "-e alone runs and exits without reading stdin"
out=$("$T" -e 'error("first")' -e 'print("not reached")' 2>/dev/null); is "$?:$out" "1:" \
    "the first failing -e stops the run"
out=$("$T" args.lua -e x 2>&1); like "$out" "$(printf 'file\tnil\t2\t-e\tx')" "options after FILE belong to the script"

printf 'v = 6\n' > init.lua
out=$(printf 'v * 7\nfunction f(x)\n  return x + 1\nend\nf(v)\nfloor on\n' | "$T" -i init.lua 2>&1)
is "$?:$out" "$(printf '0:42\n7\nfloor on')" "-i runs FILE then the REPL; expressions printed, no prompt"
out=$(printf 'error("x")\nprint("still here")\n' | "$T" -i 2>/dev/null); is "$?:$out" "1:still here" \
    "piped REPL goes on after an error and exits 1"
out=$(printf 'quit\nprint("after quit")\n' | "$T" -i 2>&1); is "$?:$out" "0:" "quit leaves the REPL"
out=$(printf 'function g()\n  return 1\n' | "$T" -i 2>&1); rc=$?
like "$rc:$out" "^1:ttail: stdin:2: 'end' expected" "unfinished chunk at end of input is reported"

mkdir cases
echo 'ttail.case_opts("empty", ..., {}) x = 1' > cases/empty.lua
printf 'ttail.case_opts("demo", ..., {})\nprint("own demo")\nreturn ttail.model{ name = "mine" }\n' > cases/demo.lua
out=$(echo 'case empty' | TTAIL_PATH=$tmp/cases "$T" -i 2>&1); rc=$?
is "$rc:$out" "1:ttail: load: case 'empty' returned no model" "case command: a case must return a model"
out=$(printf 'case demo\nm.name\n' | TTAIL_PATH=/nonexistent:$tmp/cases "$T" -i 2>&1); rc=$?
is "$rc:$(printf '%s\n' "$out" | sed -n '1p;3p' | tr '\n' ' ')" "0:own demo mine " \
    "case NAME searches TTAIL_PATH first and sets the global m"
like "$out" "^ttail.model 'mine'" "case NAME prints the model"

out=$(printf 'case nosuch\ncase "demo\nca /etc/passwd\n' | TTAIL_PATH=$tmp/cases "$T" -i 2>&1); rc=$?
is "$rc:$out" "$(printf '%s\n' "1:ttail: load: no case 'nosuch' (available: canonical_ttail, demo, empty, goland, hale, rigid_htp, windtunnel_ttail)" \
    'ttail: load: unterminated quote in "demo' \
    "ttail: load: '/etc/passwd' is not a case name (available: canonical_ttail, demo, empty, goland, hale, rigid_htp, windtunnel_ttail)")" \
    "case errors: one line each, no internal paths, the cases listed"
out=$(printf 'case "demo"\nm.name\n' | TTAIL_PATH=$tmp/cases "$T" -i 2>&1)
like "$out" "mine" "case \"NAME\" is the command, not a Lua call"

home=$tmp/home; mkdir "$home"
echo 'print(1)' | HOME=$home "$T" -i >/dev/null 2>&1
test ! -e "$home/.ttail_history"; ok $? "no history file when stdin is not a terminal"

# Ctrl-C in a script: ends it with "interrupted" and exit status 1.
printf 'print("ready")\nio.stdout:flush()\nwhile true do end\n' > loop.lua
"$T" loop.lua > loop.out 2> loop.err &
pid=$!
i=0
while [ ! -s loop.out ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
kill -INT $pid
wait $pid; rc=$?
is "$rc" 1 "SIGINT ends a script with exit 1"
like "$(cat loop.err)" "^ttail: .*interrupted" "SIGINT in a script reports interrupted"

tap_done
