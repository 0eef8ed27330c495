-- UVLM flutter of the canonical T-tail at zero incidence (paper table 2,
-- paper Table 2: SHARP 178 m/s floor on, 195 m/s floor off, 1.80 Hz; 5 %).
-- Mesh: 8 chordwise boxes, 12 fin strips, 24 HTP strips, 10-chord wake,
-- exact wake convection (see tests/bench/uvlm_convergence.lua). At zero
-- incidence the HTP carries no steady load, so the UVLM must also agree
-- with the standard DLM of the same model (within 3 %).
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail", { nchord = 8, nspan = 12, htp_nspan = 24 })
local V = { from = 120, to = 260, step = 10 }

local function uvlm(o)
  o.method = "uvlm"
  return m:flutter(o)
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
local function dlm(floor)
  return m:flutter{ method = "dlm", V = V, rho = 1.225, floor = floor, nmodes = 6 }
end
for _, fl in ipairs{ true, false } do
  local d = dlm(fl)
  local u = fl and on or off
  print(("# floor %s: DLM %.2f m/s %.4f Hz, UVLM %.2f m/s %.4f Hz"):format(fl and "on" or "off", d.speed,
    d.frequency, u.speed, u.frequency))
  t:near(u.speed, d.speed, 0.03, ("floor %s: UVLM within 3 %% of the DLM"):format(fl and "on" or "off"))
end

-- discrete-time wake on the same mesh: lower (first-order convergence from below)
local dis = uvlm{ V = V, rho = 1.225, floor = false, convection = "discrete" }
print(("# discrete-time wake: %.2f m/s %.4f Hz"):format(dis.speed, dis.frequency))
t:ok(dis.speed < off.speed and dis.speed > 0.85 * off.speed, "discrete wake: lower, within 15 %", dis.speed)
t:done()
