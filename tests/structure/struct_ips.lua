-- The infinite plate spline (m:plate_spline, ttail-methods(7) 3.2): a plane
-- of nodes moving rigidly is interpolated exactly, in and off the nodes'
-- plane and between them; the spline passes through the nodes' normal
-- displacements of an elastic plate.
local t = require("ttail.tap").new()

-- Nodes on a tilted 4x3 grid linked rigidly to a centre on springs.
local m = ttail.model { name = "ips" }
local a, b = math.rad(20), math.rad(-35)
local e1 = { math.cos(a), math.sin(a), 0 }
local e2 = { -math.sin(a) * math.cos(b), math.cos(a) * math.cos(b), math.sin(b) }
local function at(x, y) return { 2 + x * e1[1] + y * e2[1], 1 + x * e1[2] + y * e2[2], 0.5 + x * e1[3] + y * e2[3] } end
local c = at(0.4, 0.3)
m:node { "c", at = c }
m:mass { at = "c", mass = 3, inertia = { 1, 2, 3, 0.1, 0.2, 0.3 } }
m:spring { at = "c", k = { 1e3, 2e3, 3e3, 4e3, 5e3, 6e3 } }
local names = { "ips" }
for i = 0, 3 do
  for j = 0, 2 do
    local nm = ("n%d%d"):format(i, j)
    m:node { nm, at = at(i * 0.35 + 0.07 * j, j * 0.4 - 0.05 * i) }
    m:link("c", nm)
    names[#names + 1] = nm
  end
end
m:plate_spline(names)
local md = m:modes { n = 6 }
local n = { e1[2] * e2[3] - e1[3] * e2[2], e1[3] * e2[1] - e1[1] * e2[3], e1[1] * e2[2] - e1[2] * e2[1] }
local function dot(u, v) return u[1] * v[1] + u[2] * v[2] + u[3] * v[3] end
local worst_u, worst_t = 0, 0
for j = 1, 6 do
  local uc, tc = md:shape(j, "c")
  for _, q in ipairs { { 0.1, 0.2 }, { 1.5, 0.9 }, { -0.7, 1.4 }, { 0.35, 0.0 }, { 3.0, -2.0 } } do
    local p = at(q[1], q[2])
    local u, th = md:shape(j, p, "ips")
    local d = { p[1] - c[1], p[2] - c[2], p[3] - c[3] }
    local rig = { uc[1] + tc[2] * d[3] - tc[3] * d[2], uc[2] + tc[3] * d[1] - tc[1] * d[3], uc[3] + tc[1] * d[2] - tc[2] * d[1] }
    local scale = math.max(math.abs(uc[1]), math.abs(uc[2]), math.abs(uc[3]), math.abs(tc[1]), math.abs(tc[2]), math.abs(tc[3]))
    worst_u = math.max(worst_u, math.abs(dot(u, n) - dot(rig, n)) / scale,
      math.abs(u[1] - dot(u, n) * n[1]) / scale)
    local tn = dot(tc, n)
    for k = 1, 3 do worst_t = math.max(worst_t, math.abs(th[k] - (tc[k] - tn * n[k])) / scale) end
  end
end
t:ok(worst_u < 1e-9, ("rigid plane: the normal displacement exact, none in the plane (error %.1e)"):format(worst_u))
t:ok(worst_t < 1e-9, ("rigid plane: the rotation's in-plane components exact, none about the normal (error %.1e)"):format(worst_t))

-- An elastic plate: the spline through its nodes' normal displacements.
local p = ttail.model { name = "plate" }
local nm = {}
for i = 0, 4 do
  for j = 0, 4 do
    local s = ("p%d_%d"):format(i, j)
    p:node { s, at = { i * 0.25, j * 0.25, 0 } }
    nm[#nm + 1] = s
  end
end
for i = 0, 3 do
  for j = 0, 3 do
    p:shell { nodes = { ("p%d_%d"):format(i, j), ("p%d_%d"):format(i + 1, j), ("p%d_%d"):format(i + 1, j + 1),
      ("p%d_%d"):format(i, j + 1) }, thickness = 0.01, E = 7e10, density = 2700 }
  end
end
for j = 0, 4 do p:clamp(("p0_%d"):format(j)) end
table.insert(nm, 1, "sp")
p:plate_spline(nm)
local pm = p:modes { n = 3 }
local worst = 0
for j = 1, 3 do
  for i = 2, #nm do
    local un = pm:shape(j, nm[i])
    local us = pm:shape(j, p:node(nm[i]), "sp")
    worst = math.max(worst, math.abs(us[3] - un[3]))
  end
end
t:ok(worst < 1e-9, ("elastic plate: the spline passes through every node's normal displacement (error %.1e)"):format(worst))

t:raises(function() p:plate_spline { "line", "p0_0", "p1_0", "p2_0" } end,
  "m:plate_spline: the nodes of a plate spline lie on a line %(they must span a plane%)", "collinear nodes refused")
t:raises(function() p:plate_spline { "two", "p0_0", "p1_0" } end,
  "m:plate_spline: spline 'two' needs at least 3 nodes %(got 2%)", "two nodes refused")
t:raises(function() p:plate_spline { "sp", "p0_0", "p1_0", "p1_1" } end,
  "m:plate_spline: 'sp' is already a name of the model", "a name taken refused")
t:done()
