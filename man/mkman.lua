-- Fill the man page template: the line @COMMANDS@ becomes the REPL command
-- list from lua/ttail/commands.lua. Usage: ttail man/mkman.lua ttail.1.in
local path = assert(arg[1], "usage: ttail mkman.lua TEMPLATE")
local f = assert(io.open(path, "r"))
local text = f:read("a")
f:close()
local list = require("ttail.commands").mdoc()
text = text:gsub("@pkgdatadir@", function() return ttail.datadir end)
local out, n = text:gsub("\n@COMMANDS@\n", function() return "\n" .. list end)
if n ~= 1 then error(path .. ": expected exactly one @COMMANDS@ line", 0) end
io.write(out)
