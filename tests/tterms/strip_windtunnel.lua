-- The CSIR wind-tunnel T-tail (paper figure 4a): the flutter speed falls as
-- the HTP incidence rises from -6 to +10 deg, a conventional swept T-tail
-- with fin torsion above fin bending, for both T-tail methods; the standard
-- DLM gives one speed for all. Floor on (the fin stands on the tunnel
-- wall), first three modes, 2.1 % damping each, rho = 1.0757 kg/m3.
-- csir at -6 deg: the fin-bending branch's hump stays just below zero
-- damping (g = -0.008 near 65 m/s; +0.063 at -5 deg), so its flutter moves
-- to another crossing, 118.6 m/s at 5.2 Hz: still falling with incidence,
-- but far above the paper's range there. The UVLM (flat junction, 16
-- chordwise boxes on both surfaces, where it is within 1 % of 24) falls
-- too, and from -4 to +10 deg the three T-tail methods agree within 10 %
-- of each other at equal CL_htp (paper figure 4b), aim within 7 % of csir
-- (measured 6 % at -4 deg: 50.4 against 47.6 m/s); at -6 deg the
-- fin-bending hump stays below zero damping for all three (aim 114.9,
-- uvlm 107.8, csir 122.0 m/s). AiM's paper variant (ttail-methods(7) 4.2)
-- agrees as well here: the swept bound vortex's terms it lacks are left
-- out of the default too.
local t = require("ttail.tap").new()
local w = ttail.case("windtunnel_ttail")
local wu = ttail.case("windtunnel_ttail", { nchord = 16, htp_nchord = 16 })
local incidences = { -6, -4, -2, 2, 6, 10 }
local speeds, CL, CLm = {}, {}, {}
for _, meth in ipairs { "aim", "csir", "uvlm", "dlm" } do
  speeds[meth], CLm[meth] = {}, {}
  local line = ""
  for i, inc in ipairs(incidences) do
    local r = (meth == "uvlm" and wu or w):flutter { method = meth, rho = 1.0757, V = { from = 10, to = 150, step = 2 },
      nmodes = 3, damping = { zeta = { 0.021 } }, floor = true, incidence = inc, progress = false }
    speeds[meth][i] = r.speed
    CLm[meth][i] = r.CL_htp
    if meth == "csir" then CL[i] = r.CL_htp end
    line = line .. ("  %+d deg (CL_htp %+.3f): %s"):format(inc, r.CL_htp,
      r.speed and ("%.1f m/s %.2f Hz mode %d"):format(r.speed, r.frequency, r.mode) or "stable")
  end
  print("# " .. meth .. ":" .. line)
end
for _, meth in ipairs { "aim", "csir", "uvlm" } do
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
-- speed at csir's CL_htp, linear in CL on the method's own segment that
-- holds it (the last one beyond its ends), from -4 deg on
local function at_cl(meth, cl)
  local c, v = CLm[meth], speeds[meth]
  local i = 3
  while i < #incidences and cl > c[i] do i = i + 1 end
  return v[i - 1] + (cl - c[i - 1]) / (c[i] - c[i - 1]) * (v[i] - v[i - 1])
end
for i = 2, #incidences do
  local a, c, u = at_cl("aim", CL[i]), speeds.csir[i], at_cl("uvlm", CL[i])
  local lo, hi = math.min(a, c, u), math.max(a, c, u)
  t:ok(hi / lo < 1.10, ("CL_htp %+.3f: aim %.1f, csir %.1f, uvlm %.1f m/s within 10 %% of each other (figure 4b)")
    :format(CL[i], a, c, u))
  t:near(a, c, 0.07, ("CL_htp %+.3f: aim within 7 %% of csir (figure 4b)"):format(CL[i]))
end
t:done()
