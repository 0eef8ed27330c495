-- Standard-DLM flutter of the wings from the literature and of the CSIR
-- wind-tunnel T-tail (paper section 4; Goland, HALE). Goland and HALE have only
-- strip-theory-class references (3-D methods predict other values), so
-- their DLM results are printed and held as regression values; the
-- wind-tunnel model must flutter between 30 and 60 m/s (measured range).
local t = require("ttail.tap").new()

local function report(name, r)
  print(("# %s: %s"):format(name, r.speed and ("flutter %.3f m/s, %.3f rad/s (%.4f Hz), mode %d"):format(
    r.speed, 2 * math.pi * r.frequency, r.frequency, r.mode) or "no flutter"))
end

-- Goland wing (Goland 1945): strip theory 137-141 m/s, 69-71 rad/s.
local g = ttail.case("goland", { nspan = 16, nchord = 8 })
local rg = g:flutter{ method = "dlm", rho = 1.02, V = { from = 50, to = 300, step = 5 } }
report("Goland DLM p-k", rg)
t:near(rg.speed, 165.66, 0.003, "Goland: DLM flutter speed (regression)")
t:near(2 * math.pi * rg.frequency, 70.84, 0.003, "Goland: DLM flutter frequency [rad/s] (regression)")
t:ok(rg.speed > 137, "Goland: the 3-D DLM flutter speed is above the strip-theory values")
local rgk = g:flutter{ method = "dlm", rho = 1.02, V = { from = 50, to = 300, step = 5 }, solver = "k" }
t:near(rgk.speed, rg.speed, 0.01, "Goland: K agrees with p-k")

-- Patil-Hodges-Cesnik HALE wing at 20 km (Patil, Hodges and Cesnik 2001): strip theory
-- 32.21 m/s at 22.61 rad/s, divergence 37.29 m/s.
-- 64 x 8 boxes: the spanwise convergence of this AR-32 wing is slow
-- (16 x 4 gives 10 % less)
local h = ttail.case("hale", { nspan = 64, nchord = 8 })
local rh = h:flutter{ method = "dlm", altitude = 20000, V = { from = 5, to = 60, step = 1 } }
report("HALE DLM p-k", rh)
t:near(rh.speed, 31.568, 0.003, "HALE: DLM flutter speed (regression)")
t:near(2 * math.pi * rh.frequency, 23.537, 0.003, "HALE: DLM flutter frequency [rad/s] (regression)")
t:near(rh.speed, 32.21, 0.05, "HALE: within 5 % of the strip-theory reference")
local div
for _, p in ipairs(rh.points) do if p.kind == "divergence" then div = p end end
t:ok(div ~= nil, "HALE: divergence found in the range")
if div then
  print(("# HALE DLM divergence %.3f m/s (strip theory 37.29)"):format(div.speed))
  t:near(div.speed, 37.29, 0.10, "HALE: divergence within 10 % of strip theory")
end

-- CSIR wind-tunnel T-tail (paper table 1): first three modes, 2.1 %
-- damping each, rho = 1.0757; panels fin 12 x 12, stabilisers 20 x 10.
local w = ttail.case("windtunnel_ttail")
for _, floor in ipairs{ true, false } do
  local r = w:flutter{ method = "dlm", rho = 1.0757, V = { from = 5, to = 100, step = 1 }, nmodes = 3,
                       damping = { zeta = { 0.021 } }, floor = floor }
  report("wind-tunnel T-tail DLM p-k, floor " .. (floor and "on" or "off"), r)
  t:ok(r.speed and r.speed > 30 and r.speed < 60,
    ("wind-tunnel T-tail, floor %s: DLM flutter between 30 and 60 m/s"):format(floor and "on" or "off"), r.speed)
end
t:done()
