-- The test decks tests/data/*.bdf, written from the Lua cases by
-- tests/data/write_decks.lua: each reads into a model whose modes and
-- flutter point (under the deck's own FLUTTER conditions) equal the case's
-- within 1e-8, and writes back byte for byte.
local t = require("ttail.tap").new()
local data = ttail.srcdir .. "/tests/data/"
local conditions = dofile(ttail.srcdir .. "/tests/io/bdf_conditions.lua")

local function slurp(path)
  local f = assert(io.open(path, "rb"))
  local s = f:read("a")
  f:close()
  return s
end

for _, c in ipairs(conditions) do
  t:run(c.case, function()
    local deck = data .. c.case .. ".bdf"
    local m = ttail.read_bdf(deck)
    local ref = ttail.case(c.case)
    t:ok(m.name == c.case and m.bref == ref.bref, c.case .. ": name and bref from TITLE and AERO")
    local a, b = ref:modes { n = 6 }, m:modes { n = 6 }
    for i = 1, 6 do
      t:near(b.frequency[i], a.frequency[i], 1e-8, ("%s: mode %d frequency"):format(c.case, i))
    end
    local d = m:flutter_defaults()
    t:ok(d and d.solver == "pk" and d.rho == c.flutter.rho and d.method == "dlm",
      c.case .. ": the FLUTTER card gives m:flutter's defaults")
    local opts = { method = "dlm" }
    for k, v in pairs(c.flutter) do opts[k] = v end
    local r1, r2 = assert(ref:flutter(opts)), assert(m:flutter(d))
    t:near(r2.speed, r1.speed, 1e-8, c.case .. ": flutter speed")
    t:near(r2.frequency, r1.frequency, 1e-8, c.case .. ": flutter frequency")
    local out = os.tmpname()
    t:ok(m:write_bdf(out) == out, c.case .. ": written again")
    t:ok(slurp(out) == slurp(deck), c.case .. ": write -> read -> write is byte-identical")
    os.remove(out)
  end)
end

t:done()
