-- The flat junction (ttail-methods(7) 5.9, 5.10) against CSIR, two
-- discretisations of the same first-order physics, canonical T-tail with 16
-- chordwise boxes (the UVLM converges at first order in the box chord: at
-- zero incidence it is then 4 % below the DLM and CSIR). They agree within
-- 5 % at zero and 10 % at -3 deg HTP incidence, floor on and off. At positive
-- incidence and at +-9 deg they do not: the flat UVLM falls on both sides
-- of zero incidence while CSIR rises for positive incidence (16 % apart at
-- +3 deg, 20 to 25 % at +-9 deg; an open question, ttail-methods(7) 7.1).
-- Those gaps are held to their present size plus a margin so that they
-- cannot grow unnoticed; whole-tail angle of attack (floor off) likewise.
-- Every incidence and angle in 3 deg steps is in
-- tests/bench/uvlm_junction.lua.
local t = require("ttail.tap").new()
local m = ttail.case("canonical_ttail", { nchord = 16 })
local V = { from = 60, to = 340, step = 10 }
local function pair(o)
  o.V, o.rho = V, 1.225
  o.method = "uvlm"
  o.junction = "flat"
  local u = assert(m:flutter(o))
  o.method, o.junction = "csir", nil
  local c = assert(m:flutter(o))
  return u.speed, c.speed
end
for _, fl in ipairs{ false, true } do
  for _, inc in ipairs{ -9, -3, 0, 3, 9 } do
    local u, c = pair{ incidence = inc, floor = fl }
    local tol = inc == 0 and 0.05 or inc == -3 and 0.10 or inc == 3 and 0.20 or 0.30
    t:near(u, c, tol, ("floor %s, %+d deg: uvlm %.1f, csir %.1f m/s within %d %%"):format(fl and "on" or "off",
      inc, u, c, tol * 100))
  end
end
for _, a in ipairs{ -6, 6 } do
  local u, c = pair{ aoa = a, floor = false }
  t:near(u, c, 0.25, ("aoa %+d deg: uvlm %.1f, csir %.1f m/s within 25 %%"):format(a, u, c))
end
t:done()
