-- The UVLM's junction models (ttail-methods(7) 5.9) and their results:
-- the flat junction is the default; the result carries the steady lift
-- coefficients, the angles, the junction and the wake's shape; the three
-- junctions are one lattice at zero incidence; an aperiodic root at high
-- speed is followed. The full 1 deg grid of every junction is
-- tests/uvlm/uvlm_grid.lua (coarse meshes) and tests/bench/uvlm_junction.lua.
local t = require("ttail.tap").new()

local can = ttail.case("canonical_ttail", { nchord = 4, nspan = 6, htp_nspan = 12 })
local wt = ttail.case("windtunnel_ttail", { nchord = 6, nspan = 6, htp_nspan = 5, htp_nchord = 5 })

-- the result says what produced it
local V = { from = 60, to = 320, step = 20 }
local r = assert(can:flutter{ method = "uvlm", V = V, rho = 1.225, incidence = 3, aoa = 1, wake = 4 })
t:ok(r.junction == "flat", "the flat junction is the default", r.junction)
t:ok(r.toggles:find("incidence=htp=3", 1, true) and r.toggles:find("aoa=1", 1, true)
  and r.toggles:find("junction=flat", 1, true), "toggles name incidence, aoa and junction", r.toggles)
t:ok(r.incidence.htp == 3 and r.aoa == 1, "r.incidence and r.aoa as run")
-- HTP at 4 deg of local incidence (3 + 1) for a wing of aspect ratio 4:
-- CL about 0.25; CL_htp is the one surface with a pivot
t:ok(r.CL.htp > 0.2 and r.CL.htp < 0.3, "r.CL.htp of an AR 4 HTP at 4 deg", r.CL.htp)
t:near(r.CL_htp, r.CL.htp, 1e-12, "r.CL_htp: the surfaces with a pivot")
t:ok(math.abs(r.CL.fin) < 0.01, "no steady side force on the fin", r.CL.fin)
local w = assert(wt:flutter{ method = "uvlm", V = { from = 10, to = 70, step = 10 }, rho = 1.0757, incidence = 4, wake = 4 })
t:ok(math.abs(w.CL.htp_left / w.CL.htp_right - 1) < 1e-6, "wind tunnel: the two halves carry the same CL",
  w.CL.htp_left, w.CL.htp_right)
t:ok(w.CL_htp > 0.15 and w.CL_htp < 0.3, "wind tunnel: CL_htp of both halves at 4 deg", w.CL_htp)
local r0 = assert(can:flutter{ method = "uvlm", V = V, rho = 1.225, wake = 4, junction = "extend" })
local r1 = assert(can:flutter{ method = "uvlm", V = V, rho = 1.225, wake = 4, junction = "exact" })
local r2 = assert(can:flutter{ method = "uvlm", V = V, rho = 1.225, wake = 4, junction = "flat" })
t:ok(r0.speed == r1.speed and r0.speed == r2.speed, "at zero incidence the three junctions are one lattice",
  r0.speed, r1.speed, r2.speed)

t:raises(function() can:flutter{ method = "uvlm", V = V, junction = "bent" } end, "junction", "an unknown junction named")

-- the wake's shape: convected by default, frozen on request; the same
-- until the lattice is loaded
local rc = assert(can:flutter{ method = "uvlm", V = V, rho = 1.225, wake = 4, incidence = 6 })
local rf = assert(can:flutter{ method = "uvlm", V = V, rho = 1.225, wake = 4, incidence = 6, wake_motion = "frozen" })
t:ok(rc.toggles:find("wake=convected", 1, true) and rf.toggles:find("wake=frozen", 1, true),
  "toggles name the wake's shape", rc.toggles)
t:ok(math.abs(rc.speed / rf.speed - 1) > 0.02, "loaded: the convected and the frozen wake differ", rc.speed, rf.speed)
local z = assert(can:flutter{ method = "uvlm", V = V, rho = 1.225, wake = 4, wake_motion = "frozen" })
t:ok(z.speed == r2.speed, "unloaded: the two are one model", z.speed, r2.speed)
t:raises(function() can:flutter{ method = "uvlm", V = V, wake_motion = "free" } end,
  "option 'wake_motion' must be \"frozen\" or \"convected\"", "an unknown wake_motion named")
t:raises(function() can:flutter{ method = "uvlm", V = V, junction_core = 0 } end, "junction_core",
  "junction_core out of range named")

-- An aperiodic root at high speed (the discrete scheme above 325 m/s at
-- +9 deg on SHARPy's mesh, which used to discard the whole sweep and then
-- left a gap): followed through the meeting of its complex pair on the
-- real axis and through p = 0, its divergence crossing refined: nothing
-- lost. SHARPy's lattice loads (te_loads = "lattice", tests/uvlm/uvlm_sharpy.lua).
local s12 = ttail.case("canonical_ttail", { htp_yaw = "roll", nchord = 12 })
local lost = assert(s12:flutter{ method = "uvlm", V = { from = 150, to = 345, step = 5 }, rho = 1.225,
  incidence = 9, junction = "extend", convection = "discrete", wake = 4, wake_motion = "frozen",
  te_loads = "lattice" })
local nan = 0
for _, c in ipairs(lost.curves) do for i = 1, #c.g do if c.g[i] ~= c.g[i] then nan = nan + 1 end end end
t:ok(nan == 0 and lost.nonconverged == 0, "the aperiodic root is followed through p = 0, nothing lost",
  lost.nonconverged, nan)
t:ok(#lost.curves == 6 and lost.curves[1].g[1] == lost.curves[1].g[1], "the rest of the sweep is kept")
t:near(lost.speed, 183.5, 0.01, "and its flutter point (SHARPy, preloaded: 182.3 m/s)")
t:done()
