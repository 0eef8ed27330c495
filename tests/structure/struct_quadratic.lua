-- Quadratic mode-shape components against finite differences of exact
-- large-rotation kinematics: a rigid arm turned by the exact (Rodrigues)
-- rotation of its rotation vector, and an inextensible beam axis whose
-- tangent is the exactly rotated e1 (a cantilever's tip moves on an arc).
local t = require("ttail.tap").new()

-- Displacement R(v) d - d of the arm d under the exact rotation R(v),
-- written without cancellation (1 - cos = 2 sin^2(phi/2)).
local function rodrigues(v, d)
  local phi = math.sqrt(v[1] ^ 2 + v[2] ^ 2 + v[3] ^ 2)
  if phi == 0 then return { 0, 0, 0 } end
  local k = { v[1] / phi, v[2] / phi, v[3] / phi }
  local omc, s = 2 * math.sin(phi / 2) ^ 2, math.sin(phi)
  local kd = k[1] * d[1] + k[2] * d[2] + k[3] * d[3]
  local kx = { k[2] * d[3] - k[3] * d[2], k[3] * d[1] - k[1] * d[3], k[1] * d[2] - k[2] * d[1] }
  local r = {}
  for a = 1, 3 do r[a] = -d[a] * omc + kx[a] * s + k[a] * kd * omc end
  return r
end

local rotmax = 1   -- largest modal rotation: finite-difference steps scale with it

-- d2 f / dxi_i dxi_j at 0 for f(a, b) (a, b the two modal amplitudes), with
-- Richardson extrapolation of the central difference.
local function mixed(f, h)
  h = h / rotmax
  local function cd(hh)
    local pp, pm, mp, mm = f(hh, hh), f(hh, -hh), f(-hh, hh), f(-hh, -hh)
    local r = {}
    for a = 1, 3 do r[a] = (pp[a] - pm[a] - mp[a] + mm[a]) / (4 * hh * hh) end
    return r
  end
  local c1, c2 = cd(h), cd(h / 2)
  local r = {}
  for a = 1, 3 do r[a] = (4 * c2[a] - c1[a]) / 3 end
  return r
end

local function set_rotmax(md)
  rotmax = 0
  for i = 1, md.n do
    local nodes = md.model:nodes()
    for _, nd in ipairs(nodes) do
      local _, th = md:shape(i, nd.name)
      for a = 1, 3 do rotmax = math.max(rotmax, math.abs(th[a])) end
    end
  end
end

local function close(got, want, tol, name)
  local diff, size = 0, 0
  for a = 1, 3 do
    diff = math.max(diff, math.abs(got[a] - want[a]))
    size = math.max(size, math.abs(want[a]))
  end
  t:ok(size > 0 and diff <= tol * size, name,
    ("got {%.10g, %.10g, %.10g}, want {%.10g, %.10g, %.10g}, relative %.3g"):format(
      got[1], got[2], got[3], want[1], want[2], want[3], size > 0 and diff / size or 0))
end

local function thetas(md, i, j, p, on)
  local _, ti = md:shape(i, p, on)
  local _, tj = md:shape(j, p, on)
  return ti, tj
end

local function comb(a, ti, b, tj)
  return { a * ti[1] + b * tj[1], a * ti[2] + b * tj[2], a * ti[3] + b * tj[3] }
end

-- A cantilever along y with flap, chordwise and torsional flexibility and a
-- cg offset (so its modes mix bending and torsion).
local L, ne = 4.0, 8
local m = ttail.model { name = "arc" }
m:beam { "b", from = { 0.3, 0, 0.1 }, to = { 0.3, L, 0.1 }, elements = ne, EA = math.huge,
  GJ = 3e5, EI_flap = 1e6, EI_chord = 2.5e6, chord_axis = { 1, 0, 0 },
  mass = 20, inertia = 2, cg = 0.25 }
m:clamp("b.root")
local md = m:modes { n = 4 }
set_rotmax(md)

-- Exact axis displacement at span s: integral of R(theta(s')) e1 - e1.
local gx = { 0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263 }
local gw = { 0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269 }
local function axis_exact(i, j, a, b, s)
  local x = { 0, 0, 0 }
  local h = L / ne
  local e = 0
  while e * h < s - 1e-12 do
    local len = math.min(h, s - e * h)
    for g = 1, 4 do
      local y = e * h + gx[g] * len
      local ti, tj = thetas(md, i, j, { 0.3, y, 0.1 }, "b")
      local r = rodrigues(comb(a, ti, b, tj), { 0, 1, 0 })
      for c = 1, 3 do x[c] = x[c] + gw[g] * len * r[c] end
    end
    e = e + 1
  end
  return x
end

for _, pr in ipairs { { 1, 1 }, { 1, 2 }, { 2, 3 }, { 3, 4 }, { 4, 4 } } do
  local i, j = pr[1], pr[2]
  local fd = mixed(function(a, b) return axis_exact(i, j, a, b, L) end, 1e-2)
  local psi = md:quadratic(i, j, "b.tip")
  close(psi, fd, 1e-6, ("cantilever tip on its arc: psi_%d%d vs finite differences"):format(i, j))
end

-- An off-axis point inside an element: axis foreshortening up to its
-- projection, then an exactly rotated rigid arm (torsion turns it too).
local p = { 0.3 + 0.7, 1.37 * L / 2, 0.1 - 0.2 }
for _, pr in ipairs { { 1, 2 }, { 2, 2 }, { 1, 4 } } do
  local i, j = pr[1], pr[2]
  local s = p[2]
  local fd = mixed(function(a, b)
    local x = axis_exact(i, j, a, b, s)
    local ti, tj = thetas(md, i, j, p, "b")
    local r = rodrigues(comb(a, ti, b, tj), { p[1] - 0.3, 0, p[3] - 0.1 })
    return { x[1] + r[1], x[2] + r[2], x[3] + r[3] }
  end, 1e-2)
  local psi = md:quadratic(i, j, p, "b")
  close(psi, fd, 1e-6, ("off-axis point on the beam: psi_%d%d vs finite differences"):format(i, j))
end

-- Rigid arm from a node: the canonical T-tail's HTP tip relative to the fin
-- tip, then the whole chain fin + arm.
local tt = ttail.case("canonical_ttail")
local tm = tt:modes { n = 3 }
set_rotmax(tm)
local tip = tt:node("fin.tip")
local q = { 0.9, 4.0, 6.0 }
local d = { q[1] - tip[1], q[2] - tip[2], q[3] - tip[3] }
for _, pr in ipairs { { 1, 1 }, { 1, 2 }, { 2, 3 } } do
  local i, j = pr[1], pr[2]
  local ti, tj = thetas(tm, i, j, "fin.tip")
  local fd = mixed(function(a, b) return rodrigues(comb(a, ti, b, tj), d) end, 1e-2)
  local pq = tm:quadratic(i, j, q, "fin.tip")
  local pn = tm:quadratic(i, j, "fin.tip")
  close({ pq[1] - pn[1], pq[2] - pn[2], pq[3] - pn[3] }, fd, 1e-6,
    ("rigid arm on the fin tip: psi_%d%d vs exact rotation"):format(i, j))
  -- fin foreshortening: the tip node's own component against the exact axis
  local fin = mixed(function(a, b)
    local x = { 0, 0, 0 }
    for e = 0, 11 do
      for g = 1, 4 do
        local z = (e + gx[g]) * 0.5
        local si, sj = thetas(tm, i, j, { 0.5, 0, z }, "fin")
        local r = rodrigues(comb(a, si, b, sj), { 0, 0, 1 })
        for c = 1, 3 do x[c] = x[c] + gw[g] * 0.5 * r[c] end
      end
    end
    return x
  end, 1e-2)
  close(pn, fin, 1e-6, ("fin tip foreshortening: psi_%d%d vs exact axis"):format(i, j))
end

-- The same cantilever defined from tip to root (clamped at its `to` end):
-- the tree reaches each element from its far node; psi must not change.
local r = ttail.model { name = "reversed" }
r:beam { "b", from = { 0.3, L, 0.1 }, to = { 0.3, 0, 0.1 }, elements = ne, EA = math.huge,
  GJ = 3e5, EI_flap = 1e6, EI_chord = 2.5e6, chord_axis = { 1, 0, 0 },
  mass = 20, inertia = 2, cg = 0.25 }
r:clamp("b.tip")
local rm = r:modes { n = 4 }
for _, pr in ipairs { { 1, 2 }, { 2, 2 }, { 3, 4 } } do
  local i, j = pr[1], pr[2]
  -- mode signs may differ between the two models: compare psi_ij s_i s_j
  local ua, ub = md:shape(i, "b.tip"), rm:shape(i, "b.root")
  local va, vb = md:shape(j, "b.tip"), rm:shape(j, "b.root")
  local function sgn(a, b)
    local k = math.abs(a[1]) > math.abs(a[3]) and 1 or 3
    return (a[k] > 0) == (b[k] > 0) and 1 or -1
  end
  local s = sgn(ua, ub) * sgn(va, vb)
  local pa = md:quadratic(i, j, p, "b")
  local pb = rm:quadratic(i, j, p, "b")
  close({ s * pb[1], s * pb[2], s * pb[3] }, pa, 1e-9,
    ("beam defined tip to root: same psi_%d%d at an off-axis point"):format(i, j))
end

t:near(md:quadratic(1, 2, "b.root")[1], 0, 1e-14, "psi vanishes at the clamp", true)
t:near(md:quadratic(2, 1, "b.tip")[2], md:quadratic(1, 2, "b.tip")[2], 1e-12, "psi is symmetric in i, j")

t:done()
