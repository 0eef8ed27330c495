/* The reduced frequencies a mesh and a Q table resolve, the flutter points
 * beyond them, and the speeds too low for any (ttail-methods(7) 6.11). */
#include <math.h>
#include "flutter_priv.h"

double tt_flutter_mesh_kmax(double box_chord, double bref, double bpw)
{
    if (!(box_chord > 0) || !(bpw > 0)) return INFINITY;
    return 2 * M_PI * bref / (bpw * box_chord);
}

double tt_flutter_resolved_speed(double omega, double bref, double kmax)
{
    return isfinite(kmax) && kmax > 0 ? omega * bref / kmax : 0;
}

void tt_flutter_result_resolve(tt_flutter_result *r, double kmesh, double ktable)
{
    r->kmesh = kmesh;
    r->ktable = ktable;
    for (int i = 0; i < r->npoints; i++) {
        tt_flutter_point *p = &r->points[i];
        p->unresolved = 0;
        if (p->kind != TT_POINT_FLUTTER) continue;
        /* a hair of relative slack: a point refined onto the limit itself */
        if (p->k > kmesh * (1 + TT_FLUTTER_SLACK)) p->unresolved |= TT_UNRESOLVED_MESH;
        if (p->k > ktable * (1 + TT_FLUTTER_SLACK)) p->unresolved |= TT_UNRESOLVED_TABLE;
    }
}

int tt_flutter_check_low_speed(const double *omega, int n, double bref, double V0, double kmax,
                               tt_err *err)
{
    int top = -1;
    for (int i = 0; i < n; i++)
        if (top < 0 || omega[i] > omega[top]) top = i;
    if (top < 0 || !(kmax > 0)) return TT_OK;
    double Vmin = tt_flutter_resolved_speed(omega[top], bref, kmax);
    if (V0 >= Vmin) return TT_OK;
    double f = omega[top] / (2 * M_PI);
    return TT_ERR(err, TT_EINVAL,
                  "speed %g m/s is too low: mode %d (%.4g Hz) would be at k = %.3g (wavelength "
                  "V/f = %.2g m), beyond k = %g where the steady state and the wake mean nothing; "
                  "these modes need V >= %.3g m/s (ttail-methods(7) 6.11)",
                  V0, top + 1, f, omega[top] * bref / V0, V0 / f, kmax, Vmin);
}
