-- The structural cases: canonical T-tail (two independent models of the
-- rigid HTP), CSIR wind-tunnel T-tail, HALE and Goland wings.
local t = require("ttail.tap").new()

t:run("canonical T-tail", function()
  local lumped = ttail.case("canonical_ttail"):modes { n = 4 }
  local beam = ttail.case("canonical_ttail", { htp = "beam" }):modes { n = 4 }
  local want = { { 1.635, "^fin torsion$" }, { 2.880, "^fin bending$" }, { 11.37, "^2nd fin bending$" } }
  for i, w in ipairs(want) do
    t:near(lumped.frequency[i], w[1], 0.015, ("mode %d %.4g Hz within 1.5 %%"):format(i, w[1]))
    t:ok(lumped:describe(i):find(w[2]), ("mode %d identified as %s"):format(i, w[2]:sub(2, -2)),
      lumped:describe(i))
    t:near(beam.frequency[i], lumped.frequency[i], 1e-6,
      ("mode %d: HTP as a rigid 8-element beam agrees with the lumped HTP"):format(i))
  end
  -- the paper's 1.7 and 2.9 Hz within 4 %
  t:near(lumped.frequency[1], 1.7, 0.04, "paper's 1.7 Hz fin torsion within 4 %")
  t:near(lumped.frequency[2], 2.9, 0.04, "paper's 2.9 Hz fin bending within 4 %")
  -- the rigid HTP moves with the fin tip in both models
  local u1 = lumped:shape(2, { 0.5, 4, 6 }, "fin.tip")
  local u2 = beam:shape(2, { 0.5, 4, 6 }, "htp")
  t:near(u2[3], u1[3], 1e-6, "HTP tip motion identical in both models")
  t:ok(beam.ndof == lumped.ndof, "rigid HTP beam adds no degree of freedom")
  -- quadratic components at the HTP tips agree too (up to the modes' signs)
  for _, q in ipairs { { 0.5, -4, 6 }, { 1.5, 4, 6 } } do
    for _, pr in ipairs { { 1, 1 }, { 1, 2 }, { 2, 3 } } do
      local i, j = pr[1], pr[2]
      local si = lumped:shape(i, "fin.tip")[2] * beam:shape(i, "fin.tip")[2] > 0 and 1 or -1
      local sj = lumped:shape(j, "fin.tip")[2] * beam:shape(j, "fin.tip")[2] > 0 and 1 or -1
      local a = lumped:quadratic(i, j, q, "fin.tip")
      local b = beam:quadratic(i, j, q, "htp")
      local ok = true
      for k = 1, 3 do ok = ok and math.abs(a[k] - si * sj * b[k]) <= 1e-6 * math.max(1e-9, math.abs(a[k])) end
      t:ok(ok, ("psi_%d%d at {%g, %g, %g}: lumped HTP and rigid HTP beam agree"):format(i, j, q[1], q[2], q[3]))
    end
  end
end)

t:run("CSIR wind-tunnel T-tail", function()
  local md = ttail.case("windtunnel_ttail"):modes { n = 3 }
  local want = { 2.62, 4.64, 13.69 }
  for i = 1, 3 do
    t:near(md.frequency[i], want[i], 0.01, ("mode %d %.4g Hz within 1 %% (%s)"):format(i, want[i],
      md:describe(i)))
  end
  t:ok(md:describe(1):find("mount roll") and md:describe(1):find("fin bending"),
    "mode 1 is mount roll with fin bending")
  t:ok(md:describe(2) == "fin torsion", "mode 2 is fin torsion")
  t:ok(md:describe(3) == "2nd fin bending", "mode 3 is the second fin bending")
end)

t:run("HALE wing", function()
  local md = ttail.case("hale"):modes { n = 5 }
  local L, m = 16, 0.75
  local function bend(beta, EI) return beta ^ 2 * math.sqrt(EI / (m * L ^ 4)) end
  t:near(md.omega[1], bend(1.8751040687, 2e4), 0.005, "first flap bending (closed form)")
  t:near(md.omega[2], bend(4.6940911330, 2e4), 0.005, "second flap bending (closed form)")
  t:near(md.omega[3], math.pi / (2 * L) * math.sqrt(1e4 / 0.1), 0.005, "first torsion (closed form)")
  -- chordwise bending carries the section's in-plane rotary inertia: within 0.5 %
  t:near(md.omega[4], bend(1.8751040687, 4e6), 0.005, "first chordwise bending (closed form)")
  t:ok(md:describe(4) == "wing chordwise bending", "chordwise mode identified")
end)

t:run("Goland wing", function()
  local md = ttail.case("goland"):modes { n = 3 }
  -- exact coupled-beam roots (see struct_beam.lua): 7.66 and 15.24 Hz
  t:near(md.frequency[1], 7.66, 0.005, "first mode 7.66 Hz (bending)")
  t:near(md.frequency[2], 15.24, 0.005, "second mode 15.24 Hz (torsion)")
end)

t:done()
