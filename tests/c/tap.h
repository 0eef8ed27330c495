/* A tiny TAP producer for the C unit tests (header only):
 *   tap_ok(cond, fmt, ...)               one test point
 *   tap_near(got, want, tol, fmt, ...)   |got - want| <= tol * max(|want|, 1)
 *   tap_skip(why, fmt, ...)              a skipped point
 *   return tap_done();                   plan line and exit status
 * Diagnostics go to stdout as "# " lines, which the TAP driver shows in the
 * log. */
#ifndef TT_TAP_H
#define TT_TAP_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static int tap_count, tap_failed;

static inline void tap_vreport(int pass, const char *directive, const char *fmt, va_list ap)
{
    tap_count++;
    printf("%s %d - ", pass ? "ok" : "not ok", tap_count);
    vprintf(fmt, ap);
    if (directive) printf(" # %s", directive);
    putchar('\n');
    if (!pass) tap_failed++;
    fflush(stdout);
}

static inline int tap_ok(int cond, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static inline int tap_ok(int cond, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    tap_vreport(cond, NULL, fmt, ap);
    va_end(ap);
    return cond;
}

/* Relative tolerance with a floor of 1 on the scale, so values near zero are
 * compared absolutely. */
static inline int tap_near(double got, double want, double tol, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static inline int tap_near(double got, double want, double tol, const char *fmt, ...)
{
    double scale = fabs(want) > 1 ? fabs(want) : 1;
    int pass = fabs(got - want) <= tol * scale;   /* false for NaN */
    va_list ap;
    va_start(ap, fmt);
    tap_vreport(pass, NULL, fmt, ap);
    va_end(ap);
    if (!pass) printf("# got %.17g, want %.17g (tolerance %.3g)\n", got, want, tol);
    return pass;
}

static inline void tap_skip(const char *why, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static inline void tap_skip(const char *why, const char *fmt, ...)
{
    char d[256];
    snprintf(d, sizeof d, "SKIP %s", why);
    va_list ap;
    va_start(ap, fmt);
    tap_vreport(1, d, fmt, ap);
    va_end(ap);
}

static inline void tap_diag(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static inline void tap_diag(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("# ", stdout);
    vprintf(fmt, ap);
    putchar('\n');
    va_end(ap);
}

static inline int tap_done(void)
{
    printf("1..%d\n", tap_count);
    fflush(stdout);
    return tap_failed ? 1 : 0;
}

#endif
