# The methods page man/ttail-methods.7: mandoc lint, its numbered sections,
# and every citation of a subsection by number in the sources, scripts,
# tests and pages ("ttail-methods(7) 3.4", also with a section sign) names a
# subsection the page has (".Ss 3.4 Title").
. "$top_srcdir/tests/tap.sh"
page=$top_srcdir/man/ttail-methods.7

test -s "$page"; ok $? "man/ttail-methods.7 exists"
if [ -n "$MANDOC" ] && [ "$MANDOC" != no ] && command -v "$MANDOC" >/dev/null 2>&1; then
    msgs=$("$MANDOC" -Tlint -Wwarning "$page" 2>&1); rc=$?
    is "$rc:$msgs" "0:" "mandoc -Tlint -Wwarning is clean"
else
    skip "mandoc -Tlint -Wwarning is clean" "mandoc not installed"
fi

for s in NAME DESCRIPTION "1 CONVENTIONS" "2 STRUCTURE" "3 DOUBLET-LATTICE METHOD" \
         "4 T-TAIL TERMS ON THE DLM" "5 LINEARISED UVLM" "6 FLUTTER SOLVERS" \
         "7 OPEN QUESTIONS" "SEE ALSO"; do
    grep -q "^\.Sh $s\$" "$page"; ok $? "section $s"
done

# Every subsection title starts with its number N.M, N the section's.
bad=$(awk '/^\.Sh [0-9]+ / { sec = $2 }
    /^\.Ss / { split($2, a, "."); if ($2 !~ /^[0-9]+\.[0-9]+$/ || a[1] != sec) print $2 }' "$page" |
    tr '\n' ' ' | sed 's/ $//')
is "$bad" "" "every subsection is numbered N.M within its section N"
dups=$(sed -n 's/^\.Ss \([0-9][0-9.]*\) .*/\1/p' "$page" | sort | uniq -d | tr '\n' ' ' | sed 's/ $//')
is "$dups" "" "subsection numbers are unique"
for n in 1.4 1.5 2.5 3.4 3.7 3.10 4.2 4.3 4.4 4.6 5.4 5.5 5.6 6.2 6.3 6.10 7.1 7.4; do
    grep -q "^\.Ss $n " "$page"; ok $? "subsection $n"
done

# Citations in the tree; the generated embedded_lua.c repeats lua/ and
# binary files are skipped.
refs=$(cd "$top_srcdir" && grep -rIhoE 'ttail-methods\(7\),? (§ ?)?[0-9]+\.[0-9]+' \
           --exclude=embedded_lua.c src lua tests man 2>/dev/null |
       sed -E 's/.*[^0-9.]([0-9]+\.[0-9]+)$/\1/' | sort -u)
n=$(printf '%s\n' "$refs" | grep -c .)
missing=
for r in $refs; do
    grep -q "^\.Ss $r " "$page" || missing="$missing $r"
done
is "$missing" "" "every ttail-methods(7) N.M citation names a subsection ($n cited)"

tap_done
