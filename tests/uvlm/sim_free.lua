-- m:simulate with the structure free: the damping and frequency that
-- s:damping fits to the time-marched response against m:flutter's roots
-- (uvlm, the same mesh, convection = "discrete") below and above the
-- flutter speed of the coarse canonical T-tail at 3 deg, the flutter speed
-- bracketed by two marches (ttail-methods(7) 9.4, 9.5); a 1-cosine gust;
-- the far wake kept at its steady shape (near) and its error.
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail", { nspan = 6, nchord = 4, htp_nspan = 12 })
local lin = { method = "uvlm", convection = "discrete", incidence = 3, nmodes = 2, rho = 1.225 }
local function with(a, b)
  local c = {}
  for k, v in pairs(a) do c[k] = v end
  for k, v in pairs(b) do c[k] = v end
  return c
end
local r = assert(m:flutter(with(lin, { V = { from = 60, to = 340, step = 10 } })))
local Vf = r.speed
-- 235.28 m/s with the surface's share of the trailing-edge loads (5.14);
-- 206.55 with the whole lattice's (te_loads = "lattice") on these 4 boxes
t:near(Vf, 235.28, 1e-3, "linear flutter speed of the coarse tail at 3 deg (fin torsion)")
local function march(V)
  return assert(m:simulate { V = V, rho = 1.225, incidence = 3, nmodes = 2, free = true,
    xidot0 = { 0.1, 0.05 }, time = 2, progress = false })
end
-- the linear roots at V: { {g =, f =} per mode }
local function roots(V)
  local rr = assert(m:flutter(with(lin, { V = { V - 20, V } })))
  local out = {}
  for i, c in ipairs(rr.curves) do out[i] = { g = c.g[#c.g], f = c.f[#c.f] } end
  return out
end

-- below (0.87 Vf) and above (1.11 Vf) the flutter speed: every mode's g
-- within 5 % and f within 1 %
for _, V in ipairs { 0.87 * Vf, 1.11 * Vf } do
  local fit = march(V):damping { from = 0.5 }
  local want = roots(V)
  t:ok(#fit == 2, ("V = %g: two roots fitted"):format(V), #fit)
  for i, w in ipairs(want) do
    local best
    for _, d in ipairs(fit) do
      if not best or math.abs(d.f - w.f) < math.abs(best.f - w.f) then best = d end
    end
    print(("# V = %g mode %d: march f %.6g Hz g %.6g, m:flutter f %.6g Hz g %.6g"):format(V, i, best.f, best.g, w.f, w.g))
    t:near(best.f, w.f, 0.01, ("V = %g, mode %d: frequency within 1 %% of m:flutter's"):format(V, i))
    t:near(best.g, w.g, 0.05, ("V = %g, mode %d: damping within 5 %% of m:flutter's"):format(V, i))
  end
end

-- the flutter speed bracketed within 1 %: stable at 0.99 Vf, unstable at 1.01 Vf
local function g1(V)
  local fit = march(V):damping { from = 0.5 }
  return fit[1].g
end
local lo, hi = g1(0.99 * Vf), g1(1.01 * Vf)
print(("# g at 0.99 Vf %.4g, at 1.01 Vf %.4g"):format(lo, hi))
t:ok(lo < 0 and hi > 0, "the march brackets m:flutter's speed within 1 %", lo, hi)

-- a vertical 1-cosine gust of 1.5 m/s and 20 m (10 chords) on the rigid
-- lattice: the HTP's lift rises by at most its quasi-steady value
-- CL_alpha w / V and by more than half of it, and is back after the gust
local s = assert(m:simulate { V = 150, incidence = 3, nmodes = 2, steps = 120, progress = false,
  motion = { mode = 1, k = 0.1, amplitude = 0 }, gust = { amplitude = 1.5, length = 20, start = 0.02 } })
local cl = s:series().CL.htp
local peak = -math.huge
for _, c in ipairs(cl) do peak = math.max(peak, c - cl[1]) end
local qs = cl[1] / math.rad(3) * 1.5 / 150
print(("# gust: peak lift / quasi-steady %.4g"):format(peak / qs))
t:ok(peak > 0.5 * qs and peak < qs, "gust: peak lift between half and all of the quasi-steady value", peak / qs)
t:near(cl[#cl], cl[1], 0.02, "gust: lift back to its steady value 20 m after the gust")

-- the far wake: beyond 3 chords at its steady shape, the first harmonic at
-- k = 0.1 moves by less than 1 % of the column (measured in ttail-methods(7) 9.6)
local function h(near)
  return assert(m:simulate { V = 150, incidence = 3, nmodes = 2, near = near, cycles = 2, progress = false,
    motion = { mode = 1, k = 0.1, amplitude = 1e-3 } }):harmonic()
end
local a, b = h(nil), h(3)
local num, den = 0, 0
for i = 1, 2 do
  local ar, ai = a:get(i, 1)
  local br, bi = b:get(i, 1)
  num, den = num + (ar - br) ^ 2 + (ai - bi) ^ 2, den + ar ^ 2 + ai ^ 2
end
print(("# far wake beyond 3 chords: %.3g of the column"):format(math.sqrt(num / den)))
t:ok(math.sqrt(num / den) < 0.01, "far wake beyond 3 chords at its steady shape: within 1 %", math.sqrt(num / den))

t:raises(function() m:simulate { V = 150, free = true, time = 1, motion = { mode = 1, k = 0.1, amplitude = 1 } } end,
  "option 'motion' does not apply with free = true", "motion with free refused")
t:raises(function() m:simulate { V = 150, steps = 2, motion = { mode = 1, k = 0.1, amplitude = 1 }, xi0 = { 1 } } end,
  "options 'xi0' and 'xidot0' need free = true", "initial state without free")
t:raises(function() m:simulate { V = 150, steps = 2, motion = { mode = 1, k = 0.1, amplitude = 1 }, gust = { amplitude = 1 } } end,
  "gust needs amplitude", "gust without length")

t:done()
