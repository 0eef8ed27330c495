-- The CSIR wind-tunnel T-tail (paper figure 4a): the flutter speed falls as
-- the HTP incidence rises from -6 to +10 deg, a conventional swept T-tail
-- with fin torsion above fin bending, for both T-tail methods; the standard
-- DLM gives one speed for all. Floor on (the fin stands on the tunnel
-- wall), first three modes, 2.1 % damping each, rho = 1.0757 kg/m3.
-- csir at -6 deg: the fin-bending branch's hump stays just below zero
-- damping (g = -0.008 near 65 m/s; +0.063 at -5 deg), so its flutter moves
-- to another crossing, 118.6 m/s at 5.2 Hz: still falling with incidence,
-- but far above the paper's range there.
local t = require("ttail.tap").new()
local w = ttail.case("windtunnel_ttail")
local incidences = { -6, -2, 2, 6, 10 }
local speeds, CL = {}, {}
for _, meth in ipairs { "aim", "csir", "dlm" } do
  speeds[meth] = {}
  local line = ""
  for i, inc in ipairs(incidences) do
    local r = w:flutter { method = meth, rho = 1.0757, V = { from = 10, to = 150, step = 2 }, nmodes = 3,
      damping = { zeta = { 0.021 } }, floor = true, incidence = inc, progress = false }
    speeds[meth][i] = r.speed
    CL[i] = r.CL_htp
    line = line .. ("  %+d deg (CL_htp %+.3f): %s"):format(inc, r.CL_htp,
      r.speed and ("%.1f m/s %.2f Hz mode %d"):format(r.speed, r.frequency, r.mode) or "stable")
  end
  print("# " .. meth .. ":" .. line)
end
for _, meth in ipairs { "aim", "csir" } do
  local s, falls = speeds[meth], true
  for i = 1, #incidences do
    falls = falls and s[i] ~= nil and (i == 1 or s[i] < s[i - 1])
  end
  t:ok(falls, meth .. ": flutter speed falls steadily with HTP incidence from -6 to +10 deg (paper figure 4a)")
end
local same = true
for i = 2, #incidences do same = same and speeds.dlm[i] == speeds.dlm[1] end
t:ok(same, "dlm: one flutter speed for every incidence (the standard DLM has no steady-load terms)")
local up = true
for i = 2, #incidences do up = up and CL[i] > CL[i - 1] end
t:ok(up, "CL_htp rises with incidence")
t:done()
