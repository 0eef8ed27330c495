-- Malformed decks: each error names the file, line, card and field, the
-- file is left as it was and no model is returned.
local t = require("ttail.tap").new()

local base = {
  "GRID,1,,0.,0.,0.",
  "GRID,2,,0.,1.,0.",
  "GRID,3,,0.,2.,0.",
  "CBAR,1,1,1,2,1.,0.,0.",
  "CBAR,2,1,2,3,1.,0.,0.",
  "PBAR,1,1,1.,2.,3.,4.,5.",
  "MAT1,1,1.+7,4.+6",
  "SPC1,1,123456,1",
}

-- The base deck with lines replaced ({[i] = text}) or added (extra).
local function deck(replace, extra)
  local l = {}
  for i, s in ipairs(base) do l[i] = replace and replace[i] or s end
  for _, s in ipairs(extra or {}) do l[#l + 1] = s end
  local path = os.tmpname()
  local f = assert(io.open(path, "w"))
  f:write(table.concat(l, "\n"), "\n")
  f:close()
  return path, table.concat(l, "\n") .. "\n"
end

local function fails(name, replace, extra, want)
  local path, text = deck(replace, extra)
  local ok, msg = pcall(ttail.read_bdf, path, { warn = function() end })
  want = "ttail.read_bdf: " .. path .. want:gsub("PATH", path)
  t:ok(not ok and msg == want, name, ok and "no error" or ("got:  %s\nwant: %s"):format(msg, want))
  local f = io.open(path, "rb")
  t:ok(f:read("a") == text, name .. ": the file is unchanged")
  f:close()
  os.remove(path)
end

local path = deck()
t:ok(ttail.read_bdf(path), "the base deck reads")
os.remove(path)

fails("a field wider than its column", { [2] = "GRID,2,,0.,1.0000001,0." }, nil,
  ":2: GRID 2 field 4: '1.0000001' is wider than its 8 columns")
fails("a fixed field spilling over", { [2] = ("%-8s%8s%8s%9s%8s"):format("GRID", "2", "", "1.0000001", "0.") }, nil,
  ":2: GRID 2 field 4: '1      0' has an embedded blank (a value wider than its 8 columns?)")
fails("a missing property", { [5] = "CBAR,2,7,2,3,1.,0.,0." }, nil,
  ":5: CBAR 2 field 2 (PID): property 7 is not defined")
fails("a missing material", { [6] = "PBAR,1,9,1.,2.,3.,4.,5." }, nil,
  ":6: PBAR 1 field 2 (MID): material 9 is not defined")
fails("a duplicate id", { [3] = "GRID,2,,0.,2.,0." }, nil,
  ":3: GRID 2 field 1 (ID): duplicate grid id 2 (first defined at PATH:2: GRID 2)")
fails("an undefined grid", { [5] = "CBAR,2,1,2,9,1.,0.,0." }, nil,
  ":5: CBAR 2 field 4 (GB): grid 9 is not defined")
fails("a non-numeric field", { [3] = "GRID,3,,0.,two,0." }, nil,
  ":3: GRID 3 field 4 (X2): 'TWO' is not a number")
fails("a real where an integer belongs", { [4] = "CBAR,1,1.,1,2,1.,0.,0." }, nil,
  ":4: CBAR 1 field 2 (PID): '1.0' is not an integer")
fails("an unknown coordinate system", { [3] = "GRID,3,5,0.,2.,0." }, nil,
  ":3: GRID 3 field 2 (CP): unknown coordinate system 5")
fails("a CBEAM with unequal ends", { [4] = "CBEAM,1,1,1,2,1.,0.,0.", [5] = "CBEAM,2,1,2,3,1.,0.,0.",
  [6] = "PBEAM,1,1,1.,2.,3.,0.,4.,5.,+B\n+B,YESA,1.,1.,2.,2.5,0.,4.,5." }, nil,
  ":7: PBEAM 1 field 13: a beam with unequal ends (or stations) is not supported")
fails("an unsupported spline option", nil, {
  "CAERO1,100,1,,2,2,,,1,+C", "+C,0.,0.,0.,1.,0.,2.,0.,1.", "PAERO1,1",
  "SPLINE2,100,100,100,103,1,0.5", "SET1,1,1,2,3" },
  ":12: SPLINE2 100 field 6 (DZ): smoothing (DZ) is not supported")
fails("a spline on part of a panel", nil, {
  "CAERO1,100,1,,2,2,,,1,+C", "+C,0.,0.,0.,1.,0.,2.,0.,1.", "PAERO1,1",
  "SPLINE1,100,100,100,102,1", "SET1,1,1,2,3" },
  ":12: SPLINE1 100 field 3 (BOX1): the spline must take every box of CAERO1 100 (100 to 103)")
do
  -- unevenly divided elements are one beam each; a spline over them is a chain
  local path = deck({ [2] = "GRID,2,,0.,0.7,0." }, { "CAERO1,100,1,,2,2,,,1,+C", "+C,0.,0.,0.,1.,0.,2.,0.,1.",
    "PAERO1,1", "SPLINE2,100,100,100,103,1", "SET1,1,1,2,3" })
  local ok, m = pcall(ttail.read_bdf, path, { warn = function() end })
  t:ok(ok and #m:beams() == 2, "a spline over unevenly divided elements: splined to the chain of their beams",
    tostring(m))
  os.remove(path)
end
fails("a spline over grids off the beams", nil, {
  "GRID,4,,1.,0.,0.", "CAERO1,100,1,,2,2,,,1,+C", "+C,0.,0.,0.,1.,0.,2.,0.,1.", "PAERO1,1",
  "SPLINE2,100,100,100,103,1", "SET1,1,1,2,4" },
  ":13: SPLINE2 100 field 5 (SETG): the grids of set 1 are not nodes of one beam, of a chain of beams, or rigidly linked")
fails("a spring on a scalar point", nil, { "CELAS2,10,100.,2,3,3,0" },
  ":9: CELAS2 10 field 6 (C2): the component must be 1 to 6 (scalar points are not supported)")
fails("a spring with damping", nil, { "CELAS2,10,100.,2,3,,,0.02" },
  ":9: CELAS2 10 field 7 (GE): structural damping (GE) is not supported")
fails("a rod", nil, { "CROD,10,1,1,3" },
  ":9: CROD 10: a rod has no bending stiffness, which ttail's beams need; use CBAR or CBEAM")
fails("a beam on a grid coincident with another", nil, { "GRID,4,,0.,2.,0.", "CBAR,3,1,3,4,1.,0.,0." },
  ":10: CBAR 3 field 4 (GB): grid 4 lies at an earlier grid's point, which a beam end cannot tell apart")
fails("an unsupported flutter method", nil, { "FLUTTER,1,PKX,1,1,1", "FLFACT,1,1." },
  ":9: FLUTTER 1 field 2 (METHOD): method 'PKX' is not supported (PK, PKS, PKNL, K, KE)")
fails("PKNL lists of unequal lengths", nil, { "FLUTTER,1,PKNL,1,2,3", "FLFACT,1,1.,0.9", "FLFACT,2,0.",
  "FLFACT,3,10.,20.,30." }, ":9: FLUTTER 1 field 3 (DENS): PKNL needs as many densities as speeds (or one)")
do
  -- PKNL pairs density, Mach number and speed point by point
  local path = deck(nil, { "FLUTTER,1,PKNL,1,2,3", "FLFACT,1,1.,1.,0.5", "FLFACT,2,0.", "FLFACT,3,10.,-20.,30." })
  local m = ttail.read_bdf(path, { warn = function() end })
  local a, n = m:flutter_defaults(1)
  t:ok(n == 1 and a.solver == "pknl" and #a.rho == 3 and a.rho[2] == 1 and a.rho[3] == 0.5 and #a.V == 3
    and a.V[2] == 20 and a.V[3] == 30, "PKNL: point i of density i and speed i, in order, one set per Mach number")
  os.remove(path)
end
do
  -- EIGRL from a negative V1 without V2 holds every mode: read; a range above 0 is not
  local path = deck(nil, { "EIGRL,1,-0.1,,2" })
  t:ok(pcall(ttail.read_bdf, path, { warn = function() end }), "EIGRL V1 = -0.1 (free-free decks) is read")
  os.remove(path)
end
fails("an EIGRL range", nil, { "EIGRL,1,1.,,2" }, ":9: EIGRL 1 field 2 (V1): a frequency range is not supported (give ND)")
fails("a continuation without a card", { [1] = "+C,1" }, nil, ":1: continuation line without a card")

t:raises(function() ttail.read_bdf("/nonexistent/deck.bdf") end,
  "^ttail.read_bdf: cannot read '/nonexistent/deck.bdf': No such file or directory$", "an unreadable file")
t:raises(function() ttail.read_bdf("/dev/zero") end,
  "^ttail.read_bdf: cannot read '/dev/zero': not a regular file$", "a device is refused unread")
t:raises(function() ttail.read_bdf("/") end, "^ttail.read_bdf: cannot read '/': Is a directory$",
  "a directory")
t:raises(function() ttail.read_bdf(path, { wrn = print }) end, "ttail.read_bdf: unknown option 'wrn'$",
  "an unknown option")

t:done()
