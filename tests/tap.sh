# A small TAP producer for shell tests: . "$top_srcdir/tests/tap.sh", then
# ok/is/like/skip, and tap_done at the end (prints the plan, sets the
# exit status).
tap_n=0
tap_failed=0

# ok STATUS NAME: passes when STATUS is 0 (e.g. ok $? "name").
ok() {
    tap_n=$((tap_n + 1))
    if [ "$1" -eq 0 ]; then
        echo "ok $tap_n - $2"
    else
        echo "not ok $tap_n - $2"
        tap_failed=$((tap_failed + 1))
    fi
}

# is GOT WANT NAME: string equality, with a diagnostic.
is() {
    if [ "$1" = "$2" ]; then ok 0 "$3"; else
        ok 1 "$3"
        printf '%s\n' "got:  $1" "want: $2" | sed 's/^/# /'
    fi
}

# like GOT GREP-PATTERN NAME: GOT contains a line matching the pattern.
like() {
    if printf '%s\n' "$1" | grep -q -e "$2"; then ok 0 "$3"; else
        ok 1 "$3"
        printf '%s\n' "got: $1" "want a line matching: $2" | sed 's/^/# /'
    fi
}

skip() {
    tap_n=$((tap_n + 1))
    echo "ok $tap_n - $1 # SKIP $2"
}

tap_done() {
    echo "1..$tap_n"
    [ "$tap_failed" -eq 0 ]
    exit $?
}
