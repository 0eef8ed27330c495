-- m:aic: the PanelAero matrices (validation/panelaero) through the Lua
-- binding, floor and half-model images against explicitly mirrored models,
-- invariance under a rotation about x, bad input.
local t = require("ttail.tap").new()
local vdir = (os.getenv("top_srcdir") or ".") .. "/../shared/validation/panelaero"

local function maxrel(A, B, map)
  local d, s = 0, 0
  for i = 1, A.rows do
    for j = 1, A.cols do
      local ar, ai = A:get(i, j)
      local br, bi
      if map then br, bi = map(i, j) else br, bi = B:get(i, j) end
      d = math.max(d, math.sqrt((ar - br) ^ 2 + (ai - bi) ^ 2))
      s = math.max(s, math.sqrt(br ^ 2 + bi ^ 2))
    end
  end
  return d / s
end

local function read_panels(name)
  local f = io.open(("%s/%s_k0.0_panels.txt"):format(vdir, name))
  if not f then return nil end
  local p = {}
  for line in f:lines() do
    if not line:match("^#") then
      local v = {}
      for x in line:gmatch("%S+") do v[#v + 1] = tonumber(x) end
      p[#p + 1] = { { v[2], v[3], v[4] }, { v[5], v[6], v[7] }, { v[8], v[9], v[10] }, { v[11], v[12], v[13] } }
    end
  end
  f:close()
  return p
end

local function read_q(name, k, n)
  local Q = ttail.cmatrix(n, n)
  local parts = {}
  for _, part in ipairs{ "re", "im" } do
    local f = io.open(("%s/%s_k%.1f_Qjj_%s.txt"):format(vdir, name, k, part))
    if not f then return nil end
    parts[part] = {}
    for line in f:lines() do
      local row = {}
      for x in line:gmatch("%S+") do row[#row + 1] = tonumber(x) end
      parts[part][#parts[part] + 1] = row
    end
    f:close()
  end
  for i = 1, n do for j = 1, n do Q:set(i, j, parts.re[i][j], parts.im[i][j]) end end
  return Q
end

-- a surface over panels first .. first + ns*nc - 1 of a panels file
local function surface_from(m, name, p, first, ns, nc)
  local a, b = p[first + 1], p[first + (ns - 1) * nc + nc]
  local c = p[first + (ns - 1) * nc + 1]
  local r = p[first + nc]
  m:surface{ name, le = { a[1], c[4] }, chord = { r[2][1] - a[1][1], b[3][1] - c[4][1] },
    nspan = ns, nchord = nc }
end

local cases = {
  { name = "rect_AR2_8x4", bref = 0.5, build = function(m, p) surface_from(m, "wing", p, 0, 8, 4) end },
  { name = "ttail_4_4_4", bref = 0.2125, build = function(m, p)
      surface_from(m, "fin", p, 0, 4, 4)
      surface_from(m, "htp_left", p, 16, 4, 4)
      surface_from(m, "htp_right", p, 32, 4, 4)
    end },
}
for _, c in ipairs(cases) do
  local p = read_panels(c.name)
  if not p then
    t:skip(c.name, "no validation data in " .. vdir)
  else
    local m = ttail.model{ bref = c.bref }
    c.build(m, p)
    local b = m:boxes()
    local g = 0
    for i = 1, #p do for k = 1, 4 do for d = 1, 3 do
      g = math.max(g, math.abs(b[i].corners[k][d] - p[i][k][d]))
    end end end
    t:ok(#b == #p and g < 1e-9, ("%s: m:boxes reproduces the panels (max diff %.2g)"):format(c.name, g))
    for _, k in ipairs{ 0.0, 0.1, 0.5 } do
      local Qr = read_q(c.name, k, #p)
      if Qr then
        local d = maxrel(m:aic{ k = k }, Qr)
        t:ok(d < 1e-6, ("%s k_red %.1f: Qjj max relative difference %.2g < 1e-6"):format(c.name, k, d))
      end
    end
  end
end

-- Floor image equals the explicitly mirrored model: a swept fin rooted at
-- z = 0 with an HTP on top; the images are defined so that their normals
-- are the reflected normals (fin bottom to top, HTP right to left).
local h, ns_f, nc = 1.2, 3, 3
local function ttail_model(mirror)
  local m = ttail.model{ bref = 0.5 }
  m:surface{ "fin", le = { { 0, 0, 0 }, { 0.4, 0, h } }, chord = { 1.1, 0.9 }, nspan = ns_f, nchord = nc }
  m:surface{ "htp", le = { { 0.5, -1, h }, { 0.5, 1, h } }, chord = { 0.8, 0.8 }, nspan = 4, nchord = nc }
  if mirror then
    m:surface{ "fin_image", le = { { 0.4, 0, -h }, { 0, 0, 0 } }, chord = { 0.9, 1.1 }, nspan = ns_f, nchord = nc }
    m:surface{ "htp_image", le = { { 0.5, 1, -h }, { 0.5, -1, -h } }, chord = { 0.8, 0.8 }, nspan = 4, nchord = nc }
  end
  return m
end
local nfin, n = ns_f * nc, ns_f * nc + 4 * nc
local function image_of(j)   -- 1-based box of the original -> its image in the mirrored model
  local j0 = j - 1
  if j0 < nfin then
    local s, r = j0 // nc, j0 % nc
    return n + (ns_f - 1 - s) * nc + r + 1
  end
  local s, r = (j0 - nfin) // nc, (j0 - nfin) % nc
  return n + nfin + (4 - 1 - s) * nc + r + 1
end
for _, k in ipairs{ 0, 0.5 } do
  local Qf = ttail_model(false):aic{ k = k, mach = 0.3, floor = true }
  local Qm = ttail_model(true):aic{ k = k, mach = 0.3 }
  local d = maxrel(Qf, nil, function(i, j)
    local ar, ai = Qm:get(i, j)
    local br, bi = Qm:get(i, image_of(j))
    return ar + br, ai + bi
  end)
  t:ok(d < 1e-10, ("floor=true equals the mirrored model, k %.1f, M 0.3 (max rel diff %.2g < 1e-10)"):format(k, d))
end
local Qn = ttail_model(false):aic{ k = 0.5 }
local Qf = ttail_model(false):aic{ k = 0.5, floor = true }
t:ok(maxrel(Qn, Qf) > 1e-3, "the floor changes the AIC")

-- Half model in y = 0: symmetric and antisymmetric against the full wing.
local function wing(y0, sweep)
  local m = ttail.model{ bref = 0.5 }
  m:surface{ "w", le = { { sweep * math.abs(y0), y0, 0 }, { sweep, 1, 0 } }, chord = { 1, 0.6 }, nspan = 4, nchord = 3 }
  return m
end
local full = ttail.model{ bref = 0.5 }
full:surface{ "l", le = { { 0.3, -1, 0 }, { 0, 0, 0 } }, chord = { 0.6, 1 }, nspan = 4, nchord = 3 }
full:surface{ "r", le = { { 0, 0, 0 }, { 0.3, 1, 0 } }, chord = { 1, 0.6 }, nspan = 4, nchord = 3 }
local QF = full:aic{ k = 0.5, mach = 0.5 }
for _, sym in ipairs{ { "symmetric", 1 }, { "antisymmetric", -1 } } do
  local Qh = wing(0, 0.3):aic{ k = 0.5, mach = 0.5, sym = sym[1] }
  local d = maxrel(Qh, nil, function(i, j)
    local ar, ai = QF:get(12 + i, 12 + j)
    local s, r = (j - 1) // 3, (j - 1) % 3
    local br, bi = QF:get(12 + i, (3 - s) * 3 + r + 1)
    return ar + sym[2] * br, ai + sym[2] * bi
  end)
  t:ok(d < 1e-10, ("half model, %s, equals the full wing (max rel diff %.2g)"):format(sym[1], d))
end

-- Invariance under a rigid rotation of the whole geometry about x (25 deg).
local function rot(p, a)
  local c, s = math.cos(math.rad(a)), math.sin(math.rad(a))
  return { p[1], c * p[2] - s * p[3], s * p[2] + c * p[3] }
end
local function rotated(a)
  local m = ttail.model{ bref = 0.5 }
  m:surface{ "fin", le = { rot({ 0, 0, 0 }, a), rot({ 0.4, 0, h }, a) }, chord = { 1.1, 0.9 }, nspan = 3, nchord = 3 }
  m:surface{ "htp", le = { rot({ 0.5, -1, h }, a), rot({ 0.5, 1, h }, a) }, chord = { 0.8, 0.8 }, nspan = 4, nchord = 3 }
  return m
end
for _, sch in ipairs{ "parabolic", "quartic" } do
  local d = maxrel(rotated(25):aic{ k = 0.5, mach = 0.5, scheme = sch }, (rotated(0):aic{ k = 0.5, mach = 0.5, scheme = sch }))
  t:ok(d < 1e-10, ("%s AIC invariant under a rotation about x (max rel diff %.2g < 1e-10)"):format(sch, d))
end
local dq = maxrel(rotated(0):aic{ k = 0.5, scheme = "quartic" }, (rotated(0):aic{ k = 0.5 }))
t:ok(dq > 1e-6 and dq < 0.1, ("quartic and parabolic schemes differ slightly (%.3g)"):format(dq))

-- Bad input
local m = rotated(0)
t:raises(function() m:aic{ mach = 1 } end, "subsonic only", "Mach >= 1")
t:raises(function() m:aic{ mach = -0.1 } end, "'mach'", "negative Mach")
t:raises(function() m:aic{ k = -0.1 } end, "m:aic: option 'k' must be in %[0, 100%] %(got %-0.1%)", "k < 0")
t:raises(function() m:aic{ scheme = "cubic" } end, "'scheme'", "unknown scheme")
t:raises(function() m:aic{ kk = 1 } end, "unknown option 'kk'", "unknown option")
t:raises(function() ttail.model{}:aic{} end, "m:aic: the model has no lifting surfaces", "model without surfaces")
t:done()
