-- UVLM flutter of the canonical T-tail at zero incidence (paper Table 2:
-- SHARP 178 m/s floor on, 195 m/s floor off, 1.80 Hz). The UVLM converges
-- at first order in the box chord (ttail-methods(7), the UVLM's wake), so it
-- runs here with 16 chordwise boxes (12 fin strips, 24 HTP strips, 10-chord
-- wake, exact convection) and is compared within 5 %. At zero incidence the
-- HTP carries no steady load, so the UVLM's limit (Richardson, from 8 and 16
-- chordwise boxes) must also meet the standard DLM of the same model, within
-- 4 %, and exact and discrete convection agree.
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail", { nchord = 16, nspan = 12, htp_nspan = 24 })
local coarse = ttail.case("canonical_ttail", { nchord = 8, nspan = 12, htp_nspan = 24 })
local V = { from = 120, to = 260, step = 10 }

local function uvlm(o, model)
  o.method = "uvlm"
  return (model or m):flutter(o)
end

local on = uvlm{ V = V, rho = 1.225, floor = true }
local off = uvlm{ V = V, rho = 1.225, floor = false }
print(("# UVLM floor on %.2f m/s %.4f Hz; floor off %.2f m/s %.4f Hz"):format(on.speed, on.frequency,
  off.speed, off.frequency))
t:near(on.speed, 178, 0.05, "floor on: flutter speed within 5 % of 178 m/s")
t:near(on.frequency, 1.80, 0.05, "floor on: frequency within 5 % of 1.80 Hz")
t:near(off.speed, 195, 0.05, "floor off: flutter speed within 5 % of 195 m/s")
t:near(off.frequency, 1.80, 0.05, "floor off: frequency within 5 % of 1.80 Hz")
t:ok(off.speed / on.speed > 1.05 and off.speed / on.speed < 1.15, "the floor lowers the speed by about 10 %",
  off.speed / on.speed)
t:ok(on.mode == 1 and on.points[1].converged and on.points[1].kind == "flutter",
  "fin torsion (mode 1) flutters; refined crossing converged")
t:ok(on.method == "uvlm" and on.solver == "eig", "result names method and solver")
local s = tostring(on)
t:ok(s:find("floor=on", 1, true) and s:find("fin", 1, true) and s:find("wake", 1, true),
  "print(r): toggles and mesh", s)

-- the same model with the standard DLM (zero incidence: no steady load)
for _, fl in ipairs{ true, false } do
  local d = m:flutter{ method = "dlm", V = V, rho = 1.225, floor = fl, nmodes = 6 }
  local u = fl and on or off
  local u8 = uvlm({ V = V, rho = 1.225, floor = fl }, coarse)
  local lim = 2 * u.speed - u8.speed
  print(("# floor %s: DLM %.2f m/s %.4f Hz; UVLM %.2f (8 boxes), %.2f (16), limit %.2f m/s"):format(
    fl and "on" or "off", d.speed, d.frequency, u8.speed, u.speed, lim))
  t:ok(u8.speed < u.speed and u.speed < lim, ("floor %s: the UVLM rises with the mesh"):format(fl and "on" or "off"))
  t:near(lim, d.speed, 0.04, ("floor %s: the UVLM's limit within 4 %% of the DLM"):format(fl and "on" or "off"))
end

local dis = uvlm{ V = V, rho = 1.225, floor = false, convection = "discrete" }
print(("# discrete-time wake: %.2f m/s %.4f Hz"):format(dis.speed, dis.frequency))
t:near(dis.speed, off.speed, 1e-3, "discrete and exact convection agree within 0.1 %")
t:done()
