-- UVLM of the canonical T-tail at HTP incidence (loaded steady state; paper
-- figures 5-9): the flutter speed is not monotonic
-- in incidence (fin torsion below fin bending); without chordwise forces
-- and quadratic modes the flutter mode at negative incidence switches to a
-- much higher-frequency one, with chordwise forces it stays fin torsion;
-- whole-tail angle of attack differs from HTP incidence.
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail", { nchord = 8, nspan = 12, htp_nspan = 24 })
local V = { from = 60, to = 340, step = 20 }
local function run(o)
  o.V, o.rho, o.floor = V, 1.225, false
  o.method = "uvlm"
  return assert(m:flutter(o))
end

local speeds, line = {}, {}
for i, inc in ipairs{ -6, -3, 0, 3, 6 } do
  local r = run{ incidence = { htp = inc } }
  speeds[i] = r.speed
  line[#line + 1] = ("%+d deg %.1f m/s %.3f Hz"):format(inc, r.speed, r.frequency)
  t:ok(r.mode == 1 or r.mode == 2, ("%+d deg: a fin mode flutters (mode %d, %.2f Hz)"):format(inc, r.mode, r.frequency))
end
print("# HTP incidence: " .. table.concat(line, "; "))
local imax = 1
for i = 2, #speeds do if speeds[i] > speeds[imax] then imax = i end end
t:ok(imax > 1 and imax < #speeds, "flutter speed is not monotonic in HTP incidence (maximum inside the range)")
-- Both the UVLM and the CSIR method find nose-down incidence lowers the
-- speed; by how much is open (flat junction 174, CSIR 183 m/s at -6 deg;
-- the extend junction 108 m/s, ttail-methods(7) 5.10), so only the sign is
-- held here and the size in tests/uvlm_csir.lua.
t:ok(speeds[1] < speeds[3], "negative incidence lowers the flutter speed", speeds[1], speeds[3])

local on = run{ incidence = { htp = -6 }, quadratic = false, chordwise = true }
local off = run{ incidence = { htp = -6 }, quadratic = false, chordwise = false }
print(("# -6 deg, no quadratic modes: chordwise on %.1f m/s %.2f Hz; off %s"):format(on.speed, on.frequency,
  off.speed and ("%.1f m/s %.2f Hz"):format(off.speed, off.frequency) or "stable"))
t:ok(on.frequency < 2.5, "-6 deg with chordwise forces: fin torsion flutter", on.frequency)
t:ok(not off.speed or off.frequency > 10 * on.frequency,
  "-6 deg without chordwise forces and quadratic modes: a much higher-frequency mode (or none)")

local ia = run{ aoa = 3 }
local ih = run{ incidence = { htp = 3 } }
print(("# +3 deg: whole-tail angle of attack %.1f m/s, HTP incidence %.1f m/s"):format(ia.speed, ih.speed))
t:ok(math.abs(ia.speed / ih.speed - 1) > 0.01, "whole-tail angle of attack and HTP incidence differ")
t:raises(function() m:flutter{ method = "uvlm", V = V, incidence = { fin = 2 } } end, "has no pivot", "incidence needs a pivot")
t:done()
