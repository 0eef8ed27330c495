/* Minimal TAP output for the UVLM C unit tests. */
#ifndef TEST_UVLM_TAP_H
#define TEST_UVLM_TAP_H
#include <math.h>
#include <stdio.h>

static int tap_n, tap_fail;
#define OK(cond, ...) do { tap_n++; if (cond) printf("ok %d - ", tap_n); \
    else { tap_fail++; printf("not ok %d - ", tap_n); } printf(__VA_ARGS__); printf("\n"); } while (0)
#define NEAR(got, want, rel, ...) do { double g_ = (got), w_ = (want); \
    OK(fabs(g_ - w_) <= (rel) * fabs(w_), __VA_ARGS__); \
    printf("#   got %.10g want %.10g (rel %.3g)\n", g_, w_, fabs(g_ - w_) / fabs(w_)); } while (0)
#define DONE() (printf("1..%d\n", tap_n), tap_fail ? 1 : 0)
#endif
