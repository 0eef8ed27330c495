-- Fill the man page template: the line @COMMANDS@ becomes the REPL command
-- list from lua/ttail/commands.lua, @SESSION@ and @METHODS@ the session
-- options and the methods and solvers of the engine's tables. Usage: ttail man/mkman.lua ttail.1.in
local path = assert(arg[1], "usage: ttail mkman.lua TEMPLATE")
local f = assert(io.open(path, "r"))
local text = f:read("a")
f:close()
local C = require("ttail.commands")
text = text:gsub("@pkgdatadir@", function() return ttail.datadir end)
-- @SESSION@: the session options, @METHODS@: the methods and solvers, from
-- the engine's tables (ttail.option_specs, ttail.methods, ttail.solvers)
for _, fill in ipairs({ { "COMMANDS", C.mdoc }, { "SESSION", C.session_mdoc }, { "METHODS", C.methods_mdoc } }) do
  local list = fill[2]()
  local n
  text, n = text:gsub("\n@" .. fill[1] .. "@\n", function() return "\n" .. list end)
  if n ~= 1 then error(path .. ": expected exactly one @" .. fill[1] .. "@ line", 0) end
end
io.write(text)
