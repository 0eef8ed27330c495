-- Figure 9 of the paper on the canonical T-tail (ttail-methods(7) 8.8):
-- csir, floor off, k = 0.1, slopes with angle (+-1 deg) of the generalised
-- forces of mode 1 (fin torsion: HTP yaw) and mode 2 (fin bending: HTP
-- roll). Paper: Im(Q12)/k grows 4.24 times faster with whole-tail AoA than
-- with HTP incidence (its strip theory: 4), Im(Q21)/k 1.98 times slower
-- (strip theory: 2). ttail's values are asserted to a tolerance so that a
-- change of the T-tail terms shows; the strip-theory ratios of a rigidly
-- rolling and yawing HTP (8.3, 8.4) are 1 + Re C(k) for both.
local t = require("ttail.tap").new()
local k, d = 0.1, 1
local c = ttail.case("canonical_ttail")
local function slopes(extra)
  local function Q(key, ang)
    local o = { method = "csir", k = k, nmodes = 2, floor = false, [key] = ang }
    for kk, v in pairs(extra) do o[kk] = v end
    return c:gaf(o)
  end
  local s = {}
  for _, key in ipairs { "incidence", "aoa" } do
    local P, M = Q(key, d), Q(key, -d)
    local function im(i, j)
      local _, a = P:get(i, j)
      local _, b = M:get(i, j)
      return (a - b) / (2 * d) / k
    end
    s[key] = { q12 = im(1, 2), q21 = im(2, 1) }
  end
  return s.aoa.q12 / s.incidence.q12, s.incidence.q21 / s.aoa.q21
end
local r12, r21 = slopes {}
local n12, n21 = slopes { chordwise = false }
local CR = ttail.theodorsen(k)
print(("# Im(Q12)/k slope, AoA / incidence: ttail csir %.2f, paper 4.24, paper's strip theory 4, " ..
  "strip theory of 8.3 for AR -> infinity %.2f (quasi-steady 2); chordwise forces off %.2f"):format(r12, 1 + CR, n12))
print(("# Im(Q21)/k slope, incidence / AoA: ttail csir %.2f, paper 1.98, paper's strip theory 2, " ..
  "strip theory of 8.4 for AR -> infinity %.2f (quasi-steady 2); chordwise forces off %.2f"):format(r21, 1 + CR, n21))
t:near(r12, 2.95, 0.03, "Im(Q12)/k slope ratio AoA / incidence: ttail's 2.95 (paper 4.24)")
t:near(r21, 1.69, 0.03, "Im(Q21)/k slope ratio incidence / AoA: ttail's 1.69 (paper 1.98)")
t:near(n12, 1.25, 0.05, "chordwise forces off: Im(Q12)/k slope ratio 1.25 (the AoA-only term T2 is a chordwise force)")
t:near(n21, r21, 0.02, "chordwise forces off: Im(Q21)/k slope ratio unchanged (8.4: no chordwise force in it)")
t:done()
