# The layering of src/: only the bindings (src/lua) and the program
# (src/app) may include the Lua, readline or curses headers; every engine
# area is plain C over LAPACK. The build enforces this too (the engine is
# compiled without those include paths); this test names the offender.
# Engine files include other areas only through their public headers.
. "$top_srcdir/tests/tap.sh"
src=$top_srcdir/src
areas="core structure aero tterms flutter uvlm analysis io"
for a in $areas; do
    test -d "$src/$a"; ok $? "src/$a exists"
    bad=$(grep -lE '#include *[<"](lua|lauxlib|lualib|readline/|curses|ncurses)' "$src/$a"/*.[ch] 2>/dev/null)
    is "$bad" "" "src/$a includes no Lua, readline or curses header"
    priv=$(grep -hoE '#include "[a-z]+/[a-z_]+_priv\.h"' "$src/$a"/*.[ch] 2>/dev/null | sort -u)
    is "$priv" "" "src/$a includes no other area's private header"
done
stray=$(find "$src" -maxdepth 1 -name '*.[ch]' | sed "s#^$src/##")
is "$stray" "" "no source file outside an area folder"
tap_done
