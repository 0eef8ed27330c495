-- The default study run by ./quickstart. For now a smoke run of the
-- workbench: the version, the session toggles, and an empty model; the
-- T-tail flutter study replaces it as the physics lands.
print(("ttail %s"):format(ttail.version))
local keys = {}
for k in pairs(ttail.options) do keys[#keys + 1] = k end
table.sort(keys)
for _, k in ipairs(keys) do print(("  %-10s %s"):format(k, tostring(ttail.options[k]))) end
local m = ttail.model{ name = "demo", bref = 0.5 }
print(m)
return m
