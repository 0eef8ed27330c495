# The man page: mandoc lint, and agreement of its COMMANDS section with the
# REPL's command table and the REPL's help output.
. "$top_srcdir/tests/tap.sh"
T=${TTAIL:-./ttail}
page=$top_builddir/man/ttail.1
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ttail-man.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

test -s "$page"; ok $? "man/ttail.1 is built"
if [ -n "$MANDOC" ] && [ "$MANDOC" != no ] && command -v "$MANDOC" >/dev/null 2>&1; then
    msgs=$("$MANDOC" -Tlint -Wwarning "$page" 2>&1); rc=$?
    is "$rc:$msgs" "0:" "mandoc -Tlint -Wwarning is clean"
    "$MANDOC" -Tascii "$page" > "$tmp/page.txt" 2>&1; ok $? "mandoc renders the page"
else
    skip "mandoc -Tlint -Wwarning is clean" "mandoc not installed"
    skip "mandoc renders the page" "mandoc not installed"
fi

for s in NAME SYNOPSIS DESCRIPTION OPTIONS "THE REPL" COMMANDS ENVIRONMENT FILES "EXIT STATUS" EXAMPLES; do
    grep -q "^\.Sh $s\$" "$page"; ok $? "section $s"
done
for v in TTAIL_PATH GNUPLOT HOME; do
    grep -q "^\.It Ev $v\$" "$page"; ok $? "ENVIRONMENT documents $v"
done
for o in e i v h; do
    grep -q "^\.It Fl $o\\b" "$page"; ok $? "OPTIONS documents -$o"
done

# The same page regenerated from the table now: fails when the built page is stale.
"$T" "$top_srcdir/man/mkman.lua" "$top_srcdir/man/ttail.1.in" > "$tmp/fresh.1"
cmp -s "$tmp/fresh.1" "$page"; ok $? "man page is current with the command table"

"$T" -e 'local C = require("ttail.commands")
  for _, c in ipairs(C.list) do print(c.name .. "\t" .. C.synopsis(c)) end' > "$tmp/table"
n=$(wc -l < "$tmp/table")
[ "$n" -ge 9 ]; ok $? "the command table has the commands ($n)"
help=$(echo help | "$T" -i 2>&1)
man_items=$(sed -n '/^\.Sh COMMANDS$/,/^\.Sh /p' "$page" | grep -c '^\.It Ic ')
is "$man_items" "$n" "COMMANDS lists as many commands as the table"
help_items=$(printf '%s\n' "$help" | grep -o '  [a-z][^ ]*' | grep -c .)
help_lines=$(printf '%s\n' "$help" | wc -l)
help_wide=$(printf '%s\n' "$help" | awk '{ if (length($0) > w) w = length($0) } END { print w + 0 }')
[ "$help_items" -ge "$n" ] && [ "$help_lines" -le 23 ] && [ "$help_wide" -le 80 ]
ok $? "REPL help lists the $n commands in $help_lines lines of at most $help_wide columns (an 80x24 screen)"
missing=
while IFS="$(printf '\t')" read -r name syn; do
    sed -n '/^\.Sh COMMANDS$/,/^\.Sh /p' "$page" | grep -q "^\.It Ic $name\\b" || missing="$missing man:$name"
    printf '%s\n' "$help" | sed 's/$/ /' | grep -qF "  $syn " || missing="$missing help:$name"
    echo "help $name" | "$T" -i 2>&1 | head -n 1 | grep -qxF "$syn" || missing="$missing help-$name"
done < "$tmp/table"
is "$missing" "" "every command is in the man page, in help, and in help CMD"
for w in floor quadratic chordwise method solver; do
    def=$("$T" -e "local v = ttail.options.$w; io.write(type(v) == 'boolean' and (v and 'on' or 'off') or v)")
    sed -n "/^\.It Ic $w /,/^\.It /p" "$page" | grep -q "^\.Cm $def \.\$"; ok $? "man page gives the default of $w ($def)"
done

tap_done
