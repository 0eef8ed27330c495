# The Lua library page man/ttail-lua.3: mandoc lint, and agreement with the
# program: every module field, model method and method of the library's
# objects is documented (an ".It Fn NAME" or ".It Va NAME" entry), and every
# documented name exists. A failure lists the names to add or remove.
. "$top_srcdir/tests/tap.sh"
T=${TTAIL:-./ttail}
page=$top_srcdir/man/ttail-lua.3
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ttail-manlua.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

test -s "$page"; ok $? "man/ttail-lua.3 exists"
if [ -n "$MANDOC" ] && [ "$MANDOC" != no ] && command -v "$MANDOC" >/dev/null 2>&1; then
    msgs=$("$MANDOC" -Tlint -Wwarning "$page" 2>&1); rc=$?
    is "$rc:$msgs" "0:" "mandoc -Tlint -Wwarning is clean"
else
    skip "mandoc -Tlint -Wwarning is clean" "mandoc not installed"
fi

for s in NAME SYNOPSIS DESCRIPTION EXAMPLES "SEE ALSO" CAVEATS; do
    grep -q "^\.Sh $s\$" "$page"; ok $? "section $s"
done
for s in MODULE MATRICES PLOTS MODELS STRUCTURE MODES AERODYNAMICS FLUTTER UVLM CASES \
         "SESSION OPTIONS"; do
    grep -q "^\.Ss $s\$" "$page"; ok $? "subsection $s"
done

# What the program has, one "PREFIX:NAME" or "ttail.NAME" a line. Each object
# is made small, so this takes well under a second. Methods come from the
# metatable's `methods`, a table __index, or the tables a closure __index
# looks methods up in (its upvalues); names starting with _ are internal.
cat > "$tmp/list.lua" <<'EOF'
local out = {}
local function put(name) out[#out + 1] = name end
local function methods_of(mt, prefix, extra)
  local seen = {}
  local function add(t)
    if type(t) ~= "table" then return end
    for k, v in pairs(t) do
      if type(k) == "string" and type(v) == "function" and k:sub(1, 1) ~= "_" and not seen[k] then
        seen[k] = true
        put(prefix .. ":" .. k)
      end
    end
  end
  add(mt.methods)
  local idx = mt.__index
  if type(idx) == "table" then add(idx)
  elseif type(idx) == "function" then
    for i = 1, 255 do
      local n, v = debug.getupvalue(idx, i)
      if not n then break end
      add(v)
    end
  end
  add(extra)
end
local function object(prefix, make, extra)
  local ok, v = pcall(make)
  if not ok or v == nil then
    io.stderr:write(("cannot make an object for %s: methods: %s\n"):format(prefix, tostring(v)))
    put("?" .. prefix)
    return
  end
  methods_of(getmetatable(v), prefix, extra)
end
for k, v in pairs(ttail) do put("ttail." .. k) end
local m = ttail.case("canonical_ttail", { nspan = 2, htp_nspan = 2, nchord = 2 })
methods_of(getmetatable(m), "m")
object("A", function() return ttail.matrix(2) end)
object("A", function() return ttail.cmatrix(2) end)
object("modes", function() return assert(m:modes{ n = 2 }) end)
object("st", function() return assert(m:steady{ V = 10 }) end)
object("T", function() return assert(m:gaf{ k = { 0, 0.1 }, nmodes = 2, interp = "linear" }) end)
object("ss", function() return assert(m:statespace{ V = 50, nmodes = 2 }) end)
object("g", function() return setmetatable({}, debug.getregistry()["ttail.gnuplot"]) end)
object("r", function()
  local I = ttail.matrix{ { 1, 0 }, { 0, 1 } }
  return assert(ttail.flutter{ M = I, K = ttail.matrix{ { 1, 0 }, { 0, 4 } }, rho = 1, V = { 1, 2 },
    Q = function() return ttail.cmatrix(2) end, progress = false })
end, require("ttail.flutter").methods)
table.sort(out)
print(table.concat(out, "\n"))
EOF
"$T" "$tmp/list.lua" > "$tmp/code" 2> "$tmp/code.err"
ok $? "the program lists its functions and methods"
sed 's/^/# /' "$tmp/code.err"
n=$(wc -l < "$tmp/code")
[ "$n" -ge 60 ]; ok $? "the listing is complete enough to compare ($n names)"

# What the page documents: the name after each Fn on an .It line, and every
# name after Va (".It Va ttail.srcdir , ttail.datadir"); only library names.
awk '/^\.It / {
    for (i = 2; i <= NF; i++) {
        if ($i == "Fn" && i < NF) print $(i + 1)
        if ($i == "Va") for (j = i + 1; j <= NF && $j !~ /^[A-Z][a-z]$/; j++) if ($j != ",") print $j
    }
}' "$page" | grep -E '^(ttail\.|[A-Za-z_]+:)' | sort -u > "$tmp/page"
sort -u "$tmp/code" > "$tmp/code.sorted"
undocumented=$(comm -23 "$tmp/code.sorted" "$tmp/page" | tr '\n' ' ' | sed 's/ $//')
stale=$(comm -13 "$tmp/code.sorted" "$tmp/page" | tr '\n' ' ' | sed 's/ $//')
is "$undocumented" "" "every function and method of the program is in man/ttail-lua.3"
is "$stale" "" "every function and method in man/ttail-lua.3 exists"

# SESSION OPTIONS lists every toggle with its default.
"$T" -e 'for k, v in pairs(ttail.options) do print(k, type(v) == "string" and "Qq " .. v or "(" .. tostring(v) .. ")") end' \
    > "$tmp/options"
missing=
while IFS="$(printf '\t')" read -r key def; do
    sed -n '/^\.Ss SESSION OPTIONS$/,/^\.Sh /p' "$page" | grep -A1 "^\.It Va $key\$" | grep -qF "$def" ||
        missing="$missing $key($def)"
done < "$tmp/options"
is "$missing" "" "SESSION OPTIONS gives every toggle and its default"

# The EXAMPLES run as printed.
sed -n '/^\.Sh EXAMPLES$/,/^\.Sh /p' "$page" | awk -v dir="$tmp" '
    /^\.Bd -literal/ { n++; f = dir "/example" n ".lua"; on = 1; next }
    /^\.Ed/ { on = 0; next }
    on { print > f }'
for f in "$tmp"/example*.lua; do
    out=$("$T" "$f" 2>&1); rc=$?
    is "$rc" 0 "EXAMPLES: $(basename "$f") runs"
    [ "$rc" -eq 0 ] || printf '%s\n' "$out" | sed 's/^/# /'
done

tap_done
