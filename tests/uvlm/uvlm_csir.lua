-- The flat junction (ttail-methods(7) 5.9, 5.10) against CSIR, two
-- discretisations of the same first-order physics, canonical T-tail, both
-- on the default mesh (8 chordwise boxes, 12 fin strips, 24 HTP strips):
-- within 10 % at every HTP incidence from -9 to +9 deg in 3 deg steps,
-- floor on and off, and at every whole-tail angle of attack (floor off).
-- The UVLM converges at second order in the box chord at zero load
-- (5.14); loaded, at +-9 deg, 16 chordwise boxes move it by under 1.5 %.
-- Printed: the table of 5.10.
local t = require("ttail.tap").new()
local m = ttail.case("canonical_ttail")
local V = { from = 60, to = 340, step = 10 }
local function speed(model, o)
  o.V, o.rho, o.progress = V, 1.225, false
  return assert(model:flutter(o)).speed
end
for _, fl in ipairs { false, true } do
  local lu, lc = "", ""
  for inc = -9, 9, 3 do
    local u = speed(m, { method = "uvlm", incidence = inc, floor = fl })
    local c = speed(m, { method = "csir", incidence = inc, floor = fl })
    t:near(u, c, 0.10, ("floor %s, %+d deg: uvlm %.1f, csir %.1f m/s within 10 %%"):format(fl and "on" or "off",
      inc, u, c))
    lu, lc = lu .. (" %6.1f"):format(u), lc .. (" %6.1f"):format(c)
  end
  print(("# floor %s, HTP incidence -9 .. 9 deg:\n#   uvlm %s\n#   csir %s"):format(fl and "on" or "off", lu, lc))
end
local lu, lc = "", ""
for a = -9, 9, 3 do
  local u = speed(m, { method = "uvlm", aoa = a, floor = false })
  local c = speed(m, { method = "csir", aoa = a, floor = false })
  t:near(u, c, 0.10, ("aoa %+d deg, floor off: uvlm %.1f, csir %.1f m/s within 10 %%"):format(a, u, c))
  lu, lc = lu .. (" %6.1f"):format(u), lc .. (" %6.1f"):format(c)
end
print("# floor off, whole-tail aoa -9 .. 9 deg:\n#   uvlm " .. lu .. "\n#   csir " .. lc)
local m16 = ttail.case("canonical_ttail", { nchord = 16 })
for _, inc in ipairs { -9, 9 } do
  local u8 = speed(m, { method = "uvlm", incidence = inc, floor = false })
  local u16 = speed(m16, { method = "uvlm", incidence = inc, floor = false })
  t:near(u8, u16, 0.015, ("floor off, %+d deg: 8 and 16 chordwise boxes within 1.5 %% (%.1f, %.1f m/s)"):format(inc,
    u8, u16))
end
t:done()
