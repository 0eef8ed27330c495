-- ttail.read_f06: the REAL EIGENVECTOR blocks, on the f06 Simcenter Nastran
-- printed for pyNastran's beam_modes (10 modes, 12 grids, MAX
-- normalisation), and a vector that goes on over a page.
local t = require("ttail.tap").new()
local f06 = assert(ttail.read_f06(ttail.srcdir .. "/tests/data/beam_modes/beam_modes.f06"))
local sets = f06.eigenvectors
t:ok(#sets == 1 and #sets[1] == 10, ("one set of 10 eigenvectors (%d sets)"):format(#sets))
local same, npts = true, true
for i, v in ipairs(sets[1]) do
  same = same and v.mode == i and v.cycles == f06.eigenvalues[1].cycles[i]
  npts = npts and #v.ids == 12 and v.ids[1] == 1 and v.ids[12] == 12 and #v[7] == 6
end
t:ok(same, "each vector's CYCLES is the eigenvalue table's")
t:ok(npts, "every vector: grids 1 to 12 in print order, six components each")
local v1, v10 = sets[1][1], sets[1][10]
t:ok(v1.eigenvalue == 8.232777e6 and v1[11][3] == 1 and v1[11][2] == -1.784742e-1 and v1[2][5] == -3.055872e-2,
  "mode 1: EIGENVALUE 8.232777E+06, grid 11 T3 = 1 (MAX), T2 -0.1784742, grid 2 R2 -0.03055872")
t:ok(v10[11][5] == 1 and v10[3][2] == -9.248814e-1 and v10[1][1] == 0, "mode 10: grid 11 R2 = 1, grid 3 T2 -0.9248814")
-- a vector over two pages: the heading repeated, one vector
local path = os.tmpname()
local f = assert(io.open(path, "w"))
local head = "      EIGENVALUE =  4.0E+00\n          CYCLES =  3.183099E-01         R E A L   E I G E N V E C T O R   N O .          1\n \n"
  .. "      POINT ID.   TYPE          T1             T2             T3             R1             R2             R3\n"
f:write(head, "             1      G      1.0            0.0            0.0            0.0            0.0            0.0\n",
  "1    TITLE                                                                 PAGE     2\n", head,
  "             2      G      0.5            0.0            0.0            0.0            0.0            0.0\n",
  "           100      S      2.5\n")
f:close()
local g = assert(ttail.read_f06(path))
os.remove(path)
local v = g.eigenvectors[1] and g.eigenvectors[1][1]
t:ok(#g.eigenvectors == 1 and v and #v.ids == 3 and v[2][1] == 0.5 and v[100][1] == 2.5 and #v[100] == 1
  and v.cycles == 3.183099e-1,
  "a vector over a page break is one vector (grids 1, 2 and scalar point 100)")
-- compare_f06's MAC: the BAH wing's elastic modes 3 to 8 written as
-- Nastran prints them, in the grids' CD axes (basic: the deck's, which the
-- model's ACSID 2 turns: x and z reversed), modes 5 and 6 swapped
local dir = ttail.srcdir .. "/tests/data/bah_plane/"
local m = ttail.read_bdf(dir .. "bah_plane.bdf", { warn = function() end })
local md = m:modes { n = 8 }
local lines = { "                                              R E A L   E I G E N V A L U E S",
  "   MODE    EXTRACTION      EIGENVALUE            RADIANS             CYCLES            GENERALIZED         GENERALIZED",
  "    NO.       ORDER                                                                       MASS              STIFFNESS" }
for i = 1, 8 do
  lines[#lines + 1] = ("  %7d %9d %19.6E %19.6E %19.6E %19.6E %19.6E"):format(i, i, md.omega[i] ^ 2, md.omega[i],
    md.frequency[i], 1, md.omega[i] ^ 2)
end
for i = 1, 8 do
  local j = i == 5 and 6 or i == 6 and 5 or i
  lines[#lines + 1] = "1    BAH WING                                                             PAGE    9"
  lines[#lines + 1] = ("      EIGENVALUE = %13.6E"):format(md.omega[i] ^ 2)
  lines[#lines + 1] = ("          CYCLES = %13.6E         R E A L   E I G E N V E C T O R   N O . %10d"):format(md.frequency[i], i)
  lines[#lines + 1] = " "
  lines[#lines + 1] = "      POINT ID.   TYPE          T1             T2             T3             R1             R2             R3"
  for g = 1, 20 do
    local ok, u, r = pcall(md.shape, md, j, "g" .. g)
    if ok then
      lines[#lines + 1] = ("  %12d      G   %14.6E %14.6E %14.6E %14.6E %14.6E %14.6E"):format(g, -u[1], u[2], -u[3],
        -r[1], r[2], -r[3])
    end
  end
end
local path = os.tmpname()
f = assert(io.open(path, "w"))
f:write(table.concat(lines, "\n"), "\n")
f:close()
local cmp = ttail.compare_f06(m, path)
os.remove(path)
local lo, hi = 1, 0
for i = 3, 8 do
  local x = cmp.modes[i].mac
  if i == 5 or i == 6 then hi = math.max(hi, x) else lo = math.min(lo, x) end
end
t:ok(lo > 1 - 1e-9 and hi < 0.5 and cmp.text:find("MAC", 1, true),
  ("compare_f06: MAC 1 where the vectors are ttail's own (%.10f), below 0.5 where two are swapped (%.3f)"):format(lo, hi))
-- ... and in CD axes that mix x and z (a system turned 36.87 deg about
-- y, cos 0.8): the MAC is 1 with the components in CD axes, not with the
-- model's
local c30, s30 = 0.8, 0.6
local deck = { "CORD2R,5,,0.,0.,0.,0.6,0.,0.8,+C", "+C,0.8,0.,-0.6" }
for g = 1, 5 do deck[#deck + 1] = ("GRID,%d,,0.,%d.,0.,5"):format(g, g - 1) end
for _, l in ipairs { "CBAR,1,1,1,2,1.,0.,0.", "CBAR,2,1,2,3,1.,0.,0.", "CBAR,3,1,3,4,1.,0.,0.", "CBAR,4,1,4,5,1.,0.,0.",
  "MAT1,1,7.+10,2.6+10,,2700.", "PBAR,1,1,5.5e-4,1.7e-7,3.4e-7,3.4e-7", "SPC1,1,123456,1", "CONM2,10,5,,2.,0.1,0.,0.2" } do
  deck[#deck + 1] = l
end
local dpath = os.tmpname()
f = assert(io.open(dpath, "w"))
f:write(table.concat(deck, "\n"), "\n")
f:close()
local cm = ttail.read_bdf(dpath, { warn = function() end })
os.remove(dpath)
local cmd = cm:modes { n = 4 }
local e1, e2, e3 = { c30, 0, -s30 }, { 0, 1, 0 }, { s30, 0, c30 }
local function f06_of(in_cd)
  local l = { "                                              R E A L   E I G E N V A L U E S",
    "   MODE    EXTRACTION      EIGENVALUE            RADIANS             CYCLES            GENERALIZED         GENERALIZED",
    "    NO.       ORDER                                                                       MASS              STIFFNESS" }
  for i = 1, 4 do
    l[#l + 1] = ("  %7d %9d %19.6E %19.6E %19.6E %19.6E %19.6E"):format(i, i, cmd.omega[i] ^ 2, cmd.omega[i],
      cmd.frequency[i], 1, cmd.omega[i] ^ 2)
  end
  for i = 1, 4 do
    l[#l + 1] = ("          CYCLES = %13.6E         R E A L   E I G E N V E C T O R   N O . %10d"):format(cmd.frequency[i], i)
    for g = 2, 5 do
      local u = cmd:shape(i, "g" .. g)
      local v = in_cd and { u[1] * e1[1] + u[3] * e1[3], u[2], u[1] * e3[1] + u[3] * e3[3] } or u
      l[#l + 1] = ("  %12d      G   %14.6E %14.6E %14.6E %14.6E %14.6E %14.6E"):format(g, v[1], v[2], v[3], 0, 0, 0)
    end
  end
  local p = os.tmpname()
  local h = assert(io.open(p, "w"))
  h:write(table.concat(l, "\n"), "\n")
  h:close()
  local c = ttail.compare_f06(cm, p)
  os.remove(p)
  local lo = 1
  for i = 1, 4 do lo = math.min(lo, c.modes[i].mac) end
  return lo
end
local good, bad = f06_of(true), f06_of(false)
t:ok(good > 1 - 1e-9 and bad < 0.99, ("MAC in the grids' CD axes: %.10f (the model's axes taken for CD: %.3f)"):format(good, bad))
t:done()
