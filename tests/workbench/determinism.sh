# Results do not depend on the thread count: the canonical T-tail's DLM,
# CSIR and UVLM flutter speeds are bit-identical with 1 and 2 OpenMP
# threads (every reduction has a fixed order; BLAS runs on one thread).
# The CSIR and UVLM cases are loaded (HTP incidence) on a coarse mesh.
. "$top_srcdir/tests/tap.sh"
script=$(mktemp "${TMPDIR:-/tmp}/determinism.XXXXXX") || exit 1
trap 'rm -f "$script"' EXIT
cat > "$script" <<'LUA'
local m = ttail.case("canonical_ttail", { nspan = 12, htp_nspan = 16, nchord = 8 })
local d = m:flutter{ method = "dlm", rho = 1.225, V = { from = 100, to = 300, step = 5 }, floor = false,
  progress = false }
print(("dlm %.17g"):format(d.speed))
local c = ttail.case("canonical_ttail", { nspan = 6, htp_nspan = 8, nchord = 4 })
local r = c:flutter{ method = "csir", rho = 1.225, V = { from = 80, to = 400, step = 10 }, floor = true,
  incidence = 3, progress = false }
print(("csir %.17g"):format(r.speed))
local u = c:flutter{ method = "uvlm", rho = 1.225, V = { from = 100, to = 340, step = 20 }, floor = true,
  incidence = 3, nmodes = 4, progress = false }
print(("uvlm %.17g"):format(u.speed))
LUA
one=$(OMP_NUM_THREADS=1 "$TTAIL" "$script" 2>&1)
two=$(OMP_NUM_THREADS=2 "$TTAIL" "$script" 2>&1)
for method in dlm csir uvlm; do
    a=$(printf '%s\n' "$one" | sed -n "s/^$method //p")
    b=$(printf '%s\n' "$two" | sed -n "s/^$method //p")
    [ -n "$a" ]; ok $? "$method: flutter speed with 1 thread ($a)"
    is "$b" "$a" "$method: the same speed to the last bit with 2 threads"
done
tap_done
