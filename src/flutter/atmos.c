/* The International Standard Atmosphere: piecewise-linear temperature in
 * geopotential altitude, hydrostatic pressure. */
#include <math.h>
#include "flutter.h"

#define ISA_G0 9.80665
#define ISA_R 287.05287
#define ISA_GAMMA 1.4

int tt_isa_eval(double h, tt_isa *out, tt_err *err)
{
    /* layer bases [m] and lapse rates [K/m] (ICAO Doc 7488) */
    static const double base[] = { 0, 11000, 20000, 32000, 47000, 51000, 71000, 84852 };
    static const double lapse[] = { -0.0065, 0, 0.001, 0.0028, 0, -0.0028, -0.002 };
    if (!(h >= -5000 && h <= base[7]))
        return TT_ERR(err, TT_EINVAL, "altitude %g m outside -5000 .. %g m", h, base[7]);
    double T = 288.15, p = 101325.0;
    int l = 0;
    for (; l < 6 && h > base[l + 1]; l++) {
        double dh = base[l + 1] - base[l];
        double T1 = T + lapse[l] * dh;
        p = lapse[l] == 0 ? p * exp(-ISA_G0 * dh / (ISA_R * T))
                          : p * pow(T1 / T, -ISA_G0 / (ISA_R * lapse[l]));
        T = T1;
    }
    double dh = h - base[l];
    double T1 = T + lapse[l] * dh;
    p = lapse[l] == 0 ? p * exp(-ISA_G0 * dh / (ISA_R * T))
                      : p * pow(T1 / T, -ISA_G0 / (ISA_R * lapse[l]));
    out->T = T1;
    out->p = p;
    out->rho = p / (ISA_R * T1);
    out->a = sqrt(ISA_GAMMA * ISA_R * T1);
    return TT_OK;
}
