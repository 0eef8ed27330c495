-- The session: ttail.options is strict, m:flutter and m:gaf take their
-- defaults from it, and results say what produced them.
local t = require("ttail.tap").new()
local o = ttail.options

-- Strict keys and values
t:raises(function() o.foo = 1 end, "ttail.options: unknown option 'foo' %(known: floor, quadratic, .*junction",
  "an unknown key is named, with the known ones")
t:raises(function() o.floor = "yes" end, "ttail.options: option 'floor' must be true or false %(got \"yes\"%)",
  "floor = \"yes\" is refused")
t:raises(function() o.method = "vlm" end, "option 'method' must be one of dlm, aim, csir, uvlm", "unknown method")
t:raises(function() o.solver = 1 end, "option 'solver' must be one of pk", "solver as a number")
t:raises(function() o.incidence = "3" end, "option 'incidence' must be a number of degrees", "incidence as a string")
t:raises(function() o.incidence = { htp = 45 } end, "within 30 per surface", "incidence beyond the linear range")
t:raises(function() o.aoa = 0 / 0 end, "option 'aoa' must be an angle", "aoa NaN")
t:raises(function() o.rho = -1 end, "option 'rho' must be a density", "negative density")
t:raises(function() o.mach = 1.5 end, "option 'mach' must be a Mach number", "supersonic Mach")
t:raises(function() o.nmodes = 2.5 end, "option 'nmodes' must be a whole number", "fractional nmodes")
t:raises(function() o.junction = "glued" end, "option 'junction' must be one of flat, extend, exact", "junction")
t:raises(function() o.V = { from = 300, to = 100, step = 10 } end, "'to' must exceed 'from'", "empty V range")
t:raises(function() o.V = { from = 100, to = 300, stp = 10 } end, "option 'V' must be", "V without step")
t:raises(function() o.V = { from = 100, to = 300, step = 10, n = 3 } end, "unknown field 'n'", "V with a stray field")

-- Defaults, nil restores them, one density
t:ok(o.floor == false and o.quadratic == true and o.method == "dlm" and o.incidence == 0 and o.aoa == 0
  and o.mach == 0 and o.rho == 1.225 and o.altitude == nil and o.nmodes == nil and o.junction == nil
  and o.V.from == 10 and o.V.to == 400 and o.V.step == 10, "defaults")
o.floor = true
o.floor = nil
t:ok(o.floor == false, "nil restores the default")
o.altitude = 3000
t:ok(o.altitude == 3000 and o.rho == nil, "altitude clears rho")
o.rho = 1.0
t:ok(o.rho == 1.0 and o.altitude == nil, "rho clears altitude")
o.rho = nil
t:ok(o.rho == 1.225, "rho back to sea level")
o.junction = "exact"
t:ok(o.junction == "exact", "junction set")
o.junction = nil
local keys = {}
for k in pairs(o) do keys[#keys + 1] = k end
local joined = " " .. table.concat(keys, " ") .. " "
t:ok(#keys >= 10 and joined:find(" V ") and joined:find(" incidence "), "pairs walks the values", joined)
local V = { from = 100, to = 300, step = 20 }
o.V = V
V.step = "x"
t:ok(o.V.step == 20, "the session keeps a copy of a table it is given")

-- m:flutter and m:gaf take the session's values
local m = ttail.case("canonical_ttail", { nspan = 4, nchord = 3, htp_nspan = 8 })
o.V = { from = 100, to = 300, step = 20 }
local base = assert(m:flutter{ method = "aim" })
o.incidence = 3
local s3 = assert(m:flutter{ method = "aim" })
local e3 = assert(m:flutter{ method = "aim", incidence = 3 })
t:ok(math.abs(s3.speed - base.speed) > 1, "ttail.options.incidence = 3 changes the aim flutter speed",
  ("%g vs %g"):format(s3.speed, base.speed))
t:near(s3.speed, e3.speed, 1e-9, "the session incidence equals the option")
local c0 = assert(m:flutter{ method = "aim", incidence = 0 })
t:near(c0.speed, base.speed, 1e-9, "an option given wins over the session")
o.incidence = 0
o.rho, o.mach = 0.9, 0.2
local sr = assert(m:flutter{})
t:ok(sr.rho == 0.9 and sr.mach == 0.2 and sr.nV == 11, "rho, mach and V from the session")
t:ok(assert(m:flutter{ rho = 1.1 }).rho == 1.1, "rho given wins")
o.altitude = 5000
t:near(assert(m:flutter{}).rho, ttail.isa(5000).rho, 1e-12, "altitude from the session")
t:ok(assert(m:flutter{ rho = 1.0 }).rho == 1.0, "rho given wins over the session's altitude")
o.altitude, o.mach = nil, nil
t:ok(o.rho == 1.225, "clearing altitude restores sea level")
o.nmodes = 4
t:ok(assert(m:flutter{}).nmodes == 4, "nmodes from the session")
local Q = m:gaf{ k = 0.1 }
t:ok(tostring(Q):find("^ttail.cmatrix 4x4"), "m:gaf takes nmodes from the session")
o.method, o.incidence = "aim", 3
local qa = m:gaf{ k = 0.1 }
local qd = m:gaf{ k = 0.1, method = "dlm" }
local qe = m:gaf{ k = 0.1, method = "aim", incidence = 3 }
t:ok(tostring(qa) == tostring(qe), "m:gaf takes the incidence from the session")
o.incidence = 0
t:ok(tostring(qa) ~= tostring(qd), "m:gaf takes the method from the session")
o.method, o.nmodes = nil, nil

-- What produced a result
o.incidence, o.floor = 2, true
local r = assert(m:flutter{ method = "aim" })
local p = r:provenance()
t:ok(p.case == "canonical_ttail" and p.case_options.nspan == 4 and p.method == "aim" and p.solver == "pk"
  and p.floor == true and p.quadratic == true and p.chordwise == true and type(p.incidence) == "table" and p.incidence.htp == 2 and p.aoa == 0
  and p.junction == "default" and p.rho == 1.225 and p.mach == 0 and p.mesh:find("36 boxes"),
  "r:provenance has case, method, solver, toggles, incidence, aoa, junction, rho, Mach, mesh")
local d = r:describe()
t:ok(d:find("canonical_ttail htp_nspan=8 nchord=3 nspan=4", 1, true) and d:find("aim pk", 1, true)
  and d:find("floor on", 1, true) and d:find("incidence htp 2 deg", 1, true) and d:find("junction default", 1, true)
  and d:find("rho 1.225", 1, true) and d:find("mesh 2 surfaces, 36 boxes", 1, true), "r:describe", d)
local text = tostring(r)
t:ok(text:find("case      canonical_ttail", 1, true) and text:find("incidence htp 2 deg", 1, true)
  and text:find("junction default", 1, true), "print(r) says the case and session")
o.incidence, o.floor = 0, false

local dir = os.tmpname()
os.remove(dir)
local csv, f06 = dir .. ".csv", dir .. ".f06"
assert(r:write(csv))
assert(r:write(f06))
local function slurp(path)
  local f = assert(io.open(path))
  local s = f:read("a")
  f:close()
  os.remove(path)
  return s
end
local c = slurp(csv)
t:ok(c:find("# case=canonical_ttail", 1, true) and c:find("# method=aim", 1, true) and c:find("# floor=on", 1, true)
  and c:find("# incidence=htp 2 deg", 1, true) and c:find("# junction=default", 1, true)
  and c:find("# mesh=2 surfaces, 36 boxes", 1, true), "the CSV header says what produced it")
local f = slurp(f06 == nil and "" or f06)
t:ok(f:find("CASE       = canonical_ttail", 1, true) and f:find("INCIDENCE  = htp 2 deg", 1, true)
  and f:find("FLOOR      = on", 1, true) and f:find("FLUTTER  SUMMARY", 1, true), "the f06 header too")
assert(r:write(f06))
local blocks = ttail.read_f06(f06)
os.remove(f06)
t:ok(type(blocks) == "table" and #blocks == r.nmodes, "the f06 with its header still reads back")

t:done()
