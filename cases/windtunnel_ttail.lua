-- CSIR wind-tunnel T-tail of van Zyl and Mathews (T-tail paper, Murua et
-- al., IFASD 2013, section 3.1). Axes: x aft, y starboard, z up; the fin
-- root leading edge at the origin.
--
-- From the paper: untapered fin, height 0.497 m, chord 0.425 m, swept back
-- 33.1 deg; stabilisers with leading-edge sweep 36.5 deg, aspect ratio 5.4,
-- taper 0.276, no dihedral, practically rigid; flexibility only in the
-- roll-only mounting and the fin; modes 2.62 Hz (first fin bending), 4.64 Hz
-- (fin torsion), 13.69 Hz (second fin bending); rho = 1.0757 kg/m3.
--
-- Assumed here (the geometry and mass data are not public):
-- * HTP root chord = fin chord 0.425 m, which with AR 5.4 and taper 0.276
--   gives a span of 1.464 m and a tip chord of 0.117 m; the HTP root leading
--   edge is the fin tip leading edge, at z = 0.497 m;
-- * fin elastic axis at 40 % chord, cg at 45 % chord, 3.0 kg/m,
--   0.02 kg m about the elastic axis; extension and in-plane bending rigid;
-- * HTP of uniform areal density 3.0 kg/m2 (1.19 kg), rigid, lumped at the
--   fin tip with the mass, cg and inertia of its planform;
-- * mounting: the fin root clamped except the roll rotation (about x),
--   which a grounded spring restrains;
-- * surfaces as the paper's panelling (fin 12 x 12, stabilisers 20 x 10:
--   10 strips per side), the HTP halves moving with the fin tip, the
--   incidence pivot at 25 % of the HTP root chord.
-- Tuned to the measured frequencies by Newton iteration on the fin EI_flap,
-- GJ and the roll spring (the other values above held fixed):
--   EI_flap = 164.0 N m2, GJ = 107.0 N m2, k_roll = 258.7 N m/rad
-- give 2.620 / 4.640 / 13.690 Hz (mode 1: mount roll with fin bending,
-- mode 2: fin torsion, mode 3: second fin bending).
local known = { fin_elements = "integer", EI_flap = "number",
  GJ = "number", k_roll = "number", nspan = "integer", nchord = "integer", htp_nspan = "integer",
  htp_nchord = "integer" }
local opts = ttail.case_opts("windtunnel_ttail", ..., known)
local rad = math.pi / 180

local fin = { height = 0.497, chord = 0.425, sweep = 33.1, ea = 0.40, cg = 0.45,
  mass = 3.0, inertia = 0.02 }
local htp = { root = 0.425, ar = 5.4, taper = 0.276, sweep = 36.5, density = 3.0 }
htp.tip = htp.root * htp.taper
htp.span = htp.ar * (htp.root + htp.tip) / 2

local EI_flap = opts.EI_flap or 164.0
local GJ = opts.GJ or 107.0
local k_roll = opts.k_roll or 258.7

local m = ttail.model { name = "windtunnel_ttail", bref = fin.chord / 2 }
local tipx = fin.height * math.tan(fin.sweep * rad)
local xea = fin.ea * fin.chord
m:beam { "fin", from = { xea, 0, 0 }, to = { tipx + xea, 0, fin.height },
  elements = opts.fin_elements or 12, EA = math.huge, GJ = GJ, EI_flap = EI_flap,
  EI_chord = math.huge, chord_axis = { 1, 0, 0 }, mass = fin.mass, inertia = fin.inertia,
  cg = (fin.cg - fin.ea) * fin.chord }
m:clamp("fin.root", "12356")
m:spring { "mount", at = "fin.root", k = { 0, 0, 0, k_roll, 0, 0 } }

-- Rigid HTP: integrate the trapezoidal planform (uniform areal density) in
-- spanwise strips for its mass, cg and inertia tensor about the cg.
do
  local n, M, S = 400, 0, { 0, 0, 0 }
  local II = { xx = 0, yy = 0, zz = 0, xy = 0 }
  local z = fin.height
  local strips = {}
  for side = -1, 1, 2 do
    for i = 1, n do
      local eta = (i - 0.5) / n
      local y = side * eta * htp.span / 2
      local c = htp.root + (htp.tip - htp.root) * eta
      local xle = tipx + math.abs(y) * math.tan(htp.sweep * rad)
      local dm = htp.density * c * htp.span / 2 / n
      -- each strip: a uniform chordwise line from xle to xle + c
      strips[#strips + 1] = { x = xle + c / 2, y = y, dm = dm, c = c }
      M = M + dm
      S[1], S[2] = S[1] + dm * (xle + c / 2), S[2] + dm * y
    end
  end
  local cgx, cgy = S[1] / M, S[2] / M
  for _, s in ipairs(strips) do
    local dx, dy = s.x - cgx, s.y - cgy
    local chordwise = s.dm * s.c ^ 2 / 12
    II.xx = II.xx + s.dm * dy ^ 2
    II.yy = II.yy + s.dm * dx ^ 2 + chordwise
    II.zz = II.zz + s.dm * (dx ^ 2 + dy ^ 2) + chordwise
    II.xy = II.xy - s.dm * dx * dy
  end
  local tip = m:node("fin.tip")
  m:mass { at = "fin.tip", mass = M, cg = { cgx - tip[1], cgy - tip[2], z - tip[3] },
    inertia = { II.xx, II.yy, II.zz, II.xy, 0, 0 } }
end

m:surface { "fin", le = { { 0, 0, 0 }, { tipx, 0, fin.height } }, chord = { fin.chord, fin.chord },
  nspan = opts.nspan or 12, nchord = opts.nchord or 12, structure = "fin" }
local half = htp.span / 2
local xtip = tipx + half * math.tan(htp.sweep * rad)
local pivot = { tipx + 0.25 * htp.root, 0, fin.height }
m:surface { "htp_left", le = { { xtip, -half, fin.height }, { tipx, 0, fin.height } },
  chord = { htp.tip, htp.root }, nspan = opts.htp_nspan or 10, nchord = opts.htp_nchord or 10,
  structure = "fin.tip", pivot = pivot }
m:surface { "htp_right", le = { { tipx, 0, fin.height }, { xtip, half, fin.height } },
  chord = { htp.root, htp.tip }, nspan = opts.htp_nspan or 10, nchord = opts.htp_nchord or 10,
  structure = "fin.tip", pivot = pivot }

return m
