-- Canonical "unconventional" T-tail of Murua, Martinez, Climent, van Zyl and
-- Palacios (IFASD 2013, section 3.2, Table 1; the same case as SHARPy's
-- Ttail_canonical template). Axes: x aft, y starboard, z up.
--
-- Fin: chord 2 m, height 6 m, leading edge at x = 0, elastic axis at 25 %
-- chord (x = 0.5), clamped at the root; GJ = 1e6 N m2, out-of-plane EI =
-- 1e7 N m2, in-plane bending and extension rigid; 35 kg/m, 8 kg m about the
-- elastic axis, cg at 35 % chord (0.2 m aft of the elastic axis).
-- HTP: chord 2 m, span 8 m at z = 6, rigid in every sense, same strip
-- properties; its mass and inertia are lumped at the fin tip (computed
-- below from the strips: 280 kg; roll 1493 kg m2; yaw 1557 kg m2, which
-- includes the chordwise inertia 8 kg m x 8 m; cg 0.2 m aft).
--
-- In-vacuo modes of this model: fin torsion 1.635 Hz, fin bending 2.880 Hz,
-- second fin bending 11.37 Hz. The paper quotes 1.7, 2.9 and 10.0 Hz: the
-- first two agree within 4 %; the third is not reproducible from Table 1
-- (no reading of the table found gives 10.0 Hz; without the chordwise part
-- of the yaw inertia the torsion mode is 1.67 Hz).
--
-- Lifting surfaces: the fin from root to tip (normal -y) on the fin beam,
-- the HTP from left to right (normal up) moving with the fin tip, its
-- incidence pivot on its elastic axis. bref = 1 m (the semi-chord).
--
-- Options (the `...` table): fin_elements (12); htp = "lumped" (default) or
-- "beam" (the HTP as a rigid beam of 8 elements: an independent check);
-- nchord (8 boxes per chord), nspan (12 fin strips), htp_nspan (24 HTP
-- strips); htp_yaw = "full" (default: the yaw inertia of the HTP strips
-- includes their chordwise part, 8 kg m x 8 m) or "roll" (the yaw inertia
-- reduced to its roll part, as SHARPy's Ttail_canonical has it: sectional
-- inertia diag(8, 0.01, 0.01) kg m; fin torsion then 1.669 Hz, for the
-- comparison with tests/uvlm/uvlm_sharpy.lua). This default mesh comes from the
-- convergence studies: the standard DLM is within 2 % of a mesh twice as
-- fine (200.8 m/s floor off, 182.2 m/s floor on). The UVLM converges at
-- first order in the box chord and wants more chordwise boxes: 8 give
-- 181.1 and 162.1 m/s, 12 % below its limit, 16 give 194.2 and 175.5 m/s
-- (ttail-methods(7) 5.14; tests/bench/uvlm_convergence.lua).
local known = { fin_elements = "integer",
  htp = { "lumped", "beam" }, htp_yaw = { "full", "roll" }, nspan = "integer", nchord = "integer", htp_nspan = "integer" }
local opts = ttail.case_opts("canonical_ttail", ..., known)

local chord, height, semispan = 2.0, 6.0, 4.0
local xea = 0.25 * chord                  -- elastic axis
local cg = 0.35 * chord - xea             -- cg aft of the elastic axis
local mass, inertia = 35.0, 8.0           -- kg/m, kg m about the elastic axis

local m = ttail.model { name = "canonical_ttail", bref = 1.0 }
m:beam { "fin", from = { xea, 0, 0 }, to = { xea, 0, height }, elements = opts.fin_elements or 12,
  EA = math.huge, GJ = 1e6, EI_flap = 1e7, EI_chord = math.huge,
  chord_axis = { 1, 0, 0 }, mass = mass, inertia = inertia, cg = cg }
m:clamp("fin.root")

local htp = opts.htp or "lumped"
if htp == "lumped" then
  -- Rigid strips from y = -4 to 4: mass, cg, and the inertia about the cg.
  local span = 2 * semispan
  local M = mass * span
  local Ixx = mass * span ^ 3 / 12                -- roll: about x through the EA
  local Iyy = inertia * span                      -- pitch: the strips' torsion
  local Izz = Ixx + inertia * span                -- yaw: roll part + chordwise inertia
  if opts.htp_yaw == "roll" then Izz = Ixx end
  -- Shift pitch and yaw to the cg (parallel axes, offset cg along x).
  m:mass { at = "fin.tip", mass = M, cg = { cg, 0, 0 },
    inertia = { Ixx, Iyy - M * cg ^ 2, Izz - M * cg ^ 2 } }
else   -- "beam" (ttail.case_opts refused anything else)
  local inf = math.huge
  m:beam { "htp", from = { xea, -semispan, height }, to = { xea, semispan, height }, elements = 8,
    EA = inf, GJ = inf, EI_flap = inf, EI_chord = inf,
    chord_axis = { 1, 0, 0 }, mass = mass, inertia = inertia, cg = cg }
end

local nchord = opts.nchord or 8
m:surface { "fin", le = { { 0, 0, 0 }, { 0, 0, height } }, chord = { chord, chord },
  nspan = opts.nspan or 12, nchord = nchord, structure = "fin" }
m:surface { "htp", le = { { 0, -semispan, height }, { 0, semispan, height } }, chord = { chord, chord },
  nspan = opts.htp_nspan or 24, nchord = nchord, structure = htp == "beam" and "htp" or "fin.tip",
  pivot = { xea, 0, height } }

return m
