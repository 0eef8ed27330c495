-- m:boundary: predictor-corrector continuation of the flutter boundary
-- against independent sweeps, on the csir case of paper figure 7
-- (canonical T-tail, floor on, no quadratic modes, no chordwise forces:
-- the 1.7 Hz fin-torsion branch gives way to a 61 Hz branch below about
-- -7 deg) over -9..+9 deg at a coarse mesh: the same curve as a 0.5 deg
-- sweep within 0.5 %, every switch found, at most half the solves of a
-- 0.25 deg sweep (73); the options, a parameter function, failures as
-- nil, message. tests/bench/boundary.lua runs the 0.25 deg sweep itself at
-- the default mesh and prints the times.
local t = require("ttail.tap").new()

-- The 61 Hz branch flutters at k = 1.3 to 1.5: Q is tabulated to k = 2 (the
-- default stops at 1 and extrapolates) and, the 4-box chord being coarse for
-- it, a root counts as resolved at 8 boxes per wavelength instead of 12.5
-- (ttail-methods(7) 6.11): enough to test the continuation, not the physics
-- (tests/tterms/csir_flutter.lua has the branch on the default mesh).
local m = ttail.case("canonical_ttail", { nspan = 6, htp_nspan = 8, nchord = 4 })
local flutter = { method = "csir", rho = 1.225, V = { from = 60, to = 360, step = 5 }, floor = true,
  quadratic = false, chordwise = false, boxes_per_wavelength = 8,
  kref = { 0, 0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2, 0.3, 0.5, 1.0, 1.5, 2.0 } }
local function with(extra)
  local o = {}
  for k, v in pairs(flutter) do o[k] = v end
  for k, v in pairs(extra) do o[k] = v end
  return o
end

local from, to, dp = -9, 9, 0.5
local fine = math.floor((to - from) / 0.25 + 0.5) + 1
local sweep = {}
for i = 0, math.floor((to - from) / dp + 0.5) do
  local r = assert(m:flutter(with { incidence = from + i * dp, progress = false }))
  sweep[#sweep + 1] = { param = from + i * dp, speed = r.speed, frequency = r.frequency, mode = r.mode }
end

local b = assert(m:boundary(with { param = "incidence", from = from, to = to, switch_tol = 0.01 }))
print("# " .. tostring(b):gsub("\n", "\n# "))
t:ok(getmetatable(b) and b.solves > 0 and #b.points > 3, "m:boundary returns a result with points and a solve count")
local worst, nsw, found = 0, 0, 0
for i, s in ipairs(sweep) do
  local v, f = b:at(s.param)
  if v then worst = math.max(worst, math.abs(v - s.speed) / s.speed) end
  local n = sweep[i + 1]
  if n and n.mode ~= s.mode then
    nsw = nsw + 1
    for _, sw in ipairs(b.switches) do
      if sw.param >= s.param and sw.param <= n.param and sw.from_mode == s.mode and sw.to_mode == n.mode then
        found = found + 1
      end
    end
  end
end
t:ok(nsw == 1, "the sweep has one switch of the critical mode between -9 and +9 deg", nsw)
t:ok(found == nsw and #b.switches == nsw, "the continuation finds every switch of the sweep, and no other",
  ("%d of %d, %d reported"):format(found, nsw, #b.switches))
t:ok(worst <= 0.005, ("the continuation's curve is the sweep's within 0.5 %% (%.3f %%)"):format(100 * worst))
t:ok(b.solves * 2 <= fine, ("at most half the flutter solves of a 0.25 deg sweep: %d against %d"):format(b.solves,
  fine))
t:ok(b.solves < #sweep, ("fewer than the 0.5 deg sweep's too (%d)"):format(#sweep))
local sw = b.switches[1]
if sw then
  t:ok(sw.param > -9 and sw.param < -6 and math.abs(sw.bracket[2] - sw.bracket[1]) <= 0.01 + 1e-12,
    ("the switch between -9 and -6 deg, at %.3f deg, located to 0.01 deg"):format(sw.param))
  local lo, hi = math.min(sw.from_frequency, sw.to_frequency), math.max(sw.from_frequency, sw.to_frequency)
  t:ok(sw.from_frequency > 50 and sw.to_frequency < 2,
    ("from the high-frequency branch (%.1f Hz) to the fin-torsion one (%.2f Hz)"):format(hi, lo))
  t:ok(math.abs(sw.from_speed - sw.to_speed) < 0.02 * sw.speed,
    "at the switch the two branches flutter at the same speed (the curves cross)")
  local v1 = b:at(sw.bracket[1])
  t:ok(v1 and math.abs(v1 - sw.from_speed) < 1e-6 * v1, "r:at gives the curve up to the switch")
else
  for _ = 1, 4 do t:ok(false, "no switch found") end
end
t:ok(b:at(-8.5) and select(3, b:at(-8.5)) == sweep[1].mode, "beyond the switch r:at follows the other branch")

-- the CSV and the printed table
local dir = os.tmpname()
os.remove(dir)
assert(os.execute("mkdir " .. dir))
local path = assert(b:write(dir .. "/b.csv"))
local f = assert(io.open(path))
local text = f:read("a")
f:close()
t:ok(text:find("# switch param=", 1, true) and text:find("param,speed,frequency,k,mode,segment\n", 1, true),
  "r:write: the switches and the points as CSV")
local rows = 0
for _ in text:gmatch("\n%-?%d[^\n]*") do rows = rows + 1 end
t:ok(rows == #b.points, ("r:write: one row per point (%d)"):format(rows))
t:ok(tostring(b):find("switch at incidence = ", 1, true), "print(r) names the switch")
if ttail.gnuplot() then
  local png = b:plot { output = dir .. "/b.png" }
  local g = png and io.open(png, "rb")
  local size = g and g:seek("end") or 0
  if g then g:close() end
  t:ok(size > 1000, "r:plot writes a PNG", size)
else
  t:skip("r:plot writes a PNG", "gnuplot not installed")
end
os.execute("rm -rf " .. dir)

-- a parameter function: options, or a modified model
local short = { from = -3, to = -4, step = 0.5, switch_tol = 0.05 }
local function opts(extra)
  local o = with(short)
  for k, v in pairs(extra) do o[k] = v end
  return o
end
local bf = assert(m:boundary(opts { param = function(_, v) return { incidence = { htp = v } } end }))
local bi = assert(m:boundary(opts { param = "incidence" }))
t:near(bf.points[#bf.points].speed, bi.points[#bi.points].speed, 1e-9,
  "param as a function returning options: the same boundary as param = \"incidence\"")
local calls = 0
local bm = assert(m:boundary(opts { param = function(_, v)
  calls = calls + 1
  local c = ttail.case("canonical_ttail", { nspan = 6, htp_nspan = 8, nchord = 4 })
  return c, v
end, incidence = 0 }))
t:ok(calls == bm.solves and #bm.points >= 2, "param as a function returning a model: one model per solve")

-- misuse raises, a failing method is nil, message
t:raises(function() m:boundary(with { param = "height", from = 0, to = 1 }) end,
  "m:boundary: option 'param' must be", "unknown param")
t:raises(function() m:boundary(with { param = "aoa", from = 1, to = 1 }) end, "'from' and 'to' must differ",
  "from = to")
t:raises(function() m:boundary(with { param = "aoa", from = 0, to = 1, tol = -1 }) end,
  "option 'tol' must be a positive number", "bad tol")
t:raises(function() m:boundary { param = "aoa", from = 0, to = 1, method = "csir", V = { from = 2, to = 1, step = 1 } } end,
  "option 'V' must be a speed list", "a bad V")
local r, msg = m:boundary(with { param = "aoa", from = 0, to = 1, method = "nosuch" })
t:ok(r == nil and msg:find("^m:boundary: ") and msg:find("nosuch"), "a failing flutter call: nil, message", msg)
t:done()
