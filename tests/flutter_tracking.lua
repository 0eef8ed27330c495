-- Mode tracking through a frequency crossing: the typical section plus an
-- uncoupled third mode whose aerodynamic stiffness (force q c xi3) pulls
-- its frequency (with some aerodynamic damping) from above the pitch mode down through both section modes
-- to static divergence at V = 3.2. Every curve must keep its own shape.
local t = require("ttail.tap").new()

local a, xt, mu, r2, sigma = -0.2, 0.1, 20, 0.24, 0.4
local m = mu * math.pi
local w3, Vd = 1.2, 3.2
local c3 = m * w3 ^ 2 / (0.5 * Vd ^ 2)          -- divergence of mode 3 at Vd (rho = 1)
local M = ttail.matrix{ { m, m * xt, 0 }, { m * xt, m * r2, 0 }, { 0, 0, m } }
local K = ttail.matrix{ { m * sigma ^ 2, 0, 0 }, { 0, m * r2, 0 }, { 0, 0, m * w3 ^ 2 } }

local function cmul(x, y) return { x[1] * y[1] - x[2] * y[2], x[1] * y[2] + x[2] * y[1] } end
local function Q(k)
  local C = { ttail.theodorsen(k) }
  local w = { 1, k * (0.5 - a) }
  local p2, p4 = 2 * math.pi, 4 * math.pi
  local Cik, Cw = cmul(C, { 0, k }), cmul(C, w)
  return ttail.cmatrix{
    { { p2 * k * k - p4 * Cik[1], -p4 * Cik[2] }, { -p2 * a * k * k - p4 * Cw[1], -p2 * k - p4 * Cw[2] }, 0 },
    { { -p2 * a * k * k + p4 * (a + 0.5) * Cik[1], p4 * (a + 0.5) * Cik[2] },
      { p2 * (0.125 + a * a) * k * k + p4 * (a + 0.5) * Cw[1], -p2 * k * (0.5 - a) + p4 * (a + 0.5) * Cw[2] }, 0 },
    { 0, 0, { c3, -2 * math.pi * k } } }     -- some aerodynamic damping on mode 3
end

local kref = { 0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0, 3.0, 4.0 }
for _, solver in ipairs{ "pk", "g" } do
  local r = ttail.flutter{ M = M, K = K, Q = Q, rho = 1, V = { from = 0.3, to = 3.4, step = 0.05 },
                           solver = solver, kref = kref, interp = "spline" }
  t:near(r.speed, 2.1839, 0.005, solver .. ": section flutter unchanged by the third mode")
  t:ok(r.mode == 2, solver .. ": flutter in mode 2", r.mode)
  -- mode 3 keeps its shape (xi3 only), modes 1 and 2 never take it
  local worst3, worst12 = 1, 0
  for i = 1, r.nV do
    for j = 1, 3 do
      local _, _, v = r:eigen(j, i)
      local re, im = v:get(3, 1)
      local a3 = math.sqrt(re * re + im * im)
      if j == 3 then worst3 = math.min(worst3, a3) else worst12 = math.max(worst12, a3) end
    end
  end
  t:ok(worst3 > 0.999, solver .. ": mode 3 stays the uncoupled mode through the crossings", worst3)
  t:ok(worst12 < 1e-3, solver .. ": modes 1 and 2 never switch to it", worst12)
  -- the crossing really happens: f3 starts above f2 and ends below it
  local c, late = r.curves, nil
  for i = 1, r.nV do if math.abs(c[3].V[i] - 3.1) < 1e-9 then late = i end end
  t:ok(c[3].f[1] > c[2].f[1] and c[3].f[late] < c[2].f[late], solver .. ": frequencies cross",
    ("%g %g %g %g"):format(c[3].f[1], c[2].f[1], c[3].f[late], c[2].f[late]))
  if solver == "pk" then
    local div
    for _, p in ipairs(r.points) do
      if p.kind == "divergence" and p.mode == 3 then div = p end
    end
    t:ok(div ~= nil, "pk: divergence of mode 3 found")
    if div then t:near(div.speed, Vd, 1e-3, "pk: divergence speed of mode 3") end
  end
end

-- A hump mode: one degree of freedom (M = K = 1, b = rho = 1) whose
-- aerodynamic damping turns negative in a band of reduced frequency,
-- Q = i k h(k), h = 2 exp(-((k - 1/2)/0.1)^2) - 1. At g = 0 the root is
-- p = i exactly, so flutter starts at V = 1/k+ and ends at V = 1/k-, with
-- k+- = 1/2 +- 0.1 sqrt(ln 2).
local function hump(k)
  local h = 2 * math.exp(-((k - 0.5) / 0.1) ^ 2) - 1
  return ttail.cmatrix{ { { 0, k * h } } }
end
local one = ttail.matrix{ { 1 } }
local kp, km = 0.5 + 0.1 * math.sqrt(math.log(2)), 0.5 - 0.1 * math.sqrt(math.log(2))
-- (Not the g method: its first-order term k h'(k) is large for so sharp a
-- band, and its damping away from g = 0 legitimately differs.)
for _, solver in ipairs{ "pk", "pkb", "k", "ke" } do
  local r = ttail.flutter{ M = one, K = one, Q = hump, rho = 1, V = { from = 1, to = 4, step = 0.1 },
                           solver = solver, exact = true, kref = { 0.1, 1.5 } }
  local on, off
  for _, p in ipairs(r.points) do
    if p.restabilising then off = p else on = p end
  end
  t:ok(on and off and #r.points == 2, solver .. ": onset and re-stabilisation both reported", #r.points)
  if on and off then
    t:near(on.speed, 1 / kp, 1e-3, solver .. ": hump onset speed")
    t:near(off.speed, 1 / km, 1e-3, solver .. ": hump end speed")
    t:ok(on.converged and off.converged and on.kind == "flutter", solver .. ": both converged")
    t:near(r.speed, 1 / kp, 1e-3, solver .. ": r.speed is the onset")
  end
end
t:done()
