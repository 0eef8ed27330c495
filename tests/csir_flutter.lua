-- m:flutter with method "aim" and "csir" on the canonical T-tail
-- (VALIDATION.md 1a): at zero incidence exactly the DLM flutter point
-- (targets CSIR 180 m/s floor on, 199 off; AiM 182 / 201; 5 %); trends
-- with HTP incidence; the result names the method, the toggles and the terms.
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail", { nspan = 12, htp_nspan = 16, nchord = 8 })
local V = { from = 100, to = 300, step = 5 }
local target = { csir = { on = 180, off = 199 }, aim = { on = 182, off = 201 } }
for _, floor in ipairs{ true, false } do
  local d = m:flutter{ method = "dlm", rho = 1.225, V = V, floor = floor, progress = false }
  local key = floor and "on" or "off"
  for _, meth in ipairs{ "aim", "csir" } do
    local r = m:flutter{ method = meth, rho = 1.225, V = V, floor = floor, progress = false }
    t:near(r.speed, d.speed, 1e-9, ("%s, zero incidence, floor %s: the DLM flutter speed"):format(meth, key))
    t:near(r.speed, target[meth][key], 0.05, ("%s, floor %s: %g m/s within 5 %%"):format(meth, key,
      target[meth][key]))
    print(("# %s floor %s: %.2f m/s %.4f Hz (dlm %.2f)"):format(meth, key, r.speed, r.frequency, d.speed))
  end
end

-- toggles and terms in the result
local c = ttail.case("canonical_ttail", { nspan = 6, htp_nspan = 8, nchord = 4 })
local Vc = { from = 80, to = 400, step = 10 }
local r = c:flutter{ method = "csir", rho = 1.225, V = Vc, floor = true, incidence = 3, quadratic = false,
  progress = false }
t:ok(r.method == "csir", "r.method is csir")
local s = tostring(r)
t:ok(s:find("quadratic=off", 1, true) and s:find("chordwise=on", 1, true) and s:find("terms=bc", 1, true)
  and s:find("htp=3deg", 1, true), "print(r): toggles and terms of csir", s)
local ra = c:flutter{ method = "aim", rho = 1.225, V = Vc, floor = true, incidence = 3, cv = 1, progress = false }
t:ok(ra.method == "aim" and tostring(ra):find("cv=1 terms=tilt,qvel,sideslip,quad", 1, true),
  "print(r): toggles and terms of aim")
t:raises(function() c:flutter{ method = "csir", rho = 1.225, V = Vc, cv = 2 } end, "'cv' applies to method",
  "cv only with aim")

-- Flutter against HTP incidence (coarse mesh, floor on). With the first 4
-- modes, an upward HTP load lowers the fin-torsion flutter speed steadily
-- (about 175 -> 111 m/s from 0 to +9 deg, still about 1.75 Hz), a downward
-- one removes it below 400 m/s (AiM at -9 deg: a 3.4 Hz flutter at 387 m/s). With the default 6 modes a branch of modes
-- 5-6 (about 60 Hz, k about 2, where 4 boxes per chord are coarse) flutters
-- at negative incidence, which makes the speed curve non-monotonic
-- (VALIDATION.md 1a asks for a non-monotonic curve; here that is its cause).
for _, meth in ipairs{ "csir", "aim" } do
  local sp4, sp6, line = {}, {}, ""
  local f4 = {}
  for i, inc in ipairs{ -9, -6, -3, 0, 3, 6, 9 } do
    local r4 = c:flutter{ method = meth, rho = 1.225, V = Vc, floor = true, incidence = inc, nmodes = 4,
      progress = false }
    local r6 = c:flutter{ method = meth, rho = 1.225, V = Vc, floor = true, incidence = inc, progress = false }
    sp4[i] = r4.speed or math.huge
    f4[i] = r4.frequency or 0
    sp6[i] = r6.speed or math.huge
    line = line .. (" %+d:%s/%s"):format(inc, r4.speed and ("%.0f"):format(r4.speed) or "stable",
      r6.speed and ("%.0f m/s %.1f Hz"):format(r6.speed, r6.frequency) or "stable")
  end
  t:ok(sp4[5] < sp4[4] and sp4[6] < sp4[5] and sp4[7] < sp4[6] and sp4[7] < 0.8 * sp4[4],
    meth .. ", 4 modes: an upward HTP load lowers the flutter speed", ("%.0f %.0f %.0f %.0f"):format(sp4[4],
      sp4[5], sp4[6], sp4[7]))
  t:ok(f4[7] > 1.5 and f4[7] < 2.0, meth .. ", 4 modes, +9 deg: still fin-torsion flutter", f4[7])
  t:ok(sp4[1] > 300 and sp4[2] > 300 and sp4[3] > 300,
    meth .. ", 4 modes: a downward load raises it above 300 m/s or removes it (-9..-3 deg)")
  local up, down = false, false
  for i = 2, #sp6 do
    if sp6[i] > sp6[i - 1] then up = true elseif sp6[i] < sp6[i - 1] then down = true end
  end
  t:ok(up and down, meth .. ", 6 modes: flutter speed not monotonic in HTP incidence (-9..+9 deg)")
  print(("# %s, floor on, 4 modes / 6 modes:%s"):format(meth, line))
end
-- paper 3.2.4 (without chordwise forces and quadratic modes the flutter mode
-- switches to a much higher-frequency one below about -3 deg; with chordwise
-- forces it does not): printed, not reproduced here (see the report)
for _, chord in ipairs{ false, true } do
  local rr = c:flutter{ method = "csir", rho = 1.225, V = Vc, floor = true, incidence = -6, quadratic = false,
    chordwise = chord, progress = false }
  print(("# csir -6 deg, no hij, chordwise %s: %s"):format(chord and "on" or "off",
    rr.speed and ("%.0f m/s %.2f Hz"):format(rr.speed, rr.frequency) or "stable"))
end
t:done()
