-- The T-tail terms as a polynomial in the angles and their cache
-- (src/tterms/tterms.c, ttail-methods(7) 4.7): AiM's and CSIR's Q is
-- exactly of degree 2 in (aoa, incidences) -- third differences along a
-- line in angle space vanish, second ones do not; the cached polynomial,
-- built from unit angles only, equals the direct computation at other
-- angles, toggles, floor and Mach to 1e-12, and a freshly built model's
-- result; repeated calls are answered from the cache; a model edit that
-- changes Q by several per cent empties the cache and the next call has it.
local t = require("ttail.tap").new()

local function maxabs(A)
  local s = 0
  for i = 1, A.rows do for j = 1, A.cols do
    local r, im = A:get(i, j); s = math.max(s, math.sqrt(r * r + im * im))
  end end
  return s
end
-- largest |A - B| over the largest |A| (lists of matrices: the worst of them)
local function rel(A, B)
  if A.rows == nil then
    local w = 0
    for i = 1, #A do w = math.max(w, rel(A[i], B[i])) end
    return w
  end
  local s = 0
  for i = 1, A.rows do for j = 1, A.cols do
    local r, im = A:get(i, j); local r2, i2 = B:get(i, j)
    s = math.max(s, math.sqrt((r - r2) ^ 2 + (im - i2) ^ 2))
  end end
  return s / maxabs(A)
end
-- sum_i c_i A_i, matrix by matrix
local function comb(c, As)
  local out = {}
  for k = 1, #As[1] do
    local C = ttail.cmatrix(As[1][k].rows, As[1][k].cols)
    for i = 1, C.rows do for j = 1, C.cols do
      local re, im = 0, 0
      for n = 1, #c do local r, q = As[n][k]:get(i, j); re = re + c[n] * r; im = im + c[n] * q end
      C:set(i, j, re, im)
    end end
    out[k] = C
  end
  return out
end

local mesh = { nspan = 6, htp_nspan = 8, nchord = 4 }
local m = ttail.case("canonical_ttail", mesh)
local ks = { 0, 0.1, 0.5 }
local function gaf(model, meth, o)
  local p = { method = meth, k = ks, nmodes = 4 }
  for k, v in pairs(o) do p[k] = v end
  return model:gaf(p)
end

-- degree 2 along the line (aoa, incidence) = s (1.5, 4), s = 0..3, computed directly
for _, meth in ipairs{ "aim", "csir" } do
  local Q = {}
  for s = 0, 3 do Q[s + 1] = gaf(m, meth, { aoa = 1.5 * s, incidence = 4 * s, floor = true, cache = false }) end
  local third = comb({ 1, -3, 3, -1 }, { Q[4], Q[3], Q[2], Q[1] })
  local second = comb({ 1, -2, 1 }, { Q[3], Q[2], Q[1] })
  local terms = comb({ 1, -1 }, { Q[4], Q[1] })
  local w3, w2 = 0, 0
  for i = 1, #ks do
    w3 = math.max(w3, maxabs(third[i]) / maxabs(terms[i]))
    w2 = math.max(w2, maxabs(second[i]) / maxabs(terms[i]))
  end
  t:ok(w3 < 1e-10, meth .. ": third differences in the angles vanish (degree <= 2)", w3)
  t:ok(w2 > 1e-3, meth .. ": second differences do not (terms quadratic in the angles)", w2)
end

-- cached polynomial (unit angles) = direct computation at other angles
local cases = {
  { aoa = 0, incidence = 4.7, floor = true },
  { aoa = -1.3, incidence = -7.2, floor = false },
  { aoa = 2.1, incidence = 3.3, floor = true, quadratic = false },
  { aoa = 0.6, incidence = -2.9, floor = true, chordwise = false, mach = 0.3 },
}
for _, meth in ipairs{ "aim", "csir" } do
  for ci, c in ipairs(cases) do
    local o = {}
    for k, v in pairs(c) do o[k] = v end
    if meth == "aim" and ci == 2 then o.cv = 1.4 end
    local cached = gaf(m, meth, o)
    o.cache = false
    local direct = gaf(m, meth, o)
    t:ok(rel(direct, cached) < 1e-12, ("%s, case %d: cached = direct to 1e-12"):format(meth, ci),
      rel(direct, cached))
  end
end

-- against a freshly built model, and repeated calls from the cache
do
  local o = { aoa = 1.1, incidence = -5.5, floor = true }
  local a = gaf(m, "csir", o)
  local s0 = m:_tterms_cache()
  local b = gaf(m, "csir", o)
  local s1 = m:_tterms_cache()
  local fresh = gaf(ttail.case("canonical_ttail", mesh), "csir", o)
  t:ok(rel(fresh, a) < 1e-12, "csir: cached = a fresh model's to 1e-12", rel(fresh, a))
  t:ok(rel(a, b) == 0, "the same call twice: the same Q")
  t:ok(s1.hits == s0.hits + #ks and s1.misses == s0.misses and s1.basis_builds == s0.basis_builds,
    "the same call twice: every k from the cache, nothing built",
    ("hits %d -> %d, misses %d -> %d"):format(s0.hits, s1.hits, s0.misses, s1.misses))
end

-- m:flutter through the cache against a fresh model, new angles and toggles
do
  local V = { from = 80, to = 400, step = 10 }
  local function fl(model, o)
    local p = { method = "csir", rho = 1.225, V = V, floor = true, nmodes = 4, progress = false }
    for k, v in pairs(o) do p[k] = v end
    return model:flutter(p)
  end
  local c = ttail.case("canonical_ttail", mesh)
  fl(c, { incidence = 2 })
  local s0 = c:_tterms_cache()
  for _, o in ipairs{ { incidence = -6 }, { aoa = 3 }, { incidence = 4, quadratic = false, chordwise = false } } do
    local r = fl(c, o)
    local f = fl(ttail.case("canonical_ttail", mesh), o)
    t:near(r.speed, f.speed, 1e-12, ("m:flutter csir %s: cached = fresh model"):format(
      o.aoa and "aoa 3" or ("incidence %g%s"):format(o.incidence, o.quadratic == false and ", toggles off" or "")))
  end
  local s1 = c:_tterms_cache()
  t:ok(s1.misses == s0.misses and s1.basis_builds == s0.basis_builds,
    "new incidence, aoa and toggles: nothing computed, only combined", ("misses %d -> %d"):format(s0.misses, s1.misses))
end

-- a model edit invalidates the cache: a second plate riding on the fin
-- tip 1 m above the HTP (no mass, so the modes stay) changes Q by a lot
do
  local e = ttail.case("canonical_ttail", mesh)
  local o = { aoa = 1, incidence = 5, floor = true }
  local before = gaf(e, "csir", o)
  local s0 = e:_tterms_cache()
  e:surface{ "upper", le = { { 0, -4, 7 }, { 0, 4, 7 } }, chord = { 2, 2 }, nspan = 8, nchord = 4,
    structure = "fin.tip", pivot = { 0.5, 0, 7 } }
  local s1 = e:_tterms_cache()
  local edited = gaf(e, "csir", o)
  local fresh_model = ttail.case("canonical_ttail", mesh)
  fresh_model:surface{ "upper", le = { { 0, -4, 7 }, { 0, 4, 7 } }, chord = { 2, 2 }, nspan = 8, nchord = 4,
    structure = "fin.tip", pivot = { 0.5, 0, 7 } }
  local fresh = gaf(fresh_model, "csir", o)
  t:ok(s0.bases == 1 and s0.coefs == #ks and s1.bases == 0 and s1.coefs == 0,
    "the edit empties the cache", ("%d/%d before, %d/%d after"):format(s0.bases, s0.coefs, s1.bases, s1.coefs))
  t:ok(rel(before, edited) > 0.05 and rel(fresh, edited) < 1e-12,
    ("a model edit invalidates the cache (Q changes by %.1f %%, %.1e from a fresh model)"):format(
      100 * rel(before, edited), rel(fresh, edited)))
  -- aim shares the cache entry's life
  local ab = gaf(e, "aim", o)
  e:mass{ at = "fin.tip", mass = 150 }
  local ae = gaf(e, "aim", o)
  t:ok(rel(ab, ae) > 0.05, ("aim: a mass edit gives new modes and new terms (%.1f %%)"):format(100 * rel(ab, ae)))
end

-- misuse
t:raises(function() m:gaf{ method = "csir", k = 0.1, nmodes = 2, cache = 1 } end, "m:gaf: option 'cache'",
  "cache is a boolean")
t:raises(function() m:gaf{ method = "aim", k = 0.1, nmodes = 2, incidence = { fin = 2 } } end, "no pivot",
  "an incidence needs a pivot")
t:done()
