-- Goland wing (Goland 1945; properties as in SHARPy's Goland template,
-- Aeroelasticity.jl and AeroBeams.jl; Goland 1945 flutter data). Axes: x aft,
-- y starboard (along the span), z up; leading edge on the y axis.
--
-- Semi-span 6.096 m (20 ft), chord 1.8288 m (6 ft), elastic axis at 33 %
-- chord, cg at 43 % chord, 35.71 kg/m, 8.64 kg m about the elastic axis,
-- GJ = 0.987581e6 N m2, EI = 9.77221e6 N m2 (flap). Assumed: extension and
-- chordwise bending rigid (not given). Clamped at the root; rho = 1.02
-- kg/m3 in the flutter examples (strip theory about 137-141 m/s, 69-71
-- rad/s). Reference semi-chord bref = 0.9144 m.
--
-- Lifting surface "wing" on the beam. Options (the `...` table): elements
-- (20), nspan (16 strips), nchord (8 boxes).
local known = { elements = "integer", nspan = "integer", nchord = "integer" }
local opts = ttail.case_opts("goland", ..., known)
local span, chord = 6.096, 1.8288
local xea, xcg = 0.33 * chord, 0.43 * chord

local m = ttail.model { name = "goland", bref = chord / 2 }
m:beam { "wing", from = { xea, 0, 0 }, to = { xea, span, 0 }, elements = opts.elements or 20,
  EA = math.huge, GJ = 0.987581e6, EI_flap = 9.77221e6, EI_chord = math.huge,
  chord_axis = { 1, 0, 0 }, mass = 35.71, inertia = 8.64, cg = xcg - xea }
m:clamp("wing.root")
m:surface { "wing", le = { { 0, 0, 0 }, { 0, span, 0 } }, chord = { chord, chord },
  nspan = opts.nspan or 16, nchord = opts.nchord or 8, structure = "wing" }
return m
