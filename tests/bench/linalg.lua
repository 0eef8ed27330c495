-- Timings of the dense algebra behind ttail.matrix (run by make bench).
local function rand_matrix(n, m, complex)
  local A = complex and ttail.cmatrix(n, m) or ttail.matrix(n, m)
  local s = 1
  for i = 1, n do
    for j = 1, m do
      s = (s * 16807) % 2147483647
      local v = s / 2147483647 - 0.5
      if complex then A:set(i, j, v, 0.5 - v) else A:set(i, j, v) end
    end
  end
  return A
end

local function time(name, reps, fn)
  local t0 = os.clock()
  for _ = 1, reps do fn() end
  local dt = (os.clock() - t0) / reps
  print(("%-40s %10.3f ms"):format(name, 1e3 * dt))
end

local A, B = rand_matrix(300, 300), rand_matrix(300, 300)
time("matrix product 300x300", 10, function() return A * B end)
local R = rand_matrix(400, 10)
local S = rand_matrix(400, 400)
time("solve 400x400, 10 right-hand sides", 10, function() return S:solve(R) end)
local E = rand_matrix(200, 200)
time("eig 200x200 real, vectors", 5, function() return E:eig{ vectors = true } end)
local C, D = rand_matrix(20, 20, true), rand_matrix(20, 20, true)
time("eig(B) 20x20 complex (flutter size)", 200, function() return C:eig(D, { vectors = true }) end)
local K = ttail.matrix(300, 300)
for i = 1, 300 do
  K:set(i, i, 2)
  if i < 300 then K:set(i, i + 1, -1); K:set(i + 1, i, -1) end
end
time("symmetric lowest 10 of 300", 10, function() return K:eig{ symmetric = true, n = 10 } end)
