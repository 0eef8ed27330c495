-- Plates of shell elements (m:shell, ttail-methods(7) section 2.6) against
-- the closed forms of Leissa, "Vibration of Plates" (NASA SP-160, 1969),
-- nu = 0.3: lambda = omega a^2 sqrt(rho t / D). Square plate of side a,
-- clamped on all four edges (table 4.23) and cantilevered from one edge
-- (table 4.51). Thin (a/t = 100), so that shear deformation changes lambda
-- by less than 0.1 %; the tolerance 1 % is the discretisation error of the
-- meshes used (measured below 0.6 % at 16 and 20 elements a side).
local t = require("ttail.tap").new()

local a, th, E, nu, rho = 1, 0.01, 70e9, 0.3, 2700
local D = E * th ^ 3 / (12 * (1 - nu ^ 2))

local function plate(n, opts)
  local m = ttail.model { name = "plate" }
  local function nm(i, j) return "p" .. i .. "_" .. j end
  for i = 0, n do
    for j = 0, n do m:node { nm(i, j), at = { a * i / n, a * j / n, 0 } } end
  end
  local prop = { thickness = th, E = E, nu = nu, density = rho, lumped = opts.lumped }
  local function shell(nodes)
    local p = { nodes = nodes }
    for k, v in pairs(prop) do p[k] = v end
    m:shell(p)
  end
  for i = 0, n - 1 do
    for j = 0, n - 1 do
      local q = { nm(i, j), nm(i + 1, j), nm(i + 1, j + 1), nm(i, j + 1) }
      if opts.tri then
        shell { q[1], q[2], q[3] }
        shell { q[1], q[3], q[4] }
      else
        shell(q)
      end
    end
  end
  for k = 0, n do
    m:clamp(nm(0, k))
    if opts.all then
      m:clamp(nm(n, k)); m:clamp(nm(k, 0)); m:clamp(nm(k, n))
    end
  end
  local md = m:modes { n = 4 }
  local lam = {}
  for i = 1, 4 do lam[i] = md.frequency[i] * 2 * math.pi * a ^ 2 / math.sqrt(D / (rho * th)) end
  return lam, m
end

-- Consistent mass converges from above as h^2 (1.5 % high at 20x20 for
-- the second mode), lumped mass faster: the consistent-mass values are
-- checked within 2 % and their Richardson extrapolation from 16x16 and
-- 20x20 within 0.5 %, the lumped-mass ones within 1 %.
local cccc = { 35.985, 73.394, 73.394 }
local c16 = plate(16, { all = true })
for _, lumped in ipairs { false, true } do
  local lam = plate(20, { all = true, lumped = lumped })
  for i = 1, 3 do
    t:near(lam[i], cccc[i], lumped and 0.01 or 0.02,
      ("clamped square plate, 20x20 MITC4, %s mass: lambda_%d = %.3f (Leissa %.3f)"):format(
        lumped and "lumped" or "consistent", i, lam[i], cccc[i]))
    if not lumped then
      local ex = (400 * lam[i] - 256 * c16[i]) / 144
      t:near(ex, cccc[i], 0.005,
        ("clamped square plate, consistent mass extrapolated from 16x16 and 20x20: lambda_%d = %.3f"):format(i, ex))
    end
  end
end

local cfff = { 3.4917, 8.5246, 21.429 }
local lam, m = plate(16, {})
for i = 1, 3 do
  t:near(lam[i], cfff[i], 0.01,
    ("cantilever square plate, 16x16 MITC4: lambda_%d = %.4f (Leissa %.4f)"):format(i, lam[i], cfff[i]))
end
local lt = plate(16, { tri = true })
for i = 1, 3 do
  t:near(lt[i], cfff[i], 0.02,
    ("cantilever square plate, 16x16x2 triangles: lambda_%d = %.4f (Leissa %.4f, 2 %%)"):format(i, lt[i], cfff[i]))
end

-- messages
t:raises(function() m:shell { nodes = { "p0_0", "p1_0" }, thickness = th, E = E } end,
  "m:shell: option 'nodes' must list 3 or 4 nodes %(got 2%)", "two nodes refused")
t:raises(function() m:shell { nodes = { "p0_0", "p1_0", "p1_1", "p0_1" }, E = E } end,
  "m:shell: option 'thickness' is required", "thickness required")
t:raises(function() m:shell { nodes = { "p0_0", "p1_1", "p1_0", "p0_1" }, thickness = th, E = E } end,
  "m:shell: a shell element's nodes must make a convex polygon", "crossed quadrilateral refused")
t:raises(function() m:shell { nodes = { "p0_0", "p1_0", "p1_1" }, thickness = th, E = E, membrane = { 1, 0, 0, 0, 1, 0, 0, 0, 1 } } end,
  "m:shell: option 'thickness' and option 'membrane' exclude each other", "isotropic and matrix forms exclusive")
t:raises(function() m:shell { nodes = { "p0_0", "p1_0", "p1_1" }, thickness = th, E = E, colour = 1 } end,
  "m:shell: unknown option 'colour'", "unknown option named")
-- the matrix form gives the isotropic plate back
local m2 = ttail.model { name = "one" }
for i, x in ipairs { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 } } do m2:node { "n" .. i, at = x } end
local c = E / (1 - nu ^ 2)
local Q = { c, nu * c, 0, nu * c, c, 0, 0, 0, E / (2 * (1 + nu)) }
local A, B = {}, {}
for i = 1, 9 do A[i] = Q[i] * th; B[i] = Q[i] * th ^ 3 / 12 end
local G = E / (2 * (1 + nu)) * th * 5 / 6
m2:shell { nodes = { "n1", "n2", "n3", "n4" }, membrane = A, bending = B, shear = { G, 0, 0, G }, mass_area = rho * th }
m2:clamp("n1"); m2:clamp("n2")
local m3 = ttail.model { name = "two" }
for i, x in ipairs { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 } } do m3:node { "n" .. i, at = x } end
m3:shell { nodes = { "n1", "n2", "n3", "n4" }, thickness = th, E = E, nu = nu, density = rho }
m3:clamp("n1"); m3:clamp("n2")
t:near(m2:modes { n = 1 }.frequency[1], m3:modes { n = 1 }.frequency[1], 1e-12, "matrix form = isotropic form")
-- the strain energy of a mass-normalised mode is omega^2/2, all in the shells
local mm = m:modes { n = 2 }
local en = mm:energy(2)
t:ok(#en == 1 and en[1].part == "shells" and en[1].kind == "deformation", "the energy is the shells'")
t:near(en[1].energy, mm.omega and mm.omega[2] ^ 2 / 2 or (2 * math.pi * mm.frequency[2]) ^ 2 / 2, 1e-9,
  "shell strain energy of mode 2 = omega^2/2")
-- the writer writes shells now (tests/io/bdf_write.lua): written and read back, the same mode
local out = os.tmpname()
t:ok(m3:write_bdf(out, { rho = 1.225, V = { 10 } }) == out, "a deck is written with its shells")
t:near(ttail.read_bdf(out, { warn = function() end }):modes { n = 1 }.frequency[1], m3:modes { n = 1 }.frequency[1],
  1e-9 * m3:modes { n = 1 }.frequency[1], "and reads back with the same mode")
os.remove(out)
t:done()
