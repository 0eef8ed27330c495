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
t:done()
