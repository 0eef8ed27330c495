-- The resolved-frequency guard (ttail-methods(7) 6.11): a crossing beyond
-- the reduced frequency the mesh (12.5 boxes per wavelength V/f of the
-- longest box chord) or the Q table resolves is marked, kept in the V-g
-- table with one line saying why, and is never r.speed, compare's row, the
-- explorer's V_F or the f06's FLUTTER line; the session's speeds start where
-- the lowest mode is resolved; speeds too low for any wake are refused.
local t = require("ttail.tap").new()
local C = require("ttail.commands")
local E = require("ttail.explore")

local m = ttail.case("canonical_ttail")
-- 2 m chords of 8 boxes, bref = 1 m: dx = 0.25 m, k_mesh = 2 pi / (12.5 * 0.25)
local KMESH = 2 * math.pi / (12.5 * 0.25)

local function quiet(fn)
  local saved = print
  print = function() end
  local ok, a = pcall(fn)
  print = saved
  if not ok then error(a, 0) end
  return a
end

-- Every point beyond k_resolved is marked, every other one is not.
local function marks_agree(r)
  local kres = r.k_resolved or math.huge
  for _, p in ipairs(r.points) do
    local beyond = p.kind == "flutter" and p.k > kres * (1 + 1e-9)
    if beyond == p.resolved then return false, ("mode %d at %g m/s, k = %g, resolved %s"):format(
      p.mode, p.speed, p.k, tostring(p.resolved)) end
  end
  return true
end

-- r.speed is a resolved onset among r.points.
local function speed_is_resolved(r)
  for _, p in ipairs(r.points) do
    if p.speed == r.speed and p.resolved and not p.restabilising and p.kind == "flutter" then return true end
  end
  return false
end

-- ---- compare at the defaults, floor off and on ----
_G.m = m
local saved_floor = ttail.options.floor
for _, floor in ipairs{ false, true } do
  ttail.options.floor = floor
  local rows = quiet(C.compare)
  local tag = floor and "floor on" or "floor off"
  t:ok(#rows == #ttail.methods, tag .. ": a compare row per method", #rows)
  for _, w in ipairs(rows) do
    local r = w.result
    t:ok(r and w.speed and w.speed >= 100, ("%s: %s's row is a flutter point at >= 100 m/s"):format(tag, w.method),
      w.error or w.speed)
    if r and w.speed then
      t:ok(speed_is_resolved(r) and w.k <= r.k_resolved, ("%s: %s's row is resolved (k %.4f <= %.4f)")
        :format(tag, w.method, w.k, r.k_resolved or math.huge))
      t:ok(marks_agree(r), ("%s: %s marks exactly the points beyond k_resolved"):format(tag, w.method),
        select(2, marks_agree(r)))
      t:near(r.k_mesh, KMESH, 1e-12, ("%s: %s's k_mesh = 2 pi bref / (12.5 dx)"):format(tag, w.method))
    end
    if w.method == "dlm" then
      t:near(w.speed, floor and 182.2 or 200.8, 5e-4, tag .. ": dlm at its known flutter speed")
      t:near(r.k_table, 1, 0, tag .. ": dlm's k_table is the top of the default kref")
    end
    if w.method == "uvlm" then t:ok(r.k_table == nil, tag .. ": the uvlm has no table limit") end
  end
end
ttail.options.floor = saved_floor

-- every solver: the same resolved point on the standard DLM
for _, s in ipairs{ "pk", "pkb", "k", "ke", "g" } do
  local r = m:flutter{ method = "dlm", solver = s, progress = false }
  t:near(r.speed, 200.8, 5e-4, ("dlm %s: the resolved flutter point"):format(s))
  t:ok(marks_agree(r), ("dlm %s: marks agree with k_resolved"):format(s), select(2, marks_agree(r)))
end

-- ---- the session's range starts where the lowest mode is resolved ----
do
  local r = m:flutter{ method = "dlm", progress = false }
  -- mode 1 (1.635 Hz) reaches the table's k = 1 at 2 pi 1.635 / 1 = 10.28 m/s
  t:ok(tostring(r.range_note):find("speeds below 10.28 m/s left out of the default range", 1, true),
    "default range: the note says what was cut", r.range_note)
  t:near(r.curves[1].V[1], 20, 0, "default range: the sweep starts at 20 m/s, not 10")
  t:ok(tostring(r):find("\n  range     speeds below 10.28 m/s", 1, true), "print(r) shows the note")
  local given = m:flutter{ method = "dlm", V = { from = 10, to = 400, step = 10 }, progress = false }
  t:ok(given.range_note == nil and given.curves[1].V[1] == 10, "speeds given in the call are not cut")
  local u = m:flutter{ method = "uvlm", progress = false }
  t:ok(u.range_note == nil and u.curves[1].V[1] == 10,
    "uvlm: no table, mode 1 resolved by the mesh from 5.1 m/s: the default range stays")
end

-- ---- 1 to 40 m/s: no flutter point, and why ----
for _, meth in ipairs{ "uvlm", "dlm", "csir", "aim" } do
  local r = m:flutter{ method = meth, V = { from = 1, to = 40, step = 1 }, rho = 1.225, nmodes = 3,
                       progress = false }
  local s = tostring(r)
  t:ok(r.speed == nil, meth .. " 1..40 m/s: no flutter point", r.speed)
  t:ok(s:find("beyond the resolved k (k <= 2.011 by the mesh (12.5 boxes per wavelength V/f of its 0.25 m box chord)",
    1, true), meth .. " 1..40 m/s: print(r) says why", s)
  t:ok(not s:find("stable throughout", 1, true), meth .. " 1..40 m/s: not 'stable throughout'")
  t:ok(marks_agree(r), meth .. " 1..40 m/s: marks agree with k_resolved", select(2, marks_agree(r)))
  t:ok(s:find("\n  %* beyond the resolved k: ") ~= nil, meth .. ": the V-g table's marks are explained")
  if meth == "uvlm" then
    t:ok(#r.points > 0 and s:find("UNRESOLVED", 1, true), "uvlm 1..40 m/s: the crossings stay, marked")
    t:ok(s:find("no resolved flutter point in the range", 1, true), "uvlm 1..40: no resolved point, said")
    t:ok(E.point_line("uvlm", r):find("^uvlm eig: no resolved flutter point: "),
      "explorer: no V_F, and why", E.point_line("uvlm", r))
  else
    t:ok(s:find("mode 3 up to 40 m/s", 1, true), meth .. " 1..40 m/s: mode 3 (11.4 Hz) beyond k = 1 throughout")
  end
end

-- the REPL's flutter command on such a session: no V_F, and the range cut
do
  local R = require("ttail.repl")
  local saved = {}
  for _, k in ipairs{ "V", "nmodes", "method" } do saved[k] = ttail.options[k] end
  ttail.options.V, ttail.options.nmodes, ttail.options.method = { from = 1, to = 40, step = 1 }, 3, "uvlm"
  local lines = {}
  local p0 = print
  print = function(...)
    local a = table.pack(...)
    for i = 1, a.n do a[i] = tostring(a[i]) end
    lines[#lines + 1] = table.concat(a, "\t", 1, a.n)
  end
  local ok, err = pcall(R.command("flutter", false))
  print = p0
  for _, k in ipairs{ "V", "nmodes", "method" } do ttail.options[k] = saved[k] end
  local out = table.concat(lines, "\n")
  -- whether unresolved crossings remain above the cut depends on the lattice's
  -- high-k roots; what matters is that no V_F is printed
  t:ok(ok and (out:find("^flutter: no resolved flutter point in the speed range  %[")
    or out:find("^flutter: no flutter in the speed range  %[")) and not out:find("V_F", 1, true),
    "flutter command: no V_F", err or out)
  t:ok(out:find("\n  range     speeds below 5.111 m/s left out of the default range: there mode 1 (1.635 Hz) "
    .. "has k above 2.011, beyond what the mesh resolves\n", 1, true), "uvlm: the session's range cut at 5.1 m/s")
end

-- the f06 and CSV headers: the resolved point only
do
  local dir = os.getenv("TMPDIR") or "/tmp"
  local path = ("%s/ttail-guard-%d.f06"):format(dir, math.random(1, 1 << 30))
  local r = m:flutter{ method = "uvlm", V = { from = 1, to = 40, step = 1 }, nmodes = 3, progress = false }
  assert(r:write(path))
  local f = assert(io.open(path)); local text = f:read("a"); f:close()
  t:ok(text:find("\n     FLUTTER    = none resolved\n", 1, true), "f06: no flutter point at 1..40 m/s")
  t:ok(text:find("\n     UNRESOLVED = ", 1, true), "f06: the unresolved crossings said")
  t:ok(#ttail.read_f06(path) == 3, "f06: still one block per mode")
  local d = m:flutter{ method = "dlm", progress = false }
  assert(d:write(path))
  f = assert(io.open(path)); text = f:read("a"); f:close()
  t:ok(text:find("\n     FLUTTER    = 200.79", 1, true), "f06: the resolved flutter point of dlm")
  assert(d:write(path, "csv"))
  f = assert(io.open(path)); text = f:read("a"); f:close()
  t:ok(text:find("\n# flutter=200.79", 1, true) and text:find("resolved=false", 1, true),
    "csv: the resolved point, and the unresolved mode-6 crossing marked")
  os.remove(path)
end

-- ---- the option boxes_per_wavelength ----
do
  local r = m:flutter{ method = "uvlm", V = { from = 10, to = 400, step = 10 }, boxes_per_wavelength = 25,
                       progress = false }
  t:near(r.k_mesh, KMESH / 2, 1e-12, "boxes_per_wavelength = 25 halves k_mesh")
  t:ok(r.boxes_per_wavelength == 25 and marks_agree(r), "and the marks follow it")
  t:raises(function() m:flutter{ method = "dlm", boxes_per_wavelength = 1 } end,
    "m:flutter: option 'boxes_per_wavelength' must be in %[2, 1000%] %(got 1%)", "boxes_per_wavelength below 2")
end

-- ---- a user's table: beyond its top k the root is extrapolated ----
do
  -- the typical section of tests/flutter/flutter_tracking.lua (a = -0.2, xt = 0.1, mu = 20, r2 = 0.24, sigma = 0.4)
  local a, xt, mu, r2, sigma = -0.2, 0.1, 20, 0.24, 0.4
  local mm = mu * math.pi
  local M = ttail.matrix{ { mm, mm * xt }, { mm * xt, mm * r2 } }
  local K = ttail.matrix{ { mm * sigma ^ 2, 0 }, { 0, mm * r2 } }
  local function cmul(x, y) return { x[1] * y[1] - x[2] * y[2], x[1] * y[2] + x[2] * y[1] } end
  local function Q(k)
    local Ck = { ttail.theodorsen(k) }
    local w = { 1, k * (0.5 - a) }
    local p2, p4 = 2 * math.pi, 4 * math.pi
    local Cik, Cw = cmul(Ck, { 0, k }), cmul(Ck, w)
    return ttail.cmatrix{
      { { p2 * k * k - p4 * Cik[1], -p4 * Cik[2] }, { -p2 * a * k * k - p4 * Cw[1], -p2 * k - p4 * Cw[2] } },
      { { -p2 * a * k * k + p4 * (a + 0.5) * Cik[1], p4 * (a + 0.5) * Cik[2] },
        { p2 * (0.125 + a * a) * k * k + p4 * (a + 0.5) * Cw[1], -p2 * k * (0.5 - a) + p4 * (a + 0.5) * Cw[2] } } }
  end
  local V = { from = 0.5, to = 3, step = 0.05 }
  local full = ttail.flutter{ M = M, K = K, Q = Q, rho = 1, V = V, progress = false,
                              kref = { 0, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.6, 0.8, 1.0, 1.5, 2.0 } }
  t:ok(full.speed and full.k < 2 and full.k_table == 2 and full.k_mesh == nil,
    "user table: the flutter point inside the table is resolved", full.k)
  local top = full.k * 0.8
  local short = ttail.flutter{ M = M, K = K, Q = Q, rho = 1, V = V, progress = false,
                               kref = { 0, top / 4, top / 2, top } }
  local p, div
  for _, q in ipairs(short.points) do
    if q.kind == "flutter" then p = q else div = q end
  end
  t:ok(div and div.resolved, "user table: the divergence (k = 0) stays resolved")
  t:ok(short.speed == nil and p and not p.resolved and p.unresolved == "table",
    "user table: a crossing beyond its top k is unresolved (table), never r.speed", p and p.k)
  t:ok(tostring(short):find("by the Q table (extrapolated beyond)", 1, true), "user table: print(r) says why")
  local exact = ttail.flutter{ M = M, K = K, Q = Q, rho = 1, V = V, exact = true, progress = false }
  t:ok(exact.speed and exact.k_resolved == nil, "Q called directly: no limit")
end

-- ---- V -> 0: a clear error for every method ----
for _, meth in ipairs{ "uvlm", "dlm", "csir", "aim" } do
  t:raises(function()
    m:flutter{ method = meth, V = { from = 1e-3, to = 1, step = 1e-3 }, rho = 1.225, nmodes = 3, incidence = 3,
               progress = false }
  end, "^m:flutter: speed 0%.001 m/s is too low: mode 3 %(11%.37 Hz%) would be at k = 7%.15e%+04 "
    .. "%(wavelength V/f = 8%.8e%-05 m%), beyond k = 100 where the steady state and the wake mean nothing; "
    .. "these modes need V >= 0%.715 m/s %(ttail%-methods%(7%) 6%.11%)$", meth .. ": V from 1e-3 to 1 m/s refused")
end
t:raises(function() m:flutter{ method = "dlm", solver = "g", V = { 0.5, 10 }, nmodes = 3, progress = false } end,
  "^m:flutter: speed 0%.5 m/s is too low: ", "dlm g: the same check")
local ok = pcall(m.flutter, m, { method = "uvlm", V = { from = 0.8, to = 2, step = 0.2 }, nmodes = 3,
                                 progress = false })
t:ok(ok, "uvlm from 0.8 m/s, above 0.715 m/s: runs")

t:done()
