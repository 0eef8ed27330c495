-- ttail.study: the definition and its errors, the points of a grid and of
-- seeded samples (counter-based: a point's draws depend on its id only),
-- the model scales, 1 worker against 2, resume after a torn line, a worker
-- that dies, shards and their merge, the Slurm and GNU parallel recipes.
local t = require("ttail.tap").new()
local study = require("ttail.study")

local tmp = os.tmpname()
os.remove(tmp)
assert(os.execute("mkdir " .. tmp))
local function read(path)
  local f = io.open(path, "rb")
  if not f then return nil end
  local s = f:read("a")
  f:close()
  return s
end
local function write(path, s)
  local f = assert(io.open(path, "wb"))
  f:write(s)
  f:close()
end

-- a cheap user function with an error at some points
local function cheap(p)
  if p.a == 2 and p.x > 1 then error("x too large") end
  return { f = p.a * p.b + p.x, tag = "a,b" }
end
local function def(extra)
  local d = { name = "cheap", grid = { a = { 1, 2, 3 }, b = { from = 0, to = 1, step = 0.25 } },
    random = { x = { "normal", mean = 0, sd = 1 } }, samples = 7, seed = 11, run = cheap }
  for k, v in pairs(extra or {}) do d[k] = v end
  return d
end

t:run("definition errors", function()
  t:raises(function() ttail.study(def { foo = 1 }) end, "ttail.study: unknown option 'foo'", "unknown option named")
  t:raises(function() ttail.study(def { seed = 1.5 }) end, "random needs an integer seed", "seed checked")
  t:raises(function() ttail.study(def { random = { a = { "normal", mean = 0, sd = 1 } } }) end,
    "parameter 'a' is both in grid and in random", "a parameter in grid and random")
  t:raises(function() ttail.study(def { random = { x = { "gauss", mean = 0, sd = 1 } } }) end,
    "random 'x' must be { \"normal\" | \"truncnormal\" | \"uniform\", ... }", "unknown distribution")
  t:raises(function() ttail.study(def { random = { x = { "uniform", lo = 1, hi = 0 } } }) end,
    "random 'x' %(uniform%): needs lo < hi", "uniform bounds")
  t:raises(function() ttail.study(def { random = { x = { "normal", mean = 0, sd = 1, lo = 2 } } }) end,
    "random 'x' %(normal%): unknown key 'lo'", "distribution keys checked")
  t:raises(function() ttail.study(def { grid = { a = { from = 0, to = 1 } } }) end,
    "grid 'a': step must be a positive number", "range needs step or n")
  t:raises(function() ttail.study { grid = { speed_scale = { 1 } }, case = "canonical_ttail" } end,
    "unknown model parameter 'speed_scale'", "unknown scale")
  t:raises(function() ttail.study { grid = { incidence = { 1 } } } end,
    "the flutter analysis needs a case", "flutter needs a case")
  t:raises(function() ttail.study(def { columns = { "f", "id" } }) end,
    "column 'id' is reserved", "reserved column name")
  t:raises(function() ttail.study(def()):run { threads = 2 } end, "s:run: unknown option 'threads'",
    "run options checked")
end)

t:run("grid points", function()
  local s = ttail.study { grid = { b = { 10, 20 }, a = { from = 0, to = 1, n = 3 } }, run = cheap }
  t:ok(s:count() == 6, "3 x 2 points")
  local p1, p2, p6 = s:point(1), s:point(2), s:point(6)
  t:ok(p1.a == 0 and p1.b == 10 and p2.a == 0 and p2.b == 20 and p6.a == 1 and p6.b == 20,
    "the first name (sorted) varies slowest")
  t:near(s:point(3).a, 0.5, 0, "n = 3 from 0 to 1 gives 0.5 in the middle", true)
  local r = ttail.study { grid = { v = { from = 0, to = 0.3, step = 0.1 } }, run = cheap }
  t:ok(r:count() == 4, "step 0.1 from 0 to 0.3: 4 values despite rounding")
  t:raises(function() s:point(7) end, "s:point: id must be an integer from 1 to 6", "point id checked")
end)

t:run("seeded samples", function()
  local s1, s2 = ttail.study(def()), ttail.study(def())
  local same = true
  for id = 1, s1:count() do same = same and s1:point(id).x == s2:point(id).x end
  t:ok(same, "the same seed gives the same draws")
  local s3 = ttail.study(def { seed = 12 })
  t:ok(s3:point(1).x ~= s1:point(1).x, "another seed, other draws")
  local s4 = ttail.study(def { random = { x = { "normal", mean = 0, sd = 1 }, y = { "uniform", lo = 0, hi = 1 } } })
  same = true
  for id = 1, s1:count() do same = same and s4:point(id).x == s1:point(id).x end
  t:ok(same, "adding a parameter leaves the draws of the others alone")
  local n = 4000
  local m = ttail.study { random = { z = { "normal", mean = 2, sd = 0.5 }, u = { "uniform", lo = -1, hi = 3 },
    w = { "truncnormal", mean = 1, sd = 0.05, lo = 0.95, hi = 1.02 } }, samples = n, seed = 5, run = cheap }
  local sz, szz, su, wlo, whi, ulo, uhi = 0, 0, 0, math.huge, -math.huge, math.huge, -math.huge
  for id = 1, n do
    local p = m:point(id)
    sz, szz, su = sz + p.z, szz + p.z ^ 2, su + p.u
    wlo, whi = math.min(wlo, p.w), math.max(whi, p.w)
    ulo, uhi = math.min(ulo, p.u), math.max(uhi, p.u)
  end
  local mean = sz / n
  -- 4000 samples: the standard error of the mean is 0.5/63 = 0.008, of the sd 0.006
  t:near(mean, 2, 0.03, "normal: mean 2 (4000 samples)", true)
  t:near(math.sqrt(szz / n - mean ^ 2), 0.5, 0.025, "normal: sd 0.5", true)
  t:near(su / n, 1, 0.06, "uniform on (-1, 3): mean 1", true)
  t:ok(ulo >= -1 and uhi <= 3 and ulo < -0.99 and uhi > 2.99, "uniform: inside its bounds and filling them")
  t:ok(wlo >= 0.95 and whi <= 1.02 and wlo < 0.951 and whi > 1.019, "truncated normal: inside [0.95, 1.02]")
end)

t:run("model scales", function()
  local base = { case = "canonical_ttail", case_opts = { nspan = 2, htp_nspan = 2, nchord = 2 },
    run = function() return {} end }
  local function freqs(grid)
    local d = {}
    for k, v in pairs(base) do d[k] = v end
    d.grid = grid
    local s = ttail.study(d)
    local md = assert(s:model(s:point(1)):modes { n = 3 })
    return { md.frequency[1], md.frequency[2], md.frequency[3] }
  end
  local f0 = freqs { ["case.nchord"] = { 2 } }
  local fk = freqs { GJ_scale = { 1.21 }, EI_scale = { 1.21 } }
  local fm = freqs { mass_scale = { 1.21 } }
  local fb = freqs { ["fin.GJ_scale"] = { 1.21 }, ["fin.EI_scale"] = { 1.21 } }
  for i = 1, 3 do
    t:near(fk[i] / f0[i], 1.1, 1e-9, ("stiffness x 1.21: mode %d frequency x 1.1"):format(i))
    t:near(fm[i] / f0[i], 1 / 1.1, 1e-9, ("mass x 1.21 (beams and lumped): mode %d frequency / 1.1"):format(i))
    t:near(fb[i] / f0[i], 1.1, 1e-9, ("fin.GJ_scale and fin.EI_scale: mode %d frequency x 1.1"):format(i))
  end
  t:raises(function() freqs { ["tail.GJ_scale"] = { 1.1 } } end, "tail.GJ_scale: no beam 'tail' in the model",
    "a scale of a beam that is not there")
  -- the case builds normally afterwards (the wrappers are gone)
  local m = ttail.case("canonical_ttail", { nspan = 2, htp_nspan = 2, nchord = 2 })
  t:near(assert(m:modes { n = 1 }).frequency[1], f0[1], 1e-12, "ttail.case unchanged after a scaled build")
end)

t:run("1 worker and 2 workers", function()
  local s = ttail.study(def())
  local a, b = tmp .. "/w1.csv", tmp .. "/w2.csv"
  local r1 = s:run { output = a, workers = 1, progress = false }
  local r2 = s:run { output = b, workers = 2, progress = false }
  t:ok(r1.done == 105 and r1.ran == 105 and r2.done == 105, "105 points done by each")
  t:ok(read(a) == read(b), "the CSVs are identical")
  local text = read(a)
  t:ok(text:find("^# ttail study 1\n# definition: {") and text:find("\n# points: 105\nid,a,b,x,f,tag,error\n", 1, true),
    "the header: format, definition, points, columns")
  t:ok(text:find("\n1,1,0,[^,]+,[^,]+,\"a,b\",\n") ~= nil, "a row: id, parameters, results, empty error")
  local nerr = select(2, text:gsub(",study_api.lua:%d+: x too large\n", ""))
  t:ok(nerr == r1.failed and nerr > 0, ("an error is a row with its message (%d)"):format(nerr))
  local r3 = s:run { output = a, workers = 2, progress = false }
  t:ok(r3.ran == 0 and r3.done == 105 and read(a) == text, "a finished study runs nothing again")
  t:raises(function() ttail.study(def { seed = 99 }):run { output = a, progress = false } end,
    "w1.csv holds the results of another study %(its header differs%)", "another study's file is refused")

  local f = ttail.study { name = "fl", case = "canonical_ttail", case_opts = { nchord = 2, nspan = 4, htp_nspan = 4 },
    flutter = { method = "csir", V = { from = 100, to = 300, step = 20 }, rho = 1.225, nmodes = 3 },
    grid = { incidence = { -2, 2 } }, random = { GJ_scale = { "uniform", lo = 0.95, hi = 1.05 } },
    samples = 3, seed = 1 }
  local fa, fb = tmp .. "/f1.csv", tmp .. "/f2.csv"
  f:run { output = fa, workers = 1, progress = false }
  f:run { output = fb, workers = 2, progress = false }
  t:ok(read(fa) == read(fb), "flutter points: 1 and 2 workers give the same CSV")
  local speed = tonumber(read(fa):match("\n1,%-2,[^,]+,([^,]+),"))
  local m = ttail.case("canonical_ttail", { nchord = 2, nspan = 4, htp_nspan = 4 })
  local ref = assert(f:model(f:point(1)):flutter { method = "csir", V = { from = 100, to = 300, step = 20 },
    rho = 1.225, nmodes = 3, incidence = -2, progress = false })
  t:near(speed, ref.speed, 1e-15, "a flutter row is m:flutter of the point's model")
  local plain = assert(m:flutter { method = "csir", V = { from = 100, to = 300, step = 20 }, rho = 1.225,
    nmodes = 3, incidence = -2, progress = false })
  t:ok(math.abs(plain.speed - speed) > 1e-6, "the point's GJ_scale changed its flutter speed")
end)

t:run("resume", function()
  local s = ttail.study(def())
  local ref = read(tmp .. "/w1.csv")
  local head, rows = ref:match("^(.-\nid,[^\n]*\n)(.*)$")
  local list = {}
  for line in rows:gmatch("[^\n]*\n") do list[#list + 1] = line end
  -- some rows done out of order, then a line torn by a crash
  local part = head .. list[40] .. list[3] .. list[17] .. list[18]:sub(1, 9)
  local path = tmp .. "/resume.csv"
  write(path, part)
  local r = s:run { output = path, workers = 2, progress = false }
  t:ok(r.ran == 102 and r.done == 105, "the resumed run does the 102 points not done")
  t:ok(read(path) == ref, "resumed after a torn line: the same CSV, sorted by id")
  write(path, ref:sub(1, 40))
  s:run { output = path, workers = 1, progress = false }
  t:ok(read(path) == ref, "a header torn at creation is written again")
end)

t:run("a worker that dies", function()
  local die = true
  local s = ttail.study(def { run = function(p, st)
    if die and p.a == 3 and p.b == 0.5 and p.x < 0 then os.exit(3) end
    return cheap(p, st)
  end })
  local path = tmp .. "/die.csv"
  t:raises(function() s:run { output = path, workers = 2, progress = false } end,
    "ttail.study: %d+ points? not done %([%d, ]+%): run the study again to resume", "the lost points are named")
  die = false
  local r = s:run { output = path, workers = 2, progress = false }
  t:ok(r.ran > 0 and r.done == 105, ("the run again does the %d lost points"):format(r.ran))
  t:ok(read(path) == read(tmp .. "/w1.csv"), "and the CSV is the serial one")
end)

t:run("shards and merge", function()
  local s = ttail.study(def())
  local out = tmp .. "/sh.csv"
  for i = 0, 3 do s:run { output = out, shard = i .. "/4", workers = 1, progress = false } end
  local dir = tmp .. "/sh.shards"
  local shard1 = read(dir .. "/1-of-4.csv")
  t:ok(shard1:find("\n# shard: 1/4\n", 1, true) and not shard1:find("\n1,", 1, true) and shard1:find("\n2,", 1, true),
    "shard 1/4 holds points 2, 6, 10, ...")
  local o, n = study.merge(dir)
  t:ok(o == out and n == 105, "merge writes DIR without .shards plus .csv")
  t:ok(read(out) == read(tmp .. "/w1.csv"), "the merged shards are the serial CSV")
  local line = shard1:match("\n(2,[^\n]*\n)")
  write(dir .. "/1-of-4.csv", shard1:gsub("\n2,[^\n]*\n", "\n"))
  t:raises(function() study.merge(dir) end, "%-%-merge: 1 of 105 points missing in .*: 2$", "a missing point is named")
  write(dir .. "/1-of-4.csv", shard1)
  write(dir .. "/0-of-4.csv", read(dir .. "/0-of-4.csv") .. line)
  t:raises(function() study.merge(dir) end, "%-%-merge: point 2 is in both 0%-of%-4.csv and 1%-of%-4.csv",
    "a duplicate point is named")
  t:raises(function() s:run { shard = "4/4", output = out } end, "shard must be I/N with 0 <= I < N %(got 4/4%)",
    "shard checked")
end)

t:run("a model kept across points that share it", function()
  -- each build appends a line: the workers are processes of their own
  local log = tmp .. "/builds"
  local function case(opts)
    local f = assert(io.open(log, "a")) f:write("built\n") f:close()
    return ttail.case("canonical_ttail", { nspan = 4, nchord = 2, htp_nspan = 4, ["fin.GJ_scale"] = opts and opts.g })
  end
  local function builds(grid)
    os.remove(log)
    local s = ttail.study { name = "reuse", grid = grid, case = case, flutter = { V = { from = 100, to = 300, step = 50 } } }
    s:run { output = tmp .. "/reuse.csv", workers = 1, progress = false }
    os.remove(tmp .. "/reuse.csv")
    local n = 0
    for _ in (read(log) or ""):gmatch("built") do n = n + 1 end
    return n
  end
  t:ok(builds { rho = { 1.0, 1.1, 1.225 } } == 1, "three densities, one model: built once")
  t:ok(builds { ["case.g"] = { 0.9, 1.1 } } == 2, "two fin stiffnesses: two models")
end)

t:run("cluster recipes", function()
  local s = ttail.study(def { output = tmp .. "/c.csv" })
  local script = tmp .. "/c.lua"
  write(script, "-- a study\n")
  local out = {}
  local print0 = print
  print = function(...) out[#out + 1] = table.concat({ ... }, " ") end
  local ok, p = pcall(s.slurm, s, { array = 8, script = script, ttail = "/opt/bin/ttail", time = "00:10:00" })
  print = print0
  assert(ok, p)
  t:ok(#out == 3 and out[1] == "s:slurm: wrote " .. p.array and out[3] == "s:slurm: wrote " .. p.submit,
    "s:slurm prints the paths it writes", table.concat(out, "; "))
  local a, m, sub = read(p.array), read(p.merge), read(p.submit)
  t:ok(a:find("#SBATCH --array=0-7\n", 1, true) and a:find("#SBATCH --time=00:10:00\n", 1, true)
    and a:find('/opt/bin/ttail --shard "$SLURM_ARRAY_TASK_ID/8" ' .. script, 1, true), "the array script")
  t:ok(m:find("/opt/bin/ttail --merge " .. tmp .. "/c.shards " .. tmp .. "/c.csv", 1, true), "the merge script")
  t:ok(sub:find("--dependency=afterok:", 1, true), "the merge waits for the array (afterok)")
  local l = s:parallel { jobs = 2, shards = 4, script = script, ttail = "/opt/bin/ttail", print = false }
  t:ok(l:find("^parallel %-j 2 'TTAIL_WORKERS=1 /opt/bin/ttail %-%-shard {}/4 .*c%.lua' ::: %$%(seq 0 3%) && /opt/bin/ttail %-%-merge ")
    ~= nil, "GNU parallel on this machine: " .. l)
  l = s:parallel { hosts = { "node1", "2/node2" }, script = script, ttail = "ttail", print = false }
  t:ok(l:find("--sshlogin node1 --sshlogin 2/node2 --workdir ", 1, true) and l:find("{}/8 ", 1, true),
    "GNU parallel over ssh: " .. l)
end)

os.execute("rm -rf " .. tmp)
t:done()
