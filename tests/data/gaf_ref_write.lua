-- Writes tests/data/gaf_ref_values.txt: ./ttail tests/data/gaf_ref_write.lua
-- > tests/data/gaf_ref_values.txt (run once, with the code whose results
-- the regression test keeps).
local dir = (arg and arg[0] or ""):match("(.*/)") or ttail.srcdir .. "/tests/data/"
local cases = dofile(dir .. "gaf_ref_cases.lua")
for _, c in ipairs(cases.list) do
  local v = c[2]()
  io.write(("%s %d\n"):format(c[1], #v))
  for i = 1, #v do io.write(("%.17g\n"):format(v[i])) end
end
