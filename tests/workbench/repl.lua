-- The REPL's policy, headless: which lines are commands, what the commands
-- do to ttail.options, the prompt, and tab completion.
local t = require("ttail.tap").new()
local R = require("ttail.repl")
local C = require("ttail.commands")

-- Run fn with print captured; returns the printed text.
local function captured(fn)
  local lines, saved = {}, print
  print = function(...)
    local parts = table.pack(...)
    for i = 1, parts.n do parts[i] = tostring(parts[i]) end
    lines[#lines + 1] = table.concat(parts, "\t", 1, parts.n)
  end
  local ok, err = pcall(fn)
  print = saved
  if not ok then error(err, 0) end
  return table.concat(lines, "\n")
end

local function has(list, s)
  for _, v in ipairs(list) do if v == s then return true end end
  return false
end

local saved_options = {}
for k, v in pairs(ttail.options) do saved_options[k] = v end

-- Which lines are commands
t:ok(type(R.command("floor on", false)) == "function", "'floor on' is a command")
t:ok(type(R.command("FL off", false)) == "function", "abbreviations, any case")
t:ok(R.command("floor = 1", true) == nil, "'floor = 1' is Lua")
t:ok(type(R.command("help", true)) == "function", "bare 'help' is the command while no global help")
help = 1
t:ok(R.command("help", true) == nil, "bare word is Lua once a global of that name exists")
help = nil
t:ok(R.command("x + 1", true) == nil and R.command("print(1)", true) == nil, "Lua lines stay Lua")
t:ok(R.command("nosuchcmd arg", false) == nil, "unknown first word is not a command")
-- a command word with an argument is the command even when the line is Lua
t:ok(type(R.command('case "demo"', true)) == "function", "case \"demo\" (a Lua call) is the command")
t:ok(type(R.command("case 'demo'", true)) == "function", "case 'demo' is the command")
t:ok(type(R.command("ca /etc/passwd", true)) == "function", "ca /etc/passwd (a Lua division) is the command")
t:ok(type(R.command("cas demo", false)) == "function", "an unambiguous prefix is the command")
t:ok(R.command("floor.x = 1", true) == nil and R.command("help(1)", true) == nil
  and R.command("case{}", true) == nil, "a command word used as a Lua variable stays Lua")
t:ok(C.find("q").name == "quit" and C.find("qu").name == "quadratic" and C.find("qui").name == "quit",
  "abbreviations first, then unique prefixes")
t:ok(C.find("c") == nil and C.find("xyz") == nil, "ambiguous or unknown words are no command")
local w = C.words(C.find("case"), [[ "a b"  'c' d/e.f ]])
t:ok(#w == 3 and w[1] == "a b" and w[2] == "c" and w[3] == "d/e.f", "quoted and path-like words",
  table.concat(w, "|"))
t:raises(R.command('case "demo', false), "^load: unterminated quote in \"demo$", "an open quote is named")
t:raises(R.command("case /etc/passwd", true), "^load: '/etc/passwd' is not a case name", "a path is no case name")
t:raises(R.command('case "no such"', true), "^load: 'no such' is not a case name", "a quoted name with a blank")
t:raises(R.command("case nosuch", true), "^load: no case 'nosuch' %(available: [%w_, ]*canonical_ttail", "an unknown case, one line without paths")

-- Commands edit ttail.options
local out = captured(R.command("method aim", false))
t:ok(ttail.options.method == "aim" and out == "method aim", "method aim sets and shows the method")
captured(R.command("me CSIR", false))
t:ok(ttail.options.method == "csir", "method abbreviation, value case-insensitive")
captured(R.command("solver k", false))
t:ok(ttail.options.solver == "k", "solver k")
captured(R.command("floor on", false))
captured(R.command("qu off", false))
captured(R.command("chordwise off", false))
t:ok(ttail.options.floor == true and ttail.options.quadratic == false and ttail.options.chordwise == false,
  "toggles floor, quadratic, chordwise")
out = captured(R.command("floor", true))
t:ok(ttail.options.floor == true and out == "floor on", "bare toggle shows, does not change")
t:raises(R.command("method foo", false), "^method: expected dlm, aim, csir, uvlm %(got 'foo'%)$",
  "bad method named")
t:raises(R.command("floor maybe", false), "^floor: expected on or off", "bad toggle value named")
t:raises(R.command("solver pk k", false), "^solver: too many arguments", "too many arguments")
t:raises(R.command("case", true), "^load: missing argument", "case needs NAME")
t:raises(R.command("help nosuch", false), "^help: no command 'nosuch'", "help on an unknown command")
out = captured(R.command("options", true))
t:ok(out:find("floor on", 1, true) and out:find("method csir", 1, true) and out:find("solver k", 1, true),
  "options shows the toggles", out)

-- The prompt shows what differs from the defaults
t:ok(R.prompt(1) == "ttail[csir k floor]> ", "prompt shows the method, solver and the toggles on",
  R.prompt(1))
for k, v in pairs(saved_options) do ttail.options[k] = v end
-- dlm does not use quadratic and chordwise (its toggles say "no effect on dlm"): not shown as set
t:ok(R.prompt(1) == "ttail[dlm pk]> " and R.prompt(2) == ">> ", "default prompts",
  R.prompt(1))
ttail.options.case, ttail.options.incidence = "canonical_ttail", 3
t:ok(R.prompt(1) == "ttail[canonical_ttail dlm pk inc=3]> ", "prompt shows the case and incidence",
  R.prompt(1))
ttail.options.case, ttail.options.incidence = nil, nil
_PROMPT = "custom> "
t:ok(R.prompt(1) == "custom> ", "_PROMPT overrides the prompt")
_PROMPT = nil

-- case NAME loads into the global m
m = nil
out = captured(R.command("case canonical_ttail", false))
t:ok(getmetatable(m) and getmetatable(m).__name == "ttail.model" and out:find("ttail.model", 1, true),
  "case canonical_ttail sets the global m and prints it", out)
m = nil

-- "?" is help; a mistyped command gets a suggestion
t:ok(captured(R.command("?", false)):find("floor [on|off]", 1, true), "? lists the commands")
t:ok(captured(R.command("? so", false)):find("^solver"), "? CMD describes a command")
t:ok((R.hint("flor on") or ""):find("did you mean floor?", 1, true), "flor on: did you mean floor")
t:ok((R.hint("METHD aim") or ""):find("did you mean method?", 1, true), "any case")
t:ok(R.hint("x y") == nil and R.hint("print 5") == nil and R.hint("floor on") == nil,
  "no hint for Lua mistakes or real commands")

-- Results: plain tables by their contents, the rest through tostring
t:ok(captured(function() R.print({ 1, "a", { x = 2 } }) end) == '{ 1, "a", { x = 2 } }', "a table is shown by its contents")
t:ok(captured(function() R.print(ttail.options) end):find('method = "dlm"', 1, true), "ttail.options shown")
local cyc = {}
cyc.self = cyc
t:ok(captured(function() R.print(cyc) end) == "{ self = <cycle> }", "cycles are cut")
local big = {}
for i = 1, 100 do big[i] = i end
t:ok(captured(function() R.print(big) end):find("... (60 more) }", 1, true), "long tables are cut")
t:ok(captured(function() R.print(setmetatable({}, { __tostring = function() return "mine" end }), 7, nil) end)
  == "mine\t7\tnil", "__tostring and other values through print")
t:ok(captured(function() R.print({ { { { 1 } } } }) end) == "{ { { {...} } } }", "nesting is cut")

-- A note for locals, which do not survive the line
t:ok((R.note("local x = 1") or ""):find("'x' is local to this line", 1, true), "note for a local")
t:ok((R.note("  local function f() end") or ""):find("'f' is local", 1, true), "note for a local function")
t:ok(R.note("x = 1") == nil and R.note("print('local y')") == nil, "no note otherwise")

-- quit
t:ok(not R.done(), "not done before quit")
captured(R.command("quit", true))
t:ok(R.done(), "quit ends the REPL")
C.quit = nil

-- Help lists every command of the table
out = captured(function() C.help() end)
local all = true
for _, c in ipairs(C.list) do
  all = all and (out:gsub("\n", " \n")):find("  " .. C.synopsis(c) .. " ", 1, true) ~= nil
end
t:ok(all, "help lists every command's synopsis", out)
out = captured(function() C.help("so") end)
t:ok(out:find("^solver %[pk|pkb|k|ke|g|eig|pknl%]") and out:find("Lua: ttail.options.solver", 1, true),
  "help CMD describes one command", out)

-- Completion
local got = R.complete("ttail.ver", "")
t:ok(#got == 1 and got[1] == "ttail.version", "ttail.ver completes to ttail.version", table.concat(got, " "))
got = R.complete("ttail.ca", "")
t:ok(has(got, "ttail.case(") and has(got, "ttail.case_path("), "functions complete with (")
got = R.complete("ttai", "")
t:ok(has(got, "ttail."), "a global table completes with a dot")
got = R.complete("whi", "x = 1 ")
t:ok(has(got, "while"), "keywords complete")
got = R.complete("flo", "")
t:ok(has(got, "floor"), "command names complete at the start of a line")
got = R.complete("flo", "x = ")
t:ok(not has(got, "floor"), "command names only at the start of a line")
got = R.complete("a", "method ")
t:ok(#got == 1 and got[1] == "aim", "a command's words complete", table.concat(got, " "))
got = R.complete("", "so ")
t:ok(#got == 7, "solver completes its seven choices")
got = R.complete("q", "help ")
t:ok(#got == 2 and has(got, "quit") and has(got, "quadratic"), "help completes command names")
s_demo = "text"
got = R.complete("s_demo:up", "")
t:ok(#got == 1 and got[1] == "s_demo:upper(", "string methods through the metatable __index")
s_demo = nil
obj_demo = setmetatable({ own = 1 }, { __index = { frob = function() end, level = 2 } })
got = R.complete("obj_demo.", "")
t:ok(has(got, "obj_demo.own") and has(got, "obj_demo.frob(") and has(got, "obj_demo.level"),
  "table keys and __index keys complete", table.concat(got, " "))
got = R.complete("obj_demo:", "")
t:ok(#got == 1 and got[1] == "obj_demo:frob(", "after ':' only methods")
obj_demo = nil
local model = ttail.model{}
local mt = getmetatable(model)
t:ok(type(mt.__index) == "function" and type(mt.methods) == "table", "model class exposes methods")
local name = next(mt.methods)
if name then
  mm_demo = model
  got = R.complete("mm_demo:" .. name:sub(1, 1), "")
  t:ok(has(got, "mm_demo:" .. name .. "("), "model methods complete from metatable.methods")
  mm_demo = nil
else
  mt.methods.demo_probe = function() end
  mm_demo = model
  got = R.complete("mm_demo:demo_p", "")
  t:ok(#got == 1 and got[1] == "mm_demo:demo_probe(", "model methods complete from metatable.methods")
  mt.methods.demo_probe, mm_demo = nil, nil
end
local listdir = ttail.listdir
ttail.listdir = function(dir)
  return dir == ttail.case_path()[1] and { "wing.lua", "wind.lua", "notes.txt", "demo.lua" } or { "demo.lua" }
end
got = R.complete("win", "case ")
t:ok(#got == 2 and got[1] == "wind" and got[2] == "wing", "case completes case names", table.concat(got, " "))
got = R.complete("", "ca ")
t:ok(#got == 2 and not has(got, "demo"), "case names once each, .lua files only, no study (demo)",
  table.concat(got, " "))
ttail.listdir = listdir
t:ok(#R.complete("nosuch.x", "") == 0, "unknown table completes to nothing")
t:ok(#R.complete("ttail.nosuch.x", "") == 0, "a missing field completes to nothing")

-- A plot drawn as text prints itself; the REPL does not echo it again
do
  local ok, txt = pcall(ttail.plot, { series = { { y = { 1, 3, 2 } } }, term = "dumb", print = false })
  if ok and type(txt) == "string" then
    local writes, write = 0, io.write
    io.write = function() writes = writes + 1 end
    local echoed = captured(function()
      R.print(ttail.plot{ series = { { y = { 1, 3, 2 } } }, term = "dumb" })
    end)
    io.write = write
    t:ok(writes == 1 and echoed == "", "a text plot is shown once, not echoed by the REPL",
      ("%d writes, echoed %d bytes"):format(writes, #echoed))
    t:ok(captured(function() R.print("x") end) == "x", "other strings are still echoed")
  else
    t:skip("a text plot is shown once, not echoed by the REPL", "gnuplot not available")
    t:skip("other strings are still echoed", "gnuplot not available")
  end
end

-- Completion of results, private methods, option strings and arguments
do
  local mm = ttail.case("canonical_ttail", { nspan = 4, nchord = 3, htp_nspan = 8 })
  rr_demo = assert(mm:flutter{ V = { from = 100, to = 200, step = 50 } })
  local got = R.complete("rr_demo.sp", "")
  t:ok(#got == 1 and got[1] == "rr_demo.speed", "r. completes result fields", table.concat(got, " "))
  got = R.complete("rr_demo:de", "")
  t:ok(#got == 1 and got[1] == "rr_demo:describe(", "r: completes result methods", table.concat(got, " "))
  got = R.complete("rr_demo:", "")
  t:ok(has(got, "rr_demo:write(") and has(got, "rr_demo:plot(") and has(got, "rr_demo:eigen("),
    "r: lists the C and Lua methods", table.concat(got, " "))
  md_demo = mm:modes{ n = 2 }
  got = R.complete("md_demo.", "")
  t:ok(has(got, "md_demo.n") and has(got, "md_demo:plot(") == false, "modes complete their fields",
    table.concat(got, " "))
  got = R.complete("md_demo:pl", "")
  t:ok(#got == 1 and got[1] == "md_demo:plot(", "modes complete their methods", table.concat(got, " "))
  mm_demo = mm
  got = R.complete("mm_demo:", "")
  local private = false
  for _, g in ipairs(got) do private = private or g:find(":_", 1, true) ~= nil end
  t:ok(not private and has(got, "mm_demo:flutter("), "m: hides private methods", table.concat(got, " "))
  got = R.complete("mm_demo:_", "")
  t:ok(#got >= 1, "private methods once _ is typed")
  got = R.complete("v", 'rr_demo:plot{kind="')
  t:ok(#got == 2 and got[1] == "vf" and got[2] == "vg", "kind=\" offers the plot kinds", table.concat(got, " "))
  got = R.complete("", 'mm_demo:flutter{ method = "')
  t:ok(#got == 4 and has(got, "csir") and has(got, "uvlm"), "method=\" offers the methods", table.concat(got, " "))
  got = R.complete("", "incidence ")
  m = mm
  got = R.complete("", "incidence ")
  t:ok(#got == 1 and got[1] == "htp", "incidence offers the surfaces with a pivot", table.concat(got, " "))
  got = R.complete("i", "sweep ")
  t:ok(#got == 1 and got[1] == "incidence", "sweep offers its parameters", table.concat(got, " "))
  got = R.complete("", "plot ")
  t:ok(#got == 5 and has(got, "sweep"), "plot offers its kinds", table.concat(got, " "))
  m, rr_demo, md_demo, mm_demo = nil, nil, nil, nil
end

-- Progress of compare and sweep: on a terminal only
do
  local isatty, stderr, buf = ttail.isatty, io.stderr, {}
  io.stderr = { write = function(_, ...) for _, x in ipairs({ ... }) do buf[#buf + 1] = x end end,
                flush = function() end }
  ttail.isatty = function() return true end
  local step = C.progress("sweep incidence")
  step(0, 3, "incidence = -3")
  step(3, 3)
  ttail.isatty = function() return false end
  local quiet = C.progress("compare")
  quiet(0, 4, "dlm")
  ttail.isatty, io.stderr = isatty, stderr
  local text = table.concat(buf)
  t:ok(text == "\r\27[Ksweep incidence 1/3 incidence = -3\r\27[K", "progress on a terminal, cleared at the end",
    (text:gsub("\27", "ESC")))
end

-- REPL error messages: one line, no library positions
t:ok(R.errmsg("lua/ttail/commands.lua:98: case: no case 'x'\nstack traceback:\n\t...") == "case: no case 'x'",
  "library positions and the traceback are dropped")
t:ok(R.errmsg("stdin:1: m:flutter: unknown option 'foo'\nstack traceback:\n...") == "stdin:1: m:flutter: unknown option 'foo'",
  "the typed line's position stays, the traceback goes")
t:ok(R.errmsg("study.lua:3: boom\nstack traceback:\n\tstudy.lua:3: in main chunk"):find("stack traceback", 1, true),
  "an error in a user's file keeps its traceback")
t:ok(type(R.command("hlep", true)) == "function", "hlep is no Lua nil but a suggestion")
t:raises(R.command("hlep", true), "^no command 'hlep'; did you mean 'help'%?", "hlep suggests help")
t:ok(R.command("hlep = 1", true) == nil and R.command("end", false) == nil, "assignments and keywords stay Lua")

-- The man page list comes from the same table
local mdoc = C.mdoc()
all = true
for _, c in ipairs(C.list) do all = all and mdoc:find("\n.It Ic " .. c.name .. "[ \n]") ~= nil end
t:ok(all and mdoc:match("^%.Bl") and mdoc:match("%.El\n$"), "mdoc list has every command")

t:done()
