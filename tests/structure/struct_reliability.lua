-- Reliability of the structure, model, matrix and modes bindings: objects
-- closed by an option table's metamethod are refused (not used after free),
-- non-finite numbers and NUL bytes are refused, writers report failures,
-- Lua-side methods and ttail.case name themselves, and node lookup is fast.
local t = require("ttail.tap").new()

-- The whole message, matched literally.
local function exact(s) return "^" .. s:gsub("[%^%$%(%)%%%.%[%]%*%+%-%?]", "%%%0") .. "$" end
-- The message msg exactly, after the position of the caller if any.
local function raises(fn, msg, name)
  local ok, got = pcall(fn)
  got = tostring(got)
  t:ok(not ok and (got == msg or got:match("^[^\n]-struct_reliability%.lua:%d+: (.*)$") == msg), name, got)
end
local function beam(m, opts)
  local o = { "b", from = { 0, 0, 0 }, to = { 0, 1, 0 }, GJ = 1, EI_flap = 1, EI_chord = 1, mass = 1, inertia = 0 }
  for k, v in pairs(opts or {}) do o[k] = v end
  return m:beam(o)
end
-- An option table whose every read closes obj first, then answers from vals.
local function closing(obj, vals)
  return setmetatable({}, { __index = function(_, k) getmetatable(obj).__gc(obj) return (vals or {})[k] end })
end

-- 1. Closed by the options: refused with the contract's message.
do
  local m = ttail.case("hale")
  raises(function() m:modes(closing(m)) end, "m:modes: the ttail.model is closed", "m:modes: model closed by its options")
  m = ttail.case("hale")
  raises(function() m:mass(closing(m, { at = "wing.tip", mass = 1 })) end,
    "m:mass: the ttail.model is closed", "m:mass: model closed by its options")
  m = ttail.case("hale")
  raises(function() m:spring(closing(m, { at = "wing.tip", k = { 1, 1, 1, 1, 1, 1 } })) end,
    "m:spring: the ttail.model is closed", "m:spring: model closed by its options")
  m = ttail.model {}
  raises(function() m:beam(setmetatable({ "b" }, { __index = function(_, k)
      getmetatable(m).__gc(m)
      return ({ from = { 0, 0, 0 }, to = { 0, 1, 0 }, GJ = 1, EI_flap = 1, EI_chord = 1, mass = 1, inertia = 0 })[k]
    end })) end, "m:beam: the ttail.model is closed", "m:beam: model closed by its options")
  m = ttail.case("hale")
  raises(function() m:node(setmetatable({}, { __len = function() getmetatable(m).__gc(m) return 3 end,
      __index = function() return 1 end })) end,
    "m:node: the ttail.model is closed", "m:node: model closed by the point's __len")
  m = ttail.case("hale")
  local md = m:modes { n = 2 }
  raises(function() md:shape(1, setmetatable({}, { __len = function() getmetatable(md).__gc(md) return 3 end,
      __index = function() return 0 end })) end,
    "modes:shape: the ttail.modes is closed", "modes:shape: modes closed by the point")
  local A = ttail.matrix { { 2, 0 }, { 0, 3 } }
  raises(function() A:eig(closing(A)) end, "A:eig: the ttail.matrix is closed",
    "matrix:eig: matrix closed by its options")
  -- A name returned by __index and collected at once: copied, so it works.
  m = ttail.model(setmetatable({}, { __index = function(_, k)
      if k == "name" then return ("n"):rep(3) .. tostring(math.random(9)) end end }))
  collectgarbage()
  t:ok(m.name:match("^nnn%d$") ~= nil, "ttail.model: a name returned by __index is copied")
end

-- 2. Matrix metamethods called with no matrix.
do
  local mt = getmetatable(ttail.matrix(1))
  raises(function() return mt.__unm(2, 3) end, "ttail.matrix: cannot multiply a number and a number", "__unm of a number")
  raises(function() return mt.__mul(2, 3) end, "ttail.matrix: cannot multiply a number and a number", "__mul of two numbers")
  raises(function() return mt.__add(print, 3) end, "ttail.matrix: cannot add a function and a number", "__add of a function")
end

-- 3 and 7. Every input validated.
do
  local m = ttail.model {}
  raises(function() m:node { "a", at = { 0 / 0, 0, 0 } } end,
    "m:node: option 'at' must be a point of finite numbers (got {nan, 0, 0})", "NaN node refused")
  raises(function() m:node { "a", at = { math.huge, 0, 0 } } end,
    "m:node: option 'at' must be a point of finite numbers (got {inf, 0, 0})", "infinite node refused")
  raises(function() m:node { "a\0b", at = { 1, 0, 0 } } end, "m:node: the node's name must not contain a NUL byte",
    "node name with NUL")
  raises(function() beam(m, { [1] = "b\0c" }) end, "m:beam: the beam's name must not contain a NUL byte", "beam name with NUL")
  raises(function() ttail.model { name = "a\0b" } end, "ttail.model: option 'name' must not contain a NUL byte", "model name with NUL")
  raises(function() ttail.model { bref = 0 } end, "ttail.model: option 'bref' must be positive and finite (got 0)", "bref 0 (%g)")
  raises(function() ttail.model { bref = math.huge } end, "ttail.model: option 'bref' must be positive and finite (got inf)", "bref inf")
  raises(function() beam(m, { GJ = 0 / 0 }) end, "m:beam: option 'GJ' must be a finite number or math.huge (got nan)", "NaN stiffness")
  raises(function() beam(m, { mass = math.huge }) end, "m:beam: option 'mass' must be a finite number (got inf)", "infinite mass")
  raises(function() beam(m, { to = { 0, 0 / 0, 0 } }) end, "m:beam: option 'to' must be a point of finite numbers (got {0, nan, 0})", "NaN beam end")
  raises(function() beam(m, { elements = 2147483647 }) end, "m:beam: a beam of 2147483647 elements would need "
    .. ("%.4g"):format(2147483648 * (2 * 96 + 16) / 1048576) .. " MB, more than ttail.options.memory_limit ("
    .. ("%.4g"):format(ttail.options.memory_limit / 1048576) .. " MB)", "element count checked against memory_limit")
  beam(m, { EA = math.huge, GJ = math.huge })
  t:ok(#m:nodes() == 11, "math.huge stiffness stays rigid")
  local hm = ttail.case("hale")
  raises(function() hm:spring { at = "wing.tip", k = { 0 / 0, 1, 1, 1, 1, 1 } } end,
    "m:spring: option 'k' must not hold nan (stiffness 1)", "NaN spring stiffness")
  raises(function() hm:mass { at = "wing.tip", mass = 0 / 0 } end, "m:mass: option 'mass' must be a finite number (got nan)", "NaN lumped mass")
  raises(function() hm:mass { at = "wing.tip", mass = 1, inertia = { 1, 1, 1, 0 / 0, 0, 0 } } end,
    "m:mass: option 'inertia' must hold finite numbers", "NaN product of inertia")
  local md = hm:modes { n = 2 }
  raises(function() md:shape(1, { 0 / 0, 0, 0 }, "wing") end, "bad argument #2 to 'shape' (the point {nan, 0, 0} is not finite)",
    "modes:shape: NaN point refused")
  raises(function() md:quadratic(1, 1, { 0, math.huge, 0 }) end,
    "bad argument #3 to 'quadratic' (the point {0, inf, 0} is not finite)", "modes:quadratic: infinite point refused")
end

-- 4. Node lookup in linear time, with the results of a full scan. Linear
-- as a ratio of CPU times in this run, not against a clock: ten times the
-- nodes costs about ten times as much (a quadratic lookup, a hundred); the
-- bound 40 holds on any machine and load.
do
  local function named(n)
    local m2 = ttail.model {}
    for i = 1, n do m2:node { "n" .. i, at = { i, 0.5 * i, -i } } end
    local ok = true
    for i = 1, n, 7 do ok = ok and m2:node("n" .. i).index == i end
    return ok
  end
  local function cpu(f, ...)
    local best, res = math.huge, nil
    for _ = 1, 3 do
      collectgarbage()
      local c0 = os.clock()
      res = f(...)
      best = math.min(best, os.clock() - c0)
    end
    return best, res
  end
  local b1 = cpu(function() return beam(ttail.model {}, { to = { 0, 20, 0 }, elements = 20000 }) end)
  local b2 = cpu(function() return beam(ttail.model {}, { to = { 0, 200, 0 }, elements = 200000 }) end)
  local n1, ok1 = cpu(named, 2000)
  local n2, ok2 = cpu(named, 20000)
  local m = ttail.model {}
  beam(m, { to = { 0, 20, 0 }, elements = 20000 })
  print(("# beam of 20000 / 200000 elements %.3f / %.3f s, 2000 / 20000 named nodes %.3f / %.3f s"):format(
    b1, b2, n1, n2))
  t:ok(#m:nodes() == 20001 and ok1 and ok2, "the large models are complete")
  t:ok(b2 < 40 * b1 and n2 < 40 * n1, ("ten times the beam elements or named nodes: %.1f and %.1f times "
    .. "the CPU time (linear 10, quadratic 100; at most 40)"):format(b2 / b1, n2 / n1))
  -- Merging within the tolerance 1e-9 * max(extent, |x|): the first node wins.
  local mm = ttail.model {}
  beam(mm, { to = { 0, 1000, 0 }, elements = 4 })
  t:ok(mm:node { 0, 250 + 5e-7, 0 }.name == "b.1", "a point within the tolerance finds the node")
  raises(function() mm:node { 0, 250 + 5e-6, 0 } end, "m:node: no node at {0, 250, 0} (attached to nothing)",
    "a point outside the tolerance finds none")
  beam(mm, { [1] = "c", from = { 0, 500 + 1e-7, 0 }, to = { 0, 500, 1 } })
  t:ok(mm:beams()[2].nodes[1] == "b.2", "a beam starting within the tolerance is merged")
end

-- 5. Writers report failures.
do
  local md = ttail.case("hale"):modes { n = 2 }
  local f = io.open("/dev/full", "w")
  if f then
    f:close()
    local ok, msg = md:write("/dev/full")
    t:ok(ok == nil and msg == "modes:write: /dev/full: No space left on device", "modes:write to a full disk", msg)
  else
    t:skip("modes:write to a full disk", "no /dev/full")
  end
  local ok, msg = md:write("/nonexistent-dir/x.csv")
  t:ok(ok == nil and msg == "modes:write: /nonexistent-dir/x.csv: No such file or directory", "modes:write names the path", msg)
end

-- 6. Messages name the method, never lua/ttail or a case file.
do
  local md = ttail.case("hale"):modes { n = 2 }
  local function here(s) return "^[^\n]-struct_reliability%.lua:%d+: " .. exact(s):sub(2) end
  t:raises(function() md.find(3, "x") end, here("modes:find: expected a ttail.modes, got number"), "modes:find checks self")
  t:raises(function() md:find(print) end, here("modes:find: PATTERN must be a string (got function)"), "modes:find checks PATTERN")
  t:raises(function() md.describe(true, 1) end, here("modes:describe: expected a ttail.modes, got boolean"), "modes:describe checks self")
  t:raises(function() md:describe(1, "x") end, here("modes:describe: MIX must be a number from 0 to 1 (got string)"), "modes:describe checks MIX")
  t:raises(function() md:plot(print) end, here("modes:plot: OPTS must be a table (got function)"), "modes:plot checks OPTS")
  t:raises(function() md.write({}, "x") end, here("modes:write: expected a ttail.modes, got table"), "modes:write checks self")
  t:raises(function() tostring(setmetatable({}, { __tostring = getmetatable(md).__tostring })) end,
    "__tostring: expected a ttail.modes, got table", "__tostring checks self")
  t:raises(function() ttail.case("canonical_ttail", { solver = "pk" }) end, here("canonical_ttail: unknown option 'solver' (options: fin_elements, htp, htp_nspan, htp_yaw, nchord, nspan, and the scales [BEAM.]PROP_scale)"),
    "ttail.case: unknown option named at the caller")
  t:raises(function() ttail.case("goland", { nchord = "x" }) end, here("goland: option 'nchord' must be a positive integer (got x)"),
    "ttail.case: option type named at the caller")
  t:raises(function() ttail.case("hale", true) end, here("hale: the options must be a table (got boolean)"), "ttail.case: options table")
  t:raises(function() ttail.case("windtunnel_ttail", { GJ = 0 / 0 }) end,
    here("windtunnel_ttail: option 'GJ' must be a positive number (got nan)"), "ttail.case: NaN option")
end

-- Found by the long fuzz pass: a cyclic table among a model method's
-- arguments (the Nastran writer records them), and a case name with a NUL.
do
  local hm, c = ttail.case("hale"), {}
  c[1], c.x = c, c
  t:ok(pcall(hm.spring, hm, { at = "wing.tip", k = { 1, 1, 1, 1, 1, 1 } }, c),
    "a cyclic table among the arguments is recorded without a stack overflow")
  raises(function() ttail.case("\0") end, [[ttail.case: "\0" is not a case name (letters, digits, '_' and '-')]],
    "a case name with a NUL")
end
t:done()
