-- Beam elements against closed-form solutions: uniform cantilever bending
-- and torsion, and a bending-torsion coupled cantilever (Goland wing
-- properties) against its exact frequency equation; the two eigensolvers
-- agree; mechanisms give zero-frequency modes with a warning.
local t = require("ttail.tap").new()

local function cantilever(opts)
  local m = ttail.model { name = "cantilever" }
  m:beam { "wing", from = { 0, 0, 0 }, to = { 0, opts.L, 0 }, elements = opts.elements or 20,
    EA = math.huge, GJ = opts.GJ, EI_flap = opts.EI, EI_chord = opts.EIc or math.huge,
    chord_axis = { 1, 0, 0 }, mass = opts.mass, inertia = opts.inertia, cg = opts.cg or 0 }
  m:clamp("wing.root")
  return m
end

t:run("uniform cantilever", function()
  local L, EI, GJ, mass, I = 5.3, 2.4e6, 4.1e5, 12.5, 0.9
  local md = cantilever { L = L, EI = EI, GJ = GJ, mass = mass, inertia = I }:modes { n = 8 }
  local beta = { 1.8751040687120, 4.6940911329741, 7.8547574382376 }
  local bend, tors = {}, {}
  for i = 1, md.n do
    local d = md:describe(i)
    if d:find("bending$") then bend[#bend + 1] = md.omega[i] end
    if d:find("torsion$") then tors[#tors + 1] = md.omega[i] end
  end
  for k = 1, 3 do
    local want = beta[k] ^ 2 * math.sqrt(EI / (mass * L ^ 4))
    t:near(bend[k], want, 0.005, ("bending mode %d within 0.5 %% of (beta L)^2 sqrt(EI/m L^4)"):format(k))
  end
  for k = 1, 2 do
    local want = (2 * k - 1) * math.pi / (2 * L) * math.sqrt(GJ / I)
    t:near(tors[k], want, 0.005, ("torsion mode %d within 0.5 %% of (2k-1) pi/2L sqrt(GJ/I)"):format(k))
  end
  for i = 1, md.n do
    t:near(md.genmass[i], 1.0, 1e-9, ("mode %d mass-normalised"):format(i))
  end
end)

-- Exact frequency equation of a uniform cantilever with the cg offset c
-- from the elastic axis: EI w'''' = w^2 m (w + c th), GJ th'' = -w^2 (I th + m c w).
-- The transfer matrix exp(A L) of the state (w, w', w'', w''', th, th')
-- maps the free root values (w'', w''', th') to the tip moment, shear and
-- torque, whose determinant vanishes at a natural frequency.
local function expm(A, n)
  local norm = 0
  for i = 1, n do
    local s = 0
    for j = 1, n do s = s + math.abs(A[i][j]) end
    norm = math.max(norm, s)
  end
  local k = 0
  while norm / 2 ^ k > 0.5 do k = k + 1 end
  local S, E, T = {}, {}, {}
  for i = 1, n do
    S[i], E[i], T[i] = {}, {}, {}
    for j = 1, n do
      S[i][j] = A[i][j] / 2 ^ k
      E[i][j] = i == j and 1 or 0
      T[i][j] = E[i][j]
    end
  end
  local function mul(X, Y)
    local Z = {}
    for i = 1, n do
      Z[i] = {}
      for j = 1, n do
        local s = 0
        for l = 1, n do s = s + X[i][l] * Y[l][j] end
        Z[i][j] = s
      end
    end
    return Z
  end
  for p = 1, 30 do
    T = mul(T, S)
    for i = 1, n do for j = 1, n do T[i][j] = T[i][j] / p; E[i][j] = E[i][j] + T[i][j] end end
  end
  for _ = 1, k do E = mul(E, E) end
  return E
end

local function coupled_det(w, p)
  local a, b = w ^ 2 / p.EI, w ^ 2 / p.GJ
  local A = {}
  for i = 1, 6 do A[i] = { 0, 0, 0, 0, 0, 0 } end
  A[1][2], A[2][3], A[3][4], A[5][6] = 1, 1, 1, 1
  A[4][1], A[4][5] = a * p.mass, a * p.mass * p.cg
  A[6][5], A[6][1] = -b * p.inertia, -b * p.mass * p.cg
  for i = 1, 6 do for j = 1, 6 do A[i][j] = A[i][j] * p.L end end
  local E = expm(A, 6)
  -- Lengths scaled to 1: derivatives of the state carry powers of L, which
  -- do not move the zeros.
  local r, c = { 3, 4, 6 }, { 3, 4, 6 }
  local M = {}
  for i = 1, 3 do M[i] = {} for j = 1, 3 do M[i][j] = E[r[i]][c[j]] end end
  return M[1][1] * (M[2][2] * M[3][3] - M[2][3] * M[3][2])
       - M[1][2] * (M[2][1] * M[3][3] - M[2][3] * M[3][1])
       + M[1][3] * (M[2][1] * M[3][2] - M[2][2] * M[3][1])
end

t:run("coupled bending-torsion (Goland properties)", function()
  local chord = 1.8288
  local p = { L = 6.096, EI = 9.77221e6, GJ = 0.987581e6, mass = 35.71, inertia = 8.64,
    cg = (0.43 - 0.33) * chord }
  -- The state uses unscaled derivatives: rescale A by L (dimensionless s).
  local function det(w)
    local q = {}
    for k, v in pairs(p) do q[k] = v end
    return coupled_det(w, q)
  end
  local md = cantilever(p):modes { n = 3 }
  local ok_all = true
  for i = 1, 3 do
    local w0 = md.omega[i]
    local lo, hi = w0 * 0.98, w0 * 1.02
    local flo, fhi = det(lo), det(hi)
    if flo * fhi > 0 then
      ok_all = false
      t:ok(false, ("mode %d: exact root bracketed near %.4g rad/s"):format(i, w0))
    else
      for _ = 1, 60 do
        local mid = 0.5 * (lo + hi)
        local fm = det(mid)
        if fm * flo > 0 then lo, flo = mid, fm else hi = mid end
      end
      t:near(w0, 0.5 * (lo + hi), 0.005,
        ("coupled mode %d (%s) within 0.5 %% of the exact frequency equation"):format(i, md:describe(i)))
    end
  end
  t:ok(ok_all and md:describe(1):find("bending") and md:describe(2):find("torsion"),
    "Goland: first mode bending-dominated, second torsion-dominated")
end)

t:run("dense and subspace solvers agree", function()
  local m = cantilever { L = 10, EI = 3e6, GJ = 2e5, mass = 20, inertia = 1.5, cg = 0.1,
    EIc = 8e7, elements = 120 }
  local a = m:modes { n = 8, method = "dense" }
  local b = m:modes { n = 8, method = "subspace" }
  for i = 1, 8 do
    t:near(b.frequency[i], a.frequency[i], 1e-8, ("mode %d frequency"):format(i))
  end
  for i = 1, 8 do
    local ua, ra = a:shape(i, "wing.tip")
    local ub, rb = b:shape(i, "wing.tip")
    local diff, size = 0, 0
    for k = 1, 3 do
      diff = math.max(diff, math.abs(ua[k] - ub[k]), math.abs(ra[k] - rb[k]))
      size = math.max(size, math.abs(ua[k]), math.abs(ra[k]))
    end
    t:ok(diff <= 1e-6 * size, ("mode %d tip motion agrees (%.2g relative)"):format(i, diff / size))
  end
end)

t:run("mechanism", function()
  local m = ttail.model { name = "free" }
  m:beam { "b", from = { 0, 0, 0 }, to = { 0, 4, 0 }, elements = 6, EA = 1e8, GJ = 1e5,
    EI_flap = 1e6, EI_chord = 1e7, mass = 5, inertia = 0.3 }
  local md = m:modes { n = 8 }
  t:ok(md.nzero == 6, "a free-free beam has six zero-frequency modes (got " .. md.nzero .. ")")
  local zero = true
  for i = 1, 6 do zero = zero and md.frequency[i] == 0 end
  t:ok(zero, "rigid-body modes reported at exactly 0 Hz")
  t:ok(md.frequency[7] > 1, "first elastic mode is finite")
  t:ok(#md.warnings == 1 and md.warnings[1]:find("mechanism"), "warning names the mechanism")
  local sub = m:modes { n = 8, method = "subspace" }
  t:near(sub.frequency[7], md.frequency[7], 1e-8, "subspace solver with a shift agrees on the elastic mode")
  -- a pinned node: clamp translations only, the beam spins about the pin
  local p = ttail.model { name = "pinned" }
  p:beam { "b", from = { 0, 0, 0 }, to = { 0, 4, 0 }, elements = 6, EA = math.huge, GJ = 1e5,
    EI_flap = 1e6, EI_chord = math.huge, mass = 5, inertia = 0.3 }
  p:clamp("b.root", "123")
  local pm = p:modes { n = 4 }
  t:ok(pm.nzero == 3, "pinned beam: three rotations about the pin are free (got " .. pm.nzero .. ")")
end)

t:done()
