-- Writes the test decks tests/data/*.bdf from the Lua cases, with the
-- flutter conditions tests/io/bdf_cases.lua compares them under. Run from the
-- source tree: ./ttail tests/data/write_decks.lua
local here = (arg and arg[0] or ""):match("^(.*)/[^/]*$") or "."
local conditions = dofile(here .. "/../io/bdf_conditions.lua")
for _, c in ipairs(conditions) do
  local m = ttail.case(c.case)
  assert(m:write_bdf(here .. "/" .. c.case .. ".bdf", c.flutter))
end
