# man/ttail-bdf.5: mandoc lint, and one CARDS subsection for every card the
# reader takes (the FIELDS table of lua/ttail/bdf.lua), and no other.
. "$top_srcdir/tests/tap.sh"
page=$top_srcdir/man/ttail-bdf.5
src=$top_srcdir/lua/ttail/bdf.lua

test -s "$page"; ok $? "man/ttail-bdf.5 exists"
if [ -n "$MANDOC" ] && [ "$MANDOC" != no ] && command -v "$MANDOC" >/dev/null 2>&1; then
    msgs=$("$MANDOC" -Tlint -Wwarning "$page" 2>&1); rc=$?
    is "$rc:$msgs" "0:" "mandoc -Tlint -Wwarning is clean"
else
    skip "mandoc -Tlint -Wwarning is clean" "mandoc not installed"
fi
code=$( (sed -n '/^local FIELDS = {$/,/^}$/p' "$src" | sed -n 's/^  \([A-Z][A-Z0-9]*\) = {.*/\1/p'
         sed -n 's/^FIELDS\.\([A-Z][A-Z0-9]*\) = .*/\1/p' "$src") | sort -u | tr '\n' ' ')
doc=$(sed -n '/^\.Sh CARDS$/,/^\.Sh /p' "$page" | sed -n 's/^\.Ss \([A-Z0-9]*\)$/\1/p' | sort -u | tr '\n' ' ')
[ "$(echo "$code" | wc -w)" -ge 30 ]; ok $? "the reader's card list is found ($(echo "$code" | wc -w) cards)"
is "$doc" "$code" "CARDS lists every card the reader takes"
tap_done
