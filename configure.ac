AC_PREREQ([2.69])
AC_INIT([ttail], [0.1.0], [], [ttail])
AC_CONFIG_SRCDIR([src/app/main.c])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_HEADERS([config.h])
AM_INIT_AUTOMAKE([foreign subdir-objects -Wall -Werror parallel-tests])
AC_PROG_CC
AM_PROG_AR
AC_PROG_RANLIB
AC_PROG_AWK
AC_REQUIRE_AUX_FILE([tap-driver.sh])
PKG_PROG_PKG_CONFIG

dnl Lua 5.4: the .pc name differs between distributions.
PKG_CHECK_MODULES([LUA], [lua5.4], [],
  [PKG_CHECK_MODULES([LUA], [lua-5.4], [],
    [PKG_CHECK_MODULES([LUA], [lua54], [],
      [PKG_CHECK_MODULES([LUA], [lua >= 5.4])])])])
save_CPPFLAGS=$CPPFLAGS
CPPFLAGS="$CPPFLAGS $LUA_CFLAGS"
AC_MSG_CHECKING([that lua.h is 5.4 or newer])
AC_COMPILE_IFELSE([AC_LANG_PROGRAM([[#include <lua.h>
#if LUA_VERSION_NUM < 504
#error Lua 5.4 required
#endif]], [])], [AC_MSG_RESULT([yes])],
  [AC_MSG_RESULT([no]); AC_MSG_ERROR([lua.h is older than 5.4])])
CPPFLAGS=$save_CPPFLAGS

dnl LAPACK and BLAS: prefer OpenBLAS, check the symbols we call.
PKG_CHECK_MODULES([OPENBLAS], [openblas], [have_openblas=yes], [have_openblas=no])
PKG_CHECK_MODULES([LAPACK], [lapack], [],
  [AC_SEARCH_LIBS([dgeev_], [lapack openblas flexiblas], [LAPACK_LIBS="$ac_cv_search_dgeev_"],
     [AC_MSG_ERROR([no LAPACK providing dgeev_ found])])])
PKG_CHECK_MODULES([BLAS], [blas], [], [BLAS_LIBS=""])
LAPACK_LIBS="$LAPACK_LIBS $BLAS_LIBS"
AS_IF([test "x$have_openblas" = xyes], [LAPACK_LIBS="$LAPACK_LIBS $OPENBLAS_LIBS"
  AC_DEFINE([HAVE_OPENBLAS], [1], [OpenBLAS is linked])])
save_LIBS=$LIBS
LIBS="$LAPACK_LIBS $LIBS"
AC_CHECK_FUNCS([dgeev_ zgeev_ zggev_ dsygvx_ zgesv_ dgemm_ zgemm_], [],
  [AC_MSG_ERROR([LAPACK/BLAS lacks $ac_func])])
LIBS=$save_LIBS

dnl readline is optional: plain fgets prompt without it.
AC_ARG_WITH([readline], [AS_HELP_STRING([--without-readline], [plain prompt, no line editing])],
  [], [with_readline=yes])
AS_IF([test "x$with_readline" != xno], [
  PKG_CHECK_MODULES([READLINE], [readline], [have_readline=yes],
    [AC_SEARCH_LIBS([readline], [readline edit], [have_readline=yes; READLINE_LIBS="$ac_cv_search_readline"],
       [have_readline=no])])
  AS_IF([test "x$have_readline" = xyes],
    [AC_DEFINE([HAVE_READLINE], [1], [GNU readline is available])],
    [AC_MSG_WARN([readline not found; using a plain prompt])])])

PKG_CHECK_MODULES([CURSES], [ncursesw], [AC_DEFINE([HAVE_CURSES], [1], [ncursesw is available])],
  [AC_MSG_ERROR([ncursesw is required])])

AC_OPENMP
AC_SEARCH_LIBS([cos], [m])

AC_PATH_PROG([GNUPLOT], [gnuplot], [gnuplot])
AC_DEFINE_UNQUOTED([GNUPLOT_PROG], ["$GNUPLOT"], [gnuplot found at configure time])
AC_PATH_PROG([MANDOC], [mandoc], [no])
AC_PATH_PROG([TMUX], [tmux], [no])

AC_ARG_ENABLE([sanitizers], [AS_HELP_STRING([--enable-sanitizers], [build with AddressSanitizer and UBSan])],
  [], [enable_sanitizers=no])
AS_IF([test "x$enable_sanitizers" = xyes],
  [SAN_CFLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"])
AC_SUBST([SAN_CFLAGS])

dnl Optional: clang with libFuzzer, only for make fuzz-f06 (mk/fuzz.am).
AC_CHECK_PROGS([FUZZ_CLANG], [clang clang-14])
FUZZ_CC=
AS_IF([test -n "$FUZZ_CLANG"], [
  AC_MSG_CHECKING([whether $FUZZ_CLANG links -fsanitize=fuzzer,address])
  echo 'int LLVMFuzzerTestOneInput(const char *d, unsigned long n) { (void)d; (void)n; return 0; }' > conftest-fuzz.c
  AS_IF([$FUZZ_CLANG -fsanitize=fuzzer,address conftest-fuzz.c -o conftest-fuzz >&AS_MESSAGE_LOG_FD 2>&1],
    [FUZZ_CC=$FUZZ_CLANG; AC_MSG_RESULT([yes])], [AC_MSG_RESULT([no])])
  rm -f conftest-fuzz.c conftest-fuzz])
AC_SUBST([FUZZ_CC])

AC_CONFIG_FILES([Makefile])
AC_OUTPUT
