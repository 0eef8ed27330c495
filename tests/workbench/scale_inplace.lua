-- Property scales in place (m:scale, m:beam_set, m:mass_set; ttail.scales):
-- a model scaled in place gives the flutter point of a model built with
-- the scaled properties (to 1e-10 relative; in fact to the last bit) for
-- dlm, csir and uvlm, and keeps the caches of the aerodynamic geometry
-- (the DLM's factors of A(k), the UVLM's influence matrices), which an
-- edit of the geometry drops: after a surface that lowers the flutter
-- speed by 6 %, the cached path equals a model built with that surface.
local t = require("ttail.tap").new()
local co = { nchord = 4, nspan = 6, htp_nspan = 8 }
local F = { ["fin.GJ_scale"] = 1.2, mass_scale = 0.9 }

-- The reference: the case built with m:beam and m:mass multiplying the
-- properties as they are given (the test's own wrapping, not ttail.scales).
local function built_scaled()
  local mt = debug.getregistry()["ttail.model"].methods
  local beam, mass = mt.beam, mt.mass
  mt.beam = function(self, o)
    local c = {}
    for k, v in pairs(o) do c[k] = v end
    if c[1] == "fin" then c.GJ = c.GJ * 1.2 end
    c.mass, c.inertia = c.mass * 0.9, c.inertia * 0.9
    return beam(self, c)
  end
  mt.mass = function(self, o)
    local c = {}
    for k, v in pairs(o) do c[k] = v end
    c.mass = c.mass * 0.9
    local J = {}
    for i, x in ipairs(c.inertia or {}) do J[i] = x * 0.9 end
    c.inertia = J
    return mass(self, c)
  end
  local ok, m = pcall(ttail.case, "canonical_ttail", co)
  mt.beam, mt.mass = beam, mass
  assert(ok, m)
  return m
end

local opts = {
  dlm = { method = "dlm", floor = true, V = { from = 60, to = 320, step = 10 } },
  csir = { method = "csir", floor = true, incidence = 3, V = { from = 60, to = 320, step = 10 } },
  uvlm = { method = "uvlm", V = { from = 60, to = 320, step = 10 }, wake = 4 },
}
local function run(m, meth)
  local o = { rho = 1.225, progress = false }
  for k, v in pairs(opts[meth]) do o[k] = v end
  return assert(m:flutter(o))
end

for _, meth in ipairs { "dlm", "csir", "uvlm" } do
  local m = ttail.case("canonical_ttail", co)
  local base = run(m, meth)
  local f = m:scale(F)
  t:ok(f["fin.GJ_scale"] == 1.2 and f.mass_scale == 0.9, meth .. ": m:scale returns the factors in force")
  local inplace = run(m, meth)
  local fresh = run(built_scaled(), meth)
  t:ok(math.abs(inplace.speed / base.speed - 1) > 0.05, meth .. ": the scales move the flutter speed by more than 5 %",
    ("%.4f -> %.4f m/s"):format(base.speed, inplace.speed))
  print(("# %s: %.6f m/s as built, %.10f m/s scaled in place, %.10f m/s built scaled"):format(meth, base.speed,
    inplace.speed, fresh.speed))
  t:near(inplace.speed, fresh.speed, 1e-10, meth .. ": scaled in place == built scaled: speed")
  t:near(inplace.frequency, fresh.frequency, 1e-10, meth .. ": and frequency")
  m:scale { ["fin.GJ_scale"] = 1, mass_scale = 1 }
  local back = run(m, meth)
  t:near(back.speed, base.speed, 1e-10, meth .. ": factors 1 give the model as built again")
end

-- The caches of the geometry across a structural edit, and a geometry edit.
local m = ttail.case("canonical_ttail", co)
local base = run(m, "dlm")
local c0 = m:_aero_cache()
t:ok(c0.lu > 0 and c0.lu_hits == 0, "dlm: the first call keeps the factors of A(k)", c0.lu, c0.lu_hits)
m:scale(F)
local scaled = run(m, "dlm")
local c1 = m:_aero_cache()
t:ok(c1.lu_hits == c0.lu and c1.lu_misses == c0.lu_misses, "dlm: after m:scale every k is solved from the kept factors",
  c1.lu_hits, c1.lu_misses)
run(m, "uvlm")
m:scale { ["fin.GJ_scale"] = 1.1 }
run(m, "uvlm")
t:ok(m:_aero_cache().uvlm_geo_reused == 1, "uvlm: the new structure takes over the lattice's influence matrices")

local plate = { "plate", le = { { 0, -4, 7 }, { 0, 4, 7 } }, chord = { 2, 2 }, nspan = 8, nchord = 4,
  structure = "fin.tip", pivot = { 0.5, 0, 6 } }
m:scale { ["fin.GJ_scale"] = 1.2 }
m:surface(plate)
local after = run(m, "dlm")
local c2 = m:_aero_cache()
t:ok(c2.lu_misses > c1.lu_misses and c2.lu_hits == c1.lu_hits, "dlm: a new surface drops the kept factors",
  c2.lu_hits, c2.lu_misses)
local ref = built_scaled()
ref:surface(plate)
local want = run(ref, "dlm")
t:ok(math.abs(want.speed / scaled.speed - 1) > 0.05, "the surface moves the flutter speed by more than 5 %",
  ("%.4f -> %.4f m/s"):format(scaled.speed, want.speed))
print(("# dlm: %.6f m/s scaled, %.6f m/s with the surface; lu %d held, %d hits, %d misses"):format(scaled.speed,
  after.speed, c2.lu, c2.lu_hits, c2.lu_misses))
t:near(after.speed, want.speed, 1e-10, "dlm: after the surface == a model built with it: speed")
t:near(after.frequency, want.frequency, 1e-10, "dlm: and frequency")
local ua, uw = run(m, "uvlm"), run(ref, "uvlm")
t:ok(m:_aero_cache().uvlm_geo_reused == 1, "uvlm: nothing is taken over across the new surface")
t:near(ua.speed, uw.speed, 1e-10, "uvlm: after the surface == a model built with it")
t:ok(base.speed ~= scaled.speed, "dlm: m:scale moved the speed")

-- A study over a scale: one model scaled in place, the points those of
-- models built scaled; with uvlm the session's solver (pk) gives way to eig.
do
  local tmp = os.tmpname()
  local s = ttail.study { name = "scales", case = "canonical_ttail", case_opts = co,
    flutter = { method = "uvlm", V = opts.uvlm.V, wake = 4, rho = 1.225 },
    grid = { ["fin.GJ_scale"] = { 1.2 }, mass_scale = { 0.9 } } }
  local r = s:run { output = tmp, workers = 1, progress = false }
  local f = assert(io.open(tmp))
  local text = f:read("a")
  f:close()
  os.remove(tmp)
  t:ok(r.ran == 1 and not text:find("must be", 1, true), "study: uvlm over fin.GJ_scale runs (solver eig)", r.ran)
  local speed = tonumber(text:match("\n1,[^,]*,[^,]*,([^,]*),"))
  local want = run(built_scaled(), "uvlm")
  t:near(speed, want.speed, 1e-9, "study: the point == the model built scaled (the CSV's 10 digits)")
end

-- The bindings: messages, and the recorded case options.
t:raises(function() m:beam_set("tail", { GJ = 1 }) end, "m:beam_set: no beam 'tail' in the model", "unknown beam")
t:raises(function() m:beam_set("fin", { GJ = -1 }) end, "m:beam_set: beam 'fin': 'GJ' must be zero or positive %(got %-1%)",
  "negative GJ")
t:raises(function() m:beam_set("fin", { cg = 1 }) end, "m:beam_set: unknown option 'cg'", "the cg is not a property")
t:raises(function() m:mass_set(2, { mass = 1 }) end, "m:mass_set: no lumped mass 2 %(the model has 1%)", "unknown mass")
t:raises(function() m:scale { GJ = 1 } end, "m:scale: 'GJ' is not a property scale", "not a scale")
t:raises(function() m:scale { ["tail.GJ_scale"] = 1 } end, "m:scale: tail.GJ_scale: no beam 'tail' in the model",
  "a factor 1 must meet its beam too")
m:beam_set("fin", { GJ = 2e6 })
t:near(m:beams()[1].GJ, 2e6, 0, "m:beam_set sets GJ")
m:scale { ["fin.GJ_scale"] = 1.5 }
t:near(m:beams()[1].GJ, 3e6, 0, "after an edit by hand the model as it is then is the one scaled")
m:mass_set(1, { mass = 300 })
t:near(m:masses()[1].mass, 300, 0, "m:mass_set sets the mass")
local n = ttail.case("canonical_ttail", co)
n:scale { ["fin.GJ_scale"] = 1.1 }
t:ok(ttail.case_of(n).options["fin.GJ_scale"] == 1.1, "the case's options record the factor in force")
t:done()
