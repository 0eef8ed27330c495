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
t:done()
