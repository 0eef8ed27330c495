/* Crossings of zero damping: detection, classification and the one
 * refinement of the bracket, used by the p-k, K and UVLM sweeps. */
#include <math.h>
#include "flutter.h"

/* False-position steps before the bracket is given up as closed enough. */
#define REFINE_MAXIT 100

double tt_flutter_root_damping(double complex p, double V, double bref)
{
    double im = fabs(cimag(p));
    if (im <= 1e-12 * cabs(p) || im == 0) return 2 * creal(p) * bref / (V * M_LN2);
    return 2 * creal(p) / im;
}

int tt_flutter_crosses(double ga, double gb)
{
    return isfinite(ga) && isfinite(gb) && (ga < 0) != (gb < 0) && fmax(fabs(ga), fabs(gb)) > 1e-9;
}

int tt_flutter_is_divergence(double complex p, double omega0)
{
    return fabs(cimag(p)) < TT_FLUTTER_DIVERGENCE_RATIO * omega0;
}

static int closed(const tt_flutter_end *a, const tt_flutter_end *b, double vtol)
{
    return fabs(a->V - b->V) <= vtol * fmin(a->V, b->V);
}

int tt_flutter_refine_root(const tt_flutter_refine *rf, tt_flutter_end a, tt_flutter_end b,
                           double *x, int *converged, tt_err *err)
{
    double fa = a.g, fb = b.g;          /* Illinois-weighted values */
    double jump0 = fabs(a.g - b.g);
    int side = 0, rc;
    for (int it = 0; it < REFINE_MAXIT && !closed(&a, &b, rf->vtol); it++) {
        tt_flutter_end m;
        m.x = b.x - fb * (b.x - a.x) / (fb - fa);
        if (!((m.x - a.x) * (m.x - b.x) < 0)) m.x = 0.5 * (a.x + b.x);
        if ((rc = rf->solve(rf->ctx, m.x, (m.x - a.x) / (b.x - a.x), &m.g, &m.V, err))) return rc;
        if (!isfinite(m.g)) break;
        if ((m.g < 0) == (a.g < 0)) {
            rf->keep(rf->ctx, 0);
            a = m; fa = m.g;
            if (side == -1) fb *= 0.5;
            side = -1;
        } else {
            rf->keep(rf->ctx, 1);
            b = m; fb = m.g;
            if (side == 1) fa *= 0.5;
            side = 1;
        }
        if (m.g == 0) { a = b = m; break; }
    }
    double xs = a.x == b.x ? a.x : a.x - a.g * (b.x - a.x) / (b.g - a.g);
    double t = a.x == b.x ? 0 : (xs - a.x) / (b.x - a.x), g, V;
    if ((rc = rf->solve(rf->ctx, xs, t, &g, &V, err))) return rc;
    *x = xs;
    /* the 1.0001 admits a bracket that closed on the tolerance itself */
    *converged = fabs(a.V - b.V) <= rf->vtol * fmin(a.V, b.V) * 1.0001
                 && fabs(a.g - b.g) <= 0.05 * jump0 + 1e-9;
    return TT_OK;
}
