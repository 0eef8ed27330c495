-- Benchmark: the lowest modes of a 1000-element cantilever, once with every
-- deformation flexible (6000 DOF) and once with extension and chordwise
-- bending rigid (3000 constraints eliminated); cg offset in both; then a
-- T-tail of two 500-element beams, the HTP crossing the fin tip (the node
-- ordering keeps its band narrow). Banded subspace iteration. Target:
-- under 0.5 s each (CPU time, os.clock).
local n_el = tonumber(arg and arg[1]) or 1000
local nmodes = tonumber(arg and arg[2]) or 20
for _, rigid in ipairs { false, true } do
  local m = ttail.model { name = "bench" }
  m:beam { "wing", from = { 0, 0, 0 }, to = { 0, 30, 0 }, elements = n_el,
    EA = rigid and math.huge or 2e9, GJ = 1e6, EI_flap = 2e7,
    EI_chord = rigid and math.huge or 4e8, chord_axis = { 1, 0, 0 },
    mass = 40, inertia = 6, cg = 0.15 }
  m:clamp("wing.root")
  local t0 = os.clock()
  local md = m:modes { n = nmodes }
  local dt = os.clock() - t0
  print(("modes: %d elements%s, %d DOF, %d modes in %.3f s (target < 0.5 s) %s"):format(n_el,
    rigid and " (EA, EI_chord rigid)" or "", md.ndof, md.n, dt, dt < 0.5 and "OK" or "SLOW"))
  print(("  first %.6g Hz, last %.6g Hz"):format(md.frequency[1], md.frequency[md.n]))
end

do
  local m = ttail.model { name = "bench_ttail" }
  for _, b in ipairs { { "fin", { 0.5, 0, 0 }, { 0.5, 0, 6 } }, { "htp", { 0.5, -4, 6 }, { 0.5, 4, 6 } } } do
    m:beam { b[1], from = b[2], to = b[3], elements = n_el // 2, EA = 1e9, GJ = 1e6, EI_flap = 1e7,
      EI_chord = 1e8, chord_axis = { 1, 0, 0 }, mass = 35, inertia = 8, cg = 0.2 }
  end
  m:clamp("fin.root")
  local t0 = os.clock()
  local md = m:modes { n = nmodes }
  local dt = os.clock() - t0
  print(("modes: T-tail of %d elements, %d DOF, %d modes in %.3f s (target < 0.5 s) %s"):format(n_el,
    md.ndof, md.n, dt, dt < 0.5 and "OK" or "SLOW"))
  print(("  first %.6g Hz, last %.6g Hz"):format(md.frequency[1], md.frequency[md.n]))
end
