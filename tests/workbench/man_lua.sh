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

# What the program has, one "PREFIX:NAME" or "ttail.NAME" a line. One small
# object of each kind is made (well under a second), so the classes that are
# created on first use exist; then every ttail.* metatable in the registry is
# listed, under the prefix the page uses for it, or under its own name when
# it is new (so it shows up as undocumented). Methods come from the
# metatable's `methods`, a table __index, or the tables a closure __index
# looks methods up in (its upvalues); names starting with _ are internal.
cat > "$tmp/list.lua" <<'EOF'
local prefix = { ["ttail.model"] = "m", ["ttail.matrix"] = "A", ["ttail.cmatrix"] = "A",
  ["ttail.modes"] = "modes", ["ttail.gaftable"] = "T", ["ttail.statespace"] = "ss",
  ["ttail.gnuplot"] = "g", ["ttail.flutter"] = "r", ["ttail.study"] = "s", ["ttail.simulation"] = "sim" }
local extra = { ["ttail.flutter"] = require("ttail.flutter").methods }
local names = {}
local function methods_of(mt, p, more)
  local function add(t)
    if type(t) ~= "table" then return end
    for k, v in pairs(t) do
      if type(k) == "string" and type(v) == "function" and k:sub(1, 1) ~= "_" then
        names[p .. ":" .. k] = true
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
  add(more)
end
local function make(what, fn)
  local ok, v = pcall(fn)
  if not ok or v == nil then
    io.stderr:write(("cannot make %s: %s\n"):format(what, tostring(v)))
    names["?" .. what] = true
  end
  return ok and v or nil
end
for k in pairs(ttail) do names["ttail." .. k] = true end
local m = ttail.case("canonical_ttail", { nspan = 2, htp_nspan = 2, nchord = 2 })
make("modes", function() return assert(m:modes{ n = 2 }) end)
make("a GAF table", function() return assert(m:gaf{ k = { 0, 0.1 }, nmodes = 2, interp = "linear" }) end)
make("a state space", function() return assert(m:statespace{ V = 50, nmodes = 2 }) end)
make("a flutter result", function()
  local I = ttail.matrix{ { 1, 0 }, { 0, 1 } }
  return assert(ttail.flutter{ M = I, K = ttail.matrix{ { 1, 0 }, { 0, 4 } }, rho = 1, V = { 1, 2 },
    Q = function() return ttail.cmatrix(2) end, progress = false })
end)
local st = make("a steady result", function() return assert(m:steady{ V = 10 }) end)
if st then methods_of(getmetatable(st), "st") end
for class, mt in pairs(debug.getregistry()) do
  if type(class) == "string" and class:find("^ttail%.") and type(mt) == "table" and mt.__name == class then
    methods_of(mt, prefix[class] or class, extra[class])
  end
end
local out = {}
for n in pairs(names) do out[#out + 1] = n end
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
[ -z "$undocumented" ]; ok $? "every function and method of the program is in man/ttail-lua.3"
[ -z "$undocumented" ] || echo "# undocumented (add an .It Fn or .It Va entry): $undocumented"
[ -z "$stale" ]; ok $? "every function and method in man/ttail-lua.3 exists"
[ -z "$stale" ] || echo "# documented but not in the program (remove or rename): $stale"

# SESSION OPTIONS lists every toggle with its default.
# A number's default depends on the machine: the page gives its rule in
# parentheses instead.
"$T" -e 'for k, v in pairs(ttail.options) do print(k, type(v) == "string" and "Qq " .. v or (type(v) == "number" or type(v) == "table") and "(" or "(" .. tostring(v) .. ")") end' \
    > "$tmp/options"
missing=
while IFS="$(printf '\t')" read -r key def; do
    sed -n '/^\.Ss SESSION OPTIONS$/,/^\.Sh /p' "$page" | grep -A1 "^\.It Va $key\$" | grep -qF "$def" ||
        missing="$missing $key($def)"
done < "$tmp/options"
is "$missing" "" "SESSION OPTIONS gives every toggle and its default"

# CASES has every case file and each case's options (its `known` table,
# the spec it gives ttail.case_opts).
missing= nkeys=0
for f in "$top_srcdir"/cases/*.lua; do
    name=$(basename "$f" .lua)
    block=$(sed -n '/^\.Ss CASES$/,/^\.Ss /p' "$page" | sed -n "/^\.It Cm $name\$/,/^\.It \|^\.El/p")
    if [ -z "$block" ]; then missing="$missing $name"; continue; fi
    keys=$(CASE_FILE=$f "$T" -e 'local f = assert(io.open(os.getenv("CASE_FILE")))
        local s = f:read("a"); f:close()
        for k in (s:match("local known = (%b{})") or ""):gmatch("([%w_]+) = ") do print(k) end') ||
        missing="$missing $name(unreadable)"
    nkeys=$((nkeys + $(printf '%s' "$keys" | grep -c .)))
    for key in $keys; do
        printf '%s\n' "$block" | grep -Eq "^\.Cm (.* )?$key( |\$)" || missing="$missing $name.$key"
    done
done
[ "$nkeys" -ge 10 ]; ok $? "the case files declare their options ($nkeys)"
[ -z "$missing" ]; ok $? "CASES documents every case and its options"
[ -z "$missing" ] || echo "# missing in CASES:$missing"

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
