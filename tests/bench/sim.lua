-- m:simulate on the default canonical T-tail (8 chordwise boxes, 12 fin
-- and 24 HTP strips, a 10-chord wake of 80 rows) at 3 deg HTP incidence:
-- 1,000 steps of prescribed harmonic motion in fin torsion, k = 0.1, the
-- whole wake moved (target: under 60 s on 2 cores), then the same with the
-- wake beyond 3 chords kept at its steady shape (near = 3; its error is
-- tests/uvlm/sim_free.lua's far-wake check). The model's linear UVLM assembly
-- (about 1 s) is in each figure.
local m = ttail.case("canonical_ttail")
local function run(steps, near)
  local a = ttail.rusage()
  local s = assert(m:simulate { V = 150, incidence = 3, nmodes = 2, steps = steps, near = near, progress = false,
    motion = { mode = 1, k = 0.1, amplitude = 1e-3 } })
  local b = ttail.rusage()
  print(("%5d steps, near %-5s: wall %.1f s  cpu %.1f s  (%.1f ms per step)  %s"):format(steps, tostring(near),
    b.wall - a.wall, b.cpu - a.cpu, 1e3 * (b.wall - a.wall) / steps, tostring(s)))
end
run(1000, nil)
run(1000, 3)
