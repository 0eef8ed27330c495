-- Lua policy of the ttail.modes userdata: descriptions of the dominant
-- motion, the printed table, CSV output and plots of the deformed structure.
-- The C side (l_struct.c) calls the returned function once with the class's
-- method table and metatable.

local ordinals = { "", "2nd ", "3rd " }
local function ordinal(k)
  return ordinals[k] or (k .. "th ")
end

local function label(e)
  return e.part .. " " .. e.kind
end

-- Descriptions are derived from the strain energy by part and deformation
-- type: the largest share names the mode, a second share above `mix` is
-- appended, and repeated names are numbered ("2nd fin bending"), counting
-- the modes where that motion was first or second.
local cache = setmetatable({}, { __mode = "k" })

local function descriptions(self, mix)
  mix = mix or 0.25
  local c = cache[self]
  if c and c.mix == mix then return c.list end
  local list, seen = {}, {}
  for i = 1, self.n do
    local d
    if i <= self.nzero then
      d = "zero frequency (mechanism)"
    else
      local es, total = self:energy(i), 0
      for _, e in ipairs(es) do total = total + e.energy end
      table.sort(es, function(a, b) return a.energy > b.energy end)
      if #es == 0 or total <= 0 then
        d = "rigid motion"
      else
        local first = label(es[1])
        local base = first
        seen[first] = (seen[first] or 0) + 1
        local k = seen[first]
        if es[2] and es[2].energy >= mix * total then
          local second = es[2].part == es[1].part and es[2].kind or label(es[2])
          base = base .. " + " .. second
          seen[label(es[2])] = (seen[label(es[2])] or 0) + 1
        end
        d = ordinal(k) .. base
      end
    end
    list[i] = d
  end
  cache[self] = { mix = mix, list = list }
  return list
end

local function csv_escape(s)
  s = tostring(s)
  if s:find('[,"\n]') then s = '"' .. s:gsub('"', '""') .. '"' end
  return s
end

return function(methods, mt)
  -- Every method checks its receiver and arguments and raises at its
  -- caller (level 3 from here, 2 from the method) under its own name, so
  -- that no message points into this file.
  local function check(self, name)
    if getmetatable(self) ~= mt then
      error(("%s: expected a ttail.modes, got %s"):format(name, type(self)), 3)
    end
    if self.n == nil then error(name .. ": the ttail.modes is closed", 3) end
    if not pcall(function() return self.model.bref end) then
      error(name .. ": the ttail.model of these modes is closed", 3)
    end
  end

  local function check_mix(mix, name)
    if mix ~= nil and (type(mix) ~= "number" or not (mix >= 0 and mix <= 1)) then
      local got = type(mix) == "number" and tostring(mix) or type(mix)
      error(("%s: MIX must be a number from 0 to 1 (got %s)"):format(name, got), 3)
    end
  end

  --- modes:describe(i [, mix]) -> short description of mode i's dominant motion.
  function methods.describe(self, i, mix)
    check(self, "modes:describe")
    if math.type(i) ~= "integer" or i < 1 or i > self.n then
      error(("modes:describe: mode %s out of range 1..%d"):format(tostring(i), self.n), 2)
    end
    check_mix(mix, "modes:describe")
    return descriptions(self, mix)[i]
  end

  --- modes:find(pattern) -> index of the first mode whose description matches.
  function methods.find(self, pattern)
    check(self, "modes:find")
    if type(pattern) ~= "string" then
      error(("modes:find: PATTERN must be a string (got %s)"):format(type(pattern)), 2)
    end
    local ok, bad = pcall(string.find, "", pattern)
    if not ok then error("modes:find: bad PATTERN: " .. tostring(bad):gsub("^.-:%d+: ", ""), 2) end
    for i, d in ipairs(descriptions(self)) do
      if d:find(pattern) then return i end
    end
    return nil
  end

  mt.__tostring = function(self)
    if getmetatable(self) ~= mt then
      error(("__tostring: expected a ttail.modes, got %s"):format(type(self)), 2)
    end
    if self.n == nil then return "ttail.modes (closed)" end
    if not pcall(function() return self.model.bref end) then
      return ("ttail.modes (%d modes of a closed model)"):format(self.n)
    end
    local m = self.model
    local out = { ("modes of '%s' (%d of %d DOF)"):format(m.name, self.n, self.ndof),
      (" %4s %12s %12s %12s  %s"):format("mode", "Hz", "rad/s", "gen. mass", "description") }
    local d = descriptions(self)
    for i = 1, self.n do
      out[#out + 1] = (" %4d %12.6g %12.6g %12.6g  %s"):format(i, self.frequency[i],
        self.omega[i], self.genmass[i], d[i])
    end
    for _, w in ipairs(self.warnings) do out[#out + 1] = "warning: " .. w end
    return table.concat(out, "\n")
  end

  --- modes:write(path [, what]): CSV; what = "summary" (default: one row per
  --- mode) or "shapes" (one row per mode and node: position, u, theta).
  function methods.write(self, path, what)
    check(self, "modes:write")
    what = what or "summary"
    if type(path) ~= "string" then error("modes:write: PATH must be a string", 2) end
    if what ~= "summary" and what ~= "shapes" then
      error("modes:write: WHAT must be \"summary\" or \"shapes\"", 2)
    end
    -- The rows are made first, so that nothing can raise while the file
    -- is open; then every write and the close are checked (a full disk
    -- shows at the close).
    local rows = {}
    if what == "summary" then
      rows[1] = "mode,frequency_hz,omega_rad_s,genmass,description\n"
      local d = descriptions(self)
      for i = 1, self.n do
        rows[#rows + 1] = ("%d,%.17g,%.17g,%.17g,%s\n"):format(i, self.frequency[i], self.omega[i],
          self.genmass[i], csv_escape(d[i]))
      end
    else
      rows[1] = "mode,node,x,y,z,ux,uy,uz,rx,ry,rz\n"
      local nodes = self.model:nodes()
      for i = 1, self.n do
        for _, nd in ipairs(nodes) do
          local u, th = self:shape(i, nd.name)
          rows[#rows + 1] = ("%d,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n"):format(i,
            csv_escape(nd.name), nd[1], nd[2], nd[3], u[1], u[2], u[3], th[1], th[2], th[3])
        end
      end
    end
    local f, err = io.open(path, "w")
    if not f then return nil, "modes:write: " .. err end
    local ok, werr = f:write(table.concat(rows))
    local closed, cerr = f:close()
    if not ok or not closed then
      return nil, ("modes:write: %s: %s"):format(path, werr or cerr)
    end
    return true
  end

  --- modes:plot{ mode=, scale=, term=, output=, title=, size=, print= }: the
  --- undeformed and deformed beams in 3-D through ttail.plot (term, output,
  --- size and print as there). scale defaults to a largest motion of 15 %
  --- of the structure's size.
  function methods.plot(self, opts)
    check(self, "modes:plot")
    opts = opts or {}
    if type(opts) ~= "table" then
      error(("modes:plot: OPTS must be a table (got %s)"):format(type(opts)), 2)
    end
    local known = { mode = true, scale = true, term = true, output = true, title = true,
      size = true, print = true }
    for k in pairs(opts) do
      if not known[k] then error(("modes:plot: unknown option '%s'"):format(tostring(k)), 2) end
    end
    local i = opts.mode or 1
    if math.type(i) ~= "integer" or i < 1 or i > self.n then
      error(("modes:plot: option 'mode' out of range 1..%d"):format(self.n), 2)
    end
    if type(ttail.plot) ~= "function" then
      return nil, "modes:plot: ttail.plot is not available"
    end
    local beams, size, umax = self.model:beams(), 0, 0
    local pts = {}
    for _, b in ipairs(beams) do
      for _, name in ipairs(b.nodes) do
        if not pts[name] then
          local nd = self.model:node(name)
          local u = self:shape(i, name)
          pts[name] = { nd, u }
          for k = 1, 3 do size = math.max(size, math.abs(nd[k])) end
          umax = math.max(umax, math.sqrt(u[1] ^ 2 + u[2] ^ 2 + u[3] ^ 2))
        end
      end
    end
    if opts.scale ~= nil and (type(opts.scale) ~= "number" or opts.scale ~= opts.scale
        or math.abs(opts.scale) == math.huge) then
      error("modes:plot: option 'scale' must be a finite number", 2)
    end
    if opts.title ~= nil and type(opts.title) ~= "string" then
      error("modes:plot: option 'title' must be a string", 2)
    end
    local scale = opts.scale or (umax > 0 and 0.15 * math.max(size, 1e-3) / umax or 1)
    local series = {}
    for _, b in ipairs(beams) do
      for pass = 1, 2 do
        local s = { x = {}, y = {}, z = {}, with = "lines",
          title = pass == 1 and (b.name .. " undeformed") or (b.name .. " mode " .. i) }
        for _, name in ipairs(b.nodes) do
          local nd, u = pts[name][1], pts[name][2]
          local f = pass == 1 and 0 or scale
          s.x[#s.x + 1] = nd[1] + f * u[1]
          s.y[#s.y + 1] = nd[2] + f * u[2]
          s.z[#s.z + 1] = nd[3] + f * u[3]
        end
        series[#series + 1] = s
      end
    end
    -- Equal ranges on the three axes, so the shape is not distorted.
    local lo, hi = { math.huge, math.huge, math.huge }, { -math.huge, -math.huge, -math.huge }
    for _, sr in ipairs(series) do
      for k, c in ipairs { "x", "y", "z" } do
        for _, v in ipairs(sr[c]) do lo[k], hi[k] = math.min(lo[k], v), math.max(hi[k], v) end
      end
    end
    local half = 0
    for k = 1, 3 do half = math.max(half, 0.5 * (hi[k] - lo[k])) end
    half = 1.05 * math.max(half, 1e-6)
    local ranges = {}
    for k = 1, 3 do
      local c = 0.5 * (lo[k] + hi[k])
      ranges[k] = { c - half, c + half }
    end
    local title = opts.title or ("mode %d: %.4g Hz, %s"):format(i, self.frequency[i],
      self:describe(i))
    return ttail.plot { title = title, series = series, term = opts.term, output = opts.output,
      size = opts.size, print = opts.print, xlabel = "x [m]", ylabel = "y [m]", zlabel = "z [m]",
      xrange = ranges[1], yrange = ranges[2], zrange = ranges[3],
      commands = { "set view equal xyz", "set xyplane relative 0" } }
  end
end
