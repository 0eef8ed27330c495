-- Reliability of ttail.flutter and m:flutter while Lua runs during the call
-- (a Q callback or an __index metamethod that drops, closes or collects
-- what the call uses), the range of the numeric options, and the messages.
local t = require("ttail.tap").new()

local mu, xt, r2, sigma = 20 * math.pi, 0.1, 0.24, 0.4
local function system()
  return ttail.matrix{ { mu, mu * xt }, { mu * xt, mu * r2 } },
         ttail.matrix{ { mu * sigma ^ 2, 0 }, { 0, mu * r2 } }
end
local function Q0() return ttail.cmatrix(2, 2) end
local function close(x) getmetatable(x).__gc(x) end
local ref = ttail.flutter{ M = select(1, system()), K = select(2, system()), Q = Q0, rho = 1, V = { 1, 2, 3 } }

-- Q drops M and K and collects them: the solve uses its own copies
local M, K = system()
local opts = { M = M, K = K, rho = 1, V = { 1, 2, 3 }, exact = true }
M, K = nil, nil
opts.Q = function()
  opts.M, opts.K = nil, nil
  collectgarbage(); collectgarbage()
  return ttail.cmatrix(2, 2)
end
local r = ttail.flutter(opts)
t:near(r.curves[1].f[3], ref.curves[1].f[3], 1e-12, "Q dropping M and K: same result")

-- Q closes M and K
M, K = system()
r = ttail.flutter{ M = M, K = K, rho = 1, V = { 1, 2, 3 }, exact = true,
  Q = function() if M then close(M); close(K); M = nil end; return ttail.cmatrix(2, 2) end }
t:near(r.curves[2].f[1], ref.curves[2].f[1], 1e-12, "Q closing M and K: same result")
M, K = system()
r = ttail.flutter{ M = M, K = K, rho = 1, V = { 1, 2, 3 },
  Q = function() close(M); close(K); return ttail.cmatrix(2, 2) end }
t:near(r.curves[2].f[1], ref.curves[2].f[1], 1e-12, "tabulated Q closing M and K: same result")

-- a nested ttail.flutter with its own damping inside Q keeps the outer damping
M, K = system()
local damped = ttail.flutter{ M = M, K = K, Q = Q0, rho = 1, V = { 1, 2, 3 }, damping = { zeta = { 0.01, 0.02 } } }
local depth = 0
r = ttail.flutter{ M = M, K = K, rho = 1, V = { 1, 2, 3 }, exact = true, damping = { zeta = { 0.01, 0.02 } },
  Q = function()
    if depth == 0 then
      depth = 1
      ttail.flutter{ M = M, K = K, rho = 1, V = { 1 }, Q = Q0, damping = 0.5 }
      ttail.flutter{ M = M, K = K, rho = 1, V = { 1 }, Q = Q0, damping = { g = { 0.3 } } }
      collectgarbage(); collectgarbage()
      depth = 0
    end
    return ttail.cmatrix(2, 2)
  end }
t:near(r.curves[1].g[2], damped.curves[1].g[2], 1e-12, "nested damping: the outer damping is kept")
t:near(r.curves[2].g[2], damped.curves[2].g[2], 1e-12, "nested damping: second mode")

-- names returned by __index as fresh strings, collected at once
local names = { interp = "spl", solver = "p", method = "my", damping_as = "struc" }
local tail = { interp = "ine", solver = "k", method = "method", damping_as = "tural" }
local o = setmetatable({ M = M, K = K, rho = 1, V = { 1, 2 }, Q = Q0, damping = 0.01 }, { __index = function(_, k)
  if names[k] then
    local s = names[k] .. tail[k]
    collectgarbage()
    return s
  end
end })
r = ttail.flutter(o)
t:ok(r.method == "mymethod" and r.solver == "pk" and r.toggles:find("structural", 1, true),
  "option names from __index are used intact", r.method .. " " .. r.solver .. " " .. r.toggles)
o = setmetatable({ M = M, K = K, rho = 1, V = { 1, 2 }, Q = Q0 },
  { __index = function(_, k) if k == "solver" then return ("x"):rep(3) .. "y" end end })
t:raises(function() ttail.flutter(o) end, "ttail.flutter: option 'solver' must be .- %(got \"xxxy\"%)$",
  "a bad solver name from __index is quoted intact")

-- a closed cmatrix from an exact Q is an error, not a read of freed memory
t:raises(function()
  ttail.flutter{ M = M, K = K, rho = 1, V = { 1 }, exact = true,
    Q = function() local c = ttail.cmatrix(2, 2); close(c); return c end }
end, "ttail.flutter: .*closed", "exact Q returning a closed cmatrix")

-- m:flutter: options read through a metamethod that closes the model
local function model()
  return ttail.case("canonical_ttail", { nspan = 4, htp_nspan = 4, nchord = 2 })
end
for _, method in ipairs{ "dlm", "aim", "csir" } do
  for _, key in ipairs{ "floor", "mach", "incidence", "interp", "damping", "kref" } do
    local m = model()
    local mo = setmetatable({ method = method, rho = 1.2, V = { 10, 20 }, nmodes = 2, progress = false },
      { __index = function(_, k) if k == key then close(m); collectgarbage() end end })
    t:raises(function() m:flutter(mo) end, "closed",
      ("m:flutter{method = %q}: %s read through __index closes the model"):format(method, key))
  end
end
local m = model()
t:raises(function() m:flutter(5) end, "m:flutter: options must be a table %(got number%)$", "m:flutter(5)")

-- numbers: finite and within the documented ranges
local re, im = ttail.theodorsen(math.huge)
t:ok(re == 0.5 and im == 0, "theodorsen(inf) is the limit 1/2", re .. " " .. im)
t:raises(function() ttail.theodorsen(0 / 0) end, "ttail.theodorsen: the reduced frequency k = .*must be >= 0$",
  "theodorsen(nan)")
t:raises(function() ttail.theodorsen("x") end, "ttail.theodorsen: the reduced frequency k must be a number %(got string%)$",
  "theodorsen(string)")
t:raises(function() ttail.isa({}) end, "ttail.isa: the altitude must be a number %(got table%)$", "isa(table)")
local base = { M = M, K = K, Q = Q0, rho = 1, V = { 1, 2 } }
local function with(changes)
  local c = {}
  for k, v in pairs(base) do c[k] = v end
  for k, v in pairs(changes) do c[k] = v end
  return c
end
local bad = {
  { { V = { 1, math.huge } }, "ttail.flutter: option 'V': entry 2 = inf is not finite$" },
  { { V = 1e7 }, "ttail.flutter: option 'V': speed 1e%+07 is not in %[0.001, 100000%] m/s$" },
  { { V = { 5e-324 } }, "ttail.flutter: option 'V': speed 4.94066e%-324 is not in %[0.001, 100000%] m/s" },
  { { V = { from = 1, to = math.huge, step = 1 } }, "ttail.flutter: option 'V': from, to and step must be finite" },
  { { V = { from = 1, to = 2, step = 1e-300 } }, "ttail.flutter: option 'V': 1e%+300 entries, more than 1000000$" },
  { { rho = math.huge }, "ttail.flutter: option 'rho' must be in %[1e%-06, 10000%] kg/m3 %(got inf%)$" },
  { { rho = 1e5 }, "ttail.flutter: option 'rho' must be in %[1e%-06, 10000%] kg/m3 %(got 100000%)$" },
  { { kref = { 0, 1e4 } }, "ttail.flutter: option 'kref': k = 10000 must be from 0 to 100$" },
  { { kref = { 0, 0 / 0 } }, "ttail.flutter: option 'kref': entry 2 = .*nan is not finite$" },
  { { damping = math.huge }, "ttail.flutter: option 'damping' = inf must be finite and >= 0$" },
  { { damping = { g = { 0.1, math.huge } } }, "ttail.flutter: option 'g': entry 2 = inf is not finite$" },
  { { damping = { alpha = math.huge } }, "ttail.flutter: option 'damping': alpha = inf and beta = 0 must be finite$" },
  { { bref = 0 / 0 }, "ttail.flutter: option 'bref' must be positive and finite" },
  { { mach = -math.huge }, "ttail.flutter: option 'mach' must be finite and >= 0 %(got %-inf%)$" },
}
for _, b in ipairs(bad) do
  local k = next(b[1])
  t:raises(function() ttail.flutter(with(b[1])) end, b[2], "refused: " .. k .. " " .. tostring(b[1][k]))
end
t:raises(function() m:flutter{ rho = 1, V = { 10, 1 / 0 }, nmodes = 2 } end,
  "m:flutter: option 'V': entry 2 = inf is not finite$", "m:flutter: infinite speed")
t:raises(function() m:flutter{ method = "uvlm", rho = 1 / 0, V = { 10 }, nmodes = 2 } end,
  "m:flutter: option 'rho' must be in", "m:flutter uvlm: infinite density")

-- files: every failure is nil, "FUNC: PATH: reason"
r = ttail.flutter{ M = M, K = K, Q = Q0, rho = 1, V = { 1, 2 } }
local dir = os.tmpname()
os.remove(dir)
os.execute("mkdir " .. dir)
local function fails(got, msg, pattern, name)
  t:ok(got == nil and type(msg) == "string" and msg:find(pattern), name, msg)
end
if io.open("/dev/full", "w") then
  fails(r:write("/dev/full"), select(2, r:write("/dev/full")), "^r:write: /dev/full: No space left on device$",
    "r:write to /dev/full (csv)")
  fails(r:write("/dev/full", "f06"), select(2, r:write("/dev/full", "f06")),
    "^r:write: /dev/full: No space left on device$", "r:write to /dev/full (f06)")
else
  t:skip("r:write to /dev/full", "no /dev/full")
end
fails(r:write(dir), select(2, r:write(dir)), "^r:write: " .. dir:gsub("%p", "%%%0") .. ": Is a directory$",
  "r:write to a directory")
fails(r:write(dir .. "/none/x"), select(2, r:write(dir .. "/none/x")), "^r:write: .*/none/x: No such file or directory$",
  "r:write into a missing directory")
fails(ttail.read_f06(dir), select(2, ttail.read_f06(dir)), "^ttail.read_f06: " .. dir:gsub("%p", "%%%0") .. ": Is a directory$",
  "read_f06 of a directory")
fails(ttail.read_f06(dir .. "/none"), select(2, ttail.read_f06(dir .. "/none")),
  "^ttail.read_f06: .*/none: No such file or directory$", "read_f06 of a missing file")
local f06 = dir .. "/r.f06"
t:ok(r:write(f06) == f06 and #ttail.read_f06(f06) == 2, "r:write and read_f06 round trip")
os.execute("chmod 000 " .. f06)
if io.open(f06) then
  t:skip("read_f06 without permission", "running with permission to read anything")
else
  fails(ttail.read_f06(f06), select(2, ttail.read_f06(f06)), "^ttail.read_f06: .*: Permission denied$",
    "read_f06 without permission")
end
os.execute("rm -rf " .. dir)

-- Lua-side methods check self and their arguments, at the caller
local here = "^[^\n]-flutter_reliability%.lua:%d+: "
t:raises(function() r.write(5, "x") end,
  here .. "r:write: expected a ttail.flutter result as self %(got number%); call it as r:write%(...%)$", "r.write(5)")
t:raises(function() r:write(5) end, here .. "r:write: PATH must be a string %(got number%)$", "r:write(5)")
t:raises(function() r.plot("x") end, here .. "r:plot: expected a ttail.flutter result as self %(got string%)", "r.plot('x')")
t:raises(function() r:plot(5) end, here .. "r:plot: options must be a table %(got number%)$", "r:plot(5)")
t:raises(function() r:plot{ term = 5 } end, here .. "r:plot: option 'term' must be a string %(got number%)$",
  "r:plot passes ttail.plot's message under its own name")
t:raises(function() r:eigen(3, 1) end, "r:eigen: mode 3 out of range 1..2$", "r:eigen: mode out of range")
t:raises(function() r:eigen(1, "x") end, "r:eigen: index must be an integer %(got string%)$", "r:eigen: index type")
t:raises(function() ttail.density_sweep{ rho = { 1 }, run = function() return 5 end } end,
  here .. "ttail.density_sweep: entry 1: run returned a number, not a flutter result$", "density_sweep: run result")
t:raises(function() ttail.density_sweep{ altitude = { "x" }, run = print } end,
  here .. "ttail.density_sweep: option 'altitude': entry 1 must be a number %(got string%)$", "density_sweep: entry type")
t:raises(function() ttail.density_sweep{ altitude = { 1e9 }, run = print } end,
  here .. "ttail.density_sweep: entry 1: ttail.isa: altitude 1e%+09 m outside", "density_sweep: altitude out of range")
t:raises(function() ttail.read_f06(false) end, here .. "ttail.read_f06: PATH must be a string %(got boolean%)$",
  "read_f06(false)")
t:raises(function() ttail.plot(true) end, here .. "ttail.plot: options must be a table %(got boolean%)$", "ttail.plot(true)")
t:raises(function() ttail.plot{ series = { { y = { 1 } } }, timeout = math.huge } end,
  "ttail.plot: option 'timeout' must be positive and finite$", "ttail.plot: infinite timeout")
getmetatable(r).__close(r)
t:raises(function() r:write("x") end, here .. "r:write: the flutter result is closed$", "r:write on a closed result")
t:raises(function() r:eigen(1, 1) end, "r:eigen: the flutter result is closed$", "r:eigen on a closed result")
t:ok(tostring(r) == "ttail.flutter (closed)", "tostring of a closed result")

-- Found by the long fuzz pass.
do
  local re, im = ttail.theodorsen(5e-324)
  t:ok(re == 1 and im == 0, "theodorsen(k) of a denormal k is C(0) = 1")
  t:raises(function() ttail.density_sweep{ rho = { 1.2, 0 / 0 }, run = function() end } end,
    "ttail.density_sweep: option 'rho': entry 2 must be a positive, finite number", "a NaN density")
  t:raises(function() ttail.plot{ series = { { y = 5 } }, term = "dumb" } end,
    "ttail.plot: series 1: option 'y' must be a table %(got number%)", "a plot series that is not a list")
  local sneaky = setmetatable({ term = "dumb", print = false, series = { { y = { 1, 2 } } } },
    { __pairs = function() return function() return true end end })
  t:ok(pcall(ttail.plot, sneaky) ~= nil, "ttail.plot walks its options without their __pairs")
end
t:done()
