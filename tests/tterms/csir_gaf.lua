-- AiM and CSIR generalised forces (src/tterms/tterms.c): exactly the DLM at zero
-- steady load; the quadratic-mode term real, symmetric, proportional to the
-- steady load and mostly on Re(Q22) (fin bending), against the softening
-- the load rotation gives (paper 3.2.3); the k -> 0 real part of the terms
-- against finite differences of the steady VLM loads under a small rigid
-- roll of a loaded stabiliser.
local t = require("ttail.tap").new()

local function maxabs(A)
  local s = 0
  for i = 1, A.rows do for j = 1, A.cols do
    local r, im = A:get(i, j); s = math.max(s, math.sqrt(r * r + im * im))
  end end
  return s
end
local function maxdiff(A, B)
  local s = 0
  for i = 1, A.rows do for j = 1, A.cols do
    local r, im = A:get(i, j); local r2, i2 = B:get(i, j)
    s = math.max(s, math.sqrt((r - r2) ^ 2 + (im - i2) ^ 2))
  end end
  return s
end
local function sub(A, B)
  local C = ttail.cmatrix(A.rows, A.cols)
  for i = 1, A.rows do for j = 1, A.cols do
    local r, im = A:get(i, j); local r2, i2 = B:get(i, j); C:set(i, j, r - r2, im - i2)
  end end
  return C
end

local m = ttail.case("canonical_ttail", { nspan = 6, htp_nspan = 8, nchord = 4 })
local ks = { 0, 0.1, 0.5 }

-- zero incidence on the symmetric T-tail: no steady load, the DLM exactly
for _, floor in ipairs{ true, false } do
  local d = m:gaf{ k = ks, nmodes = 4, floor = floor }
  for _, meth in ipairs{ "aim", "csir" } do
    local q = m:gaf{ method = meth, k = ks, nmodes = 4, floor = floor }
    local worst = 0
    for i = 1, #ks do worst = math.max(worst, maxdiff(q[i], d[i]) / maxabs(d[i])) end
    t:ok(worst <= 1e-10, ("%s = dlm at zero incidence, floor %s (k = 0, 0.1, 0.5)"):format(meth,
      floor and "on" or "off"), worst)
  end
end

-- quadratic-mode term: Q(quadratic) - Q(no quadratic)
local function quad(meth, inc, k)
  local a = m:gaf{ method = meth, k = k or 0.1, nmodes = 3, incidence = inc, floor = true, quadratic = true }
  local b = m:gaf{ method = meth, k = k or 0.1, nmodes = 3, incidence = inc, floor = true, quadratic = false }
  return sub(a, b), b
end
for _, meth in ipairs{ "aim", "csir" } do
  local q2 = quad(meth, 1)
  local q4 = quad(meth, 2)
  local asym, imag = 0, 0
  for i = 1, 3 do for j = 1, 3 do
    local r, im = q2:get(i, j); local r2 = q2:get(j, i)
    asym = math.max(asym, math.abs(r - r2)); imag = math.max(imag, math.abs(im))
  end end
  t:ok(asym <= 1e-14 * maxabs(q2) and imag == 0, meth .. ": dQ(quad) real and symmetric", asym)
  t:near(maxdiff(q4, ttail.cmatrix(3, 3)) / maxdiff(q2, ttail.cmatrix(3, 3)), 2, 0.01,
    meth .. ": doubling the incidence doubles dQ(quad)")
  t:near(q4:get(2, 2), 2 * q2:get(2, 2), 0.01, meth .. ": dQ22(quad) proportional to the incidence")
  local d22 = math.abs(q4:get(2, 2))
  t:ok(d22 > 3 * math.max(math.abs(q4:get(1, 1)), math.abs(q4:get(1, 2))),
    meth .. ": dQ(quad) mostly on Re(Q22) (fin torsion/bending block)",
    ("%.3e vs %.3e, %.3e"):format(q4:get(2, 2), q4:get(1, 1), q4:get(1, 2)))
  -- paper 3.2.3: an upward trim load raises Re(Q22) (softening) through the
  -- rotation of the load; the quadratic modes reduce that slope
  local q4, lin = quad(meth, 4)
  local dlm = m:gaf{ k = 0.1, nmodes = 3, floor = true }   -- the DLM part: no incidence
  local rise = lin:get(2, 2) - dlm:get(2, 2)
  t:ok(rise > 0, meth .. ": upward load raises Re(Q22) without quadratic modes", rise)
  t:ok(q4:get(2, 2) < 0, meth .. ": the quadratic modes reduce Re(Q22) (stiffening for an upward load)",
    q4:get(2, 2))
  print(("# %s at +4 deg, k = 0.1: Re dQ22 linear terms %.4e, quadratic %.4e (DLM Q22 %.4e)"):format(meth,
    rise, q4:get(2, 2), dlm:get(2, 2)))
end

-- chordwise = false drops x force components: the terms change at incidence
do
  local a = m:gaf{ method = "csir", k = 0.1, nmodes = 3, incidence = 5, floor = true }
  local b = m:gaf{ method = "csir", k = 0.1, nmodes = 3, incidence = 5, floor = true, chordwise = false }
  t:ok(maxdiff(a, b) > 1e-3 * maxabs(a), "csir: chordwise=false changes Q at incidence", maxdiff(a, b))
end

-- Rigid roll of a loaded isolated stabiliser about a point 2 m below it (a
-- node on roll/yaw/pitch springs): the steady VLM with the boxes rolled by
-- +-eps gives, by central differences, the k -> 0 generalised forces of the
-- roll column. Roll about the stream direction leaves the flow relative to
-- the surface unchanged, so the whole change is the rotation of the load:
-- AiM's tilting term reproduces it (within 2 %: the terms use the box
-- geometry without incidence, loads along its normals, and the steady load
-- linear in the incidence, 1.6 % below the rotated-box VLM's at 5 deg); CSIR's Kutta-Joukowski loads
-- (bound vortices, chordwise segments, induced velocities moving with the
-- lattice) within 5 %: they also rotate the steady side forces of the
-- inclined chordwise vortices, which a pressure-based VLM does not have.
local rig = ttail.model{ name = "rig", bref = 1 }
rig:node{ "hub", at = { 1.0, 0, 4 } }
rig:mass{ at = "hub", mass = 280, inertia = { 1493, 400, 1557, 0, 0, 0 } }
rig:clamp("hub", "123")
rig:spring{ at = "hub", k = { 0, 0, 0, 1e6, 1e8, 3e6 } }
rig:surface{ "htp", le = { { 0, -4, 6 }, { 0, 4, 6 } }, chord = { 2, 2 }, nspan = 8, nchord = 4,
  structure = "hub", pivot = { 0.5, 0, 6 } }
local md = rig:modes{ n = 3 }
local u, th = md:shape(1, "hub")
t:ok(math.abs(th[1]) > 0.01 and math.abs(th[2]) < 1e-12 * math.abs(th[1]) and math.abs(th[3]) < 1e-12 * math.abs(th[1]),
  "rig: mode 1 is a pure roll")
local eps = 1e-3
local gp = rig:_steady_gforce{ mode = 1, eps = eps, nmodes = 3, incidence = 5 }
local gm = rig:_steady_gforce{ mode = 1, eps = -eps, nmodes = 3, incidence = 5 }
local a0 = rig:gaf{ method = "aim", k = 0, nmodes = 3, incidence = 5, quadratic = false }
local c0 = rig:gaf{ method = "csir", k = 0, nmodes = 3, incidence = 5, quadratic = false }
local d0 = rig:gaf{ k = 0, nmodes = 3 }
for j = 1, 2 do
  local fd = (gp[j] - gm[j]) / (2 * eps)
  t:near(a0:get(j, 1) - d0:get(j, 1), fd - d0:get(j, 1), 0.02,
    ("aim: Q%d1(k=0) = finite differences of the steady VLM within 2 %%"):format(j))
  t:near(c0:get(j, 1) - d0:get(j, 1), fd - d0:get(j, 1), 0.05,
    ("csir: Q%d1(k=0) = finite differences within 5 %%"):format(j))
  print(("# rig Q%d1: fd %.6e aim %.6e csir %.6e dlm %.3e"):format(j, fd, a0:get(j, 1), c0:get(j, 1), d0:get(j, 1)))
end
-- the same on the canonical T-tail (the fixed fin adds interference the
-- terms do not model): printed for the record
do
  local tt = ttail.case("canonical_ttail", { nspan = 6, htp_nspan = 8, nchord = 4, htp = "lumped" })
  local a = tt:gaf{ method = "aim", k = 0, nmodes = 2, incidence = 5, quadratic = false }
  local c = tt:gaf{ method = "csir", k = 0, nmodes = 2, incidence = 5, quadratic = false }
  for i = 1, 2 do
    local p = tt:_steady_gforce{ mode = i, eps = 1e-2, nmodes = 2, incidence = 5 }
    local q = tt:_steady_gforce{ mode = i, eps = -1e-2, nmodes = 2, incidence = 5 }
    for j = 1, 2 do
      print(("# T-tail Q%d%d(k=0), +5 deg: fd %.4e aim %.4e csir %.4e"):format(j, i, (p[j] - q[j]) / 2e-2,
        a:get(j, i), c:get(j, i)))
    end
  end
end

-- misuse is named
t:raises(function() m:gaf{ method = "csir", k = 0.1, nmodes = 2, cv = 1 } end, "m:gaf: option 'cv' applies to method \"aim\" only",
  "cv is an AiM option")
t:raises(function() m:gaf{ method = "aim", k = 0.1, nmodes = 2, sym = "symmetric" } end, "half models are not supported",
  "half models refused")
t:raises(function() m:gaf{ method = "aim", k = 0.1, nmodes = 2, foo = 1 } end, "m:gaf: unknown option 'foo'", "unknown option")
t:raises(function() m:gaf{ method = "aim", k = 0.1 } end, "'nmodes' is required", "nmodes required")
t:done()
