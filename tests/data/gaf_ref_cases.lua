-- The cases of the DLM regression references (tests/data/gaf_ref_values.txt,
-- written by tests/data/gaf_ref_write.lua from the code before the AIC
-- inverse was replaced by LU solves; compared by tests/aero/gaf_reference.lua).
-- Each case returns a flat list of numbers: the real and imaginary parts of
-- its matrices column by column, or scalars.
local cases = {}

local function flat(list, Q)
  for j = 1, Q.cols do
    for i = 1, Q.rows do
      local re, im = Q:get(i, j)
      list[#list + 1] = re
      list[#list + 1] = im
    end
  end
  return list
end

local function gafs(m, opts)
  local out = {}
  local Q = m:gaf(opts)
  if type(Q) ~= "table" then Q = { Q } end
  for _, q in ipairs(Q) do flat(out, q) end
  return out
end

-- A flat AR 2 wing (span 2, chord 1) on a clamped beam along its 1/4 chord
-- line (half-span 1 each side, so 6 elastic modes: bending and torsion).
local function ar2(ns, nc)
  local m = ttail.model{ bref = 0.5 }
  m:beam{ "spar", from = { 0.25, -1, 0 }, to = { 0.25, 1, 0 }, elements = 8, EA = math.huge,
    GJ = 2e4, EI_flap = 5e4, EI_chord = 1e7, chord_axis = { 1, 0, 0 }, mass = 3, inertia = 0.1, cg = 0.05 }
  m:clamp("spar.4")
  m:surface{ "wing", le = { { 0, -1, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = ns, nchord = nc,
    structure = "spar" }
  return m
end
cases.ar2_wing = ar2

local ttail_k = { 0.0, 0.05, 0.3, 1.0 }
local function tt() return ttail.case("canonical_ttail") end

cases.list = {
  { "ttail_floor_off", function() return gafs(tt(), { k = ttail_k, nmodes = 6, floor = false }) end },
  { "ttail_floor_on", function() return gafs(tt(), { k = ttail_k, nmodes = 6, floor = true }) end },
  { "ttail_mach05_quartic", function()
    return gafs(tt(), { k = { 0.1, 0.8 }, nmodes = 4, floor = true, mach = 0.5, scheme = "quartic" }) end },
  { "ttail_incidence_aoa", function()
    return gafs(tt(), { k = { 0.2 }, nmodes = 4, floor = true, incidence = { htp = 2 }, aoa = 1.5,
      junction = "extend" }) end },
  { "ar2_wing_gaf", function() return gafs(ar2(20, 8), { k = { 0.1, 0.5, 2.0 }, nmodes = 6 }) end },
  { "ar2_half_sym", function()
    local m = ttail.model{ bref = 0.5 }
    m:surface{ "w", le = { { 0, 0, 0 }, { 0.2, 1, 0.1 } }, chord = { 1, 0.6 }, nspan = 6, nchord = 3 }
    local out = {}
    flat(out, (m:aic{ k = 0.4, sym = "symmetric", mach = 0.3 }))
    return flat(out, (m:aic{ k = 0.4, sym = "antisymmetric", floor = true }))
  end },
  { "ar2_wing_qjj", function() return flat({}, (ar2(8, 4):aic{ k = 0.1 })) end },
  { "ar2_wing_qjj_quartic", function() return flat({}, (ar2(8, 4):aic{ k = 1.3, scheme = "quartic", mach = 0.7 })) end },
  { "ttail_flutter", function()
    local m = tt()
    local V = { from = 100, to = 300, step = 5 }
    local on = m:flutter{ method = "dlm", rho = 1.225, V = V, floor = true }
    local off = m:flutter{ method = "dlm", rho = 1.225, V = V, floor = false }
    return { on.speed, on.frequency, off.speed, off.frequency }
  end },
}
return cases
