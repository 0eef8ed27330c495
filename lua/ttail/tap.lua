-- A small TAP producer for the test scripts: ok, near (with a tolerance),
-- raises (with a message pattern), then done() prints the plan and sets
-- the exit status.
local tap = {}
tap.__index = tap

function tap.new()
  return setmetatable({ n = 0, failed = 0 }, tap)
end

local function report(t, pass, name, diag)
  t.n = t.n + 1
  io.write(("%s %d - %s\n"):format(pass and "ok" or "not ok", t.n, name or ""))
  if not pass then
    t.failed = t.failed + 1
    if diag then io.write("# ", (tostring(diag):gsub("\n", "\n# ")), "\n") end
  end
  io.flush()
  return pass
end

function tap:ok(cond, name, diag)
  return report(self, cond and true or false, name, diag)
end

--- Relative tolerance |got - want| <= tol * max(|want|, tiny); an absolute
--- tolerance when abs = true.
function tap:near(got, want, tol, name, abs)
  local pass, diag
  if type(got) ~= "number" then
    pass, diag = false, ("got %s, expected a number near %.10g"):format(tostring(got), want)
  else
    local err = math.abs(got - want)
    local scale = abs and 1 or math.max(math.abs(want), 1e-300)
    pass = err <= tol * scale
    diag = ("got %.12g, want %.12g, %s error %.3g > %.3g"):format(
      got, want, abs and "absolute" or "relative", err / scale, tol)
  end
  return report(self, pass, name, diag)
end

--- fn must raise an error whose message matches the Lua pattern.
function tap:raises(fn, pattern, name)
  local ok, msg = pcall(fn)
  if ok then return report(self, false, name, "no error raised") end
  msg = tostring(msg)
  return report(self, msg:find(pattern) ~= nil, name,
    ("message %q does not match %q"):format(msg, pattern))
end

function tap:skip(name, why)
  self.n = self.n + 1
  io.write(("ok %d - %s # SKIP %s\n"):format(self.n, name, why or ""))
end

--- Run fn(t) as a group; an error inside counts as one failure, not a crash.
function tap:run(name, fn)
  local ok, err = xpcall(fn, debug.traceback, self)
  if not ok then report(self, false, name .. " (raised)", err) end
end

function tap:done()
  io.write(("1..%d\n"):format(self.n))
  io.flush()
  if self.failed > 0 then os.exit(1) end
end

return tap
