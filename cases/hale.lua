-- Patil-Hodges-Cesnik HALE wing (Patil, Hodges and Cesnik 2001; properties
-- as in AeroBeams.jl create_SMW; Patil, Hodges and Cesnik 2001). Axes: x aft,
-- y starboard (along the span), z up; leading edge on the y axis.
--
-- Semi-span 16 m, chord 1 m, elastic axis = cg at 50 % chord; GJ = 1e4
-- N m2, EI_flap = 2e4 N m2, EI_chord = 4e6 N m2; 0.75 kg/m, 0.1 kg m about
-- the elastic axis. Assumed: extension rigid. Clamped at the root; 20 km
-- altitude (rho about 0.0889 kg/m3). Linear flutter 32.21 m/s at 22.61
-- rad/s, divergence 37.29 m/s (strip-theory-class reference). Reference
-- semi-chord bref = 0.5 m. In-vacuo modes: flap 2.24 rad/s, 2nd flap 14.1,
-- torsion 31.0, chordwise bending 31.7 (closed form for a uniform beam).
--
-- Lifting surface "wing" on the beam. Options (the `...` table): elements
-- (32), nspan (64 strips), nchord (8 boxes).
local known = { elements = "integer", nspan = "integer", nchord = "integer" }
local opts = ttail.case_opts("hale", ..., known)
local span, chord = 16.0, 1.0

local m = ttail.model { name = "hale", bref = chord / 2 }
m:beam { "wing", from = { 0.5 * chord, 0, 0 }, to = { 0.5 * chord, span, 0 },
  elements = opts.elements or 32, EA = math.huge, GJ = 1e4, EI_flap = 2e4, EI_chord = 4e6,
  chord_axis = { 1, 0, 0 }, mass = 0.75, inertia = 0.1, cg = 0 }
m:clamp("wing.root")
m:surface { "wing", le = { { 0, 0, 0 }, { 0, span, 0 } }, chord = { chord, chord },
  nspan = opts.nspan or 64, nchord = opts.nchord or 8, structure = "wing" }
return m
