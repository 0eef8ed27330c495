-- UVLM of the canonical T-tail at HTP incidence (loaded steady state; paper
-- figures 5-9): the flutter speed is not monotonic
-- in incidence (fin torsion below fin bending); without chordwise forces
-- and quadratic modes the flutter mode at large negative incidence switches
-- to a much higher-frequency one (paper: below about -3 deg; with the wake's
-- shape convected, ttail-methods(7) 5.2, at -9 deg on 16 chordwise boxes,
-- not yet at -6; with a frozen wake already at -3), with chordwise forces
-- it stays fin torsion; whole-tail angle of attack differs from HTP incidence.
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail", { nchord = 8, nspan = 12, htp_nspan = 24 })
local V = { from = 60, to = 340, step = 20 }
local function run(o)
  o.V, o.rho, o.floor = V, 1.225, false
  o.method = "uvlm"
  return assert(m:flutter(o))
end

local speeds, line = {}, {}
for i, inc in ipairs{ -6, -3, 0, 3, 6, 9 } do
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
-- held here and the size in tests/uvlm/uvlm_csir.lua.
t:ok(speeds[1] < speeds[3], "negative incidence lowers the flutter speed", speeds[1], speeds[3])

local m16 = ttail.case("canonical_ttail", { nchord = 16 })
local function run16(o)
  o.V, o.rho, o.floor, o.method, o.quadratic, o.incidence = V, 1.225, false, "uvlm", false, -9
  return assert(m16:flutter(o))
end
local on, off = run16{ chordwise = true }, run16{ chordwise = false }
local frozen = run16{ chordwise = false, incidence = -3, wake_motion = "frozen" }
print(("# -9 deg, no quadratic modes: chordwise on %.1f m/s %.2f Hz; off %s"):format(on.speed, on.frequency,
  off.speed and ("%.1f m/s %.2f Hz"):format(off.speed, off.frequency) or "stable"))
t:ok(on.frequency < 2.5, "-9 deg with chordwise forces: fin torsion flutter", on.frequency)
t:ok(not off.speed or off.frequency > 10 * on.frequency,
  "-9 deg without chordwise forces and quadratic modes: a much higher-frequency mode (or none)")
t:ok(frozen.frequency > 10 * on.frequency, "a frozen wake switches already at -3 deg", frozen.frequency)

local ia = run{ aoa = 3 }
local ih = run{ incidence = { htp = 3 } }
print(("# +3 deg: whole-tail angle of attack %.1f m/s, HTP incidence %.1f m/s"):format(ia.speed, ih.speed))
t:ok(math.abs(ia.speed / ih.speed - 1) > 0.01, "whole-tail angle of attack and HTP incidence differ")
t:raises(function() m:flutter{ method = "uvlm", V = V, incidence = { fin = 2 } } end, "has no pivot", "incidence needs a pivot")
t:done()
