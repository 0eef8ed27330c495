-- The TAP helper itself and the module basics.
local t = require("ttail.tap").new()
t:ok(type(ttail) == "table" and require("ttail") == ttail, "module is global and required")
t:ok(ttail.version:match("^%d+%.%d+%.%d+$"), "version is MAJOR.MINOR.PATCH")
t:near(1.0 + 1e-9, 1.0, 1e-8, "near accepts within tolerance")
local probe = setmetatable({ n = 0, failed = 0 }, getmetatable(t))
io.write("# probe output follows\n")
local saved = io.write
io.write = function() end
local rejected = not probe:near(1.1, 1.0, 1e-3, "probe")
local nomatch = not probe:raises(function() error("boom") end, "bang", "probe")
io.write = saved
t:ok(rejected, "near rejects outside tolerance")
t:ok(nomatch, "raises rejects a non-matching message")
t:raises(function() error("bad option 'x'") end, "bad option 'x'", "raises matches the message")
t:raises(function() ttail.case("no_such_case") end, "no case 'no_such_case'", "unknown case named")
t:ok(ttail.options.floor == false and ttail.options.method == "dlm" and ttail.options.solver == "pk",
  "session option defaults")
t:done()
