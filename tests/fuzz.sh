# The short seeded pass of the Lua-API fuzzer (tests/fuzz/run.sh): 2,000
# cases of wrong types, non-finite and huge numbers, metatables that raise
# or close objects, and nested calls. Every case must end in a result or a
# clean error that names its function; a crash, hang, non-finite result or
# unclear message fails and prints its reproducer. The per-case budget is
# generous so that a loaded machine cannot fail it: hangs are caught by the
# runner's timeout. `make fuzz` runs the long pass.
. "$top_srcdir/tests/tap.sh"
out=$(sh "$top_srcdir/tests/fuzz/run.sh" --ttail "$TTAIL" --seed 1 --cases 2000 --budget 30000 2>&1)
totals=$(printf '%s\n' "$out" | grep '^totals:')
like "$totals" "^totals: cases 2000," "the fuzzer ran 2,000 cases"
for kind in crashes hangs non-finite unclear slow; do
    n=$(printf '%s\n' "$totals" | sed -n "s/.* $kind \([0-9]*\).*/\1/p")
    is "$n" 0 "fuzz: $kind"
done
printf '%s\n' "$out" | grep -E '^(finding|repro)' | sed 's/^/# /'
tap_done
