/* Crossings of zero damping: detection, classification and the one
 * refinement of the bracket, used by the p-k, K and UVLM sweeps. */
#include <math.h>
#include "flutter.h"

/* False-position steps before the bracket is given up as closed enough. */
#define REFINE_MAXIT 100

/* A root whose imaginary part is below this fraction of its modulus is
 * real (an aperiodic mode): its damping comes from the time to halve,
 * 2 Re(p) b / (V ln 2), not from 2 Re/Im, which would blow up on rounding. */
static const double TT_CROSS_REAL_ROOT = 1e-12;
/* A damping below this in magnitude is zero: two such values are not a
 * crossing (rounding of a neutral mode), and a refined bracket whose g
 * differ by less has converged. */
static const double TT_CROSS_G_ZERO = 1e-9;
/* A refined bracket has converged when its speeds are within vtol (times
 * this: a bracket that closed on the tolerance itself counts) and its
 * damping changes by at most this fraction of the bracket's first jump,
 * so that a jump of g between two roots (a hump, a mode switch) is not
 * taken for a crossing. */
static const double TT_CROSS_VTOL_SLACK = 1.0001;
static const double TT_CROSS_JUMP = 0.05;

double tt_flutter_root_damping(double complex p, double V, double bref)
{
    double im = fabs(cimag(p));
    if (im <= TT_CROSS_REAL_ROOT * cabs(p) || im == 0) return 2 * creal(p) * bref / (V * M_LN2);
    return 2 * creal(p) / im;
}

int tt_flutter_crosses(double ga, double gb)
{
    return isfinite(ga) && isfinite(gb) && (ga < 0) != (gb < 0)
           && fmax(fabs(ga), fabs(gb)) > TT_CROSS_G_ZERO;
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
    *converged = fabs(a.V - b.V) <= rf->vtol * fmin(a.V, b.V) * TT_CROSS_VTOL_SLACK
                 && fabs(a.g - b.g) <= TT_CROSS_JUMP * jump0 + TT_CROSS_G_ZERO;
    return TT_OK;
}
