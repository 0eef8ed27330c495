/* Theodorsen's lift-deficiency function from the Bessel functions of libm. */
#include <math.h>
#include "flutter.h"

double complex tt_theodorsen(double k)
{
    if (k <= 0) return 1.0;
    if (isinf(k)) return 0.5;   /* the limit; the Bessel functions give 0/0 there */
    /* H_n^(2) = J_n - i Y_n */
    double complex h1 = j1(k) - I * y1(k);
    double complex h0 = j0(k) - I * y0(k);
    return h1 / (h1 + I * h0);
}
