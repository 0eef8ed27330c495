-- m:flutter with method "aim" and "csir" on the canonical T-tail
-- (paper table 2): at zero incidence exactly the DLM flutter point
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

-- CSIR against the linearised UVLM (the flat junction, on 16 chordwise
-- boxes) at positive HTP incidence, floor on: within 5 % at +3, +6 and
-- +9 deg (the paper: within 10 % at +9 deg). The whole range, floor on and
-- off, is tests/uvlm/uvlm_csir.lua.
local m16 = ttail.case("canonical_ttail", { nchord = 16 })
for _, inc in ipairs{ 3, 6, 9 } do
  local u = m16:flutter{ method = "uvlm", rho = 1.225, V = { from = 100, to = 340, step = 20 }, incidence = inc,
    floor = true, progress = false }
  local r = m:flutter{ method = "csir", rho = 1.225, V = { from = 80, to = 400, step = 10 }, incidence = inc,
    floor = true, progress = false }
  t:near(r.speed, u.speed, 0.05, ("%+d deg: csir flutter speed within 5 %% of the UVLM"):format(inc))
  t:near(r.frequency, u.frequency, 0.06, ("%+d deg: csir flutter frequency within 6 %% of the UVLM"):format(inc))
  print(("# %+d deg: csir %.1f m/s %.3f Hz, uvlm %.1f m/s %.3f Hz"):format(inc, r.speed, r.frequency, u.speed,
    u.frequency))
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
t:ok(ra.method == "aim" and tostring(ra):find("cv=1 terms=strip(kj,v0,dv,follow),quad unvalidated=", 1, true),
  "print(r): toggles and terms of aim")
t:raises(function() c:flutter{ method = "csir", rho = 1.225, V = Vc, cv = 2 } end, "'cv' applies to method",
  "cv only with aim")

-- Flutter against HTP incidence (coarse mesh, 4 modes, floor on): CSIR
-- gives a non-monotonic curve (about 155 m/s at -6 deg, 177 at 0, 216 at
-- +6, 202 at +9), the fin-torsion flutter frequency rising with an upward
-- load (1.74 -> 2.3 Hz; the UVLM gives 1.90, 2.11, 2.31 Hz at +3, +6, +9
-- deg, tests/bench/tterms.lua); without quadratic modes and chordwise
-- forces it comes close to AiM without them (paper 3.2.4, figure 7a; an
-- earlier AiM had no chordwise forces and was compared with its quadratic
-- modes on).
local sp, fr, line = {}, {}, ""
for i, inc in ipairs{ -9, -6, -3, 0, 3, 6, 9 } do
  local rr = c:flutter{ method = "csir", rho = 1.225, V = Vc, floor = true, incidence = inc, nmodes = 4,
    progress = false }
  sp[i] = rr.speed or math.huge
  fr[i] = rr.frequency or 0
  line = line .. (" %+d:%s"):format(inc, rr.speed and ("%.0f m/s %.2f Hz"):format(rr.speed, rr.frequency) or "stable")
end
print("# csir, 4 modes, floor on:" .. line)
t:ok(sp[2] < sp[4] and sp[6] > sp[4] and sp[7] < sp[6],
  "csir: flutter speed not monotonic in HTP incidence (down at -6, up at +6, down again at +9)")
t:ok(fr[7] > 2.1 and fr[7] < 2.5 and fr[5] > fr[4] and fr[6] > fr[5],
  "csir: flutter frequency rises with an upward load (about 2.3 Hz at +9 deg)", fr[7])
local function run(meth, inc, extra)
  local o = { method = meth, rho = 1.225, V = Vc, floor = true, incidence = inc, nmodes = 4, progress = false }
  for k, v in pairs(extra or {}) do o[k] = v end
  return c:flutter(o)
end
for _, inc in ipairs{ -3, 3, 9 } do
  local a = run("aim", inc, { quadratic = false, chordwise = false })
  local n = run("csir", inc, { quadratic = false, chordwise = false })
  t:near(n.speed, a.speed, 0.10, ("%+d deg: csir and aim without quadratic modes and chordwise forces within 10 %%")
    :format(inc))
  print(("# %+d deg: aim %.1f m/s, csir (no hij, no Fx) %.1f m/s"):format(inc, a.speed, n.speed))
end
-- quadratic modes: dropping them is conservative on one side of zero
-- incidence and not on the other (paper 3.2.3)
local q3, n3 = run("csir", 6), run("csir", 6, { quadratic = false })
local qm, nm = run("csir", -6), run("csir", -6, { quadratic = false })
print(("# csir +6 deg: %.1f m/s with hij, %.1f without; -6 deg: %.1f with, %.1f without"):format(q3.speed,
  n3.speed, qm.speed, nm.speed))
t:ok(n3.speed < q3.speed and nm.speed > qm.speed,
  "csir: without quadratic modes conservative at +6 deg, non-conservative at -6 deg")
-- paper 3.2.4: without chordwise forces and quadratic modes the flutter
-- mode switches to a much higher-frequency one below about -3 deg (here
-- below about -7 deg, tests/paper/boundary.lua); with chordwise forces it does
-- not (6 modes, as in the default). The high-frequency mode flutters at
-- k = 1.2 to 1.5: beyond the default Q table (k <= 1, extrapolated) and, on
-- the 4-box chord of c, beyond what the mesh resolves (k <= 1.005 at 12.5
-- boxes per wavelength, ttail-methods(7) 6.11), so it runs on the default
-- 8-box chord (k <= 2.01) with Q tabulated to k = 2: 318 m/s, 60.2 Hz.
local c8 = ttail.case("canonical_ttail")
local kref2 = { 0, 0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2, 0.3, 0.5, 1.0, 1.5, 2.0 }
local function f6(chord)
  local rr = c8:flutter{ method = "csir", rho = 1.225, V = Vc, floor = true, incidence = -9, quadratic = false,
    chordwise = chord, kref = kref2, progress = false }
  return rr.frequency or 0
end
local hi, lo = f6(false), f6(true)
t:ok(hi > 10, "csir, -9 deg, no hij, no Fx: a high-frequency flutter mode", hi)
t:ok(lo > 0 and lo < 3, "csir, -9 deg, no hij, with Fx: fin flutter", lo)
print(("# csir -9 deg without quadratic modes: %.2f Hz without chordwise forces, %.2f Hz with"):format(hi, lo))
t:done()
