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

-- Veering: an aerodynamic stiffness pulls DOF 1 (1.5 rad/s) down through
-- DOF 2 (1.01 rad/s) near V = 1, coupled by c. Nearly uncoupled (c small)
-- it is a crossing and each curve keeps its shape; with real coupling the
-- roots repel and each curve follows its own continuous branch.
local I2 = ttail.matrix{ { 1, 0 }, { 0, 1 } }
local Kv = ttail.matrix{ { 1.5, 0 }, { 0, 1.0201 } }
for _, c in ipairs{ 0.002, 0.02, 0.1 } do
  local function Qv(k)
    return ttail.cmatrix{ { { 0.6, -0.2 * k }, { c, 0 } }, { { c, 0 }, { 0, -0.2 * k } } }
  end
  local r = ttail.flutter{ M = I2, K = Kv, Q = Qv, rho = 1, V = { from = 0.5, to = 1.5, step = 0.02 },
                           exact = true }
  local jump, ordered = 0, true
  for i = 1, r.nV do
    if i > 1 then
      for j = 1, 2 do jump = math.max(jump, math.abs(r.curves[j].f[i] - r.curves[j].f[i - 1])) end
    end
    ordered = ordered and r.curves[1].f[i] < r.curves[2].f[i]
  end
  t:ok(jump < 0.003, ("c = %g: no jump along the curves"):format(c), jump)
  if c < 0.01 then
    local _, _, v = r:eigen(2, r.nV)
    local re, im = v:get(1, 1)
    t:ok(not ordered and re * re + im * im > 0.99, "weak coupling: a crossing, shapes followed")
  else
    t:ok(ordered, ("c = %g: veering, the branches do not swap"):format(c))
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

-- A jump of damping is no root: aerodynamic damping that changes sign
-- abruptly at k = 0.6 gives a crossing that cannot
-- converge; it is reported and flagged, not dropped.
local function step(k)
  return ttail.cmatrix{ { { 0, k * ((k > 0.4 and k < 0.6) and 1 or -1) } } }
end
local rj = ttail.flutter{ M = one, K = one, Q = step, rho = 1, V = { from = 1, to = 2, step = 0.1 }, exact = true }
local pj
for _, p in ipairs(rj.points) do if not p.restabilising then pj = p end end
t:ok(pj ~= nil and pj.converged == false, "a damping jump is reported with converged = false")
if pj then t:near(pj.k, 0.6, 1e-3, "and located at the jump, k = 0.6") end
t:ok(tostring(rj):find("NOT CONVERGED", 1, true), "print(r) flags it")
t:done()
