-- The flat junction (ttail-methods(7) 5.9, 5.10) against CSIR, two
-- discretisations of the same first-order physics, canonical T-tail,
-- default mesh: within 10 % from -3 to +3 deg HTP incidence, floor on and
-- off; at +-9 deg the gap is larger (7.1): held to 25 % so that it cannot
-- grow unnoticed; whole-tail angle of attack (floor off) follows CSIR's
-- trend within 20 % at +-6 deg. Every incidence and angle in 3 deg steps
-- is in tests/bench/uvlm_junction.lua.
local t = require("ttail.tap").new()
local m = ttail.case("canonical_ttail")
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
    local tol = math.abs(inc) <= 3 and 0.10 or 0.25
    t:near(u, c, tol, ("floor %s, %+d deg: uvlm %.1f, csir %.1f m/s within %d %%"):format(fl and "on" or "off",
      inc, u, c, tol * 100))
  end
end
for _, a in ipairs{ -6, 6 } do
  local u, c = pair{ aoa = a, floor = false }
  t:near(u, c, 0.20, ("aoa %+d deg: uvlm %.1f, csir %.1f m/s within 20 %%"):format(a, u, c))
end
t:done()
