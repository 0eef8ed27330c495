-- The discretisation error of the flutter speed (ttail-methods(7) 6.12):
-- m:repanel's coarse copy of a model (box counts scaled, box edges a subset
-- of the original's, the structure shared), m:flutter{error = true} with
-- r.speed_error, r.speed_limit and r.error_note, and the acceptance of
-- issue 22: on the canonical T-tail the estimate brackets the speed on 24
-- chordwise boxes of every method at zero incidence and at +-6 deg, from
-- the default mesh of 8.
local t = require("ttail.tap").new()

local function opts(extra)
  local o = { rho = 1.225, V = { from = 100, to = 300, step = 10 }, nmodes = 4, progress = false }
  for k, v in pairs(extra or {}) do o[k] = v end
  return o
end

-- ---- m:repanel ----
t:run("m:repanel", function()
  local m = ttail.case("canonical_ttail")          -- fin 12 x 8, htp 24 x 8 boxes
  local c = m:repanel { chord = 0.5, span = 0.5 }
  t:ok(tostring(c):find("2 surfaces, 72 boxes", 1, true) ~= nil, "halved: 6 x 4 + 12 x 4 boxes", tostring(c))
  t:ok(c.name == m.name and c.bref == m.bref, "the copy keeps the name and bref")
  -- every box corner of the coarse mesh is a corner of the fine one
  local fb, cb = m:boxes(), c:boxes()
  local corners = {}
  local function key(p) return ("%.9f %.9f %.9f"):format(p[1], p[2], p[3]) end
  for i = 1, #fb do
    for j = 1, 4 do corners[key(fb[i].corners[j])] = true end
  end
  local nested = true
  for i = 1, #cb do
    for j = 1, 4 do nested = nested and corners[key(cb[i].corners[j])] == true end
  end
  t:ok(nested, "the halved mesh's box corners are corners of the original (nested meshes)")
  local u = m:repanel { chord = 1.5 }
  t:ok(tostring(u):find("2 surfaces, 432 boxes", 1, true) ~= nil, "chord = 1.5: 12 chordwise boxes", tostring(u))
  -- the structure is shared: the same modes, and the copy outlives its original
  local f0 = m:modes { n = 3 }.frequency
  m = nil
  collectgarbage()
  collectgarbage()
  local f1 = c:modes { n = 3 }.frequency
  t:near(f1[1], f0[1], 0, "the copy's modes are the original's after the original was collected")
  -- an edit of the shared structure drops the copy's cached analyses too
  -- (the UVLM keeps its modes with the model)
  local o = opts { method = "uvlm", V = { from = 60, to = 300, step = 20 } }
  local before = c:flutter(o).speed
  local m2 = ttail.case("canonical_ttail")
  local c2 = m2:repanel { chord = 0.5, span = 0.5 }
  c2:flutter(o)
  m2:mass { at = "fin.tip", mass = 200 }
  local after, fresh = c2:flutter(o).speed, m2:repanel { chord = 0.5, span = 0.5 }:flutter(o).speed
  t:ok(after == fresh and math.abs(after - before) > 1,
    "an edit of the original's structure reaches the copy's uvlm", ("%s, %s, %s"):format(before, after, fresh))
  t:raises(function() c:repanel { chord = 0 } end, "m:repanel: option 'chord' must be positive and finite %(got 0%)",
    "a zero factor is refused")
  t:raises(function() c:repanel { spam = 1 } end, "m:repanel: unknown option 'spam'", "unknown keys are refused")
end)

-- ---- any model: a bulk-data deck gives the case's estimate ----
t:run("bulk data", function()
  local deck = ttail.read_bdf(ttail.srcdir .. "/tests/data/goland.bdf")
  local o = deck:flutter_defaults()
  o.method, o.progress, o.error = "dlm", false, true
  local rd, rc = deck:flutter(o), ttail.case("goland"):flutter(o)
  t:ok(rd.speed_error ~= nil and rd.error_mesh:find("^1 surface, 32 boxes") ~= nil,
    "the Goland deck: an estimate from 32 boxes", rd.error_note)
  t:near(rd.speed_limit, rc.speed_limit, 1e-8, "the deck's limit is the case's")
  t:near(rd.speed_limit, 170.168, 1e-5, "Goland, dlm: 165.66 +- 4.51 m/s, limit 170.17")
end)

-- ---- the methods' declared orders ----
t:run("orders", function()
  local order = {}
  for _, e in ipairs(ttail.methods) do order[e.name] = e.order end
  for _, n in ipairs { "dlm", "aim", "csir", "uvlm" } do
    t:ok(type(order[n]) == "number" and order[n] > 0, ("ttail.methods declares the order of %s"):format(n),
      tostring(order[n]))
  end
  -- the DLM's observed order on three nested meshes (every box count
  -- doubled: 2, 4, 8 chordwise boxes): the declared order must not exceed
  -- it, so that the extrapolation is never optimistic
  local m = ttail.case("canonical_ttail")
  local V = {}
  for i, f in ipairs { 0.25, 0.5, 1 } do
    V[i] = m:repanel { chord = f, span = f }:flutter(opts { method = "dlm" }).speed
  end
  local p = math.log((V[2] - V[1]) / (V[3] - V[2]), 2)
  t:near(p, 1.409, 0.01, "the DLM's observed order from 2, 4, 8 chordwise boxes is 1.41")
  t:ok(order.dlm <= p and order.aim == order.dlm and order.csir == order.dlm,
    "aim and csir declare the DLM's order, not above the observed one", ("%g, %g"):format(order.dlm, p))
end)

-- ---- the acceptance: the estimate brackets the 24-box speed ----
t:run("brackets", function()
  -- every method from its default 8 chordwise boxes (12 fin and 24 HTP strips)
  local base = ttail.case("canonical_ttail")
  local fine = ttail.case("canonical_ttail", { nchord = 24 })
  -- measured limits (speed_limit), to catch a change of the estimate
  local limit = {
    dlm = { [0] = 208.990, [-6] = 208.990, [6] = 208.990 },
    aim = { [0] = 208.990, [-6] = 160.800, [6] = 215.416 },
    csir = { [0] = 208.990, [-6] = 170.743, [6] = 239.172 },
    uvlm = { [0] = 210.770, [-6] = 166.122, [6] = 241.151 } }
  for _, meth in ipairs { "dlm", "aim", "csir", "uvlm" } do
    local m = base
    for _, inc in ipairs { 0, -6, 6 } do
      local what = ("%s at %+d deg"):format(meth, inc)
      local r = m:flutter(opts { method = meth, incidence = inc, error = true })
      local ref = fine:flutter(opts { method = meth, incidence = inc }).speed
      local e, lim = r.speed_error, r.speed_limit
      t:ok(e ~= nil, what .. ": an estimate", r.error_note)
      if e then
        t:ok(math.abs(ref - r.speed) <= e,
          ("%s: the 24-box speed %.2f within %.2f +- %.2f m/s"):format(what, ref, r.speed, e))
        t:near(lim, limit[meth][inc], 1e-5, what .. ": the limit as measured")
        t:near(math.abs(lim - r.speed), e, 1e-12, what .. ": speed_error = |speed_limit - speed|")
      end
    end
  end
end)

-- ---- when no estimate is given, and why ----
t:run("refusals", function()
  local m = ttail.case("canonical_ttail")
  -- each reason, on results made up for it (the methods' own cases change with them)
  local F = require("ttail.flutter")
  local function res(speed, mode, f, converged)
    return { speed = speed, mode = mode, frequency = f, mesh = "m",
      points = speed and { { speed = speed, converged = converged ~= false } } or {} }
  end
  local fine = res(200, 1, 1.8)
  local cases = {
    { res(200, 1, 1.8), res(190, 1, 1.79), "^%+%-10 m/s: limit 210 m/s extrapolated from the coarse mesh's 190 m/s "
      .. "at an assumed order 1 %(two meshes cannot check it%)$" },
    { fine, res(nil), "^not estimated: the coarse mesh does not flutter in the speed range; refine the mesh$" },
    { res(nil), res(150, 2, 2), "^not estimated: only the coarse mesh flutters %(mode 2 at 150 m/s%)$" },
    { res(nil), res(nil), "^stable on both meshes: no flutter speed to estimate$" },
    { fine, res(190, 2, 1.8), "^not estimated: the meshes disagree in mode %(mode 1 at 200 m/s, 1.8 Hz; coarse "
      .. "mode 2 at 190 m/s, 1.8 Hz%)$" },
    { fine, res(190, 1, 2.0), "^not estimated: the meshes disagree in mode" },
    { res(200, 1, 1.8, false), res(190, 1, 1.8), "^not estimated: the fine mesh's flutter point did not converge$" },
    { fine, res(190, 1, 1.8, false), "^not estimated: the coarse mesh's flutter point did not converge$" },
    { fine, res(140, 1, 1.8), "^not estimated: the meshes are not in the asymptotic range %(200 against 140 m/s on "
      .. "the coarse mesh%); refine the mesh$" },
  }
  for i, c in ipairs(cases) do
    local f = F.error_fields(c[1], c[2], 1, 2)
    t:ok(tostring(f.error_note):find(c[3]) ~= nil and (f.speed_error ~= nil) == (i == 1),
      ("reason %d: %s"):format(i, tostring(f.error_note)), f.error_note)
  end
  t:near(F.error_fields(fine, res(140, 1, 1.8), 2, 2).speed_limit, 220, 1e-14,
    "at order 2 the same meshes are within the range: 200 + 60 / 3")
  local r = m:flutter(opts { method = "dlm", V = { from = 100, to = 150, step = 10 }, error = true })
  t:ok(r.speed == nil and r.error_note == "stable on both meshes: no flutter speed to estimate",
    "stable on both meshes", r.error_note)
  t:raises(function() m:flutter(opts { method = "dlm", error = 1 }) end,
    "m:flutter: option 'error' must be true, false or a table {order=, ratio=} %(got number%)", "error = 1")
  t:raises(function() m:flutter(opts { method = "dlm", error = { ordre = 2 } }) end,
    "m:flutter: option 'error': unknown key 'ordre' %(known: order, ratio%)", "a misspelt key")
  t:raises(function() m:flutter(opts { method = "dlm", error = { ratio = 1 } }) end,
    "m:flutter: option 'error': 'ratio' must be a number above 1 %(got 1%)", "ratio 1")
  -- a declared order other than the method's: a second-order assumption halves p=1's correction
  local r1 = m:flutter(opts { method = "dlm", error = { order = 1 } })
  local r2 = m:flutter(opts { method = "dlm", error = { order = 2 } })
  t:near(r2.speed_error, r1.speed_error / 3, 1e-9, "order 2: a third of order 1's correction (2^p - 1)")
  t:ok(r2.error_order == 2 and r2.error_ratio == 2, "the result says which order and ratio it assumed")
  -- odd counts round: the ratio is the meshes' own, from their box counts
  local m5 = ttail.case("canonical_ttail", { nchord = 5 })
  local r5 = m5:flutter(opts { method = "dlm", error = { ratio = 1.5 } })
  t:near(r5.error_ratio, math.sqrt(180 / 72), 1e-15, "5 x (12 + 24) boxes to 3 x (8 + 16): ratio sqrt(2.5)")
  t:ok(r5.error_mesh:find("^2 surfaces, 72 boxes") ~= nil, "the coarse mesh named", r5.error_mesh)
end)

-- ---- where it shows: print, describe, CSV, f06, the session ----
t:run("output", function()
  local m = ttail.case("canonical_ttail")
  local saved = ttail.options.error
  ttail.options.error = true
  local r = m:flutter(opts { method = "dlm" })
  ttail.options.error = saved
  t:ok(r.speed_error ~= nil, "ttail.options.error = true asks for the estimate")
  local text = tostring(r)
  t:ok(text:find("mesh error +-6.15 m/s: limit 208.99 m/s extrapolated from the coarse mesh's 194.86 m/s "
    .. "at an assumed order 1.2 (two meshes cannot check it)", 1, true) ~= nil, "print(r) gives the estimate", text)
  t:ok(text:find("coarse mesh 2 surfaces, 72 boxes", 1, true) ~= nil, "and the coarse mesh")
  t:ok(r:describe():find("mesh error +-6.15 m/s (limit 208.99 m/s, order 1.2)", 1, true) ~= nil,
    "r:describe gives it", r:describe())
  local path = os.tmpname()
  r:write(path, "csv")
  local csv = io.open(path):read("a")
  t:ok(csv:find("\n# speed_error=6.15", 1, true) ~= nil and csv:find("\n# speed_limit=208.99", 1, true) ~= nil
    and csv:find("\n# error_note=+-6.15 m/s", 1, true) ~= nil, "the CSV header carries it")
  r:write(path, "f06")
  local f06 = io.open(path):read("a")
  local blocks = ttail.read_f06(path)
  os.remove(path)
  t:ok(#blocks == 4, "the f06 still reads: one block per mode", #blocks)
  t:ok(f06:find("\n     SPEED_ERROR = 6.15", 1, true) ~= nil and f06:find("\n     ERROR_NOTE = +-6.15", 1, true) ~= nil,
    "the f06 run header carries it")
  local plain = m:flutter(opts { method = "dlm" })
  t:ok(plain.error_note == nil and not tostring(plain):find("mesh error", 1, true), "off by default")
end)

-- ---- compare: every method's row with its mesh error ----
t:run("compare", function()
  local C = require("ttail.commands")
  local saved_V, saved_n = ttail.options.V, ttail.options.nmodes
  ttail.options.V, ttail.options.nmodes = { from = 100, to = 300, step = 10 }, 4
  rawset(_G, "m", ttail.case("canonical_ttail"))
  local rows = C.compare()
  ttail.options.V, ttail.options.nmodes = saved_V, saved_n
  rawset(_G, "m", nil)
  t:ok(#rows == #ttail.methods, "one row per method", #rows)
  for _, w in ipairs(rows) do
    t:ok(type(w.error_note) == "string" and (w.speed_error ~= nil) == (w.error_note:sub(1, 2) == "+-"),
      ("compare, %s: the mesh error or why none is given"):format(w.method), w.error_note or w.error)
    if w.method ~= "uvlm" then
      t:near(w.speed_limit, 208.990, 1e-5, ("compare, %s: the limit of the bracket test"):format(w.method))
    end
  end
end)

-- ---- the paper report's option error: every table entry's mesh error ----
t:run("report", function()
  local report = require("ttail.report")
  local top = os.getenv("top_srcdir") or ttail.srcdir
  local dir = os.tmpname()
  os.remove(dir)
  assert(os.execute("mkdir " .. dir))
  local def = assert(loadfile(top .. "/cases/paper/table2.lua"))(report.LOAD)
  local run = report.run_all { studies = { def }, out = dir, quick = true, error = true }
  local s = run.sections[1]
  local tab = s.tables[#s.tables]
  t:ok(tab.caption:find("^Mesh error of every flutter speed") ~= nil, "table2 ends with the mesh-error table")
  t:ok(#tab.rows == 8, "one row per solve of Table 2 (4 methods, floor on and off)", #tab.rows)
  local complete = true
  for _, row in ipairs(tab.rows) do
    complete = complete and type(row[1]) == "string" and type(row[6]) == "string"
      and (row[3] ~= nil) == (row[6]:sub(1, 2) == "+-")
  end
  t:ok(complete, "every entry has its estimate or the reason why none is given")
  local dlm = tab.rows[1]
  t:ok(dlm[1] == "dlm floor on" and dlm[3] ~= nil and dlm[4] > dlm[2], "dlm floor on: an error, the limit above",
    table.concat({ tostring(dlm[1]), tostring(dlm[2]), tostring(dlm[3]), tostring(dlm[4]) }, " "))
  local f = io.open(dir .. "/table2_error.csv")
  local csv = f and f:read("a") or ""
  if f then f:close() end
  t:ok(csv:find("^solve,V_F %[m/s%],mesh error %[m/s%],mesh limit") ~= nil, "table2_error.csv written")
  f = io.open(dir .. "/index.html")
  local html = f and f:read("a") or ""
  if f then f:close() end
  t:ok(html:find("Mesh error of every flutter speed", 1, true) ~= nil, "index.html shows it")
  os.execute("rm -rf '" .. dir .. "'")
end)

t:done()
