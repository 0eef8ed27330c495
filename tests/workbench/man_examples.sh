# Every man page renders (mandoc, no warnings), and its examples run: the
# command lines of ttail(1)'s EXAMPLES (in a scratch folder, with the
# cases), its session, whose lines must appear in order in what the
# commands print ("..." stands for anything, each command after the
# prompt the REPL would show), and the Lua of the EXAMPLES of
# ttail-lua(3) and ttail-bdf(5), whose "-- NUMBER" comments must be what
# they print (within 0.5 %).
. "$top_srcdir/tests/tap.sh"
T=${TTAIL:-./ttail}
case $T in /*) ;; *) T=$PWD/$T ;; esac
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ttail-manex.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
export TTAIL_PATH="$top_srcdir/cases"
cat > "$tmp/lua1.lua" <<'LUA'
local page, out = arg[1], arg[2]
local f = assert(io.open(page)) local src = f:read("a") f:close()
local ex = src:match("\n%.Sh EXAMPLES\n(.-)\n%.Sh ") or ""
local function plain(l) return (l:gsub("\\%(dq", "\""):gsub("\\e", "\\"):gsub("\\&", "")) end
local n, lines = 0, {}
local inblock
for l in (ex .. "\n"):gmatch("([^\n]*)\n") do
  if l:match("^%.Bd ") then n = n + 1 inblock = assert(io.open(out .. "/block" .. n, "w"))
  elseif l == ".Ed" then inblock:close() inblock = nil
  elseif inblock then inblock:write(plain(l), "\n")
  elseif l:match("^%.Dl %$ ") then lines[#lines + 1] = plain(l:sub(7)) end
end
local g = assert(io.open(out .. "/lines", "w")) g:write(table.concat(lines, "\n"), "\n") g:close()
LUA
cat > "$tmp/lua2.lua" <<'LUA'
local R = require("ttail.repl")
local block = assert(io.open(arg[1])):read("a")
local want, shell = {}, {}
for l in block:gmatch("([^\n]*)\n") do
  local cmd = l:match("^ttail%[.-%]> (.*)$")
  if l:match("^%$ ") then shell[#shell + 1] = l:sub(3) else want[#want + 1] = l end
  if cmd then
    io.write(R.prompt(1), cmd, "\n")
    local ok, err = pcall(ttail.command, cmd)
    if not ok then print("FAILED: " .. tostring(err)) end
  end
end
local f = assert(io.open("want", "w")) f:write(table.concat(want, "\n"), "\n") f:close()
f = assert(io.open("shell", "w")) f:write(table.concat(shell, "\n"), "\n") f:close()
LUA
built=${top_builddir:-.}/man/ttail.1
pages="$built $top_srcdir/man/ttail-lua.3 $top_srcdir/man/ttail-methods.7 $top_srcdir/man/ttail-bdf.5"

if [ -n "$MANDOC" ] && [ "$MANDOC" != no ] && command -v "$MANDOC" >/dev/null 2>&1; then
    for p in $pages; do
        out=$("$MANDOC" -Tutf8 -Wwarning "$p" 2>&1 >/dev/null); rc=$?
        is "$rc:$out" "0:" "$(basename "$p") renders without warnings"
    done
    "$MANDOC" -Tascii "$built" | col -b > "$tmp/ttail.txt"
    grep -qF "printf 'load canonical_ttail\\nflutter\\n' | ttail" "$tmp/ttail.txt"
    ok $? "ttail(1): the printf example renders its \\n"
    grep -q 'ttail-bdf(5)' "$tmp/ttail.txt"; ok $? "ttail(1): SEE ALSO names ttail-bdf(5)"
else
    skip "the man pages render" "mandoc not installed"
fi

cat > "$tmp/lua3.lua" <<'LUA'
local function lines(p) local t = {} for l in io.lines(p) do t[#t + 1] = l end return t end
local got, want = lines(arg[1]), lines(arg[2])
local i = 1
for _, w in ipairs(want) do
  if w ~= "$ ttail" then
    local pat = "^" .. w:gsub("%p", "%%%0"):gsub("%%%.%%%.%%%.", ".-") .. "$"
    while i <= #got and not got[i]:match(pat) do i = i + 1 end
    if i > #got then print(w) return end
    i = i + 1
  end
end
LUA
cat > "$tmp/lua4.lua" <<'LUA'
local page, out = arg[1], arg[2]
local src = assert(io.open(page)):read("a")
local ex = src:match("\n%.Sh EXAMPLES\n(.-)\n%.Sh ") or ""
local function plain(l) return (l:gsub("\\%(dq", "\""):gsub("\\e", "\\"):gsub("\\&", "")) end
local n, f = 0, nil
for l in (ex .. "\n"):gmatch("([^\n]*)\n") do
  if l:match("^%.Bd ") then n = n + 1 f = assert(io.open(out .. "/block" .. n, "w"))
  elseif l == ".Ed" then f:close() f = nil
  elseif f then f:write(plain(l), "\n") end
end
LUA
cat > "$tmp/lua5.lua" <<'LUA'
local src = assert(io.open(arg[1])):read("a")
local out = assert(io.open(arg[2])):read("a")
local printed = {}
for v in out:gmatch("%-?%d+%.?%d*[eE]?[-+]?%d*") do printed[#printed + 1] = tonumber(v) end
local bad = {}
for c in src:gmatch("%-%-([^\n]*)") do
  for v in c:gmatch("%d+%.?%d*") do
    local x, found = tonumber(v), false
    for _, p in ipairs(printed) do if p and math.abs(p - x) <= 0.005 * math.abs(x) then found = true end end
    if not found then bad[#bad + 1] = v end
  end
end
print(table.concat(bad, " "))
LUA
# The example blocks and lines of a page's EXAMPLES section, unescaped.
"$T" "$tmp/lua1.lua" "$top_srcdir/man/ttail.1.in" "$tmp" 2>&1 || ok 1 "the EXAMPLES of ttail(1) parse"
ls "$tmp" > /dev/null

# ttail(1): the command lines, ttail standing for the program
mkdir "$tmp/run"
ln -s "$top_srcdir/cases" "$tmp/run/cases"
printf 'print(...)\n' > "$tmp/run/sweep.lua"     # "a script of your own with two arguments"
n=0
while IFS= read -r line; do
    [ -n "$line" ] || continue
    n=$((n + 1))
    (cd "$tmp/run" && ttail() { "$T" "$@"; } && eval "$line") > "$tmp/ex$n.out" 2>&1
    ok $? "ttail(1) example runs: $line"
done < "$tmp/lines"
[ "$n" -ge 5 ]; ok $? "ttail(1) has its command-line examples ($n)"
grep -q '^0.5	0.8$' "$tmp/ex3.out"; ok $? "ttail sweep.lua 0.5 0.8: the script sees its two arguments"

# ttail(1): the session, run as the REPL would, with the prompt before each command
if [ -n "$GNUPLOT" ] && [ "$GNUPLOT" != no ] && command -v "$GNUPLOT" >/dev/null 2>&1; then
    (cd "$tmp/run" && "$T" "$tmp/lua2.lua" "$tmp/block1") > "$tmp/session.out" 2>&1
    ok $? "ttail(1): the session runs"
    ! grep -q '^FAILED: ' "$tmp/session.out"; ok $? "ttail(1): every command of the session succeeds"
    grep '^FAILED' "$tmp/session.out" | sed 's/^/# /'
    missing=$("$T" "$tmp/lua3.lua" "$tmp/session.out" "$tmp/run/want")
    is "$missing" "" "ttail(1): the session's lines appear in order in what it prints"
    [ -n "$missing" ] && sed 's/^/# /' "$tmp/session.out" | head -40
    for f in sweep.png aim.f06 session.lua; do
        [ -s "$tmp/run/$f" ]; ok $? "ttail(1) session: $f written"
    done
    while IFS= read -r line; do
        [ "$line" = ttail ] && continue
        [ -n "$line" ] || continue
        (cd "$tmp/run" && ttail() { "$T" "$@"; } && eval "$line") > "$tmp/replay.out" 2>&1
        ok $? "ttail(1) session: $line"
    done < "$tmp/run/shell"
    grep -q '^flutter: V_F = .*canonical_ttail nchord=4 nspan=6; aim pk' "$tmp/replay.out"
    ok $? "the replayed session runs aim on the saved case"
else
    skip "ttail(1): the session" "gnuplot not installed (it plots)"
fi

# The Lua examples: they run, and each "-- NUMBER" comment is printed.
check_lua() {   # PAGE LABEL
    rm -f "$tmp"/block*
    "$T" "$tmp/lua4.lua" "$1" "$tmp"
    nb=0
    for b in "$tmp"/block*; do
        [ -f "$b" ] || continue
        nb=$((nb + 1))
        (cd "$tmp/run" && "$T" "$b") > "$b.out" 2>&1
        ok $? "$2 example $nb runs"
        bad=$("$T" "$tmp/lua5.lua" "$b" "$b.out")
        is "$bad" "" "$2 example $nb prints the numbers its comments give"
    done
    [ "$nb" -ge 1 ]; ok $? "$2 has Lua examples ($nb)"
}
check_lua "$top_srcdir/man/ttail-lua.3" "ttail-lua(3)"
check_lua "$top_srcdir/man/ttail-bdf.5" "ttail-bdf(5)"
tap_done
