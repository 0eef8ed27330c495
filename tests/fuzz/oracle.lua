-- The fuzzer's oracle (tests/fuzz/api.lua): what makes an answer a
-- finding. Besides crashes and hangs (tests/fuzz/run.sh), an answer is
--   nonfinite    a NaN or an infinity reachable from a result;
--   unclear      an error that is not a string naming the user's function,
--                or that shows an internal file, line or Lua iterator;
--   implausible  finite but physically absurd: a flutter point beyond the
--                resolved reduced frequency of its mesh or outside its
--                table's k, a negative frequency, a flutter frequency far
--                from every modal frequency, a matrix norm that jumps by
--                orders of magnitude under a symmetry option, a result
--                that contradicts its own provenance (an incidence given
--                but not shown, a toggle shown but not applied), a study
--                whose file is not one row per point of its known
--                function, or whose draws leave their window;
--   crash        (besides run.sh's) a study's worker killed or failing.
-- Each check returns nil or a one-line reason; tests/fuzz/fuzz_oracle.lua plants
-- an example of each class.
local O = {}

---------------------------------------------------------------- unclear
-- A message is clear when it is a string that names a function ("NAME:"
-- or "bad argument ... to 'NAME'" with a real name), points at no file of
-- the library, names no Lua iterator and shows no unexpanded format ("%g",
-- "(null)") that the arguments did not contain themselves.
-- typed: the message of lines typed at the REPL or given with -e, where the
-- position of the typed line ("stdin:2: ", "(command line):1: ") names the
-- user's own code and is clear by itself (a syntax error, a nil indexed).
-- called: the name of the function the user called (its last part:
-- "plot" for modes:plot), when known: a "bad argument" to another function
-- is an internal call's (unless a callback or metamethod ran).
function O.unclear(msg, args_text, callbacks, typed, called)
  if type(msg) ~= "string" then return "error value is a " .. type(msg) end
  local at_typed = msg:find("^stdin:%d+: ") or msg:find("^%(command line%):%d+: ")
  msg = msg:gsub("^%(fuzz%):%d+: ", ""):gsub("^stdin:%d+: ", ""):gsub("^%(command line%):%d+: ", "")
  if msg:find("fuzz%-callback%-error") or msg:find("fuzz%-meta%-error") then return nil end
  if msg:find("lua/ttail/", 1, true) then return "internal path" end
  if msg:find("%.lua:%d+:") then return "internal path" end
  if msg:find("for iterator", 1, true) then return "a Lua iterator" end
  if msg:find("\nstack traceback:", 1, true) then return "a traceback" end
  if msg:find("to '?'", 1, true) then return "no function name ('?')" end
  -- (with callbacks or metamethods the arguments may hold strings that
  -- args_text does not show: a message may quote them)
  for _, f in ipairs { "%g", "%s", "%d", "%f", "(null)" } do
    if msg:find(f, 1, true) and not (args_text or ""):find(f, 1, true) and not callbacks then
      return "unexpanded " .. f
    end
  end
  if msg:find("^[%w_.]+[:.][%w_]+: ") or msg:find("^ttail%.[%w_]+: ") or msg:find("^[%w_]+: ") then return nil end
  if typed and at_typed then return nil end
  -- the REPL's own word for a line that is no command (also through
  -- ttail.command)
  if msg:find("^no command '[^']*'; did you mean '") then return nil end
  local fname = msg:match("^bad argument #%d+ to '([%w_.:]+)'")
  if fname and called and not callbacks and fname ~= called and fname:match("[%w_]+$") ~= called then
    return ("names a function the user did not call ('%s', not '%s')"):format(fname, called)
  end
  if fname then return nil end
  if callbacks and msg:find("attempt to yield", 1, true) then return nil end
  if msg:find("^%(error object is a %a+ value%)$") then return nil end
  return "no function name"
end

---------------------------------------------------------------- nonfinite
-- Whether any number reachable from v is NaN or infinite; for userdata,
-- through the field names given and matrix entries. Returns where.
function O.nonfinite(v, keys, depth, seen, budget)
  depth, seen, budget = depth or 0, seen or {}, budget or { n = 4000 }
  budget.n = budget.n - 1
  if budget.n < 0 or depth > 5 then return nil end
  local t = type(v)
  if t == "number" then
    if v ~= v then return "nan" end
    if v == math.huge or v == -math.huge then return tostring(v) end
    return nil
  end
  if (t ~= "table" and t ~= "userdata") or seen[v] then return nil end
  seen[v] = true
  if t == "userdata" then
    local ok, rows = pcall(function() return v:totable() end)
    if ok and type(rows) == "table" then return O.nonfinite(rows, keys, depth + 1, seen, budget) end
    -- NaN in a flutter result's curves is documented (ttail-lua(3)) for
    -- the k and ke solvers (no root at that k) and for a root that could
    -- not be followed (counted in r.nonconverged)
    local okd, documented = pcall(function()
      return v.curves ~= nil and (v.solver == "k" or v.solver == "ke" or (v.nonconverged or 0) > 0)
    end)
    for _, k in ipairs(keys or {}) do
      local okf, x = pcall(function() return v[k] end)
      if k == "curves" and okd and documented then okf = false end
      if okf and type(x) ~= "function" and x ~= nil then
        local bad = O.nonfinite(x, keys, depth + 1, seen, budget)
        if bad then return k .. "=" .. bad end
      end
    end
    return nil
  end
  for k, x in pairs(v) do
    local bad = O.nonfinite(x, keys, depth + 1, seen, budget)
    if bad then return tostring(k) .. "." .. bad end
  end
  return nil
end

---------------------------------------------------------------- implausible
-- The highest reduced frequency a box mesh resolves: ten boxes per
-- wavelength of the largest streamwise box chord, k = 2 pi bref / (10 dx).
function O.resolved_k(boxes, bref)
  local dx = 0
  for _, b in ipairs(boxes) do
    local c = b.corners
    dx = math.max(dx, 0.5 * ((c[2][1] - c[1][1]) + (c[3][1] - c[4][1])))
  end
  if not (dx > 0) then return nil end
  return 2 * math.pi * bref / (10 * dx)
end

local function fmt(x) return ("%.4g"):format(x) end

-- A flutter result against what it was computed from: info = { kres = the
-- mesh's resolved k (else a field of the result), kmax = the table's
-- highest k, modal = { Hz, ... } }.
function O.flutter(r, info)
  info = info or {}
  local speed, f, k = r.speed, r.frequency, r.k
  local kres = r.k_resolved or r.resolved_k or info.kres
  if speed and k and kres and k > kres * (1 + 1e-9) then
    return ("flutter at %s m/s, k = %s beyond the mesh's resolved k = %s"):format(fmt(speed), fmt(k), fmt(kres))
  end
  if speed and k and info.kmax and k > info.kmax * (1 + 1e-9) then
    return ("flutter at %s m/s, k = %s beyond the table's highest k = %s"):format(fmt(speed), fmt(k), fmt(info.kmax))
  end
  if f and f < 0 then return ("negative flutter frequency %s Hz"):format(fmt(f)) end
  for i, c in ipairs(r.curves or {}) do
    for j, x in ipairs(c.f or {}) do
      if x < -1e-9 * math.max(1, math.abs(c.f[1] or 1)) then
        return ("negative frequency %s Hz in mode %d at V = %s"):format(fmt(x), i, fmt(c.V[j] or 0 / 0))
      end
    end
  end
  if speed and f and f > 0 and info.modal and #info.modal > 0 then
    local near = math.huge
    for _, fm in ipairs(info.modal) do
      if fm > 0 then near = math.min(near, math.abs(math.log(f / fm))) end
    end
    -- aerodynamic coupling moves a frequency, not by a factor of four
    if near ~= math.huge and near > math.log(4) then
      return ("flutter frequency %s Hz is far from every modal frequency (%s Hz)"):format(fmt(f),
        table.concat((function() local s = {} for i, x in ipairs(info.modal) do s[i] = fmt(x) end return s end)(), ", "))
    end
  end
  return nil
end

-- The norm of a matrix with a symmetry option against the whole model's:
-- images of the same surfaces change it by a factor of order one.
function O.sym_jump(n_sym, n_none, what)
  if not (n_sym and n_none and n_none > 0 and n_sym == n_sym) then return nil end
  local ratio = n_sym / n_none
  if ratio > 100 or ratio < 1e-2 then
    return ("%s: norm %s with the symmetry option, %s without (x%s)"):format(what or "matrix", fmt(n_sym),
      fmt(n_none), fmt(ratio))
  end
  return nil
end

-- An incidence given to m:flutter must be the one the result records.
function O.incidence(r, given)
  if type(given) ~= "number" or given ~= given then return nil end
  local function near(x) return type(x) == "number" and math.abs(x - given) <= 1e-6 * math.max(1, math.abs(given)) end
  local inc, got = r.incidence, {}
  if type(inc) == "table" then
    for s, x in pairs(inc) do
      if near(x) then return nil end
      got[#got + 1] = ("%s=%s"):format(tostring(s), tostring(x))
    end
  elseif near(inc) then return nil end
  if given == 0 and #got == 0 then return nil end
  table.sort(got)
  return ("incidence %s deg given, the result records {%s} (toggles %s)"):format(fmt(given), table.concat(got, ", "),
    tostring(r.toggles))
end

-- Two results whose toggles differ in one toggle that the method applies
-- (it is not marked "no effect") must differ in their numbers.
local function same_numbers(a, b)
  if #a.curves ~= #b.curves then return false end
  for i, c in ipairs(a.curves) do
    local d = b.curves[i]
    if #c.g ~= #d.g then return false end
    for j = 1, #c.g do
      if c.g[j] ~= d.g[j] or c.f[j] ~= d.f[j] then return false end
    end
  end
  return true
end
function O.toggle_applied(r_on, r_off, toggle)
  local ton, toff = tostring(r_on.toggles), tostring(r_off.toggles)
  if ton == toff then return nil end
  local noeffect = ton:match("%(([^)]*): no effect")
  if noeffect and noeffect:find(toggle, 1, true) then return nil end
  if same_numbers(r_on, r_off) then
    return ("toggle %s shown (%s against %s) but the results are identical"):format(toggle, ton, toff)
  end
  return nil
end

---------------------------------------------------------------- studies
-- The fields of one CSV line of a study (fields quoted as study.lua
-- writes them: "..." with "" for a quote).
local function csv_fields(line)
  local f, pos = {}, 1
  while pos <= #line + 1 do
    if line:sub(pos, pos) == '"' then
      local j, buf = pos + 1, {}
      while true do
        local q = line:find('"', j, true)
        if not q then return nil end
        buf[#buf + 1] = line:sub(j, q - 1)
        if line:sub(q + 1, q + 1) == '"' then buf[#buf + 1] = '"'; j = q + 2
        else pos = q + 1; break end
      end
      f[#f + 1] = table.concat(buf)
      if pos <= #line and line:sub(pos, pos) ~= "," then return nil end
      pos = pos + 1
    else
      local c = line:find(",", pos, true) or #line + 1
      f[#f + 1] = line:sub(pos, c - 1)
      pos = c + 1
    end
  end
  return f
end

-- how study.lua writes a NaN or an infinity
local NONFINITE_TEXT = { nan = true, inf = true, ["-inf"] = true }

local function same_number(a, b) return a == b or math.abs(a - b) <= 1e-12 * math.max(math.abs(a), math.abs(b)) end

-- A finished study's CSV text against the study: the points of its shard
-- (every one when shard is nil) once each in id order, each draw of
-- s:point(id) of a uniform or truncated normal inside its window, each
-- row's parameters those of s:point(id), and each row what expect(p) says: a table of
-- column -> number (the row's values), a string (an error row whose
-- message holds it) or nil (anything). Non-finite parameters or values are
-- "nonfinite". Returns the class and a one-line reason, or nil, nil and
-- the rows (column -> number, or the field's text).
function O.study(text, s, expect, shard)
  local lines = {}
  for l in text:gmatch("([^\n]*)\n") do if l:sub(1, 1) ~= "#" then lines[#lines + 1] = l end end
  local cols = csv_fields(lines[1] or "")
  if not cols or cols[1] ~= "id" or cols[#cols] ~= "error" then return "implausible", "no column line" end
  local ids = {}
  for id = shard and shard.i + 1 or 1, s:count(), shard and shard.n or 1 do ids[#ids + 1] = id end
  if #lines - 1 ~= #ids then
    return "implausible", ("%d rows for %d points"):format(#lines - 1, #ids)
  end
  local random, rows = s.def.random or {}, {}
  for i, id in ipairs(ids) do
    local f = csv_fields(lines[i + 1])
    if not f or #f ~= #cols then return "implausible", ("row %d: %s fields, %d columns"):format(i, f and #f or "bad", #cols) end
    if tonumber(f[1]) ~= id then return "implausible", ("row %d is point %s, not %d"):format(i, f[1], id) end
    local p = s:point(id)
    local row = {}
    rows[i] = row
    for j = 2, #cols - 1 do
      local v = tonumber(f[j])
      if (v and (v ~= v or math.abs(v) == math.huge)) or NONFINITE_TEXT[f[j]] then
        return "nonfinite", ("point %d: %s = %s"):format(id, cols[j], f[j])
      end
      row[cols[j]] = v or f[j]
      local pv = p[cols[j]]
      local d = random[cols[j]]
      if type(pv) == "number" and d and (d[1] == "uniform" or d[1] == "truncnormal") and not (pv >= d.lo and pv <= d.hi) then
        return "implausible", ("point %d: %s draw %s outside [%s, %s]"):format(id, cols[j], fmt(pv), fmt(d.lo), fmt(d.hi))
      end
      if pv ~= nil and not (type(pv) == "number" and v and same_number(v, pv)) and tostring(pv) ~= f[j] then
        return "implausible", ("point %d: %s = %s in the file, s:point gives %s"):format(id, cols[j], f[j], tostring(pv))
      end
    end
    local want = expect(p)
    if want == nil then
    elseif type(want) == "string" then
      if f[#f] == "" or not f[#f]:find(want, 1, true) then
        return "implausible", ("point %d: error %q, expected one with %q"):format(id, f[#f], want)
      end
    else
      if f[#f] ~= "" then return "implausible", ("point %d failed: %s"):format(id, f[#f]) end
      for c, x in pairs(want) do
        local v = row[c]
        if type(v) ~= "number" or not same_number(v, x) then
          return "implausible", ("point %d: %s = %s, the function gives %s"):format(id, c, tostring(v), fmt(x))
        end
      end
    end
  end
  return nil, nil, rows
end

-- What a study run wrote to stderr: a worker killed or failing is a crash
-- of the program (the point is lost, and the run raises "not done").
function O.study_stderr(text)
  local w = text:match("worker %d+ %(pid %d+%) ([^\n]-) at point %d+")
  if w then return "crash", "a worker " .. w end
  return nil
end

return O
