-- What the REPL and the files print: numbers in the f06 and csv headers
-- shortest-exact (RHO = 1.225, not 1.2250000000000001) and read back
-- exactly; the summary says when its V-g-f table leaves speeds out; the
-- flutter command gives TAS and EAS; a mistyped option key gets a "did you
-- mean".
local t = require("ttail.tap").new()
local C = require("ttail.commands")
local m = ttail.case("canonical_ttail", { nspan = 4, nchord = 2, htp_nspan = 4 })
local r = assert(m:flutter { method = "dlm", rho = 1.225, V = { from = 100, to = 450, step = 10 } })
local tmp = os.tmpname()
local function slurp(path) local f = assert(io.open(path)) local s = f:read("a") f:close() return s end

assert(r:write(tmp, "f06"))
local f06 = slurp(tmp)
t:ok(f06:find("RHO        = 1.225 kg/m3", 1, true) ~= nil, "f06 header: RHO = 1.225 kg/m3, shortest-exact",
  f06:match("[^\n]*RHO[^\n]*"))
t:ok(not f06:find("0000000000", 1, true), "f06: no digits beyond the double's")
assert(r:write(tmp, "csv"))
local csv = slurp(tmp)
local rho = csv:match("^# ttail flutter: method=dlm solver=pk rho=(%S+) ")
t:ok(rho == "1.225" and tonumber(rho) == r.rho, "csv header: rho=1.225, reading back the same double", rho)
local v1 = csv:match("\n1,1,([^,]+),")
t:ok(tonumber(v1) == r.curves[1].V[1], "csv rows read back exactly", v1)
os.remove(tmp)

local s = tostring(r)
t:ok(s:find("V-g-f: 12 of the 36 speeds (all in r:write(\"r.csv\")); V [m/s] TAS", 1, true) ~= nil,
  "print(r) says that 12 of the 36 speeds are shown", s:match("[^\n]*V%-g%-f[^\n]*"))
local r2 = assert(m:flutter { method = "dlm", rho = 1.225, V = { from = 100, to = 200, step = 10 } })
t:ok(tostring(r2):find("V-g-f; V [m/s] TAS", 1, true) ~= nil, "11 speeds: all shown, no note")

-- flutter: TAS and EAS at a density below sea level's
rawset(_G, "m", m)
ttail.options.rho, ttail.options.V = 0.9, { from = 100, to = 450, step = 10 }
local out = {}
local print0 = print
print = function(...)
  local parts = table.pack(...)
  for i = 1, parts.n do parts[i] = tostring(parts[i]) end
  out[#out + 1] = table.concat(parts, " ", 1, parts.n)
end
local ok, err = pcall(C.run, C.find("flutter"), "")
print = print0
assert(ok, err)
local tas, eas = out[1]:match("^flutter: V_F = ([%d.]+) m/s TAS %(EAS ([%d.]+) m/s%)")
t:near(tonumber(eas) or 0, (tonumber(tas) or 0) * math.sqrt(0.9 / 1.225), 0.01,
  "flutter: EAS = TAS sqrt(rho / 1.225)")

-- the prompt and the session commands tell the truth
local R = require("ttail.repl")
local function said(line)
  local got = {}
  local p0 = print
  print = function(...) got[#got + 1] = table.concat({ ... }, " ") end
  local okc, e = pcall(ttail.command, line)
  print = p0
  assert(okc, e)
  return table.concat(got, "\n")
end
ttail.options.case, ttail.options.case_options = nil, nil
said("method uvlm")
t:ok(R.prompt(1) == "ttail[uvlm eig quadratic chordwise]> ", "uvlm: the prompt shows the solver it runs (eig)",
  R.prompt(1))
t:ok(said("junction exact") == "junction exact", "junction exact with uvlm: set")
said("method csir")
t:ok(R.prompt(1) == "ttail[csir pk quadratic chordwise exact:n/a]> ",
  "csir: the junction it ignores is shown as not applying", R.prompt(1))
t:ok(said("junction") == "junction exact (no effect on method csir: uvlm only)", "junction says csir ignores it")
said("junction default")
said("method dlm")
t:ok(said("quadratic") == "quadratic on (no effect on method dlm)", "quadratic says dlm ignores it")
t:ok(said("altitude 3000") == "altitude 3000 m (ISA: rho 0.90912 kg/m3, speed of sound 328.58 m/s)",
  "altitude echoes its density and speed of sound")
t:ok(said("mach 0.3") == "mach 0.3 (speed of sound 328.58 m/s at 3000 m: 98.573 m/s TAS)",
  "mach echoes its speed of sound and the speed it means")
t:ok(said("speeds 100 300 10") == "V 100 to 300 step 10 m/s TAS", "speeds are true airspeeds")
ttail.options.mach, ttail.options.rho = 0, 1.225

t:raises(function() m:flutter { nmode = 3 } end, "m:flutter: unknown option 'nmode'; did you mean 'nmodes'%?",
  "a mistyped option key: did you mean")
t:raises(function() m:flutter { bogus = 3 } end, "m:flutter: unknown option 'bogus'$", "no near key: no suggestion")
t:raises(function() ttail.case("canonical_ttail", { nspn = 4 }) end,
  "unknown option 'nspn'; did you mean 'nspan'%? %(options: fin_elements,", "a mistyped case option: did you mean")
t:raises(function() r:plot { kid = "vg" } end, "r:plot: unknown option 'kid'; did you mean 'kind'%?",
  "r:plot: did you mean")
t:raises(function() ttail.plot { series = { { y = { 1 } } }, titel = "x" } end,
  "ttail.plot: unknown option 'titel'; did you mean 'title'%?", "ttail.plot: did you mean")
t:raises(function() require("ttail.explore").run { methds = {} } end,
  "explore: unknown option 'methds'; did you mean 'methods'%?", "explore: did you mean")
t:done()
