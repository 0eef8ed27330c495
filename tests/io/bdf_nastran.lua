-- Decks as Nastran users write them: the Goland wing and the canonical
-- T-tail with massless PBAR beams and CONM2 point inertias (the style the
-- paper names for AiM and CSIR; tests/data/write_massless.lua), PARAM
-- WTMASS, and the T-tail options a deck carries (the $TTAIL PIVOT card).
local t = require("ttail.tap").new()
local data = ttail.srcdir .. "/tests/data/"
local quiet = { warn = function() end }

-- Massless beams plus point inertias against the Lua cases (consistent
-- beam mass) on the same beam mesh: the modes and the flutter speed
-- within 0.5 %.
local cases = {
  { case = "goland", opts = { elements = 60 }, flutter = { rho = 1.02, V = { from = 50, to = 300, step = 5 } } },
  { case = "canonical_ttail", opts = { fin_elements = 30 },
    flutter = { rho = 1.225, V = { from = 100, to = 260, step = 5 } } },
}
for _, c in ipairs(cases) do
  local ref = ttail.case(c.case, c.opts)
  local m = ttail.read_bdf(data .. c.case .. "_massless.bdf", quiet)
  local a, b = ref:modes { n = 6 }, m:modes { n = 6 }
  for i = 1, 6 do
    t:near(b.frequency[i], a.frequency[i], 5e-3 * a.frequency[i],
      ("%s massless + CONM2: mode %d (%.3f Hz)"):format(c.case, i, a.frequency[i]))
  end
  local o = { method = "dlm" }
  for k, v in pairs(c.flutter) do o[k] = v end
  local ra, rb = assert(ref:flutter(o)), assert(m:flutter(m:flutter_defaults()))
  t:near(rb.speed, ra.speed, 5e-3 * ra.speed, ("%s massless + CONM2: flutter speed (%.2f m/s)"):format(c.case, ra.speed))
  local r0 = assert(ttail.case(c.case):flutter(o))
  t:near(rb.speed, r0.speed, 5e-3 * r0.speed, ("%s massless + CONM2: the default case's flutter speed (%.2f m/s)"):format(c.case, r0.speed))
end

-- PARAM WTMASS scales the mass matrix: 0.5 against 1.0 raises every
-- frequency by sqrt(2).
local function with_lines(path, lines)
  local text = assert(io.open(path)):read("a")
  local out = os.tmpname()
  local f = assert(io.open(out, "w"))
  f:write((text:gsub("BEGIN BULK\n", "BEGIN BULK\n" .. table.concat(lines, "\n") .. "\n", 1)))
  f:close()
  return out
end
do
  local one, half = with_lines(data .. "goland_massless.bdf", { "PARAM,WTMASS,1.0" }),
    with_lines(data .. "goland_massless.bdf", { "PARAM,WTMASS,0.5" })
  local a, b = ttail.read_bdf(one, quiet):modes { n = 6 }, ttail.read_bdf(half, quiet):modes { n = 6 }
  for i = 1, 6 do
    t:near(b.frequency[i] / a.frequency[i], math.sqrt(2), 1e-9, ("WTMASS 0.5: mode %d times sqrt(2)"):format(i))
  end
  local twice = with_lines(data .. "goland_massless.bdf", { "PARAM,WTMASS,1.0", "PARAM,WTMASS,0.5" })
  t:raises(function() ttail.read_bdf(twice, quiet) end,
    "ttail.read_bdf: " .. twice:gsub("%p", "%%%0") .. ":11: PARAM WTMASS field 1 %(N%): PARAM WTMASS is given twice %(first at "
    .. twice:gsub("%p", "%%%0") .. ":10: PARAM WTMASS%)$",
    "a PARAM given twice is an error")
  local bad = with_lines(data .. "goland_massless.bdf", { "PARAM,WTMASS,-1." })
  t:raises(function() ttail.read_bdf(bad, quiet) end, "PARAM WTMASS field 2 %(V1%): WTMASS must be positive %(got %-1.0%)",
    "a negative WTMASS")
  for _, p in ipairs { one, half, twice, bad } do os.remove(p) end
end

-- An incidence on a model with no pivoting surface is an error, never the
-- zero-incidence answer.
local goland = ttail.read_bdf(data .. "goland.bdf", quiet)
t:raises(function() goland:flutter { method = "csir", incidence = 3, rho = 1.02, V = { 100, 200 } } end,
  "m:flutter: option 'incidence': no surface of the model has a pivot %(give one with m:surface{pivot=}; a deck "
    .. "gives it with a %$TTAIL PIVOT card%)", "incidence without a pivot: the deck model")
t:raises(function() ttail.case("goland"):flutter { method = "aim", incidence = 3, rho = 1.02, V = { 100, 200 } } end,
  "m:flutter: option 'incidence': no surface of the model has a pivot", "incidence without a pivot: the Lua case")
t:ok(goland:flutter { method = "csir", incidence = 0, rho = 1.02, V = { 100, 200 } }, "incidence 0 needs no pivot")

-- A deck round trip keeps the pivot, so the incidence means the same.
do
  local ref = ttail.case("canonical_ttail", { nspan = 4, nchord = 3, htp_nspan = 8 })
  local out = os.tmpname()
  assert(ref:write_bdf(out, { rho = 1.225, V = { from = 100, to = 300, step = 20 } }))
  local text = assert(io.open(out)):read("a")
  t:ok(text:find("\n$TTAIL PIVOT*,2001,0.5,0.,6.\n", 1, true), "the pivot is written as a $TTAIL PIVOT card")
  local m = ttail.read_bdf(out, quiet)
  local o = { method = "aim", incidence = 3, rho = 1.225, V = { from = 100, to = 300, step = 20 } }
  local ra, rb = assert(ref:flutter(o)), assert(m:flutter(o))
  t:near(rb.speed, ra.speed, 1e-8 * ra.speed, ("aim at 3 deg incidence: the read deck's flutter speed is the case's (%.2f m/s)"):format(ra.speed))
  local r0 = assert(m:flutter { method = "aim", rho = 1.225, V = { from = 100, to = 300, step = 20 } })
  t:ok(math.abs(r0.speed - rb.speed) > 1, "and the incidence changes it", ("%g vs %g"):format(r0.speed, rb.speed))
  os.remove(out)
  local bad = with_lines(data .. "goland.bdf", { "$TTAIL PIVOT,9999,0.,0.,0." })
  t:raises(function() ttail.read_bdf(bad, quiet) end, ":10: %$TTAIL PIVOT 9999 field 1 %(EID%): CAERO1 9999 is not defined",
    "a pivot of no panel")
  os.remove(bad)
end

-- A deck read with chains and rigid sets writes back; what a deck cannot
-- hold is refused by the writer, never left out.
do
  local bah = ttail.read_bdf(data .. "bah_plane/bah_plane.bdf", quiet)
  local out = os.tmpname()
  t:ok(bah:write_bdf(out, { rho = 1.225, V = { 100, 200 } }) == out, "the BAH wing (chain, rigid set, ACSID) is written")
  local back = ttail.read_bdf(out, quiet)
  local a, b = bah:modes { n = 8 }, back:modes { n = 8 }
  local worst = 0
  for i = 3, 8 do worst = math.max(worst, math.abs(b.frequency[i] / a.frequency[i] - 1)) end
  t:ok(worst < 1e-12 and #back:boxes() == 228, "and reads back with the same elastic modes and boxes", worst)
  local pt = ttail.read_bdf(data .. "pt145.bdf", quiet)
  -- a CMASS2 about a turned axis goes on a helper grid (tests/io/bdf_write.lua)
  t:ok(pt:write_bdf(out) == out, "pt145 (CMASS2 about a turned axis) is written")
  os.remove(out)
end
t:done()
