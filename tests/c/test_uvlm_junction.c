/* The junction models of the UVLM lattice (ttail-methods(7) 5.7) on the
 * canonical T-tail and the wind-tunnel T-tail (swept fin, swept tapered
 * HTP halves), geometry only: every HTP incidence in 1 deg steps (-9..+9
 * and -6..+10), floor on and off, every junction model builds a lattice
 * whose influence coefficients and steady solution are finite; the flat
 * lattice does not move, extend closes the junction, exact leaves it open
 * with a smooth core. The flutter runs at a coarse subset of these angles
 * are in tests/uvlm/uvlm_junction.lua, the full grid in tests/bench/uvlm_junction.lua. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "uvlm/uvlm_priv.h"
#include "tap.h"

static tt_surface surf(const char *name, const double a[3], const double b[3], double c0, double c1,
                       int nspan, int nchord)
{
    tt_surface s;
    memset(&s, 0, sizeof s);
    snprintf(s.name, sizeof s.name, "%s", name);
    memcpy(s.le[0], a, sizeof s.le[0]);
    memcpy(s.le[1], b, sizeof s.le[1]);
    s.chord[0] = c0;
    s.chord[1] = c1;
    s.nspan = nspan;
    s.nchord = nchord;
    return s;
}

static void set_pivot(tt_surface *s, double x, double y, double z)
{
    s->has_pivot = 1;
    s->pivot[0] = x;
    s->pivot[1] = y;
    s->pivot[2] = z;
}

static int all_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* Lattice, AICs and steady state at every incidence from lo to hi; counts
 * the failures and keeps the first message. */
static void sweep(const char *what, const tt_surface *const *sp, int ns, double lo, double hi,
                  tt_uvlm_junction j, int floor)
{
    static const char *jname[] = { "flat", "extend", "exact" };
    int bad = 0;
    char first[600] = "";
    for (double a = lo; a <= hi + 1e-9; a += 1) {
        double inc[3];
        for (int s = 0; s < ns; s++) inc[s] = sp[s]->has_pivot ? a : 0;
        tt_uvlm_opts o;
        tt_uvlm_opts_init(&o);
        o.junction = j;
        o.floor = floor;
        o.wake = 2;
        tt_err err;
        tt_err_clear(&err);
        tt_uvlm_lattice *lat = NULL;
        tt_mat *A0 = NULL, *A0w = NULL;
        tt_uvlm_steady *st = NULL;
        int rc = tt_uvlm_lattice_build(sp, ns, inc, &o, &lat, &err);
        if (!rc) rc = tt_uvlm_aic(lat, &A0, &A0w, &err);
        if (!rc) rc = tt_uvlm_steady_solve(lat, A0, A0w, &st, &err);
        int fin = !rc && all_finite(lat->zeta, 3 * (size_t)lat->nv) &&
                  all_finite(A0->a, (size_t)A0->rows * A0->cols) &&
                  all_finite(A0w->a, (size_t)A0w->rows * A0w->cols) && all_finite(st->f, 3 * (size_t)lat->nv);
        if (!fin) {
            if (!bad) snprintf(first, sizeof first, "%+g deg: %s", a, rc ? err.msg : "non-finite number");
            bad++;
        }
        tt_uvlm_steady_free(st);
        tt_mat_free(A0);
        tt_mat_free(A0w);
        tt_uvlm_lattice_free(lat);
    }
    tap_ok(bad == 0, "%s, junction %s, floor %s: lattice, AICs and steady state finite at %g..%g deg%s%s",
           what, jname[j], floor ? "on" : "off", lo, hi, bad ? ": " : "", first);
}

/* Largest distance of the fin's top vertices from the HTP root chord's
 * vertices (canonical lattice: fin N = 4 strips, HTP root at j = 4). */
static double junction_gap(tt_uvlm_junction j, double inc_deg, tt_uvlm_lattice **keep)
{
    double a[3] = {0, 0, 0}, b[3] = {0, 0, 6}, l[3] = {0, -4, 6}, r[3] = {0, 4, 6};
    tt_surface fin = surf("fin", a, b, 2, 2, 4, 4), htp = surf("htp", l, r, 2, 2, 8, 4);
    set_pivot(&htp, 0.5, 0, 6);
    const tt_surface *sp[] = { &fin, &htp };
    double inc[2] = { 0, inc_deg };
    tt_uvlm_opts o;
    tt_uvlm_opts_init(&o);
    o.junction = j;
    tt_err err;
    tt_uvlm_lattice *lat = NULL;
    if (tt_uvlm_lattice_build(sp, 2, inc, &o, &lat, &err)) return NAN;
    double gap = 0;
    for (int i = 0; i <= 4; i++) {
        const double *f = lat->zeta + 3 * (lat->s[0].v0 + i * 5 + 4), *h = lat->zeta + 3 * (lat->s[1].v0 + i * 9 + 4);
        for (int k = 0; k < 3; k++) gap = fmax(gap, fabs(f[k] - h[k]));
    }
    if (keep) *keep = lat; else tt_uvlm_lattice_free(lat);
    return gap;
}

static void check_models(void)
{
    tt_uvlm_lattice *lat = NULL;
    double g = junction_gap(TT_UVLM_JFLAT, 6, &lat);
    tap_ok(g < 1e-12, "flat: the HTP root stays on the fin tip (gap %.3g m)", g);
    /* the onset-flow normal of the HTP turned nose up (trailing edge down)
     * tilts aft: x component sin(6 deg) */
    double n[3] = {0, 0, 1}, nb[3];
    tt_uvlm_onset_normal(lat, 1, n, nb);
    tap_near(nb[0], sin(6 * M_PI / 180), 1e-12, "flat: the onset normal turns with the incidence (%g)", nb[0]);
    tap_ok(lat->jcore == 0 && lat->wdir[0] == 1 && lat->wdir[2] == 0, "flat: wake along x, no junction core");
    tt_uvlm_lattice_free(lat);
    g = junction_gap(TT_UVLM_JEXTEND, 6, NULL);
    tap_ok(g < 1e-12, "extend: the fin tip follows the HTP root (gap %.3g m)", g);
    g = junction_gap(TT_UVLM_JEXACT, 6, &lat);
    /* the HTP root turns about x = 0.5: its trailing edge (1.5 m aft) moves
     * 2 * 1.5 sin(3 deg); the last ring vertices a quarter box further aft */
    double te = 2 * 1.5 * sin(3 * M_PI / 180);
    tap_ok(g > te && g < te * 1.625 / 1.5 + 1e-9, "exact: the fin keeps its planform, the HTP turns alone (%g m)", g);
    tap_near(lat->jcore, 0.25 * te, 1e-12, "exact: smooth core a quarter of the widest gap (%g m)", lat->jcore);
    tap_ok(tt_uvlm_pair_core(lat, 0, 1) < 0 && tt_uvlm_pair_core(lat, 1, 1) == lat->core,
           "exact: the smooth core acts between surfaces only");
    tt_uvlm_lattice_free(lat);
    g = junction_gap(TT_UVLM_JEXACT, 0, NULL);
    tap_ok(g < 1e-12, "exact at zero incidence is the extend lattice (gap %.3g m)", g);
}

/* The smooth core: finite on the segment's line, the singular kernel far away. */
static void check_core(void)
{
    double q[4][3] = { {0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0} };
    double on[3] = {0, 0.5, 0}, far[3] = {0.5, 0.5, 3};
    double u[3] = {0, 0, 0}, v[3] = {0, 0, 0};
    tt_uvlm_polygon_vel((const double (*)[3])q, 4, on, -0.1, 0, u);
    tap_ok(isfinite(u[0]) && isfinite(u[1]) && isfinite(u[2]), "smooth core: finite on a segment");
    memset(u, 0, sizeof u);
    tt_uvlm_polygon_vel((const double (*)[3])q, 4, far, -1e-3, 0, u);
    tt_uvlm_polygon_vel((const double (*)[3])q, 4, far, 1e-9, 0, v);
    tap_near(u[2], v[2], 1e-6 * fabs(v[2]) + 1e-15, "smooth core: the singular kernel far from the segments");
}

int main(void)
{
    check_models();
    check_core();
    /* canonical T-tail, a coarse mesh of the same planform */
    double f0[3] = {0, 0, 0}, f1[3] = {0, 0, 6}, hl[3] = {0, -4, 6}, hr[3] = {0, 4, 6};
    tt_surface fin = surf("fin", f0, f1, 2, 2, 6, 4), htp = surf("htp", hl, hr, 2, 2, 12, 4);
    set_pivot(&htp, 0.5, 0, 6);
    const tt_surface *can[] = { &fin, &htp };
    /* wind-tunnel T-tail (cases/windtunnel_ttail.lua's planform) */
    double rad = M_PI / 180, h = 0.497, c = 0.425, tipx = h * tan(33.1 * rad);
    double tip = c * 0.276, half = 5.4 * (c + tip) / 4, xtip = tipx + half * tan(36.5 * rad);
    double w0[3] = {0, 0, 0}, w1[3] = {tipx, 0, h}, wl[3] = {xtip, -half, h}, wr[3] = {xtip, half, h};
    tt_surface wfin = surf("fin", w0, w1, c, c, 6, 6);
    tt_surface left = surf("htp_left", wl, w1, tip, c, 5, 5), right = surf("htp_right", w1, wr, c, tip, 5, 5);
    set_pivot(&left, tipx + 0.25 * c, 0, h);
    set_pivot(&right, tipx + 0.25 * c, 0, h);
    const tt_surface *wt[] = { &wfin, &left, &right };
    for (int j = TT_UVLM_JFLAT; j <= TT_UVLM_JEXACT; j++)
        for (int floor = 0; floor < 2; floor++) {
            sweep("canonical", can, 2, -9, 9, (tt_uvlm_junction)j, floor);
            sweep("wind tunnel", wt, 3, -6, 10, (tt_uvlm_junction)j, floor);
        }
    return tap_done();
}
