-- AiM supplementary terms (src/tterms/tterms.c, ttail-methods(7) 4.2): structure of the
-- appended matrix Q_TT = Q_aim - Q_dlm on the loaded canonical T-tail.
-- Tilting, the yaw part of the sideslip term and the quadratic modes are
-- real and independent of k; the velocity terms (fore-aft dynamic
-- pressure, lateral velocity) are imaginary and proportional to k; the
-- fore-aft term scales with cv. The DLM part is the standard DLM of the
-- surfaces without incidence (the paper's DLM: one speed for all incidences).
local t = require("ttail.tap").new()
local m = ttail.case("canonical_ttail", { nspan = 6, htp_nspan = 8, nchord = 4 })
local ks = { 0, 0.1, 0.5 }
local o = { k = ks, nmodes = 3, incidence = 5, floor = true }
-- the DLM part is the standard DLM of the surfaces without incidence
local d = m:gaf{ k = ks, nmodes = 3, floor = true }
local function aim(extra)
  local p = {}
  for k, v in pairs(o) do p[k] = v end
  for k, v in pairs(extra or {}) do p[k] = v end
  p.method = "aim"
  return m:gaf(p)
end
local a = aim()
local function delta(A, B, i, j) local r, im = A:get(i, j); local r2, i2 = B:get(i, j); return r - r2, im - i2 end
local reerr, imerr, lin, scale = 0, 0, 0, 0
for i = 1, 3 do for j = 1, 3 do
  local r0, i0 = delta(a[1], d[1], i, j)
  local r1, i1 = delta(a[2], d[2], i, j)
  local r5, i5 = delta(a[3], d[3], i, j)
  scale = math.max(scale, math.abs(r0), math.abs(i5))
  reerr = math.max(reerr, math.abs(r1 - r0), math.abs(r5 - r0))
  imerr = math.max(imerr, math.abs(i0))
  lin = math.max(lin, math.abs(i5 - 5 * i1))
end end
t:ok(scale > 0, "the terms are present at 5 deg", scale)
t:ok(reerr <= 1e-12 * scale, "Re(Q_TT) does not depend on k", reerr)
t:ok(imerr <= 1e-12 * scale, "Q_TT(k = 0) is real", imerr)
t:ok(lin <= 1e-12 * scale, "Im(Q_TT) is proportional to k", lin)

-- cv: Q(cv) - Q(0) is imaginary and proportional to cv
local q1, q3 = aim{ cv = 0, k = 0.1 }, aim{ cv = 2, k = 0.1 }
local q2 = aim{ cv = 1, k = 0.1 }
local re, prop, size = 0, 0, 0
for i = 1, 3 do for j = 1, 3 do
  local r31, i31 = delta(q3, q1, i, j)
  local _, i21 = delta(q2, q1, i, j)
  re = math.max(re, math.abs(r31)); prop = math.max(prop, math.abs(i31 - 2 * i21))
  size = math.max(size, math.abs(i31))
end end
t:ok(size > 0 and re <= 1e-14 and prop <= 1e-12 * size, "cv term: imaginary, proportional to cv", size)

-- m:flutter at zero incidence: no steady load, the DLM flutter point; with
-- 4 modes the AiM flutter speed falls steadily with HTP incidence (about
-- 218 m/s at -9 deg, 177 at 0, 154 at +9, fin torsion throughout): the
-- AiM terms alone do not give the non-monotonic curve of the paper, which
-- CSIR gives through its chordwise forces and induced-velocity terms
-- (tests/csir_flutter.lua).
local Vc = { from = 80, to = 400, step = 10 }
local sp = {}
for i, inc in ipairs{ -9, 0, 9 } do
  local r = m:flutter{ method = "aim", rho = 1.225, V = Vc, floor = true, incidence = inc, nmodes = 4,
    progress = false }
  sp[i] = r.speed
  print(("# aim, 4 modes, %+d deg: %.1f m/s %.2f Hz"):format(inc, r.speed, r.frequency))
end
t:ok(sp[1] > sp[2] and sp[2] > sp[3] and sp[1] / sp[3] > 1.2, "aim: flutter speed falls with HTP incidence")
t:done()
