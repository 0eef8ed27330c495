-- The fuzzer's oracle (tests/fuzz/oracle.lua) on planted examples: every
-- class it judges is flagged on an example of it, and a sound answer of
-- the same kind passes. (Crashes and hangs are planted by tests/fuzz/fuzz.sh.)
local t = require("ttail.tap").new()
local O = dofile(ttail.srcdir .. "/tests/fuzz/oracle.lua")

-- unclear: the verbatim messages of issue 27 before their fixes
local issue = {
  { "lua/ttail/bdf.lua:905: attempt to call a number value (for iterator 'for iterator')", "internal path" },
  { "lua/ttail/init.lua:53: bad argument #1 to 'concat' (table expected, got string)", "internal path" },
  { "lua/ttail/bdf.lua:1067: m:nodes: the ttail.model is closed", "internal path" },
  { "attempt to index a number value (local 'm')", "no function name" },
  { "lua/ttail/commands.lua:952: '__tostring' must return a string\nstack traceback:\n\t[C]: in ?", "internal path" },
  { "attempt to call a number value (for iterator 'for iterator')", "a Lua iterator" },
  { "flutter: no model loaded\nstack traceback:\n\t(command line):1: in main chunk", "a traceback" },
  { "m:aic: bad k %g", "unexpanded %g" },
}
for _, c in ipairs(issue) do
  t:ok(O.unclear(c[1], "", false) == c[2], ("unclear (%s): %s"):format(c[2], c[1]:match("^[^\n]*")))
end
t:ok(O.unclear({}, "", false) == "error value is a table", "unclear: an error value that is not a string")
for _, m in ipairs { "m:aic: surface 'htp' crosses the symmetry plane y = 0", "ttail.read_f06: x.f06:3: field 6 ('1.0E+999') is not a finite number",
  "bad argument #2 to 'shape' (number expected)", "(fuzz):1: m:flutter: unknown option 'x'", "(error object is a table value)" } do
  t:ok(O.unclear(m, "", false) == nil, "clear: " .. m)
end
t:ok(O.unclear("bad argument #3 to 'shape' (no beam to attach the point to: name a node)", "", false, false, "plot")
  == "names a function the user did not call ('shape', not 'plot')",
  "unclear: modes:plot raising a bad argument to 'shape' (its internal call)")
t:ok(O.unclear("bad argument #3 to 'shape' (no beam to attach the point to: name a node)", "", false, false, "shape") == nil,
  "clear: the same message from modes:shape itself")
t:ok(O.unclear("stdin:2: syntax error near 'x'", "", false, true) == nil
  and O.unclear("stdin:2: syntax error near 'x'", "", false, false) == "no function name",
  "a typed line's position is clear at the REPL only")

-- nonfinite
t:ok(O.nonfinite({ 1, { 2, 0 / 0 } }) == "2.2.nan", "nonfinite: a NaN deep in a result")
t:ok(O.nonfinite({ a = -math.huge }) == "a.-inf", "nonfinite: an infinity")
t:ok(O.nonfinite({ 1, { 2, 1e300 } }) == nil, "finite: large numbers pass")

-- implausible: the resolved k of a mesh, k = 2 pi bref / (10 dx)
local m = ttail.case("canonical_ttail", { nspan = 2, htp_nspan = 2, nchord = 2, fin_elements = 4 })
local boxes = m:boxes()
local dx = 0
for _, b in ipairs(boxes) do
  local c = b.corners
  dx = math.max(dx, c[2][1] - c[1][1], c[3][1] - c[4][1])
end
local kres = O.resolved_k(boxes, m.bref)
t:near(kres, 2 * math.pi * m.bref / (10 * dx), 1e-9, "the resolved k: ten boxes per wavelength")
local r = m:flutter { V = { from = 60, to = 320, step = 20 }, rho = 1.225, nmodes = 4, progress = false, incidence = 2 }
local md = m:modes { n = 4 }
local modal = {}
for i = 1, md.n do modal[i] = md.frequency[i] end
t:ok(r.speed and O.flutter(r, { kres = kres, modal = modal }) == nil,
  ("a sound flutter point passes (%.1f m/s, k = %.3f, %.2f Hz)"):format(r.speed, r.k, r.frequency))
t:ok(O.incidence(r, 2) == nil, "the incidence given is the one recorded")

local function planted(why, name) t:ok(why ~= nil, "implausible: " .. name, why) end
planted(O.flutter({ speed = 2.71, k = 25, frequency = 1, curves = {} }, { kres = kres }),
  "the UVLM's 2.71 m/s at k = 25, beyond the mesh's resolved k")
planted(O.flutter({ speed = 10, k = 3, frequency = 1, k_resolved = 1, curves = {} }, {}),
  "a flutter k beyond the result's own resolved k")
planted(O.flutter({ speed = 10, k = 0.5, frequency = 1, curves = {} }, { kmax = 0.3 }),
  "a flutter k beyond its table's highest k")
planted(O.flutter({ speed = 10, k = 0.1, frequency = -1, curves = {} }, {}), "a negative flutter frequency")
planted(O.flutter({ curves = { { V = { 1, 2 }, g = { 0, 0 }, f = { 1, -2 } } } }, {}), "a negative frequency in a curve")
planted(O.flutter({ speed = r.speed, k = r.k, frequency = 300, curves = {} }, { modal = modal }),
  "a flutter frequency far from every modal frequency")
planted(O.sym_jump(2.2e18, 15, "m:aic"), "an AIC norm 2.2e18 under sym against 15")
t:ok(O.sym_jump(14, 15) == nil and O.sym_jump(7.5, 15) == nil, "a norm of the same order passes")
planted(O.incidence({ incidence = {}, toggles = "floor=off aoa=0" }, 2), "an incidence given but not recorded")
planted(O.incidence({ incidence = { htp = 0 }, toggles = "htp=0deg" }, 2), "an incidence given, another recorded")

-- a toggle shown but not applied: the same numbers under two toggles
local wt = ttail.case("windtunnel_ttail", { nchord = 2, nspan = 2, htp_nspan = 2, htp_nchord = 2 })
local on = wt:flutter { V = { from = 20, to = 80, step = 10 }, rho = 1.2, floor = true, progress = false }
local off = wt:flutter { V = { from = 20, to = 80, step = 10 }, rho = 1.2, floor = false, progress = false }
t:ok(O.toggle_applied(on, off, "floor") == nil, "the floor toggle applied: the results differ")
planted(O.toggle_applied({ toggles = "floor=on", curves = off.curves }, { toggles = "floor=off", curves = off.curves }, "floor"),
  "a floor toggle shown but not applied")
t:ok(O.toggle_applied({ toggles = "floor=off (quadratic=on: no effect on dlm)", curves = off.curves },
  { toggles = "floor=off (quadratic=off: no effect on dlm)", curves = off.curves }, "quadratic") == nil,
  "a toggle marked 'no effect' may leave the numbers alone")

-- studies: a sound study's file passes; a row that is not its function's,
-- a missing row, a parameter not s:point's, a draw outside its window, an
-- error row where a value is due, a non-finite value, a lost worker
local dir = os.tmpname()
os.remove(dir)
assert(os.execute("mkdir -m 700 '" .. dir .. "'"))
local function read(path)
  local f = assert(io.open(path, "rb"))
  local text = f:read("a")
  f:close()
  return text
end
local function y_of(p) return { y = 10 * p.a + p.u } end
local st = ttail.study { name = "fzo", grid = { a = { 1, 2 } }, random = { u = { "uniform", lo = 0, hi = 1 } },
  samples = 2, seed = 5, run = y_of }
local sum = st:run { output = dir .. "/fzo.csv", workers = 2, progress = false }
local text = read(sum.output)
local cls, why, rows = O.study(text, st, y_of)
t:ok(cls == nil and #rows == 4, ("a sound study passes (%d rows)"):format(rows and #rows or 0), why)
local function planted_study(want_cls, new_text, name, expect)
  local c, w = O.study(new_text, st, expect or y_of)
  t:ok(c == want_cls, ("%s: %s"):format(want_cls, name), w or "not flagged")
end
local lines = {}
for l in text:gmatch("([^\n]*)\n") do lines[#lines + 1] = l end
local last = #lines
local function with_row(f)
  local l = { table.unpack(lines) }
  l[last] = f(l[last])
  return table.concat(l, "\n") .. "\n"
end
planted_study("implausible", with_row(function(l) return (l:gsub(",([^,]*),$", ",7,")) end),
  "a study row that is not its function's value")
planted_study("implausible", table.concat(lines, "\n", 1, last - 1) .. "\n", "a study's point missing")
planted_study("implausible", with_row(function(l) return (l:gsub("^4,2,", "4,3,")) end),
  "a study row whose parameter is not s:point's")
-- a study whose draws leave their window (its file agrees with it)
local stub = { def = st.def, count = function() return st:count() end,
  point = function(_, id) local p = st:point(id); p.u = p.u + 1 return p end }
local shifted = text:gsub("\n(%d+),(%d+),([^,]*),", function(id, a, u)
  return ("\n%s,%s,%.17g,"):format(id, a, tonumber(u) + 1)
end)
local c_d, w_d = O.study(shifted, stub, function() return nil end)
t:ok(c_d == "implausible" and w_d:find("draw .* outside %[0, 1%]") ~= nil, "implausible: a uniform draw outside [0, 1]", w_d)
planted_study("implausible", text, "a value where an error was due", function() return "fuzz-callback-error" end)
planted_study("nonfinite", with_row(function(l) return (l:gsub(",([^,]*),$", ",inf,")) end), "a study value inf")
local lost = ttail.study { name = "fzlost", grid = { a = { 1, 2 } }, run = function(p)
  if p.a == 2 then os.execute("kill -9 $PPID") end
  return { y = p.a }
end }
local saved, err = io.stderr, {}
io.stderr = { write = function(self, x) err[#err + 1] = x return self end, flush = function() end }
local okl, el = pcall(lost.run, lost, { output = dir .. "/fzlost.csv", workers = 1, progress = false })
io.stderr = saved
cls, why = O.study_stderr(table.concat(err))
t:ok(not okl and cls == "crash", "crash: a study's worker killed (" .. tostring(why) .. ")", el)
t:ok(O.study_stderr("") == nil, "a study that wrote nothing to stderr passes")
os.execute("rm -rf '" .. dir .. "'")
t:done()
