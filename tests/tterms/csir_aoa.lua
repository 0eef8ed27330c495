-- Whole T-tail at an angle of attack versus HTP incidence, floor off
-- (paper 3.2.5), CSIR, canonical T-tail on a coarse mesh
-- with 4 modes. In body axes the free stream then has a component along
-- the fin's span: the bent fin sees it as sideslip (weathercock). Paper:
-- with chordwise forces the trend of flutter speed against AoA reverses
-- over most of the range; dropping quadratic modes and chordwise forces
-- errs by about 100 m/s (conservative) for AoA >= 3 deg, diminishing with
-- the angle, and by as much as 180 m/s (non-conservative) at AoA = -9 deg.
-- GAFs at k = 0.1: the slope of Im(Q12)/k against the angle is 4.24 times
-- larger for AoA than for incidence, that of Im(Q21)/k 1.98 times smaller.
-- Not reproduced: without quadratic modes and chordwise forces the paper's
-- flutter speed falls steadily with AoA; ttail's stays within 10 % of its
-- zero-AoA value, and so does the UVLM's on the same toggles (the wake's
-- shape following the free stream, ttail-methods(7) 4.3 and 5.2).
local t = require("ttail.tap").new()
local c = ttail.case("canonical_ttail", { nspan = 6, htp_nspan = 8, nchord = 4 })
local Vc = { from = 30, to = 500, step = 10 }
local angles = { -9, -6, -3, 0, 3, 6, 9 }
local function sweep(extra)
  local sp, line = {}, ""
  for i, a in ipairs(angles) do
    local o = { method = "csir", rho = 1.225, V = Vc, floor = false, nmodes = 4, aoa = a, progress = false }
    for k, v in pairs(extra or {}) do o[k] = v end
    local r = c:flutter(o)
    sp[i] = r.speed or math.huge
    line = line .. (" %+d:%s"):format(a, r.speed and ("%.0f"):format(r.speed) or "stable")
  end
  return sp, line
end
local full, lf = sweep()
local bare, lb = sweep{ quadratic = false, chordwise = false }
print("# csir, AoA, floor off, full:" .. lf)
print("# csir, AoA, floor off, no hij, no Fx:" .. lb)
local flat = true
for i = 1, #bare do flat = flat and math.abs(bare[i] / bare[4] - 1) < 0.10 end
t:ok(flat, "no hij, no Fx: flutter speed within 10 % of its zero-AoA value (the paper: falls steadily)")
local inc = true
for i = 2, 5 do inc = inc and full[i] > full[i - 1] end
t:ok(inc, "full CSIR: the trend reverses, the speed rises from -9 to +3 deg")
local e3, e6, e9 = full[5] - bare[5], full[6] - bare[6], full[7] - bare[7]
t:ok(e3 > 50 and e3 < 200 and e6 > 50 and e9 > 30 and e9 < e6 and e6 < e3,
  "AoA >= 3 deg: no hij, no Fx conservative by about 100 m/s, diminishing",
  ("%.0f %.0f %.0f"):format(e3, e6, e9))
t:ok(bare[1] - full[1] > 100, "AoA = -9 deg: no hij, no Fx non-conservative by more than 100 m/s",
  bare[1] - full[1])

-- generalised forces at k = 0.1, slopes against the angle (+-1 deg)
local function Q(o) o.k = 0.1; o.nmodes = 2; o.floor = false; o.method = "csir"; return c:gaf(o) end
local a1, a2 = Q{ aoa = 1 }, Q{ aoa = -1 }
local i1, i2 = Q{ incidence = 1 }, Q{ incidence = -1 }
local function slope(A, B, i, j) local _, x = A:get(i, j); local _, y = B:get(i, j); return (x - y) / 2 / 0.1 end
local r12 = slope(a1, a2, 1, 2) / slope(i1, i2, 1, 2)
local r21 = slope(i1, i2, 2, 1) / slope(a1, a2, 2, 1)
local CR = ttail.theodorsen(0.1)
t:near(r21, 1 + CR, 0.10, ("Im(Q21)/k slope: %.2f times smaller for AoA than for incidence, within 10 %% of "
  .. "strip theory's 1 + C'(k) = %.2f (paper 1.98)"):format(r21, 1 + CR))
t:ok(r12 > 2, "Im(Q12)/k slope: several times larger for AoA than for incidence (paper 4.24)", r12)
print(("# slope ratios: Im(Q12)/k AoA/incidence %.2f (paper 4.24), Im(Q21)/k incidence/AoA %.2f (paper 1.98)"):format(r12, r21))
t:done()
