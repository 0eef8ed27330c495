-- m:simulate: the wake geometry at chosen steps (wake_steps, s:geometry),
-- the lattice and wake drawn (s:plot{what = "wake"}) and animated
-- (s:animate, PNGs; skipped without gnuplot), the free wake (rows
-- convected with the induced velocity, ttail-methods(7) 9.2), the
-- session's options, and the REPL command simulate.
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail", { nspan = 6, nchord = 4, htp_nspan = 12 })
local function run(o)
  local c = { V = 150, nmodes = 2, progress = false, motion = { mode = 1, k = 0.1, amplitude = 0 } }
  for k, v in pairs(o) do c[k] = v end
  return assert(m:simulate(c))
end

-- the geometry at the steps asked for: the wake's first row on the moved
-- trailing edge, each later row the one before convected by dxw (prescribed)
local s = run { incidence = 3, steps = 12, wake_steps = 6, motion = { mode = 1, k = 0.3, amplitude = 0.5 } }
local st = s:geometry()
t:ok(#st == 3 and st[1] == 0 and st[2] == 6 and st[3] == 12, "wake_steps = 6: steps 0, 6 and 12 recorded",
  table.concat(st, ","))
local g0, g = s:geometry(0), s:geometry(12)
t:near(g.t, 12 * s.dt, 1e-12, "geometry: the step's time")
-- lines separated by NaN: the lattice has 2 surfaces, the wake 40 rows
t:ok(#g.lattice.x == #g0.lattice.x and #g.wake.x > 5 * #g.lattice.x, "lattice and wake lines",
  #g.lattice.x, #g.wake.x)
local moved = 0
for i, x in ipairs(g.lattice.x) do
  if x == x then moved = math.max(moved, math.abs(g.lattice.y[i] - g0.lattice.y[i])) end
end
t:ok(moved > 1e-3, "the lattice moves with the fin mode", moved)
-- the first surface's wake rows (each a line of N + 1 vertices and a NaN):
-- row 6 at step 12 is row 0 of step 6, the trailing edge then, moved 6 dxw
-- downstream (prescribed wake)
local k = 1
while g.wake.x[k] == g.wake.x[k] do k = k + 1 end
local g6, dx = s:geometry(6), 0.5
-- (the last vertex of the row: the fin's tip, which moves)
local e, r6 = k - 1, 7 * k - 1
t:near(g.wake.x[r6], g6.wake.x[e] + 6 * dx, 1e-12, "prescribed wake: row 6 at step 12 is the edge of step 6, 6 dxw on (x)")
t:near(g.wake.y[r6] + 1, g6.wake.y[e] + 1, 1e-12, "and where it was shed (y)")
t:ok(math.abs(g6.wake.y[e] - g0.wake.y[e]) > 1e-4, "the edge of step 6 had moved", g6.wake.y[e] - g0.wake.y[e])
t:raises(function() s:geometry(5) end, "step 5 was not recorded", "geometry of a step not recorded")
t:raises(function() run { steps = 2, wake_steps = 0 } end, "option 'wake_steps' must be a positive step interval",
  "wake_steps = 0 refused")
t:raises(function() run { steps = 2, wake_steps = { 1, -1 } } end, "entry 2 must be a step number", "negative step refused")

local probe = ttail.gnuplot()
if probe then
  probe:close()
  local txt = s:plot { what = "wake", step = 12, view = "side", term = "dumb", print = false }
  t:ok(type(txt) == "string" and txt:find("wake", 1, true) and txt:find("step 12", 1, true), "plot of the lattice and wake (text)")
  local dir = os.tmpname()
  os.remove(dir)
  assert(os.execute("mkdir " .. dir))
  local files = assert(s:animate { dir = dir, view = "top" })
  local sizes = {}
  for i, f in ipairs(files) do
    local h = io.open(f, "rb")
    sizes[i] = h and h:seek("end") or 0
    if h then h:close() end
  end
  t:ok(#files == 3 and files[3] == dir .. "/wake_0002.png" and sizes[1] > 2000 and sizes[3] > 2000,
    "animate: one PNG per recorded step", table.concat(sizes, ","))
  os.execute("rm -rf '" .. dir .. "'")
else
  t:skip("plot of the lattice and wake (text)", "gnuplot not installed")
  t:skip("animate: one PNG per recorded step", "gnuplot not installed")
end
t:raises(function() s:plot { what = "wake", step = 12, view = "front" } end, "option 'view' must be", "unknown view")
t:raises(function() run({ steps = 1 }):animate { dir = "/tmp" } end, "no step recorded", "animate without wake_steps")

-- the free wake: unloaded (0 deg), the induced velocity is of the order of
-- the motion, so the wake's shape moves the loads at second order: the
-- same first harmonic as the prescribed wake (measured 3e-13 of it)
local function rel(H, G)
  local num, den = 0, 0
  for i = 1, 2 do
    local a, b = H:get(i, 1)
    local c, d = G:get(i, 1)
    num, den = num + (a - c) ^ 2 + (b - d) ^ 2, den + c ^ 2 + d ^ 2
  end
  return math.sqrt(num / den)
end
local mo = { mode = 1, k = 0.1, amplitude = 1e-4 }
local Hp = run({ motion = mo, cycles = 2 }):harmonic()
local Hf = run({ motion = mo, cycles = 2, wake = "free" }):harmonic()
t:ok(rel(Hf, Hp) < 1e-6, "free wake at 0 deg, small motion: the prescribed wake's harmonic", rel(Hf, Hp))
-- loaded (3 deg), no motion: the HTP's downwash carries its wake down
-- (measured: down by up to 0.63 m after 30 m of travel, the tip vortices'
-- roll-up up to 0.13 m)
local f3 = run { incidence = 3, steps = 60, wake = "free", wake_steps = { 60 } }
local p3 = run { incidence = 3, steps = 60, wake_steps = { 60 } }
local gf, gp = f3:geometry(60), p3:geometry(60)
local dmin, sum, n = 0, 0, 0
for i = 1, #gf.wake.z do
  local d = gf.wake.z[i] - gp.wake.z[i]
  if d == d then dmin, sum, n = math.min(dmin, d), sum + d, n + 1 end
end
t:ok(sum / n < 0 and dmin < -0.3 and dmin > -1.5, "free wake at 3 deg: carried down by the downwash", sum / n, dmin)
t:ok(f3.wake == "free" and tostring(f3):find("wake free", 1, true), "the result says its wake model", tostring(f3))
t:raises(function() run { steps = 2, wake = "free", near = 2 } end, "a free wake moves every row: the whole wake must be near",
  "free wake with a far wake refused")

-- the session's incidence applies, as for m:gaf (it did not before)
ttail.options.incidence = 3
local sc = run { steps = 1 }
ttail.options.incidence = nil
local se = run { steps = 1, incidence = 3 }
t:near(sc:series().CL.htp[1], se:series().CL.htp[1], 1e-12, "the session's incidence applies to m:simulate")
t:ok(se:series().CL.htp[1] > 0.1, "and is not zero", se:series().CL.htp[1])

-- the REPL command
local C = require("ttail.commands")
local out = {}
local print0 = print
print = function(...) out[#out + 1] = table.concat({ ... }, "\t") end
rawset(_G, "m", m)
ttail.options.incidence = 3
local ok, err = pcall(C.run, C.find("simulate"), "150 0.1 2")
ttail.options.incidence = nil
print = print0
local text = table.concat(out, "\n")
local d = tonumber(text:match("difference: ([%d.e+-]+) %%"))
t:ok(ok and d and d < 0.1, "REPL simulate: the march within 0.1 % of the linear GAF (measured 0.019 %)", err or text)
t:ok(rawget(_G, "s") and rawget(_G, "s").k == 0.1, "REPL simulate leaves the march in s")
t:raises(function() C.run(C.find("simulate"), "150") end, "simulate: missing argument",
  "REPL simulate without K")
t:done()
