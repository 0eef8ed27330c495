# The layout of tests/ (HACKING.md, "a test"): every test sits in the folder
# of its area; only the helpers the tests share (tap.sh, tmux.sh,
# valgrind.supp) stay at the top of tests/.
. "$top_srcdir/tests/tap.sh"
dir=$top_srcdir/tests
for a in structure aero tterms uvlm flutter io workbench paper fuzz bench c data; do
    test -d "$dir/$a"; ok $? "tests/$a exists"
done
flat=$(find "$dir" -maxdepth 1 -type f \( -name '*.lua' -o -name '*.sh' -o -name '*.c' \) \
           ! -name tap.sh ! -name tmux.sh | sed "s#^$dir/##" | sort)
is "$flat" "" "no test flat at the top of tests/ (only the shared tap.sh and tmux.sh)"
tap_done
