-- Theodorsen limit: AR 20 rectangular wing, 8 x 40 boxes, M = 0, uniform
-- w = 1 (heave velocity hdot = -U); mid-strip cl against 2-D 2 pi C(k) + i pi k
-- within 3 % (validation/reference/dlm_theodorsen_limit_check.csv).
local t = require("ttail.tap").new()
local vdir = (os.getenv("top_srcdir") or ".") .. "/../shared/validation/reference"
local f = io.open(vdir .. "/dlm_theodorsen_limit_check.csv")
if not f then
  t:skip("Theodorsen limit", "no validation data in " .. vdir)
  t:done()
  return
end
f:read("l")
local m = ttail.model{ bref = 0.5 }
m:surface{ "wing", le = { { 0, -10, 0 }, { 0, 10, 0 } }, chord = { 1, 1 }, nspan = 40, nchord = 8 }
local boxes = m:boxes()
for line in f:lines() do
  local v = {}
  for x in line:gmatch("([^,]+)") do v[#v + 1] = tonumber(x) end
  local k, dre, dim, tre, tim = v[1], v[2], v[3], v[4], v[5]
  local Q = m:aic{ k = k }
  -- strip 20 and 21 straddle mid-span; their mean is the mid-span section
  local cre, cim = 0, 0
  for _, s in ipairs{ 20, 21 } do
    for c = 1, 8 do
      local i = (s - 1) * 8 + c
      local re, im = 0, 0
      for j = 1, Q.cols do
        local a, b = Q:get(i, j)
        re, im = re + a, im + b
      end
      cre, cim = cre + re * boxes[i].chord / 2, cim + im * boxes[i].chord / 2
    end
  end
  local d2 = tre * tre + tim * tim
  local rre, rim = (cre * tre + cim * tim) / d2, (cim * tre - cre * tim) / d2
  local dev = math.sqrt((rre - 1) ^ 2 + rim ^ 2)
  t:ok(dev < 0.03, ("k %.2f: cl %.5f%+.5fi, ratio to 2-D %.4f%+.4fi, |ratio - 1| = %.4f < 3 %%")
    :format(k, cre, cim, rre, rim, dev))
  t:near(cre, dre, 2e-3, ("k %.2f: Re cl matches the reference %.5f"):format(k, dre))
  t:near(cim, dim, 2e-3 * math.abs(dre) / math.abs(dim), ("k %.2f: Im cl matches the reference %.5f"):format(k, dim))
end
f:close()
t:done()
