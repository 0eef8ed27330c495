# The short seeded pass of the fuzzer (tests/fuzz/run.sh): the 2,000 cases
# of seed 1, always the same: API calls with wrong types, non-finite and
# huge numbers, metatables that raise or close objects and nested calls;
# physical analyses of coarse cases; REPL and -e lines; mutated bulk data
# and f06; studies. A crash, hang, non-finite result, unclear message or
# implausible answer (tests/fuzz/oracle.lua) fails and prints its
# reproducer, unless FINDINGS.md lists that case as a known open finding
# ("known: seed=1 case=N"), which is reported as TODO. Each class is first
# shown to be flagged on a planted example. The per-case budget and the
# hang guard are generous (30 s a case, 60 s beyond): no result depends on
# the machine's speed or load. `make fuzz` runs the long pass.
. "$top_srcdir/tests/tap.sh"
run="$top_srcdir/tests/fuzz/run.sh"

# Each class flagged on a planted example. The hang guard: 20 s beyond the
# case's budget for the planted hang (the driver starts in 0.3 s on an idle
# machine), 60 s for the others.
for kind in crash hang nonfinite unclear implausible; do
    slack=60
    [ "$kind" = hang ] && slack=20
    out=$(FUZZ_PLANT=$kind FUZZ_SLACK=$slack sh "$run" --ttail "$TTAIL" --seed 1 --cases 1 --budget 1000 2>&1)
    case $kind in crash) word=crashes ;; hang) word=hangs ;; nonfinite) word=non-finite ;; *) word=$kind ;; esac
    n=$(printf '%s\n' "$out" | grep '^totals:' | sed -n "s/.* $word \([0-9]*\).*/\1/p")
    is "$n" 1 "a planted $kind is flagged"
done

known=$(grep -o 'known: seed=1 case=[0-9]*' "$top_srcdir/tests/fuzz/FINDINGS.md" | sed 's/.*case=//')
out=$(sh "$run" --ttail "$TTAIL" --seed 1 --cases 2000 --budget 30000 2>&1)
totals=$(printf '%s\n' "$out" | grep '^totals:')
like "$totals" "^totals: cases 2000," "the fuzzer ran 2,000 cases"
printf '%s\n' "$totals" | sed 's/^/# /'
for kind in crash hang nonfinite unclear implausible slow; do
    new=0
    for c in $(printf '%s\n' "$out" | grep "^finding $kind " | sed 's/.* case=\([0-9]*\) .*/\1/'); do
        if printf '%s\n' $known | grep -qx "$c"; then
            printf '%s\n' "$out" | grep "^finding $kind .* case=$c " | sed 's/^/# known (FINDINGS.md): /'
        else
            new=$((new + 1))
        fi
    done
    is "$new" 0 "fuzz: $kind (beyond the known findings)"
done
printf '%s\n' "$out" | grep -E '^(finding|repro)' | sed 's/^/# /'
tap_done
