-- ttail.matrix and ttail.cmatrix: construction, access, printing,
-- arithmetic, solve, eig and the error messages.
local t = require("ttail.tap").new()

local function maxdiff(A, B)
  local d = 0
  for i = 1, A.rows do
    for j = 1, A.cols do
      local ar, ai = A:get(i, j)
      local br, bi = B:get(i, j)
      d = math.max(d, math.abs(ar - br), math.abs((ai or 0) - (bi or 0)))
    end
  end
  return d
end

-- Construction and access.
local A = ttail.matrix{ { 4, -2, 1 }, { -2, 4, -2 }, { 1, -2, 4 } }
t:ok(A.rows == 3 and A.cols == 3, "matrix from rows: 3x3")
t:ok(A:get(1, 3) == 1 and A:get(3, 2) == -2, "get is 1-based, row then column")
A:set(2, 3, 7.5)
t:ok(A:get(2, 3) == 7.5 and A:get(3, 2) == -2, "set changes one entry")
A:set(2, 3, -2)
local Z = ttail.matrix(2, 3)
t:ok(Z.rows == 2 and Z.cols == 3 and Z:get(2, 3) == 0, "matrix(n, m) is zero-filled")
t:ok(ttail.matrix(4).cols == 4, "matrix(n) is square")
local E = ttail.matrix{}
t:ok(E.rows == 0 and E.cols == 0, "empty table gives a 0x0 matrix")
local C = ttail.cmatrix(2, 2)
local re, im = C:get(2, 1)
t:ok(C.rows == 2 and re == 0 and im == 0, "cmatrix(n, m) is zero-filled")
C:set(2, 1, 1.5, -2)
re, im = C:get(2, 1)
t:ok(re == 1.5 and im == -2, "cmatrix get returns re, im")
C:set(1, 2, 3)
re, im = C:get(1, 2)
t:ok(re == 3 and im == 0, "cmatrix set with a real value")
local C2 = ttail.cmatrix{ { 1, { 2, 3 } }, { { 0, -1 }, 4 } }
re, im = C2:get(1, 2)
t:ok(re == 2 and im == 3 and select(2, C2:get(2, 1)) == -1, "cmatrix from rows of numbers and {re, im}")
local CA = ttail.cmatrix(A)
t:ok(CA.rows == 3 and select(1, CA:get(3, 1)) == 1 and select(2, CA:get(3, 1)) == 0, "cmatrix(A) promotes a real matrix")

-- totable round trips.
local tt = A:totable()
t:ok(#tt == 3 and tt[2][1] == -2 and maxdiff(ttail.matrix(tt), A) == 0, "totable round-trips a matrix")
local ct = C2:totable()
t:ok(ct[1][2][1] == 2 and ct[1][2][2] == 3 and maxdiff(ttail.cmatrix(ct), C2) == 0, "totable round-trips a cmatrix")

-- Printing.
local s = tostring(ttail.matrix{ { 1, 2, 3 }, { 4, 5, 6.5 }, { 7, 8, 10 } })
t:ok(s == "ttail.matrix 3x3\n  1  2    3\n  4  5  6.5\n  7  8   10", "tostring: header and aligned rows", s)
s = tostring(C2)
t:ok(s:match("^ttail.cmatrix 2x2\n") and s:find("2+3i", 1, true) and s:find("0-1i", 1, true),
  "tostring of a cmatrix shows a+bi", s)
local big = ttail.matrix(30, 20)
s = tostring(big)
local lines = select(2, s:gsub("\n", "")) + 1
t:ok(s:match("^ttail.matrix 30x20\n") and s:find("...", 1, true) and lines <= 13,
  "tostring of a large matrix is cut with ...", s)
t:ok(#s < 600, "the cut listing stays short (" .. #s .. " chars)")

-- Arithmetic.
local B = ttail.matrix{ { 1, 2 }, { 3, 4 }, { 5, 6 } }
local P = ttail.matrix{ { 1, 2, 3 }, { 4, 5, 6 } } * B
t:ok(P.rows == 2 and P.cols == 2 and P:get(1, 1) == 22 and P:get(2, 2) == 64, "A * B (gemm)")
t:ok(maxdiff(B + B, 2 * B) == 0 and maxdiff(B - B, ttail.matrix(3, 2)) == 0, "A + B, A - B, x * A")
t:ok(maxdiff(-B, B * -1) == 0, "unary minus")
local Bt = B:t()
t:ok(Bt.rows == 2 and Bt.cols == 3 and Bt:get(2, 3) == 6, "transpose")
local M = CA * B
t:ok(getmetatable(CA * A).__name == "ttail.cmatrix" and getmetatable(A * CA).__name == "ttail.cmatrix",
  "real * complex gives a cmatrix")
local H = C2:h()
re, im = H:get(2, 1)
t:ok(re == 2 and im == -3, "h() conjugate-transposes")
t:ok(maxdiff(C2:re(), ttail.matrix{ { 1, 2 }, { 0, 4 } }) == 0 and maxdiff(C2:im(), ttail.matrix{ { 0, 3 }, { -1, 0 } }) == 0,
  "re() and im()")
t:near(ttail.matrix{ { 3, 4 } }:norm(), 5, 1e-15, "Frobenius norm")
t:ok(M.rows == 3 and M.cols == 2 and maxdiff(M:re(), A * B) == 0, "cmatrix * matrix equals the real product")
local D = A:copy()
D:set(1, 1, 100)
t:ok(A:get(1, 1) == 4, "copy is independent")

-- Solve and inverse.
local X = A:solve(ttail.matrix{ { 3, -3 }, { 0, 6 }, { 9, -6 } })
t:ok(maxdiff(X, ttail.matrix{ { 1, 0 }, { 2, 1 }, { 3, -1 } }) < 1e-14, "solve with two right-hand sides")
local CS = ttail.cmatrix{ { { 2, 1 }, 1 }, { -1, { 3, -2 } } }
local x = CS:solve(ttail.cmatrix{ { { 3, 1 } }, { { 3, 7 } } })
re, im = x:get(1, 1)
local re2, im2 = x:get(2, 1)
t:ok(math.abs(re - 1) + math.abs(im + 1) + math.abs(re2) + math.abs(im2 - 2) < 1e-14, "complex solve: (1-i, 2i)")
t:ok(maxdiff(A * A:inv(), ttail.matrix{ { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }) < 1e-14, "A * A:inv() = I")
local none, msg = ttail.matrix{ { 1, 2 }, { 2, 4 } }:solve(ttail.matrix{ { 1 }, { 1 } })
t:ok(none == nil and msg:match("singular"), "singular solve returns nil, message", msg)
none, msg = ttail.matrix{ { 1, 2 }, { 2, 4 } }:inv()
t:ok(none == nil and msg:match("singular"), "singular inverse returns nil, message")

-- Eigenvalues: the companion matrix of (x^2 - 2x + 5)(x - 3)(x + 0.5).
local Cm = ttail.matrix{ { 4.5, -8.5, 9.5, 7.5 }, { 1, 0, 0, 0 }, { 0, 1, 0, 0 }, { 0, 0, 1, 0 } }
local w, V = Cm:eig{ vectors = true }
table.sort(w, function(a, b) return a[1] + 1e-3 * a[2] < b[1] + 1e-3 * b[2] end)
local want = { { -0.5, 0 }, { 1, -2 }, { 1, 2 }, { 3, 0 } }
local dev = 0
for i = 1, 4 do dev = math.max(dev, math.abs(w[i][1] - want[i][1]), math.abs(w[i][2] - want[i][2])) end
t:ok(#w == 4 and dev < 1e-12, "eig: {re, im} pairs 1+-2i, 3, -0.5", dev)
w = Cm:eig{ vectors = true }
local R = ttail.cmatrix(Cm) * V
dev = 0
for j = 1, 4 do
  for i = 1, 4 do
    local ar, ai = R:get(i, j)
    local vr, vi = V:get(i, j)
    local wr, wi = w[j][1], w[j][2]
    dev = math.max(dev, math.abs(ar - (wr * vr - wi * vi)), math.abs(ai - (wr * vi + wi * vr)))
  end
end
t:ok(dev < 1e-12, "eig: A V = V diag(w)", dev)
-- Symmetric generalised: fixed-free spring-mass chain, closed form.
local N, k, m = 6, 1000, 2
local K, Mm = ttail.matrix(N, N), ttail.matrix(N, N)
for i = 1, N do
  K:set(i, i, i < N and 2 * k or k)
  if i < N then K:set(i, i + 1, -k); K:set(i + 1, i, -k) end
  Mm:set(i, i, m)
end
local ws, Vs = K:eig(Mm, { symmetric = true, n = 3, vectors = true })
dev = 0
for j = 1, 3 do
  local sn = math.sin((2 * j - 1) * math.pi / (2 * (2 * N + 1)))
  dev = math.max(dev, math.abs(ws[j] / (4 * k / m * sn * sn) - 1))
end
t:ok(#ws == 3 and dev < 1e-12, "eig symmetric: lowest 3 of a spring-mass chain", dev)
local G = Vs:t() * Mm * Vs
t:ok(maxdiff(G, ttail.matrix{ { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }) < 1e-12, "eig symmetric: V^T M V = I")
-- Generalised complex: A v = lambda B v with B = 2 I gives lambda = eig(A)/2.
local B2 = ttail.matrix{ { 2, 0, 0, 0 }, { 0, 2, 0, 0 }, { 0, 0, 2, 0 }, { 0, 0, 0, 2 } }
local wg = Cm:eig(B2)
local found = 0
for _, p in ipairs(wg) do
  if math.abs(p[1] - 0.5) < 1e-12 and math.abs(math.abs(p[2]) - 1) < 1e-12 then found = found + 1 end
end
t:ok(#wg == 4 and found == 2, "eig(B): generalised values are eig(A)/2")
local wi = ttail.matrix{ { 1, 0 }, { 0, 1 } }:eig(ttail.matrix{ { 1, 0 }, { 0, 0 } })
t:ok((wi[1][1] == math.huge) ~= (wi[2][1] == math.huge), "eig(B) with singular B: one infinite value")
local wc = ttail.cmatrix{ { { 1, 1 }, 2 }, { 0, { 0, -1 } } }:eig()
table.sort(wc, function(a, b) return a[1] < b[1] end)
t:ok(math.abs(wc[1][1]) < 1e-14 and math.abs(wc[1][2] + 1) < 1e-14 and math.abs(wc[2][1] - 1) < 1e-14,
  "complex eig of a triangular matrix")

-- Closing.
do
  local Q <close> = ttail.matrix(2, 2)
  t:ok(Q.rows == 2, "a <close> matrix works inside its scope")
  Z = Q
end
t:ok(tostring(Z) == "ttail.matrix (closed)", "after __close the matrix prints as closed")
t:raises(function() return Z:get(1, 1) end, "A:get: the ttail.matrix is closed", "a closed matrix refuses access")
t:raises(function() return Z.rows end, "bad argument #1 to 'index' %(the ttail.matrix is closed%)", "a closed matrix has no size")

-- Errors name the argument.
t:raises(function() A:get(4, 1) end, "ttail.matrix:get: index %(4, 1%) out of range for 3x3 matrix", "get out of range")
t:raises(function() A:set(0, 1, 2) end, "ttail.matrix:set: index %(0, 1%) out of range", "set out of range")
t:raises(function() C:get(1, 3) end, "ttail.cmatrix:get: index %(1, 3%) out of range for 2x2 matrix", "cmatrix get out of range")
t:raises(function() A:set(1, 1, "x") end, "bad argument #3 to 'set'", "set needs a number")
t:raises(function() ttail.matrix{ { 1, 2 }, { 3 } } end, "row 2 has 1 entries, row 1 has 2", "ragged rows")
t:raises(function() ttail.matrix{ { 1, "a" } } end, "entry %(1, 2%) is not a number", "non-number entry")
t:raises(function() ttail.matrix{ 1, 2 } end, "row 1 is not a table", "rows must be tables")
t:raises(function() ttail.cmatrix{ { { "x" } } } end, "entry %(1, 1%) is not a number or {re, im}", "bad complex entry")
t:raises(function() ttail.matrix(-1, 2) end, "dimension %-1 out of range", "negative dimension")
t:raises(function() ttail.matrix("x") end, "bad argument #1", "constructor argument type")
t:raises(function() return A + B end, "cannot add a 3x3 and a 3x2 matrix", "mismatched sum")
t:raises(function() return B * B end, "cannot multiply a 3x2 and a 3x2 matrix", "mismatched product")
t:raises(function() return A + 1 end, "cannot add a ttail.matrix and a number", "matrix + number")
t:raises(function() return B:solve(A) end, "not square", "solve with a non-square matrix")
t:raises(function() return A:solve(B:t()) end, "right%-hand side has 2 rows", "solve with a mismatched right-hand side")
t:raises(function() return B:eig() end, "ttail.matrix:eig: matrix is 3x2, not square", "eig of a non-square matrix")
t:raises(function() return A:eig{ nosuch = 1 } end, "ttail.matrix:eig: unknown option 'nosuch'", "eig: strict options")
t:raises(function() return A:eig{ n = 2 } end, "needs symmetric", "eig: n only with symmetric")
t:raises(function() return C2:eig{ symmetric = true } end, "needs real matrices", "eig: symmetric needs real")
t:raises(function() return A:eig(B) end, "B is 3x2", "eig: B of the wrong size")
t:done()
