/* Theodorsen's lift-deficiency function from the Bessel functions of libm. */
#include <math.h>
#include "flutter.h"

/* Below this k, 1 - C(k) is under 1e-99: C = 1 to the last digit, and
 * K1(k) ~ 1/k would overflow for a denormal k. */
static const double TT_THEODORSEN_K0 = 1e-100;

double complex tt_theodorsen(double k)
{
    if (k <= TT_THEODORSEN_K0) return 1.0;
    if (isinf(k)) return 0.5;   /* the limit; the Bessel functions give 0/0 there */
    /* H_n^(2) = J_n - i Y_n */
    double complex h1 = j1(k) - I * y1(k);
    double complex h0 = j0(k) - I * y0(k);
    return h1 / (h1 + I * h0);
}
