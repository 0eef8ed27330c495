-- The sensitivity explorer: a full-screen ncurses page (ttail.curses, the
-- mechanism in src/lua/l_curses.c) over one model. A parameter panel, the
-- flutter point of every method side by side with the change from the
-- previous setting, a V-g chart of the selected method, and the
-- sensitivity dV_F/dp of the selected parameter. See EXPLORER in ttail(1).
--
-- Computing: every change queues jobs (the flutter run of each method at
-- the new setting, the selected method first, then the runs at the
-- parameter stepped once, which give the sensitivity and make the next +
-- instant). Jobs run one at a time inside s:busy, whose watcher thread
-- raises the engine's interrupt flag as soon as a key arrives: the run
-- unwinds with "interrupted", the key is handled and the queue restarts.
-- Finished runs are cached by setting, so nothing is computed twice.
local ttail = require("ttail")

local E = {}

-- The explorer's speeds and the ranges of its settings are the option
-- table's (ttail.speed_ranges, ttail.option_specs).
local DEFAULT_V = ttail.speed_ranges.explore
local SPEC = ttail.option_specs
local CACHE_MAX = 64

-- ---- the model and its scaled versions ----

-- The beam factors are the property scales of ttail.scales, the case's
-- options ("fin.stiffness_scale", "masses_scale") applied in place
-- (m:scale), so a model the explorer leaves in m is a case like any other:
-- r:describe() names the factors, save writes them, ttail.case rebuilds it.
local SC = require("ttail.scales")

local function stiffness_key(beam) return beam .. ".stiffness_scale" end
local function mass_key(beam) return beam .. ".mass_scale" end
local MASSES = "masses_scale"

-- ---- settings ----

local copy = require("ttail.util").plain

-- A stable text of a value: the cache key of a setting.
local function key_of(v)
  if type(v) ~= "table" then return tostring(v) end
  local ks = {}
  for k in pairs(v) do ks[#ks + 1] = k end
  table.sort(ks, function(a, b) return tostring(a) < tostring(b) end)
  local out = {}
  for _, k in ipairs(ks) do out[#out + 1] = tostring(k) .. "=" .. key_of(v[k]) end
  return "{" .. table.concat(out, ",") .. "}"
end

-- Does method accept option key? Option tables are checked before any
-- work, so a run with an invalid density answers at once.
local function accepts(m, method, key, value)
  local ok, err = pcall(m.flutter, m, { method = method, [key] = value, rho = -1 })
  return ok or not tostring(err):find("unknown option '" .. key .. "'", 1, true)
end

-- The settings the explorer starts from: opts, else ttail.options, else
-- the defaults.
local function initial(opts, o)
  local V = opts.V or o.V
  if type(V) ~= "table" or type(V.from) ~= "number" or type(V.to) ~= "number" or type(V.step) ~= "number" then
    V = DEFAULT_V
  end
  local rho = opts.rho or o.rho
  if not rho and o.altitude then rho = ttail.isa(o.altitude).rho end
  local s = {
    incidence = copy(opts.incidence or o.incidence or 0), aoa = opts.aoa or o.aoa or 0,
    floor = opts.floor, quadratic = opts.quadratic, chordwise = opts.chordwise,
    method = opts.method or o.method or SPEC.method.default, solver = opts.solver or o.solver or SPEC.solver.default,
    rho = rho or SPEC.rho.default, V = { from = V.from, to = V.to, step = V.step },
    junction = opts.junction or o.junction, scales = {},
  }
  -- the factors the session's model was loaded with, then those asked for
  for k, v in pairs(o.case_options or {}) do
    if SC.is_scale(k) then s.scales[k] = v end
  end
  for k, v in pairs(opts.scales or {}) do s.scales[k] = v end
  for _, k in ipairs { "floor", "quadratic", "chordwise" } do
    if s[k] == nil then s[k] = o[k] and true or false end
  end
  return s
end

local function method_row(name)
  for _, e in ipairs(ttail.methods) do
    if e.name == name then return e end
  end
end

-- The solver a method runs with: the setting when it accepts it, else its own first.
local function solver_for(method, solver)
  local e = method_row(method)
  if not e then return solver end
  for _, s in ipairs(e.solvers) do
    if s == solver then return solver end
  end
  return e.solvers[1]
end

-- ---- the parameter rows ----

local function fmtnum(v)
  return ("%.6g"):format(v)
end

-- Each row: label, kind (number | bool | choice), get(s), set(s, v),
-- step (numbers), choices, unit, and `fd` (the step of the sensitivity).
local function rows_for(st)
  local rows = {}
  local function num(label, unit, step, get, set, lo, hi)
    rows[#rows + 1] = { label = label, kind = "number", unit = unit, step = step, get = get, set = set,
      lo = lo, hi = hi }
  end
  if type(st.s.incidence) == "table" then
    local names = {}
    for k in pairs(st.s.incidence) do names[#names + 1] = k end
    table.sort(names)
    for _, n in ipairs(names) do
      num("incidence " .. n, "deg", 0.5, function(s) return s.incidence[n] end,
        function(s, v) s.incidence[n] = v end, SPEC.incidence.lo, SPEC.incidence.hi)
    end
  else
    num("incidence", "deg", 0.5, function(s) return s.incidence end, function(s, v) s.incidence = v end,
      SPEC.incidence.lo, SPEC.incidence.hi)
  end
  num("aoa", "deg", 0.5, function(s) return s.aoa end, function(s, v) s.aoa = v end, SPEC.aoa.lo, SPEC.aoa.hi)
  for _, k in ipairs { "floor", "quadratic", "chordwise" } do
    rows[#rows + 1] = { label = k, kind = "bool", get = function(s) return s[k] end,
      set = function(s, v) s[k] = v end }
  end
  local mnames = {}
  for _, e in ipairs(ttail.methods) do mnames[#mnames + 1] = e.name end
  rows[#rows + 1] = { label = "method", kind = "choice", choices = mnames,
    get = function(s) return s.method end, set = function(s, v) s.method = v end, nofd = true }
  local snames = {}
  for _, e in ipairs(ttail.solvers) do snames[#snames + 1] = e.name end
  rows[#rows + 1] = { label = "solver", kind = "choice", choices = snames,
    get = function(s) return s.solver end, set = function(s, v) s.solver = v end }
  num("rho", "kg/m3", 0.05, function(s) return s.rho end, function(s, v) s.rho = v end, 1e-6, 1e4)
  for _, k in ipairs { "from", "to", "step" } do
    num("V " .. k, "m/s", k == "step" and 1 or 10, function(s) return s.V[k] end,
      function(s, v) s.V[k] = v end, 1e-3, 1e5)
    rows[#rows].nofd = true
  end
  if st.junctions then
    rows[#rows + 1] = { label = "junction", kind = "choice", choices = st.junctions,
      get = function(s) return s.junction or "default" end, set = function(s, v) s.junction = v end }
  end
  local function factor(label, key)
    num(label, "x", 0.05, function(s) return s.scales[key] or 1 end,
      function(s, v) s.scales[key] = v ~= 1 and v or nil end, 0.01, 100)
  end
  for _, b in ipairs(st.beams or {}) do
    factor(b .. " stiffness", stiffness_key(b))
    factor(b .. " mass", mass_key(b))
  end
  if (st.nmass or 0) > 0 then factor("lumped masses", MASSES) end
  return rows
end

local function show_value(row, s)
  local v = row.get(s)
  if row.kind == "bool" then return v and "on" or "off" end
  if row.kind == "choice" then return tostring(v) end
  return fmtnum(v) .. " " .. row.unit
end

-- The setting with the row moved one step (dir = 1 or -1): numbers by
-- their step within their bounds, booleans flipped, choices cycled.
local function stepped(row, s, dir)
  local t = copy(s)
  local v = row.get(s)
  if row.kind == "bool" then row.set(t, not v)
  elseif row.kind == "choice" then
    local i = 1
    for j, c in ipairs(row.choices) do if c == v then i = j end end
    row.set(t, row.choices[(i - 1 + dir) % #row.choices + 1])
  else
    local n = v + dir * row.step
    -- On the grid of steps stays on it (no drift of 0.1 + 0.2); off it, a plain step.
    local q = v / row.step
    if math.abs(q - math.floor(q + 0.5)) < 1e-9 then n = (math.floor(q + 0.5) + dir) * row.step end
    row.set(t, math.max(row.lo, math.min(row.hi, n)))
  end
  return t
end

-- ---- running ----

-- The case options of a setting: the case's own and the factors.
local function case_opts_of(st, s)
  local o = {}
  for k, v in pairs(st.case_opts or {}) do o[k] = v end
  for k, v in pairs(s.scales) do o[k] = v end
  return o
end

--- The m:flutter options of a setting for one method (also what the saved
--- script passes).
function E.flutter_opts(s, method, st)
  local o = { method = method, solver = solver_for(method, s.solver), V = copy(s.V), rho = s.rho,
    incidence = copy(s.incidence), aoa = s.aoa, floor = s.floor, progress = false }
  for _, k in ipairs { "quadratic", "chordwise" } do
    if not st or st.takes[method][k] then o[k] = s[k] end
  end
  if s.junction and (not st or st.takes[method].junction) then o.junction = s.junction end
  if st and st.nmodes then o.nmodes = st.nmodes end
  return o
end

-- The slope dg/dV of mode r.mode where it crosses g = 0 at r.speed.
local function slope(r)
  local c = r.curves[r.mode]
  if not c then return nil end
  local best
  for i = 1, #c.V - 1 do
    local a, b = c.V[i], c.V[i + 1]
    if a == a and b == b and c.g[i] == c.g[i] and c.g[i + 1] == c.g[i + 1] and b ~= a then
      local mid = 0.5 * (a + b)
      if not best or math.abs(mid - r.speed) < best[1] then
        best = { math.abs(mid - r.speed), (c.g[i + 1] - c.g[i]) / (b - a) }
      end
    end
  end
  return best and best[2]
end

-- One finished run as the panel needs it; the result itself for plots.
local function summarise(r, err)
  if not r then return { err = tostring(err):gsub("^m:flutter: ", "") } end
  -- V_F is the first resolved flutter point only (ttail-methods(7) 6.11)
  return { r = r, speed = r.speed, frequency = r.frequency, mode = r.mode,
    slope = r.speed and slope(r), solver = r.solver,
    unresolved = not r.speed and require("ttail.flutter").why_unresolved(r) or nil }
end

-- The model of a setting: the session's own, or one copy of the case
-- scaled in place to the setting's factors (m:scale), which keeps the
-- caches of the aerodynamic geometry from one factor to the next.
local function model_for(st, s)
  local k = key_of(s.scales)
  if k == st.model_scales then return st.model end
  if not st.scaled then st.scaled = ttail.case(st.case, st.case_opts) end
  local f = {}
  for name in pairs(SC.factors(st.scaled)) do f[name] = 1 end
  for name, v in pairs(s.scales) do f[name] = v end
  st.scaled:scale(f)
  return st.scaled
end

local function run_one(st, s, method)
  local m = model_for(st, s)
  return m:flutter(E.flutter_opts(s, method, st))
end

local function cache_put(st, k, v, s)
  if not st.cache[k] then
    st.order[#st.order + 1] = k
    if #st.order > CACHE_MAX then
      local old = table.remove(st.order, 1)
      st.cache[old], st.setting[old] = nil, nil
    end
  end
  st.cache[k], st.setting[k] = v, s
end

local function result_of(st, s, method)
  return st.cache[key_of(s) .. "|" .. method]
end

-- The next job: the methods at the setting (the selected one first), then
-- at the stepped setting of the selected row.
local function next_job(st)
  local order = { st.s.method }
  for _, mth in ipairs(st.methods) do
    if mth ~= st.s.method then order[#order + 1] = mth end
  end
  for _, mth in ipairs(order) do
    if not result_of(st, st.s, mth) then return st.s, mth end
  end
  local row = st.rows[st.sel]
  if not row.nofd then
    local t = stepped(row, st.s, 1)
    if key_of(t) ~= key_of(st.s) then
      for _, mth in ipairs(order) do
        if not result_of(st, t, mth) then return t, mth end
      end
    end
  end
  -- the response table of two parameters: the selected method only
  for _, t in ipairs(E.neighbours(st)) do
    if not result_of(st, t, st.s.method) then return t, st.s.method end
  end
end

--- The settings of the two-parameter table (st.sel2 the second axis):
--- each parameter one step down, unchanged and one step up; {} without.
function E.neighbours(st)
  local out = {}
  local r1, r2 = st.rows[st.sel], st.sel2 and st.rows[st.sel2]
  if not r2 or st.sel2 == st.sel or r1.kind ~= "number" then return out end
  for _, d2 in ipairs { -1, 0, 1 } do
    local a = d2 == 0 and copy(st.s) or stepped(r2, st.s, d2)
    for _, d1 in ipairs { -1, 0, 1 } do
      out[#out + 1] = d1 == 0 and a or stepped(r1, a, d1)
    end
  end
  return out
end

-- ---- drawing ----

local function fmt_or(v, f, dash)
  if v == nil then return dash or "" end
  return f:format(v)
end

local function cell(x) return ("%9s"):format(x) end

-- The panel's text for one result: the same words print_points writes.
local function point_words(res)
  if not res then return "..." end
  if res.err then return "error" end
  if not res.speed then return res.unresolved and "unresolved" or "stable" end
  return ("%.2f"):format(res.speed)
end

local function draw_results(scr, st, y, x, w)
  local methods = st.methods
  local head = ("%-9s"):format("")
  for _, m in ipairs(methods) do head = head .. cell(m) end
  scr:put(y, x, head, "bold")
  local lines = {
    { "solver", function(m, r) return r and r.solver or solver_for(m, st.s.solver) end },
    { "V_F m/s", function(_, r) return point_words(r) end },
    { " change", function(m, r)
      local p = st.prev[m]
      if not (r and r.speed and p and p.speed) then return "" end
      return ("%+.2f"):format(r.speed - p.speed)
    end },
    { "f_F Hz", function(_, r) return r and r.speed and ("%.3f"):format(r.frequency) or "" end },
    { "mode", function(_, r) return r and r.mode and tostring(r.mode) or "" end },
    { "dg/dV", function(_, r) return r and r.slope and ("%.2e"):format(r.slope) or "" end },
  }
  for i, l in ipairs(lines) do
    local text = ("%-9s"):format(l[1])
    for _, m in ipairs(methods) do text = text .. cell(l[2](m, result_of(st, st.s, m))) end
    local attr = l[1] == "V_F m/s" and "bold" or nil
    scr:put(y + i, x, text:sub(1, w), attr)
  end
  -- The sensitivity: finite difference over one step of the selected row.
  local row = st.rows[st.sel]
  local yl = y + #lines + 1
  if row.nofd then
    scr:put(yl, x, ("sens.    (none for %s)"):format(row.label):sub(1, w), "dim")
    return yl
  end
  local t = stepped(row, st.s, 1)
  local text
  if row.kind == "number" then
    local h = row.get(t) - row.get(st.s)
    text = ("%-9s"):format("dV/dp")
    for _, m in ipairs(methods) do
      local a, b = result_of(st, st.s, m), result_of(st, t, m)
      text = text .. cell((a and b and a.speed and b.speed and h ~= 0)
        and ("%.3g"):format((b.speed - a.speed) / h) or (a and b) and "--" or "...")
    end
    scr:put(yl, x, text:sub(1, w))
    scr:put(yl + 1, x, ("         m/s per %s, forward step %s"):format(row.unit == "x" and "unit factor"
      or row.unit, fmtnum(h)):sub(1, w), "dim")
  else
    text = ("%-9s"):format("dV " .. show_value(row, t))
    for _, m in ipairs(methods) do
      local a, b = result_of(st, st.s, m), result_of(st, t, m)
      text = text .. cell((a and b and a.speed and b.speed) and ("%+.2f"):format(b.speed - a.speed)
        or (a and b) and "--" or "...")
    end
    scr:put(yl, x, text:sub(1, w))
    scr:put(yl + 1, x, ("         change if %s were %s"):format(row.label, show_value(row, t)):sub(1, w), "dim")
  end
  return yl + 1
end

local function draw_params(scr, st, y0, h, w)
  local n = #st.rows
  if st.sel < st.top + 1 then st.top = st.sel - 1 end
  if st.sel > st.top + h then st.top = st.sel - h end
  for i = 1, math.min(h, n - st.top) do
    local k = st.top + i
    local row = st.rows[k]
    local text = (" %-14s %s"):format(row.label, show_value(row, st.s))
    text = (k == st.sel and ">" or " ") .. text:sub(2)
    scr:put(y0 + i - 1, 0, (text .. (" "):rep(w)):sub(1, w - 1), k == st.sel and "reverse" or nil)
  end
end

--- The V-g chart in a box of the screen: one digit per mode, '-' dashes for
--- g = 0, 'X' at the flutter point. Returns nothing.
local function draw_chart(scr, res, y0, x0, h, w)
  if h < 5 or w < 20 then return end
  local r = res and res.r
  local head = ("V-g %s  - g = 0  digits: modes"):format(r and (r.method .. " " .. r.solver) or "")
  if r and r.speed then head = head .. ("  X flutter %.1f m/s"):format(r.speed) end
  if #head > w and r then   -- narrow: the legend of the marks only
    head = ("V-g %s %s  - g = 0"):format(r.method, r.solver) .. (r.speed and ("  X %.1f"):format(r.speed) or "")
  end
  scr:put(y0, x0, head:sub(1, w), "dim")
  y0, h = y0 + 1, h - 1
  if not r then
    scr:put(y0 + h // 2, x0 + 2, res and res.err and ("no chart: " .. res.err) or "V-g: computing ...", "dim")
    return
  end
  local vlo, vhi, glo, ghi = math.huge, -math.huge, 0, 0.02
  for _, c in ipairs(r.curves) do
    for i, v in ipairs(c.V) do
      local g = c.g[i]
      if v == v and g == g then
        vlo, vhi = math.min(vlo, v), math.max(vhi, v)
        glo, ghi = math.min(glo, g), math.max(ghi, g)
      end
    end
  end
  if vlo >= vhi then return end
  -- Strongly damped modes would squash the crossing: clip the lower axis.
  glo, ghi = math.max(glo, -0.4), math.min(ghi, 0.4)
  if ghi <= glo then ghi = glo + 0.1 end
  local lw = 8                                   -- the g labels
  local pw, ph = w - lw - 1, h - 2               -- plotting cells
  local grid = {}
  for j = 1, ph do grid[j] = {} end
  local function cellof(v, g)
    local cx = math.floor((v - vlo) / (vhi - vlo) * (pw - 1) + 0.5) + 1
    local cy = math.floor((ghi - g) / (ghi - glo) * (ph - 1) + 0.5) + 1
    return cx, cy
  end
  local _, zy = cellof(vlo, 0)
  for cx = 1, pw, 2 do grid[zy][cx] = { "-", nil } end
  for m, c in ipairs(r.curves) do
    local ch = m <= 9 and tostring(m) or string.char(87 + m)   -- 1..9, a..
    local attr = "c" .. ((m - 1) % 6 + 1)
    for i, v in ipairs(c.V) do
      local g = c.g[i]
      if v == v and g == g and g >= glo and g <= ghi then
        local cx, cy = cellof(v, g)
        grid[cy][cx] = { ch, attr }
      end
    end
  end
  local fx, fy
  if r.speed then
    fx, fy = cellof(r.speed, 0)
    grid[fy][fx] = { "X", "bold reverse" }
  end
  for j = 1, ph do
    local g = ghi - (j - 1) / (ph - 1) * (ghi - glo)
    local lab = (j == 1 or j == ph or j == zy) and ("%7.3f"):format(j == zy and 0 or g) or ""
    scr:put(y0 + j - 1, x0, ("%7s|"):format(lab))
    for cx = 1, pw do
      local e = grid[j][cx]
      if e then scr:put(y0 + j - 1, x0 + lw + cx - 1, e[1], e[2]) end
    end
  end
  scr:put(y0 + ph, x0 + lw - 1, "+" .. ("-"):rep(pw))
  local left, right = ("%.0f"):format(vlo), ("%.0f"):format(vhi)
  local line = left .. (" "):rep(math.max(1, (pw - 7) // 2 - #left)) .. "V [m/s]"
  scr:put(y0 + ph + 1, x0 + lw, (line .. (" "):rep(math.max(1, pw - #line - #right)) .. right):sub(1, pw))
end

-- The setting with the row's value left out: settings equal but for row.
local function without(row, s)
  local t = copy(s)
  if row.kind == "number" then row.set(t, 0) else row.set(t, false) end
  return key_of(t)
end

--- The V_F of the selected method at every value of the selected
--- parameter visited so far, the rest of the setting as now: sorted
--- {value, speed} pairs (speed nil when stable).
function E.visited(st)
  local row, out = st.rows[st.sel], {}
  if row.kind ~= "number" then return out end
  local here, seen = without(row, st.s), {}
  for k, res in pairs(st.cache) do
    local s = st.setting[k]
    if s and k:sub(-#st.s.method - 1) == "|" .. st.s.method and not res.err
       and without(row, s) == here and not seen[row.get(s)] then
      seen[row.get(s)] = true
      out[#out + 1] = { row.get(s), res.speed }
    end
  end
  table.sort(out, function(a, b) return a[1] < b[1] end)
  return out
end

-- The V_F-against-parameter chart of the values visited: '*' a point,
-- '@' the current value, 's' stable there.
local function draw_curve(scr, st, y0, x0, h, w)
  local row = st.rows[st.sel]
  if h < 5 or w < 16 then return end
  scr:put(y0, x0, ("V_F(%s) %s"):format(row.label, st.s.method):sub(1, w - 1), "dim")
  local pts = E.visited(st)
  if row.kind ~= "number" then
    scr:put(y0 + 2, x0 + 1, "(a number row)", "dim")
    return
  end
  local plo, phi, vlo, vhi = math.huge, -math.huge, math.huge, -math.huge
  for _, p in ipairs(pts) do
    plo, phi = math.min(plo, p[1]), math.max(phi, p[1])
    if p[2] then vlo, vhi = math.min(vlo, p[2]), math.max(vhi, p[2]) end
  end
  if #pts == 0 then scr:put(y0 + 2, x0 + 1, "computing ...", "dim") return end
  if phi <= plo then plo, phi = plo - row.step, phi + row.step end
  if vhi < vlo then vlo, vhi = 0, 1 end
  if vhi - vlo < 1 then vlo, vhi = vlo - 0.5, vhi + 0.5 end
  local lw = 6
  local pw, ph = w - lw - 2, h - 3
  local cur = row.get(st.s)
  for j = 1, ph do
    local v = vhi - (j - 1) / (ph - 1) * (vhi - vlo)
    local lab = (j == 1 or j == ph) and ("%5.0f"):format(v) or ""
    scr:put(y0 + j, x0, ("%5s|"):format(lab))
  end
  for _, p in ipairs(pts) do
    local cx = math.floor((p[1] - plo) / (phi - plo) * (pw - 1) + 0.5)
    local cy = p[2] and math.floor((vhi - p[2]) / (vhi - vlo) * (ph - 1) + 0.5) + 1 or ph
    local mark = p[1] == cur and "@" or "*"
    scr:put(y0 + cy, x0 + lw + cx, p[2] and mark or "s", p[1] == cur and "bold" or nil)
  end
  scr:put(y0 + ph + 1, x0 + lw - 1, "+" .. ("-"):rep(pw))
  local left, right = fmtnum(plo), fmtnum(phi)
  local line = left .. (" "):rep(math.max(1, pw - #left - #right)) .. right
  scr:put(y0 + ph + 2, x0 + lw, line:sub(1, pw))
end

-- The response table of two parameters: V_F of the selected method at the
-- neighbouring values (rows the second axis, columns the selected row).
local function draw_table(scr, st, y0, x0, h, w)
  local r1, r2 = st.rows[st.sel], st.rows[st.sel2]
  local nb = E.neighbours(st)
  scr:put(y0, x0, ("V_F %s: %s across, %s down"):format(st.s.method, r1.label, r2.label)
    :sub(1, w - 1), "dim")
  if h < 5 then return end
  local head = ("%-10s"):format("")
  for j = 1, 3 do head = head .. ("%9s"):format(fmtnum(r1.get(nb[j]))) end
  scr:put(y0 + 1, x0, head:sub(1, w - 1), "bold")
  for i = 1, 3 do
    local text = ("%-10s"):format(fmtnum(r2.get(nb[3 * i - 2])))
    for j = 1, 3 do
      local res = result_of(st, nb[3 * (i - 1) + j], st.s.method)
      text = text .. ("%9s"):format(point_words(res))
    end
    scr:put(y0 + 1 + i, x0, text:sub(1, w - 1), i == 2 and "bold" or nil)
  end
end

local HELP = {
  "ttail explore: keys",
  "",
  "  up/down, k/j    select a parameter",
  "  left/right, -/+ change it by one step (toggle, next choice)",
  "  enter, e, 0-9   type a value (enter sets it, esc cancels)",
  "  space           toggle on/off",
  "  p               plot the selected method's V-g with gnuplot",
  "                  (a window on a display, else a PNG file)",
  "  s               save the settings as a Lua script",
  "  r               forget the cached results and recompute",
  "  u               undo the last change",
  "  x               second axis: V_F over this row and the selected one",
  "  q               back to the REPL: keep the edits (y) or drop them (n)",
  "  ?               this help (any key closes it)",
  "",
  "Every change recomputes in the background; a key cancels the run.",
  "X in the chart is the flutter point; digits are the modes; - is g = 0.",
  "V_F(p): the flutter speeds of the values visited, @ the current one.",
}

local function draw(scr, st)
  scr:erase()
  local H, W = scr:size()
  st.H, st.W = H, W
  local title = ("ttail explore: %s"):format(st.model.name)
  scr:put(0, 0, title, "bold")
  st.busy_x = math.min(#title + 2, W - 1)
  if st.busy then scr:put(0, st.busy_x + 2, ("computing %s"):format(st.busy), "dim") end
  scr:put(0, math.max(st.busy_x + 24, W - 18), "? help  q quit")
  if st.help then
    for i, l in ipairs(HELP) do scr:put(1 + i, 2, l) end
    scr:refresh()
    return
  end
  local pw = math.min(34, math.max(28, W // 3))
  draw_params(scr, st, 1, H - 2, pw)
  local last = draw_results(scr, st, 1, pw + 1, W - pw - 1)
  local cy = last + 1
  local aw = W - pw - 1
  local cw = aw >= 48 and math.max(20, aw // 3) or 0     -- the V_F curve's width
  local table2 = st.sel2 and #E.neighbours(st) > 0
  if table2 and aw < 90 then cw = 0 end                   -- the table first
  if table2 then
    draw_table(scr, st, cy, pw + 1, H - 1 - cy, aw - cw)
  else
    draw_chart(scr, result_of(st, st.s, st.s.method), cy, pw + 1, H - 1 - cy, aw - cw)
  end
  if cw > 0 then draw_curve(scr, st, cy, pw + 1 + aw - cw, H - 1 - cy, cw) end
  local failed
  for _, m in ipairs(st.methods) do
    local r = result_of(st, st.s, m)
    if not failed and r and r.err then failed = m .. ": " .. r.err end
  end
  local status = st.asking and "keep the edits in the session? y keep, n drop, other key stay"
    or st.prompt and (st.prompt .. st.input .. "_") or st.msg or failed or
    "arrows select/change  e type  p plot  s save  ? help  q quit"
  scr:put(H - 1, 0, status:sub(1, W - 1), (st.prompt or st.asking) and "bold" or "dim")
  scr:refresh()
end

-- ---- keys ----

local function change(st, s)
  if key_of(s) == key_of(st.s) then return end
  for _, m in ipairs(st.methods) do
    local r = result_of(st, st.s, m)
    if r then st.prev[m] = r end
  end
  st.undo[#st.undo + 1] = st.s
  if #st.undo > 100 then table.remove(st.undo, 1) end
  st.s = s
  st.msg = nil
end

local function set_typed(st, text)
  local row = st.rows[st.sel]
  local t = copy(st.s)
  if row.kind == "number" then
    local v = tonumber(text)
    if not v or v ~= v then st.msg = ("%s: '%s' is not a number"):format(row.label, text) return end
    if v < row.lo or v > row.hi then
      st.msg = ("%s: %s is outside [%s, %s]"):format(row.label, text, fmtnum(row.lo), fmtnum(row.hi))
      return
    end
    row.set(t, v)
  elseif row.kind == "bool" then
    local v = ({ on = true, off = false, ["true"] = true, ["false"] = false })[text:lower()]
    if v == nil then st.msg = row.label .. ": on or off" return end
    row.set(t, v)
  else
    local found
    for _, c in ipairs(row.choices) do if c == text:lower() then found = c end end
    if not found then st.msg = ("%s: one of %s"):format(row.label, table.concat(row.choices, ", ")) return end
    row.set(t, found)
  end
  change(st, t)
end

-- The ttail.options keys the explorer sets on q (and the saved script):
-- the session rows of the option table that are settings of the explorer
-- (its toggles and the values it holds), in the table's order; junction
-- when a method takes one and it is set.
local function session_keys(st)
  local keys = {}
  for _, spec in ipairs(SPEC) do
    local k = spec.name
    if spec.in_session and k ~= "junction" and (st.s[k] ~= nil or (spec.type == "bool" and not spec.wrapper)) then
      keys[#keys + 1] = k
    end
  end
  if st.junctions and st.s.junction then keys[#keys + 1] = "junction" end
  return keys
end

-- The settings as a Lua script that, run headless (ttail FILE), prints
-- the flutter point of every method in the words of the result panel.
local function script(st)
  local s = st.s
  local out = { "-- ttail explore settings: run `ttail FILE` to print the flutter points again.",
    ("-- saved %s"):format(os.date("!%Y-%m-%d %H:%M UTC")) }
  local function add(...) out[#out + 1] = string.format(...) end
  local function lit(v)
    if type(v) == "string" then return ("%q"):format(v) end
    if type(v) == "number" then
      if math.type(v) == "integer" then return tostring(v) end
      local short = ("%.15g"):format(v)
      return tonumber(short) == v and short or ("%.17g"):format(v)
    end
    if type(v) ~= "table" then return tostring(v) end
    local ks = {}
    for k in pairs(v) do ks[#ks + 1] = k end
    table.sort(ks, function(a, b) return tostring(a) < tostring(b) end)
    local parts = {}
    for _, k in ipairs(ks) do
      local kk = (type(k) == "string" and k:match("^[%a_][%w_]*$")) and k or ("[" .. lit(k) .. "]")
      parts[#parts + 1] = kk .. " = " .. lit(v[k])
    end
    return "{ " .. table.concat(parts, ", ") .. " }"
  end
  for _, k in ipairs(session_keys(st)) do add("ttail.options.%s = %s", k, lit(st.s[k])) end
  if st.case then
    add("local m = ttail.case(%s, %s)", lit(st.case), lit(case_opts_of(st, s)))
  else
    add("local m = assert(rawget(_G, \"m\"), \"set the global m to the model first\")")
  end
  add("for _, o in ipairs {")
  for _, mth in ipairs(st.methods) do add("  %s,", lit(E.flutter_opts(s, mth, st))) end
  add("} do")
  add("  local r, err = m:flutter(o)")
  add("  print(require(\"ttail.explore\").point_line(o.method, r, err))")
  add("end")
  return table.concat(out, "\n") .. "\n"
end

--- "METHOD SOLVER: V_F 182.25 m/s, f_F 1.750 Hz, mode 1" (or stable, or
--- the error): the words of the result panel, for scripts and tests.
function E.point_line(method, r, err)
  local res = summarise(r, err)
  if res.err then return ("%s: error: %s"):format(method, res.err) end
  if not res.speed and res.unresolved then
    return ("%s %s: no resolved flutter point: %s"):format(method, res.solver, res.unresolved)
  end
  if not res.speed then return ("%s %s: stable"):format(method, res.solver) end
  return ("%s %s: V_F %.2f m/s, f_F %.3f Hz, mode %d"):format(method, res.solver, res.speed, res.frequency, res.mode)
end

local function save(st, path)
  if path:find("\0", 1, true) then st.msg = "save: PATH must not contain a NUL byte" return end
  local f, err = io.open(path, "w")
  if not f then st.msg = "save: " .. tostring(err) return end
  local ok, werr = f:write(script(st))
  local closed, cerr = f:close()
  st.msg = (ok and closed) and ("saved " .. path) or ("save: %s: %s"):format(path, tostring(werr or cerr))
end

local function plot(st)
  local res = result_of(st, st.s, st.s.method)
  if not (res and res.r) then st.msg = "plot: no result yet for " .. st.s.method return end
  local g = ttail.gnuplot()
  local display = g and g:console().display
  if g then g:close() end
  st.nplot = (st.nplot or 0) + 1
  local out = not display and (st.plot_output or ("ttail-explore-%d.png"):format(st.nplot)) or nil
  local ok, r, err = pcall(res.r.plot, res.r, { kind = "vg", term = display and "window" or "png",
    output = out, print = false, name = st.model.name })
  if not ok or not r then st.msg = "plot: " .. tostring(ok and err or r):gsub("^[^\n]-:%d+: ", "")
  else st.msg = out and ("plot written to " .. out) or "plot sent to gnuplot" end
end

local function key_prompt(st, key)
  if key == "enter" then
    local p, text = st.prompt, st.input
    st.prompt, st.input = nil, nil
    if p:find("^save") then
      save(st, text ~= "" and text or st.save_default)
    elseif text ~= "" then
      set_typed(st, text)
    end
  elseif key == "esc" or key == "ctrl-c" then st.prompt, st.input = nil, nil
  elseif key == "backspace" then st.input = st.input:sub(1, -2)
  elseif #key == 1 then st.input = st.input .. key end
end

local function on_key(st, key)
  if key == "resize" then return end
  if st.asking then
    st.asking = nil
    if key == "y" or key == "n" then st.keep, st.quit = key == "y", true end
    return
  end
  if st.prompt then return key_prompt(st, key) end
  if st.help then st.help = false return end
  local row = st.rows[st.sel]
  st.msg = nil
  if key == "q" then
    if key_of(st.s) == key_of(st.s0) then st.quit = true
    else st.asking = true end
  elseif key == "ctrl-c" then st.msg = "q returns to the REPL"
  elseif key == "?" then st.help = true
  elseif key == "up" or key == "k" then st.sel = math.max(1, st.sel - 1)
  elseif key == "down" or key == "j" then st.sel = math.min(#st.rows, st.sel + 1)
  elseif key == "pgup" or key == "home" then st.sel = 1
  elseif key == "pgdn" or key == "end" then st.sel = #st.rows
  elseif key == "right" or key == "+" then change(st, stepped(row, st.s, 1))
  elseif key == "left" or key == "-" then change(st, stepped(row, st.s, -1))
  elseif key == " " and row.kind == "bool" then change(st, stepped(row, st.s, 1))
  elseif key == "enter" or key == "e" or (row.kind == "number" and key:match("^[%d%.]$")) then
    st.prompt, st.input = row.label .. " = ", (#key == 1 and key ~= "e") and key or ""
  elseif key == "s" then
    st.prompt, st.input = ("save to (enter: %s): "):format(st.save_default), ""
  elseif key == "p" then plot(st)
  elseif key == "u" then
    local s = table.remove(st.undo)
    if s then
      for _, m in ipairs(st.methods) do st.prev[m] = result_of(st, st.s, m) or st.prev[m] end
      st.s = s
    else st.msg = "u: nothing to undo" end
  elseif key == "x" then
    if st.sel2 then st.sel2 = nil
    elseif row.kind ~= "number" or row.nofd then st.msg = "x: the second axis is a number row"
    else st.sel2 = st.sel st.msg = "second axis: " .. row.label .. "; select the first and see the table" end
  elseif key == "r" then st.cache, st.order, st.setting = {}, {}, {}
  end
end

-- ---- the loop ----

local function job(st, s, method)
  return summarise(run_one(st, s, method))
end

local function loop(scr, st)
  while not st.quit do
    local s, method = next_job(st)
    st.busy = s and method or nil
    draw(scr, st)
    local key = scr:key(s and 0 or -1)
    if not key and s then
      local cancelled, ok, res = scr:busy(0, st.busy_x, job, st, s, method)
      -- A watcher that keeps firing with no key to read: stdin hung up.
      st.spurious = cancelled and (st.spurious or 0) + 1 or 0
      if st.spurious > 50 then error("explore: the terminal went away", 0) end
      if ok then
        cache_put(st, key_of(s) .. "|" .. method, res, s)
      elseif not cancelled then
        if tostring(res):find("interrupted") then error(res, 0) end   -- Ctrl-C from outside
        cache_put(st, key_of(s) .. "|" .. method,
          { err = (tostring(res):gsub("^[^\n]-:%d+: ", ""):gsub("^m:flutter: ", "")) }, s)
      end
    elseif key then
      st.spurious = 0
      on_key(st, key)
      -- An escape sequence curses does not know arrives as esc and its
      -- characters: drop them, they are not keys the user typed.
      if key == "esc" then repeat until not scr:key(0) end
    end
  end
end

local function session_model(opts)
  local m = opts.model or rawget(_G, "m")
  if not m then error("explore: no model: load a case first (case NAME), or pass {model = m}", 0) end
  if not pcall(function() return m.name end) then error("explore: the model is closed", 0) end
  return m
end

-- The beams of the case and whether it can be rebuilt: the same mesh and
-- structure as the model (else its case options are not known). The
-- case's own options without the factors (those are settings).
local function rebuildable(st, opts)
  local loaded = ttail.case_of(st.model)
  local name = opts.case or (loaded and loaded.name) or st.model.name
  local own, scales = SC.split(opts.case_opts or (loaded and loaded.options))
  local ok, m2, beams, nmass = pcall(SC.beams, ttail.case, name, own)
  if ok and tostring(m2) == tostring(st.model) then
    st.case, st.case_opts, st.beams, st.nmass = name, own, beams, nmass
    local from = {}
    for _, sc in ipairs(scales) do from[sc.name] = sc.f end
    st.model_scales = key_of(from)
  elseif ok then
    st.note = "scale factors off: the model differs from case " .. name .. " (pass case_opts)"
  end
end

local KNOWN = { model = true, case = true, case_opts = true, methods = true, nmodes = true, save = true,
  plot_output = true, incidence = true, aoa = true, floor = true, quadratic = true, chordwise = true,
  method = true, solver = true, rho = true, V = true, junction = true, scales = true }

-- Strict options, checked before anything else (the terminal among it).
local function check_opts(opts)
  for k in pairs(opts) do
    if not KNOWN[k] then
      local names = {}
      for n in pairs(KNOWN) do names[#names + 1] = n end
      local best = type(k) == "string" and require("ttail.util").nearest(k, names)
      error(("explore: unknown option '%s'%s"):format(tostring(k), best and ("; did you mean '%s'?"):format(best) or ""), 0)
    end
  end
  for _, k in ipairs { "save", "plot_output" } do
    local p = opts[k]
    if p ~= nil and type(p) ~= "string" then error(("explore: option '%s' must be a path (got %s)"):format(k, type(p)), 0) end
    if p and p:find("\0", 1, true) then error(("explore: option '%s' must not contain a NUL byte"):format(k), 0) end
  end
end

local function state(opts)
  local st = { model = session_model(opts), cache = {}, order = {}, setting = {}, prev = {},
    undo = {},
    sel = 1, top = 0, save_default = opts.save or "explore-settings.lua",
    plot_output = opts.plot_output,
    nmodes = opts.nmodes }
  st.methods = opts.methods
  if not st.methods then
    st.methods = {}
    for _, e in ipairs(ttail.methods) do st.methods[#st.methods + 1] = e.name end
  end
  st.takes = {}
  for _, mth in ipairs(st.methods) do
    st.takes[mth] = { quadratic = accepts(st.model, mth, "quadratic", true),
      chordwise = accepts(st.model, mth, "chordwise", true),
      junction = accepts(st.model, mth, "junction", SPEC.junction.choices[1]) }
    if st.takes[mth].junction then st.junctions = SPEC.junction.choices end
  end
  rebuildable(st, opts)
  st.s = initial(opts, ttail.options)
  st.model_scales = st.model_scales or key_of(st.s.scales)
  st.s0 = copy(st.s)
  st.rows = rows_for(st)
  st.msg = st.note
  return st
end

-- Quit: the settings go to the session.
local function keep(st)
  if st.keep == false then print("explore: edits dropped; the session is as it was") end
  if not st.keep then return end
  local failed = {}
  for _, k in ipairs(session_keys(st)) do
    local ok = pcall(function() ttail.options[k] = copy(st.s[k]) end)
    if not ok then failed[#failed + 1] = k end
  end
  if st.case and key_of(st.s.scales) ~= st.model_scales then
    if st.explicit_model then
      print("explore: the beam factors are not applied to the model passed in (save writes them)")
    else
      local m, co = model_for(st, st.s), case_opts_of(st, st.s)
      rawset(_G, "m", m)
      ttail.options.case, ttail.options.case_options = st.case, co
      local words = {}
      for k, v in pairs(st.s.scales) do words[#words + 1] = ("%s=%g"):format(k, v) end
      table.sort(words)
      print(("explore: edits kept; m is now %s%s"):format(st.case,
        #words > 0 and " " .. table.concat(words, " ") or " without factors"))
    end
  else
    print("explore: edits kept in the session")
  end
  if #failed > 0 then print("explore: not kept in ttail.options: " .. table.concat(failed, ", ")) end
end

--- explore.run([opts]): the explorer on opts.model (default the global m)
--- with the session's settings (ttail.options) unless opts gives them.
--- Options: model, case, case_opts (to rebuild the case with scaled
--- beams), methods (list), nmodes, save (default file of s), plot_output
--- (PNG of p without a display), and the settings incidence, aoa, floor,
--- quadratic, chordwise, method, solver, rho, V, junction, scales
--- {["BEAM.stiffness_scale"] = f, ...} (ttail.scales). On q with edits it
--- asks whether to keep them in the session (ttail.options, and m with the
--- factors) or drop them. Returns nothing.
function E.run(opts)
  opts = opts or {}
  if type(opts) ~= "table" then error("explore: options must be a table", 0) end
  check_opts(opts)
  local curses = require("ttail.curses")
  if not curses.isatty() then error("explore: needs a terminal", 0) end
  local st = state(opts)
  st.explicit_model = opts.model ~= nil
  local scr0, err = curses.open()
  if not scr0 then error("explore: " .. err, 0) end
  do
    local scr <close> = scr0
    loop(scr, st)
  end
  keep(st)
end

return E
