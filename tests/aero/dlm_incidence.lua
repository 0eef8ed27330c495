-- The standard DLM at HTP incidence and whole-tail AoA (ttail-methods(7)
-- 7.2): with the default junction "flat" it is the zero-incidence solution,
-- to the last digit, and says why; the rotated-geometry DLM only under
-- junction = "extend". Every dlm, aim and csir result carries the steady
-- lift of its run: r.CL, r.CL_htp, r.incidence, r.aoa, from the steady VLM
-- in the frame of the method (m:steady{junction = "flat"} for the flat
-- junction, aim and csir: linear in the angles).
local t = require("ttail.tap").new()
local c = ttail.case("canonical_ttail", { nspan = 6, htp_nspan = 8, nchord = 4 })
local base = { method = "dlm", rho = 1.225, V = { from = 100, to = 320, step = 10 }, nmodes = 4, progress = false }
local function run(extra)
  local o = {}
  for k, v in pairs(base) do o[k] = v end
  for k, v in pairs(extra) do o[k] = v end
  return c:flutter(o)
end
local NOTE = "the standard DLM has no steady-load terms: incidence and AoA change only the steady CL"

local r0 = run {}
t:ok(r0.speed ~= nil, "dlm flutters at zero incidence", r0.speed)
t:ok(r0.note == nil, "no note at zero incidence and AoA")
for _, case in ipairs { { incidence = -9 }, { incidence = -6 }, { incidence = -3 }, { incidence = 3 },
  { incidence = 6 }, { incidence = 9 }, { aoa = -9 }, { aoa = -3 }, { aoa = 3 }, { aoa = 9 },
  { incidence = 4, aoa = -2 } } do
  local what = (case.incidence and ("incidence %+d"):format(case.incidence) or "") ..
    (case.aoa and ("%saoa %+d"):format(case.incidence and ", " or "", case.aoa) or "")
  local r = run(case)
  t:ok(r.speed == r0.speed and r.frequency == r0.frequency,
    ("dlm at %s: the zero-incidence flutter speed and frequency to the last digit"):format(what),
    ("%.17g Hz %.17g against %.17g %.17g"):format(r.speed or 0, r.frequency or 0, r0.speed, r0.frequency))
  t:ok(r.note == NOTE, ("dlm at %s: the result says why"):format(what), r.note)
  t:ok(r.toggles:find("junction=flat", 1, true), ("dlm at %s: toggles name the junction"):format(what), r.toggles)
  local st = c:steady { incidence = case.incidence, aoa = case.aoa, junction = "flat" }
  t:near(r.CL.htp, st.CL.htp, 1e-12, ("dlm at %s: r.CL.htp is m:steady's"):format(what))
  t:near(r.CL_htp, st.CL.htp, 1e-12, ("dlm at %s: r.CL_htp is m:steady's (one surface with a pivot)"):format(what))
  t:ok(r.incidence.htp == (case.incidence or 0) and r.aoa == (case.aoa or 0) and r.incidence.fin == nil,
    ("dlm at %s: r.incidence and r.aoa as run"):format(what))
end

-- m:gaf for dlm: the zero-incidence matrices, element by element
local q0 = c:gaf { method = "dlm", k = 0.1, nmodes = 3 }
local q1 = c:gaf { method = "dlm", k = 0.1, nmodes = 3, incidence = 7, aoa = -4 }
local same = true
for i = 1, 3 do
  for j = 1, 3 do
    local a, b = q0:get(i, j)
    local x, y = q1:get(i, j)
    same = same and a == x and b == y
  end
end
t:ok(same, "m:gaf{method=\"dlm\"} at incidence 7, aoa -4: the zero-incidence GAFs exactly")
t:raises(function() c:gaf { method = "dlm", k = 0.1, nmodes = 3, incidence = { tail = 2 } } end,
  "m:gaf: incidence: unknown surface 'tail'", "m:gaf dlm still checks the incidence it does not use")

-- junction = "extend": the standard DLM on the rotated boxes
local re = run { incidence = 6, junction = "extend" }
t:ok(re.speed ~= r0.speed and re.note:find("junction \"extend\"", 1, true),
  "junction = \"extend\": the rotated-geometry DLM, a different speed, and a note saying so",
  ("%s %s"):format(tostring(re.speed), tostring(re.note)))
t:near(re.CL_htp, c:steady { incidence = 6 }.CL.htp, 1e-12,
  "junction = \"extend\": its steady lift is the VLM's on the rotated boxes (m:steady's default)")
local qe = c:gaf { method = "dlm", k = 0.1, nmodes = 3, incidence = 7, junction = "extend" }
local _, e12 = qe:get(1, 2)
local _, z12 = q0:get(1, 2)
t:ok(e12 ~= z12, "m:gaf dlm junction = \"extend\": the rotated boxes")
t:raises(function() run { incidence = 3, junction = "exact" } end,
  "m:flutter: junction \"exact\" is not available for method \"dlm\": the box geometry has no junction treatment %(choices: \"flat\", \"extend\"%)",
  "junction = \"exact\" is refused for the DLM, naming the choices")
t:raises(function() run { junction = "bent" } end,
  "m:flutter: option 'junction' must be \"flat\", \"extend\" or \"exact\" %(got \"bent\"%)", "an unknown junction is named")
t:raises(function() run { method = "csir", junction = "extend" } end,
  "m:flutter: method \"csir\" works in the small.angle frame: junction must be \"flat\" %(got \"extend\"%)",
  "csir takes the flat junction only")

-- the steady lift in aim and csir results; CL_htp linear in incidence
local cl = {}
for _, inc in ipairs { -3, 3, 6 } do
  local r = run { method = "csir", incidence = inc, junction = "flat" }
  cl[inc] = r.CL_htp
  t:near(r.CL_htp, c:steady { incidence = inc, junction = "flat" }.CL.htp, 1e-12, ("csir at incidence %+d: r.CL_htp is m:steady's"):format(inc))
  t:ok(r.note == nil, ("csir at incidence %+d: no note (its terms carry the steady load)"):format(inc))
end
t:near(cl[-3], -cl[3], 1e-9, "CL_htp odd in incidence")
t:near(cl[6], 2 * cl[3], 1e-12, "CL_htp linear in incidence (the small-angle frame)")
local ra = run { method = "aim", aoa = 3 }
t:near(ra.CL_htp, c:steady { aoa = 3, junction = "flat" }.CL.htp, 1e-12, "aim at aoa 3: r.CL_htp is m:steady's")
t:near(ra.CL.fin, 0, 1e-9, "aim at aoa 3: the fin carries no steady lift", true)

-- two surfaces with a pivot: CL_htp is their lift over q times their area
local w = ttail.case("windtunnel_ttail", { nspan = 4, nchord = 4, htp_nspan = 4, htp_nchord = 4 })
local rw = w:flutter { method = "dlm", rho = 1.0757, V = { from = 10, to = 80, step = 5 }, nmodes = 3, incidence = 4,
  progress = false }
local sw = w:steady { incidence = 4, junction = "flat" }
local want = (sw.lift.htp_left + sw.lift.htp_right) / (sw.q * (sw.area.htp_left + sw.area.htp_right))
t:near(rw.CL_htp, want, 1e-12, "wind-tunnel T-tail: r.CL_htp of both HTP halves")
t:ok(rw.incidence.htp_left == 4 and rw.incidence.htp_right == 4 and rw.incidence.fin == nil,
  "wind-tunnel T-tail: r.incidence per surface with a pivot")
t:done()
