# One declared vocabulary (src/analysis/analysis.h, the solvers of
# src/flutter/flutter.h): every row of the option, method and solver tables
# is documented, and no binding or Lua file spells a word of the vocabulary
# again. A failure names the row to document or the file and line of the
# copy to replace by a read of the table.
. "$top_srcdir/tests/tap.sh"
T=${TTAIL:-./ttail}
lua3=$top_srcdir/man/ttail-lua.3
page=$top_builddir/man/ttail.1
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ttail-vocab.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# the rows: KIND NAME DOC-LENGTH (session rows as "session")
"$T" -e '
for _, s in ipairs(ttail.option_specs) do
  print((s.in_session and "session" or "option") .. " " .. s.name .. " " .. #(s.doc or ""))
end
for _, m in ipairs(ttail.methods) do print("method " .. m.name .. " " .. #(m.doc or "")) end
for _, s in ipairs(ttail.solvers) do print("solver " .. s.name .. " " .. #(s.doc or "")) end' > "$tmp/rows"
n=$(wc -l < "$tmp/rows")
[ "$n" -ge 40 ]; ok $? "the tables have their rows ($n)"

nodoc=$(awk '$3 < 5 { printf " %s", $2 }' "$tmp/rows")
is "$nodoc" "" "every option, method and solver row has a line of doc"

# session rows: an entry in ttail-lua.3's SESSION OPTIONS and in ttail.1's
# (generated from the table: fails when the built page is stale)
sed -n '/^\.Ss SESSION OPTIONS$/,/^\.S[hs] /p' "$lua3" > "$tmp/lua3.session"
sed -n '/^\.Sh SESSION OPTIONS$/,/^\.Sh /p' "$page" > "$tmp/man1.session"
missing=
for k in $(awk '$1 == "session" { print $2 }' "$tmp/rows"); do
    grep -qE "^\.It Va ([a-z_]+ , )*$k( ,|\$)" "$tmp/lua3.session" || missing="$missing ttail-lua.3:$k"
    grep -qx "\.It Va $k" "$tmp/man1.session" || missing="$missing ttail.1:$k"
done
is "$missing" "" "every session option is in SESSION OPTIONS of ttail-lua(3) and ttail(1)"

# the options of a call: named in ttail-lua.3 as an option (Cm NAME, NAME =)
missing=
for k in $(awk '$1 == "option" { print $2 }' "$tmp/rows"); do
    grep -qE "(\.Cm|\.It Cm|\.Va|\.It Va|Brq|Ql) ([^ ]+ )*$k\b|\b$k ?=" "$lua3" || missing="$missing $k"
done
is "$missing" "" "every option of a call is documented in ttail-lua(3)"

# methods and solvers: in ttail.1's METHODS AND SOLVERS (from the tables)
sed -n '/^\.Sh METHODS AND SOLVERS$/,/^\.Sh /p' "$page" > "$tmp/man1.methods"
missing=
for k in $(awk '$1 == "method" || $1 == "solver" { print $2 }' "$tmp/rows"); do
    grep -qx "\.It Cm $k" "$tmp/man1.methods" || missing="$missing $k"
done
is "$missing" "" "every method and solver is in METHODS AND SOLVERS of ttail(1)"

# No copy of a word: the source of the bindings and of lua/ttail with its
# comments taken out (C /* */ and //, Lua --), then the quoted words.
cat > "$tmp/strip.lua" <<'EOF'
for _, path in ipairs(arg) do
  local f = assert(io.open(path))
  local text = f:read("a")
  f:close()
  if path:match("%.c$") or path:match("%.h$") then
    text = text:gsub("/%*.-%*/", function(c) return (c:gsub("[^\n]", "")) end):gsub("//[^\n]*", "")
  else
    text = text:gsub("%-%-%[%[.-%]%]", function(c) return (c:gsub("[^\n]", "")) end):gsub("%-%-[^\n]*", "")
  end
  local n = 0
  for line in (text .. "\n"):gmatch("([^\n]*)\n") do
    n = n + 1
    print(("%s:%d:%s"):format(path:gsub("^.*/src/", "src/"):gsub("^.*/lua/ttail/", "lua/ttail/"), n, line))
  end
end
EOF
files=$(ls "$top_srcdir"/src/lua/*.c "$top_srcdir"/src/lua/*.h "$top_srcdir"/lua/ttail/*.lua | grep -v embedded_lua)
"$T" "$tmp/strip.lua" $files > "$tmp/code"
"$T" "$tmp/strip.lua" "$top_srcdir"/src/*/*.c "$top_srcdir"/src/*/*.h > "$tmp/engine"

# the junction names: spelled in src/analysis only
copies=$(grep -E '"(flat|extend)"' "$tmp/code" | cut -d: -f1,2 | tr '\n' ' ')
is "$copies" "" "no junction name in src/lua or lua/ttail (ttail.option_specs.junction.choices)"
n=$(grep -c '"extend"' "$tmp/engine")
is "$n" "1" "\"extend\" is spelled once in the engine (src/analysis/options.c)"

# the solvers and the methods: their tables only
copies=$(grep -E '"(pkb|ke)"|"pk", *"pkb"|= *"eig"' "$tmp/code" | cut -d: -f1,2 | tr '\n' ' ')
is "$copies" "" "no list of solvers in src/lua or lua/ttail (ttail.solvers)"
copies=$(grep -E '"csir", *"uvlm"|"aim", *"csir"|"dlm", *"aim"' "$tmp/code" | cut -d: -f1,2 | tr '\n' ' ')
is "$copies" "" "no list of methods in src/lua or lua/ttail (ttail.methods)"
copies=$(grep -E 'solver *== *"k"|"k" *or [a-z.]*solver' "$tmp/code" | cut -d: -f1,2 | tr '\n' ' ')
is "$copies" "" "no k-sweep test but the engine's (ttail.solver_sweeps_k)"

# the incidence range, the sea-level density, the default speed ranges
copies=$(grep -E -- '-30, *30|1\.225|from = (10|50), to = (400|350)' "$tmp/code" | cut -d: -f1,2 | tr '\n' ' ')
is "$copies" "" "no copy of the angle range, rho = 1.225 or a default speed range in src/lua or lua/ttail"

# the option keys of the analyses: read from the table, no known[] list of them
copies=$(grep -E 'known\[\] = \{[^}]*"junction"|known\[\] = \{[^}]*"method"[^}]*"incidence"' "$tmp/code" | cut -d: -f1,2 | tr '\n' ' ')
is "$copies" "" "no hand-written list of the keys of m:flutter, m:gaf or m:steady in src/lua (tt_l_checkopts_for)"

# the angle range: checked by one predicate of the engine
copies=$(grep -E 'fabs\([^)]*\) *<= *TT_(L_)?ANGLE_MAX|<= *TT_(L_)?ANGLE_MAX' "$tmp/code" "$tmp/engine" | grep -v 'tt_option_angle_ok' | cut -d: -f1,2 | tr '\n' ' ')
is "$copies" "" "the analysis angles are checked by tt_option_angle_ok alone"

tap_done
