-- The REPL commands. This one table drives the REPL's `help`, its tab
-- completion and the COMMANDS section of the man page (man/mkman.lua), so
-- the three cannot disagree. Each command is a thin alias: `lua` names the
-- Lua that does the same thing, for pasting into scripts.
local ttail = require("ttail")

local C = {}

local function show(key)
  local v = ttail.options[key]
  if type(v) == "boolean" then v = v and "on" or "off" end
  print(("%s %s"):format(key, tostring(v)))
end

-- A session toggle: no argument shows the value, on/off sets it.
local function toggle(key)
  return function(arg)
    if arg ~= nil then
      local v = ({ on = true, off = false })[arg:lower()]
      if v == nil then error(("%s: expected on or off (got '%s')"):format(key, arg), 0) end
      ttail.options[key] = v
    end
    show(key)
  end
end

-- A session choice among fixed names.
local function choose(key, names)
  return function(arg)
    if arg ~= nil then
      local v = arg:lower()
      local known = false
      for _, n in ipairs(names) do known = known or n == v end
      if not known then
        error(("%s: expected %s (got '%s')"):format(key, table.concat(names, ", "), arg), 0)
      end
      ttail.options[key] = v
    end
    show(key)
  end
end

-- The methods and solvers are the C tables' (ttail.methods, ttail.solvers),
-- so a method added there appears here.
local function names(list)
  local out = {}
  for i, e in ipairs(list) do out[i] = e.name end
  return out
end
local function describe(list)
  local out = {}
  for i, e in ipairs(list) do out[i] = e.name .. ": " .. e.doc end
  return table.concat(out, "; ") .. "."
end
local methods, solvers = names(ttail.methods), names(ttail.solvers)

--- The case names on ttail.case_path(), sorted, through the directory
--- lister the program gives the REPL (nil without one).
function C.cases()
  local repl = package.loaded["ttail.repl"]
  local listdir = type(repl) == "table" and repl.listdir
  if not listdir then return nil end
  local out, seen = {}, {}
  for _, dir in ipairs(ttail.case_path()) do
    for _, f in ipairs(listdir(dir)) do
      local name = f:match("^(.+)%.lua$")
      if name and not seen[name] then out[#out + 1], seen[name] = name, true end
    end
  end
  table.sort(out)
  return out
end

-- " (available: a, b)" for the message about an unknown case, or "".
local function available()
  local list = C.cases()
  if not list or #list == 0 then return "" end
  return " (available: " .. table.concat(list, ", ") .. ")"
end

-- The first line of an error, without the "FILE:LINE: " positions that
-- ttail.case and case files put in front (they point into the library).
local function plain(err)
  local msg = tostring(err):match("^[^\n]*")
  repeat
    local before = msg
    msg = msg:gsub("^[^%s:]+:%d+: ", "")
  until msg == before
  return msg
end

-- The case command: a plain name (no path), its model into the global m.
local function load_case(name)
  if not name:match("^[%w_%-]+$") then
    error(("case: '%s' is not a case name%s"):format(name, available()), 0)
  end
  local ok, m = pcall(ttail.case, name)
  if not ok then
    local msg = plain(m)
    if msg:match("^ttail%.case: no case ") then error(("case: no case '%s'%s"):format(name, available()), 0) end
    error("case: " .. msg:gsub("^ttail%.case: ", ""), 0)
  end
  if m == nil then error(("case: case '%s' returned no model"):format(name), 0) end
  rawset(_G, "m", m)
  print(m)
end

--- The table itself, in the order help lists it. Fields: name, abbrev (the
--- short form accepted besides the name), arg (placeholder of a free
--- argument) or choices (its accepted words), optional (the argument may be
--- left out), help (one line), doc (more, for help CMD and the man page),
--- lua (the equivalent Lua), option (the ttail.options key it edits),
--- run(arg).
C.list = {
  { name = "help", abbrev = "h", arg = "CMD", optional = true,
    help = "list the commands, or describe CMD (also ?)",
    run = function(arg) C.help(arg) end },
  { name = "options", abbrev = "o",
    help = "show the session toggles",
    lua = "ttail.options",
    run = function()
      for _, c in ipairs(C.list) do
        if c.option then show(c.option) end
      end
    end },
  { name = "floor", abbrev = "fl", choices = { "on", "off" }, optional = true, option = "floor",
    help = "mirror image in the floor plane z = 0",
    doc = "The image models a wind-tunnel floor or wall under the tail.",
    lua = "ttail.options.floor = true|false", run = toggle("floor") },
  { name = "quadratic", abbrev = "qu", choices = { "on", "off" }, optional = true,
    option = "quadratic",
    help = "quadratic mode-shape components in the T-tail terms",
    doc = "An extended modal model with second-order displacement terms, so the tailplane "
      .. "moves kinematically right as the fin bends and twists.",
    lua = "ttail.options.quadratic = true|false", run = toggle("quadratic") },
  { name = "chordwise", abbrev = "ch", choices = { "on", "off" }, optional = true,
    option = "chordwise",
    help = "forces on the chordwise vortex segments",
    doc = "The Kutta-Joukowski forces on the chordwise (trailing) segments of the lattice, "
      .. "which the standard DLM leaves out.",
    lua = "ttail.options.chordwise = true|false", run = toggle("chordwise") },
  { name = "method", abbrev = "me", choices = methods, optional = true, option = "method",
    help = "aerodynamic method for m:flutter and m:gaf",
    doc = describe(ttail.methods),
    lua = "ttail.options.method = \"" .. table.concat(methods, "|") .. "\"",
    run = choose("method", methods) },
  { name = "solver", abbrev = "so", choices = solvers, optional = true, option = "solver",
    help = "flutter solver for m:flutter",
    doc = describe(ttail.solvers),
    lua = "ttail.options.solver = \"" .. table.concat(solvers, "|") .. "\"",
    run = choose("solver", solvers) },
  { name = "case", abbrev = "ca", arg = "NAME",
    help = "load cases/NAME.lua into the global m and print it",
    lua = "m = ttail.case(\"NAME\")",
    run = function(arg)
      if arg == nil then error("case: NAME is missing", 0) end
      load_case(arg)
    end },
  { name = "quit", abbrev = "q",
    help = "leave ttail (end of input does the same)",
    run = function() C.quit = true end },
}

--- The command named by word, any case: its name, its abbreviation, or a
--- prefix of two or more letters of exactly one name; else nil.
function C.find(word)
  word = word and word:lower()
  if not word then return nil end
  for _, c in ipairs(C.list) do
    if word == c.name or word == c.abbrev then return c end
  end
  local found
  for _, c in ipairs(C.list) do
    if #word >= 2 and c.name:sub(1, #word) == word then
      if found then return nil end
      found = c
    end
  end
  return found
end

--- The argument words of a command line: blank-separated, a word may be
--- quoted with " or ' (the quotes removed, blanks kept). Raises
--- "NAME: unterminated quote" for a quote left open.
function C.words(c, args)
  local words, i = {}, 1
  while true do
    i = args:find("%S", i)
    if not i then return words end
    local q = args:sub(i, i)
    if q == '"' or q == "'" then
      local j = args:find(q, i + 1, true)
      if not j then error(("%s: unterminated quote in %s"):format(c.name, args:sub(i)), 0) end
      words[#words + 1] = args:sub(i + 1, j - 1)
      i = j + 1
    else
      local j = args:find("%s", i) or #args + 1
      words[#words + 1] = args:sub(i, j - 1)
      i = j
    end
  end
end

--- "floor [on|off]": the command's synopsis as plain text.
function C.synopsis(c)
  local a = c.arg or (c.choices and table.concat(c.choices, "|"))
  if not a then return c.name end
  return c.optional and ("%s [%s]"):format(c.name, a) or ("%s %s"):format(c.name, a)
end

--- Print the command list, or one command's details.
function C.help(word)
  if word then
    local c = C.find(word)
    if not c then error(("help: no command '%s' (type help for the list)"):format(word), 0) end
    print(C.synopsis(c))
    print("  " .. c.help .. ".")
    if c.doc then
      local line = " "
      for w in c.doc:gmatch("%S+") do
        if #line + #w > 76 then print(line) line = " " end
        line = line .. " " .. w
      end
      print(line)
    end
    if c.abbrev then print("  Abbreviation: " .. c.abbrev) end
    if c.option then
      local v = ttail.options[c.option]
      if type(v) == "boolean" then v = v and "on" or "off" end
      print("  Current value: " .. tostring(v))
    end
    if c.lua then print("  Lua: " .. c.lua) end
    return
  end
  local w = 0
  for _, c in ipairs(C.list) do w = math.max(w, #C.synopsis(c)) end
  for _, c in ipairs(C.list) do
    print(("  %-" .. w .. "s  %-3s %s"):format(C.synopsis(c), c.abbrev or "", c.help))
  end
  print("Anything else is Lua: an expression is printed, e.g. m:modes{n=4}.")
end

--- Run a command line "WORD ARG": raises an error naming the command on
--- a bad or missing argument.
function C.run(c, args)
  local words = C.words(c, args or "")
  local takes = (c.arg or c.choices) and 1 or 0
  if #words > takes then
    error(("%s: too many arguments (usage: %s)"):format(c.name, C.synopsis(c)), 0)
  end
  if takes == 1 and #words == 0 and not c.optional then
    error(("%s: missing argument (usage: %s)"):format(c.name, C.synopsis(c)), 0)
  end
  return c.run(words[1])
end

-- mdoc escapes for text from the table.
local function roff(s)
  return (s:gsub("\\", "\\e"):gsub("\"", "\\(dq"))
end

--- The mdoc list of the commands, for the man page's COMMANDS section;
--- defaults are read from ttail.options, so they are the program's own.
function C.mdoc()
  local out = { ".Bl -tag -width Ds" }
  for _, c in ipairs(C.list) do
    local head = ".It Ic " .. c.name
    local a
    if c.choices then a = "Cm " .. table.concat(c.choices, " | Cm ")
    elseif c.arg then a = "Ar " .. c.arg end
    if a then head = head .. (c.optional and " Op " or " ") .. a end
    out[#out + 1] = head
    local text = c.help:sub(1, 1):upper() .. c.help:sub(2)
    out[#out + 1] = roff(text) .. "."
    if c.doc then out[#out + 1] = roff(c.doc) end
    if c.option then
      local v = ttail.options[c.option]
      if type(v) == "boolean" then v = v and "on" or "off" end
      out[#out + 1] = "Without an argument, show the current value; the default is"
      out[#out + 1] = ".Cm " .. tostring(v) .. " ."
    end
    if c.abbrev then out[#out + 1] = "Abbreviation:\n.Ic " .. c.abbrev .. " ." end
    if c.lua then out[#out + 1] = "Lua:\n.Ql " .. roff(c.lua) end
  end
  out[#out + 1] = ".El"
  return table.concat(out, "\n") .. "\n"
end

return C
