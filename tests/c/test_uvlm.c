/* UVLM core on surfaces and modes filled directly in C: steady lift slope,
 * Wagner indicial lift, equivalence of the z-domain Newton roots with the
 * dense generalised eigenvalues of the discrete-time state space, typical
 * section flutter, the fin-HTP junction, bad input. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/biot.h"
#include "flutter/flutter.h"
#include "uvlm/uvlm_priv.h"
#include "tap.h"

/* NEAR is relative to |want| with no floor (tap_near floors the scale at 1). */
#define OK(cond, ...) tap_ok((cond), __VA_ARGS__)
#define NEAR(got, want, rel, ...) do { double g_ = (got), w_ = (want); \
    OK(fabs(g_ - w_) <= (rel) * fabs(w_), __VA_ARGS__); \
    tap_diag("  got %.10g want %.10g (rel %.3g)", g_, w_, fabs(g_ - w_) / fabs(w_)); } while (0)

static tt_surface wing(const char *name, double y0, double y1, double z, double c, int nspan, int nchord)
{
    tt_surface s;
    memset(&s, 0, sizeof s);
    snprintf(s.name, sizeof s.name, "%s", name);
    s.le[0][1] = y0;
    s.le[1][1] = y1;
    s.le[0][2] = s.le[1][2] = z;
    s.chord[0] = s.chord[1] = c;
    s.nspan = nspan;
    s.nchord = nchord;
    return s;
}

/* Jones' approximation of Wagner's function, s in semichords. */
static double wagner(double s) { return 1 - 0.165 * exp(-0.0455 * s) - 0.335 * exp(-0.3 * s); }

/* Typical section (Hodges & Pierce: a = -1/5, e = -1/10, mu = 20, r2 = 6/25,
 * sigma = 2/5) spread uniformly over a wing of span L and semichord b:
 * two mass-normalised modes of plunge h (down) and pitch (nose up) about the EA. */
static tt_uvlm_modal *section_modes(const tt_uvlm_lattice *lat, double b, double L, double rho,
                                    double wth, double xle)
{
    double a = -0.2, xth = 0.1, mu = 20, r2 = 6.0 / 25, sig = 0.4;
    double m = mu * M_PI * rho * b * b * L;
    double M11 = m, M12 = m * b * xth, M22 = m * b * b * r2;
    double K11 = m * sig * sig * wth * wth, K22 = M22 * wth * wth;
    /* det(K - w M) = 0 */
    double A = M11 * M22 - M12 * M12, B = -(K11 * M22 + K22 * M11), C = K11 * K22;
    double w[2] = {(-B - sqrt(B * B - 4 * A * C)) / (2 * A), (-B + sqrt(B * B - 4 * A * C)) / (2 * A)};
    tt_uvlm_modal *md = tt_uvlm_modal_alloc(2, lat->nv, 0);
    double xea = xle + b * (1 + a);
    for (int j = 0; j < 2; j++) {
        /* (K - w M) phi = 0: phi = (-(K12 - w M12), K11 - w M11) */
        double ph = w[j] * M12, pt = K11 - w[j] * M11;
        double nm = sqrt(ph * ph * M11 + 2 * ph * pt * M12 + pt * pt * M22);
        ph /= nm;
        pt /= nm;
        md->omega[j] = sqrt(w[j]);
        for (int v = 0; v < lat->nv; v++) md->u[3 * (j * lat->nv + v) + 2] = -ph - (lat->zeta[3 * v] - xea) * pt;
    }
    return md;
}

/* Steady lift slope and induced drag of a rectangular wing of aspect ratio 8. */
static void check_lift_slope(void)
{
    tt_err err;
    tt_uvlm_opts o;
    tt_uvlm_lattice *lat;
    tt_mat *A0, *A0w;
    tt_uvlm_steady *st;
    tt_surface w8 = wing("wing", -4, 4, 0, 1, 24, 6);
    const tt_surface *ws[] = {&w8};
    tt_uvlm_opts_init(&o);
    o.aoa = 1.0;
    o.wake = 200;
    tt_err_clear(&err);
    int rc = tt_uvlm_lattice_build(ws, 1, NULL, &o, &lat, &err);
    OK(rc == 0, "lattice of a rectangular wing");
    rc = tt_uvlm_aic(lat, &A0, &A0w, &err) || tt_uvlm_steady_solve(lat, A0, A0w, &st, &err);
    OK(rc == 0, "steady solve");
    double CL = (st->force[2] * cos(M_PI / 180) - st->force[0] * sin(M_PI / 180)) / (0.5 * 8.0) / (M_PI / 180);
    /* horseshoe VLM on the same mesh (validation/reference/vlm_rectangular_wing_CLalpha_computed.csv) */
    NEAR(CL, 4.69916, 0.005, "lift slope of an AR 8 wing, 6 x 24 boxes");
    double D = st->force[0] * cos(M_PI / 180) + st->force[2] * sin(M_PI / 180);
    OK(D > 0 && D < st->force[2] * st->force[2] / (0.5 * M_PI * 64) * 1.2, "induced drag positive, near elliptic (%g)", D);
    tt_uvlm_steady_free(st);
    tt_mat_free(A0);
    tt_mat_free(A0w);
    tt_uvlm_lattice_free(lat);
}

/* Wagner: step in angle of attack on a wing of aspect ratio 200. */
static void check_wagner(void)
{
    tt_err err;
    tt_uvlm_opts o;
    tt_uvlm_lattice *lat;
    int rc;
    tt_mat *A0, *A0w;
    int M = 16, N = 41;
    tt_surface wb = wing("wide", -100, 100, 0, 1, N, M);
    const tt_surface *wp[] = {&wb};
    tt_uvlm_opts_init(&o);
    o.wake = 12;
    rc = tt_uvlm_lattice_build(wp, 1, NULL, &o, &lat, &err) || tt_uvlm_aic(lat, &A0, &A0w, &err);
    OK(rc == 0, "Wagner lattice");
    double *wn = malloc(sizeof(double) * lat->K), alpha = 0.01, dir[3] = {0, 0, 1}, F[128];
    int rings[16];
    for (int i = 0; i < lat->K; i++) {
        double c[3], n[3];
        tt_uvlm_ring_geom(lat, lat->zeta, i, c, n, NULL);
        wn[i] = alpha * n[2];
    }
    for (int i = 0; i < M; i++) rings[i] = i * N + N / 2;
    rc = tt_uvlm_march_step(lat, A0, A0w, wn, 2, 96, dir, rings, M, F, &err);
    OK(rc == 0, "march");
    double dy = 200.0 / N, Lss = M_PI * alpha * dy;
    for (int chords = 2; chords <= 6; chords += 2) {
        int step = chords * M - 1;
        NEAR(F[step] / Lss, wagner(2.0 * chords), 0.02, "Wagner lift after %d chords", chords);
    }
    free(wn);
    tt_mat_free(A0);
    tt_mat_free(A0w);
    tt_uvlm_lattice_free(lat);
}

/* Typical-section modes on a small wing: z-domain Newton roots against
 * the dense generalised eigenvalues of E x(n+1) = A x(n). */
static void check_dense_eigenvalues(void)
{
    tt_err err;
    tt_uvlm_opts o;
    tt_uvlm_lattice *lat;
    int rc;
    double b = 1, L = 6, rho = 1, V = 15;
    tt_surface ww = wing("wing", -L / 2, L / 2, 0, 2 * b, 4, 4);
    const tt_surface *wp[] = {&ww};
    tt_uvlm_opts_init(&o);
    o.convection = TT_UVLM_DISCRETE;
    o.wake = 4;
    o.aoa = 3;   /* loaded: exercises every steady-load term */
    rc = tt_uvlm_lattice_build(wp, 1, NULL, &o, &lat, &err);
    tt_uvlm_modal *md = section_modes(lat, b, L, rho, 10.0, 0.0);
    tt_uvlm_sys *S = NULL;
    rc = rc || tt_uvlm_linearise(lat, md, &o, &S, &err);
    OK(rc == 0, "linearised small wing (%s)", err.msg);
    tt_mat *E, *A;
    rc = tt_uvlm_statespace(S, V, rho, &E, &A, &err);
    int ns = tt_uvlm_ss_size(S);
    tt_cmat *Ec = tt_cmat_alloc(ns, ns), *Ac = tt_cmat_alloc(ns, ns);
    for (int q = 0; q < ns * ns; q++) { Ec->a[q] = E->a[q]; Ac->a[q] = A->a[q]; }
    double complex *al = malloc(sizeof *al * ns), *be = malloc(sizeof *be * ns);
    rc = rc || tt_linalg_cggev(Ac, Ec, al, be, NULL, &err);
    OK(rc == 0, "dense eigenvalues of %d states", ns);
    double dt = lat->dxw / V;
    for (int j = 0; j < 2; j++) {
        double complex p = I * md->omega[j];
        rc = tt_uvlm_root(S, V, rho, &p, &err);
        double best = INFINITY;
        for (int q = 0; q < ns; q++) {
            if (cabs(be[q]) == 0) continue;
            double complex pz = clog(al[q] / be[q]) / dt;
            if (cabs(pz - p) < best) best = cabs(pz - p);
        }
        OK(rc == 0 && best < 1e-8 * cabs(p), "mode %d: Newton root %.10g%+.10gi matches dense eigenvalue (diff %.2g)",
           j + 1, creal(p), cimag(p), best / cabs(p));
    }
    free(al);
    free(be);
    tt_cmat_free(Ec);
    tt_cmat_free(Ac);
    tt_mat_free(E);
    tt_mat_free(A);
    tt_uvlm_sys_free(S);
    tt_uvlm_modal_free(md);
    tt_uvlm_lattice_free(lat);
}

/* Typical-section flutter on a wing of aspect ratio 40 (3-D: a few per
 * cent from the 2-D U_F = 2.1839 b w_theta, w_F = 0.6490 w_theta), with 16
 * chordwise boxes. */
static void check_section_flutter(void)
{
    tt_err err;
    tt_uvlm_opts o;
    tt_uvlm_lattice *lat;
    int rc;
    double b = 1, L = 80, rho = 1, wth = 10;
    tt_surface ww = wing("wing", -L / 2, L / 2, 0, 2 * b, 20, 16);
    const tt_surface *wp[] = {&ww};
    tt_uvlm_opts_init(&o);
    rc = tt_uvlm_lattice_build(wp, 1, NULL, &o, &lat, &err);
    tt_uvlm_modal *md = section_modes(lat, b, L, rho, wth, 0.0);
    tt_uvlm_sys *S = NULL;
    rc = rc || tt_uvlm_linearise(lat, md, &o, &S, &err);
    double Vs[] = {10, 15, 20, 25, 30};
    tt_flutter_result *sw = NULL;
    rc = rc || tt_uvlm_flutter(S, Vs, 5, rho, b, 1e-7, &sw, &err);
    OK(rc == 0 && sw->npoints > 0, "typical section flutters (%s)", rc ? err.msg : "");
    if (sw && sw->npoints) {
        NEAR(sw->points[0].speed / (b * wth), 2.1839, 0.06, "flutter speed near the 2-D value");
        NEAR(sw->points[0].frequency * 2 * M_PI / wth, 0.6490, 0.05, "flutter frequency near the 2-D value");
    }
    tt_flutter_result_free(sw);
    tt_uvlm_sys_free(S);
    tt_uvlm_modal_free(md);
    tt_uvlm_lattice_free(lat);
}

/* Theodorsen's generalised forces per unit span of a flat plate (b = 1,
 * rho = V = 1) in plunge h (down, z = -h) and pitch (nose up) about a
 * semichords aft of mid-chord, Q[i][j] = the force on mode i of mode j:
 * -L for plunge, the moment about the axis for pitch (s = i k). */
static void theodorsen_forces(double k, double a, double complex Q[2][2])
{
    double complex s = I * k, C = tt_theodorsen(k);
    for (int j = 0; j < 2; j++) {
        double h = j == 0, al = j == 1;
        double complex w34 = s * h + al + (0.5 - a) * s * al;
        double complex L = M_PI * (s * s * h + s * al - a * s * s * al) + 2 * M_PI * C * w34;
        double complex Mo = M_PI * (a * s * s * h - (0.5 - a) * s * al - (1.0 / 8 + a * a) * s * s * al) +
                            2 * M_PI * (a + 0.5) * C * w34;
        Q[0][j] = -L;
        Q[1][j] = Mo;
    }
}

/* The same from the UVLM on a two-dimensional lattice: one strip of M boxes
 * spanning 1e5 chords (its side edges too far to matter), a wake of the
 * given chords, per unit span. */
static int lattice_section_forces(int M, double k, double a, double wake, tt_uvlm_convection conv,
                                  double complex Q[2][2])
{
    tt_err err;
    tt_uvlm_opts o;
    tt_uvlm_lattice *lat = NULL;
    tt_uvlm_sys *S = NULL;
    double span = 2e5, xea = 1 + a;
    tt_surface pl = wing("plate", -span / 2, span / 2, 0, 2, 1, M);
    const tt_surface *wp[] = {&pl};
    tt_uvlm_opts_init(&o);
    o.wake = wake;
    o.convection = conv;
    int rc = tt_uvlm_lattice_build(wp, 1, NULL, &o, &lat, &err);
    tt_uvlm_modal *md = rc ? NULL : tt_uvlm_modal_alloc(2, lat->nv, 0);
    for (int v = 0; md && v < lat->nv; v++) {
        md->u[3 * v + 2] = -1;
        md->u[3 * (lat->nv + v) + 2] = -(lat->zeta[3 * v] - xea);
    }
    tt_cmat *H = tt_cmat_alloc(2, 2);
    double complex sv = I * k, sigma = NAN;
    if (!rc && conv == TT_UVLM_DISCRETE) {
        /* the trapezoidal modal velocity of m:gaf's discrete scheme */
        double complex z = cexp(sv * lat->dxw);
        sigma = 2 / lat->dxw * (z - 1) / (z + 1);
    }
    if (md) md->omega[0] = md->omega[1] = 1;
    rc = rc || !md || tt_uvlm_linearise(lat, md, &o, &S, &err) || tt_uvlm_transfer(S, sv, sigma, H, &err);
    for (int i = 0; !rc && i < 2; i++)
        for (int j = 0; j < 2; j++) Q[i][j] = TT_AT(H, i, j) / span;
    tt_cmat_free(H);
    tt_uvlm_sys_free(S);
    tt_uvlm_modal_free(md);
    tt_uvlm_lattice_free(lat);
    return rc;
}

/* Two-dimensional flat plate in plunge and pitch about 40 % chord against
 * Theodorsen (ttail-methods(7) 5.14): the lift due to pitch and the whole
 * matrix converge at second order in the box chord, the error falling
 * about four times per halving, in both convection models. A wake of 300
 * chords leaves 2.5e-5 of the forces at k = 0.1, the error of 32 boxes:
 * there the wake is 1200 chords and the finest lattice 32 boxes. */
static void check_theodorsen_order(void)
{
    double a = -0.2, ks[2] = {0.1, 0.5};
    const char *cname[2] = {"exact", "discrete"};
    for (int c = 0; c < 2; c++)
        for (int q = 0; q < 2; q++) {
            double k = ks[q], eL[4], eQ[4];
            double complex T[2][2], Q[2][2];
            theodorsen_forces(k, a, T);
            double tn = 0;
            for (int i = 0; i < 2; i++)
                for (int j = 0; j < 2; j++) tn += cabs(T[i][j]) * cabs(T[i][j]);
            int ok = 1, last = k < 0.3 ? 2 : 3;
            for (int l = 0; l <= last; l++) {
                int M = 8 << l;
                ok = ok && lattice_section_forces(M, k, a, k < 0.3 ? 1200 : 300, c ? TT_UVLM_DISCRETE : TT_UVLM_EXACT,
                                                  Q) == 0;
                double d = 0;
                for (int i = 0; i < 2; i++)
                    for (int j = 0; j < 2; j++) d += cabs(Q[i][j] - T[i][j]) * cabs(Q[i][j] - T[i][j]);
                eL[l] = cabs(Q[0][1] - T[0][1]) / cabs(T[0][1]);
                eQ[l] = sqrt(d / tn);
                tap_diag("  %s, k = %g, %d boxes: lift due to pitch %.4f %%, |Q - Q_T| / |Q_T| %.4f %%", cname[c],
                         k, M, 100 * eL[l], 100 * eQ[l]);
            }
            OK(ok, "%s convection, k = %g: two-dimensional lattices of 8 to %d boxes", cname[c], k, 8 << last);
            double worst = INFINITY;
            for (int l = 1; l <= last; l++) worst = fmin(worst, fmin(eL[l - 1] / eL[l], eQ[l - 1] / eQ[l]));
            OK(worst > 3.5, "%s convection, k = %g: error falls at least 3.5 times per halving of the box (%.2f)",
               cname[c], k, worst);
            OK(eL[0] < (k < 0.3 ? 5e-4 : 4e-3), "%s convection, k = %g: 8 boxes, lift due to pitch within %s of Theodorsen (%.3g %%)",
               cname[c], k, k < 0.3 ? "0.05 %" : "0.4 %", 100 * eL[0]);
        }
}

/* dM/dalpha (about x0) and dL/dalpha of the steady solution at alpha by
 * central differences of +-da [deg]. */
static void steady_derivatives(const tt_surface *const *wp, double alpha, double da, double x0,
                               double *dMda, double *dLda)
{
    tt_err err;
    tt_uvlm_opts o;
    tt_uvlm_lattice *lat;
    tt_mat *A0, *A0w;
    tt_uvlm_steady *st;
    double My[2], Lz[2];
    for (int q = 0; q < 2; q++) {
        tt_uvlm_opts_init(&o);
        o.aoa = alpha + (q ? da : -da);
        o.wake = 40;
        o.junction = TT_UVLM_JEXTEND;
        int rc = tt_uvlm_lattice_build(wp, 1, NULL, &o, &lat, &err) || tt_uvlm_aic(lat, &A0, &A0w, &err) ||
                 tt_uvlm_steady_solve(lat, A0, A0w, &st, &err);
        OK(rc == 0, "steady solution at %g deg", o.aoa);
        My[q] = 0;
        for (int v = 0; v < lat->nv; v++) {
            const double *r = lat->zeta + 3 * v, *f = st->f + 3 * v;
            My[q] += r[2] * f[0] - (r[0] - x0) * f[2];
        }
        Lz[q] = st->force[2];
        tt_uvlm_steady_free(st);
        tt_mat_free(A0);
        tt_mat_free(A0w);
        tt_uvlm_lattice_free(lat);
    }
    *dMda = (My[1] - My[0]) / (2 * da * M_PI / 180);
    *dLda = (Lz[1] - Lz[0]) / (2 * da * M_PI / 180);
}

/* Loaded state: for a rigid pitch mode the quasi-steady generalised
 * force H(0) (boundary-condition geometry terms times Gamma0, rotated
 * loaded segments, follower term of the steady loads) must equal the
 * derivative of the steady pitching moment with angle of attack. */
static void check_loaded_pitch(void)
{
    tt_err err;
    tt_uvlm_opts o;
    tt_uvlm_lattice *lat;
    int rc;
    double alpha = 5, x0 = 0.5, dMda, dLda;
    tt_surface wl = wing("wing", -3, 3, 0, 1, 12, 6);
    const tt_surface *wp[] = {&wl};
    steady_derivatives(wp, alpha, 0.25, x0, &dMda, &dLda);
    tt_uvlm_opts_init(&o);
    o.aoa = alpha;
    o.wake = 40;
    o.quadratic = 1;
    /* the whole steady force follows the rotation (the flat junction keeps
     * only its normal part, first order in the angle) */
    o.junction = TT_UVLM_JEXTEND;
    rc = tt_uvlm_lattice_build(wp, 1, NULL, &o, &lat, &err);
    tt_uvlm_modal *md = tt_uvlm_modal_alloc(2, lat->nv, 1);
    md->omega[0] = md->omega[1] = 1;
    for (int v = 0; v < lat->nv; v++) {
        const double *r = lat->zeta + 3 * v;
        double dx = r[0] - x0, dz = r[2];
        double *u0 = md->u + 3 * v, *u1 = md->u + 3 * (lat->nv + v);
        u0[0] = dz; u0[2] = -dx;          /* pitch nose up about y through x0 */
        u1[2] = 1;                        /* heave */
        double *p00 = md->psi + 3 * v;    /* d2x/dtheta2 of the rigid rotation */
        p00[0] = -dx; p00[2] = -dz;
    }
    tt_uvlm_sys *S = NULL;
    rc = rc || tt_uvlm_linearise(lat, md, &o, &S, &err);
    tt_cmat *H = tt_cmat_alloc(2, 2);
    rc = rc || tt_uvlm_transfer(S, 0, 0, H, &err);
    OK(rc == 0 && S->st->loaded, "loaded linearisation (%s)", rc ? err.msg : "ok");
    /* 1e-4 with the wake's shape convected (a frozen wake is 0.3 % off,
     * and without the follower term of the steady loads 0.9 %) */
    NEAR(creal(TT_AT(H, 0, 0)), dMda, 1e-4, "loaded wing: H(0) pitch = dM/dalpha of the steady solution");
    /* a steady heave carries the wake with it: no force */
    OK(cabs(TT_AT(H, 1, 1)) < 1e-6 * fabs(dLda), "loaded wing: heave force under 1e-6 of dL/dalpha per chord (%g, %g)",
       cabs(TT_AT(H, 1, 1)), dLda);
    tt_cmat_free(H);
    tt_uvlm_sys_free(S);
    tt_uvlm_modal_free(md);
    tt_uvlm_lattice_free(lat);
}

/* The loaded wing moving along the free stream (surge) and along the
 * chord with chordwise = false. */
static void check_loaded_surge(void)
{
    tt_err err;
    tt_uvlm_opts o;
    tt_uvlm_lattice *lat;
    tt_uvlm_sys *S = NULL;
    tt_surface wl = wing("wing", -3, 3, 0, 1, 12, 6);
    const tt_surface *wp[] = {&wl};
    tt_uvlm_opts_init(&o);
    o.aoa = 5;
    o.wake = 40;
    int rc = tt_uvlm_lattice_build(wp, 1, NULL, &o, &lat, &err);
    OK(rc == 0, "loaded wing lattice");
    /* surge along the free stream of the loaded wing: quasi-steady
     * dF = -2 F0 xdot / V, half from the in-plane velocity of the loaded
     * segments, half from the change of circulation (s small, sigma = s) */
    tt_uvlm_modal *md = tt_uvlm_modal_alloc(2, lat->nv, 0);
    md->omega[0] = md->omega[1] = 1;
    for (int v = 0; v < lat->nv; v++) {
        for (int k = 0; k < 3; k++) md->u[3 * v + k] = lat->uinf[k];
        md->u[3 * (lat->nv + v) + 2] = 1;
    }
    o.quadratic = 0;
    rc = tt_uvlm_linearise(lat, md, &o, &S, &err);
    tt_cmat *H = tt_cmat_alloc(2, 2);
    double sm = 1e-4;
    rc = rc || tt_uvlm_transfer(S, I * sm, I * sm, H, &err);
    NEAR(cimag(TT_AT(H, 1, 0)) / sm, -2 * S->st->force[2], 1e-3,
         "loaded wing: normal force due to surge velocity = -2 F0 / V");
    double hx = cabs(TT_AT(H, 0, 0)) + cabs(TT_AT(H, 0, 1));
    tt_uvlm_sys_free(S);
    /* chordwise = false: no force along the chord, so a mode moving
     * along x (the chord) receives none */
    for (int v = 0; v < lat->nv; v++) {
        md->u[3 * v] = 1;
        md->u[3 * v + 2] = 0;
    }
    o.chordwise = 0;
    rc = tt_uvlm_linearise(lat, md, &o, &S, &err) || tt_uvlm_transfer(S, I * 0.1, I * 0.1, H, &err);
    OK(rc == 0 && hx > 1e-4 && cabs(TT_AT(H, 0, 0)) + cabs(TT_AT(H, 0, 1)) < 1e-12,
       "chordwise = false: no generalised force on a chordwise mode (%g with chordwise forces)", hx);
    tt_cmat_free(H);
    tt_uvlm_sys_free(S);
    tt_uvlm_modal_free(md);
    tt_uvlm_lattice_free(lat);
}

/* The fin-HTP junction: the fin is extended onto the rotated HTP; a fin
 * piercing the HTP and a short wake are refused with named messages. */
static void check_junction(void)
{
    tt_err err;
    tt_uvlm_opts o;
    tt_uvlm_lattice *lat;
    int rc;
    tt_surface fin = wing("fin", 0, 0, 0, 2, 6, 4), htp = wing("htp", -4, 4, 6, 2, 8, 4);
    fin.le[1][2] = 6;
    htp.has_pivot = 1;
    htp.pivot[0] = 0.5;
    htp.pivot[2] = 6;
    const tt_surface *tp[] = {&fin, &htp};
    double inc[2] = {0, 6};
    tt_uvlm_opts_init(&o);
    o.junction = TT_UVLM_JEXTEND;
    rc = tt_uvlm_lattice_build(tp, 2, inc, &o, &lat, &err);
    OK(rc == 0, "T-tail lattice at 6 deg HTP incidence");
    double gap = 0;
    for (int i = 0; i <= 4; i++) {
        const double *a = lat->zeta + 3 * (lat->s[0].v0 + i * 7 + 6), *h = lat->zeta + 3 * (lat->s[1].v0 + i * 9 + 4);
        for (int k = 0; k < 3; k++) gap = fmax(gap, fabs(a[k] - h[k]));
    }
    OK(gap < 1e-12, "fin tip vertices lie on the HTP root (gap %.3g m)", gap);
    const double *le = lat->zeta + 3 * (lat->s[1].v0 + 4);
    OK(le[2] > 6, "positive incidence raises the HTP leading edge");
    tt_uvlm_lattice_free(lat);

    /* a fin that pierces the HTP */
    fin.le[1][2] = 7;
    inc[1] = 0;
    rc = tt_uvlm_lattice_build(tp, 2, inc, &o, &lat, &err);
    OK(rc == TT_EINVAL && strstr(err.msg, "intersect") && strstr(err.msg, "fin") && strstr(err.msg, "htp"),
       "intersecting surfaces named: %s", err.msg);
    fin.le[1][2] = 6;
    o.wake = 1.5;
    rc = tt_uvlm_lattice_build(tp, 2, inc, &o, &lat, &err);
    OK(rc == TT_EINVAL && strstr(err.msg, "shorter than two chords"), "short wake named: %s", err.msg);
}

/* The end-point derivatives of the segment kernels (the convected wake's
 * geometry terms) against central differences of the kernels themselves,
 * off the line, with the smooth core, and on the line's extension. */
static void check_segment_jacobian(void)
{
    const double a[3] = {0.3, -0.2, 0.1}, b[3] = {1.4, 0.5, -0.3};
    const double pts[3][3] = {{0.7, 0.9, 0.4}, {-0.5, 0.2, -0.8}, {2.5, 1.14545454545, -0.7}};
    double t[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double on[3] = {b[0] + 0.8 * t[0], b[1] + 0.8 * t[1], b[2] + 0.8 * t[2]};
    for (int q = 0; q < 5; q++) {
        const double *p = q < 4 ? pts[q % 3] : on;
        double core = q == 3 ? -0.3 : 1e-9;
        /* on the line the kernel's own value cancels to O(h^2): a larger step */
        double ja[9] = {0}, jb[9] = {0}, h = q == 4 ? 1e-4 : 1e-6, worst = 0, scale = 0;
        tt_biot_segment_jac(a, b, p, core, ja, jb);
        for (int end = 0; end < 2; end++)
            for (int l = 0; l < 3; l++) {
                double ap[3], bp[3], u[2][3] = {{0}};
                for (int sg = 0; sg < 2; sg++) {
                    memcpy(ap, a, sizeof ap);
                    memcpy(bp, b, sizeof bp);
                    (end ? bp : ap)[l] += sg ? -h : h;
                    if (core < 0) tt_biot_segment_smooth(ap, bp, p, -core, u[sg]);
                    else tt_biot_segment(ap, bp, p, core, u[sg]);
                }
                for (int k = 0; k < 3; k++) {
                    double fd = (u[0][k] - u[1][k]) / (2 * h), an = (end ? jb : ja)[3 * k + l];
                    worst = fmax(worst, fabs(fd - an));
                    scale = fmax(scale, fabs(fd));
                }
            }
        OK(scale > 0 && worst <= 1e-6 * scale, "segment kernel derivatives match central differences (%s): %.2g of %.2g",
           q < 3 ? "off the line" : q == 3 ? "smooth core" : "on the line's extension", worst, scale);
    }
    double ja[9] = {0}, jb[9] = {0}, in[3] = {a[0] + 0.5 * t[0], a[1] + 0.5 * t[1], a[2] + 0.5 * t[2]};
    tt_biot_segment_jac(a, b, in, 1e-9, ja, jb);
    double mx = 0;
    for (int k = 0; k < 9; k++) mx = fmax(mx, fabs(ja[k]) + fabs(jb[k]));
    OK(mx == 0, "a point inside the segment gets no derivative (singular)");
}

/* Generalised forces sum_v f_v . u_i(v) of the steady solution on the
 * lattice with its vertices (and so its wake, which trails from them along
 * the free stream) moved by e along mode j. */
static void moved_steady_forces(tt_uvlm_lattice *lat, const tt_uvlm_modal *md, int j, double e, double *G)
{
    tt_err err;
    tt_mat *A0, *A0w;
    tt_uvlm_steady *st;
    size_t n3 = 3 * (size_t)lat->nv;
    double *keep = malloc(sizeof(double) * n3);
    memcpy(keep, lat->zeta, sizeof(double) * n3);
    for (size_t v = 0; v < n3; v++) lat->zeta[v] += e * md->u[(size_t)j * n3 + v];
    int rc = tt_uvlm_aic(lat, &A0, &A0w, &err) || tt_uvlm_steady_solve(lat, A0, A0w, &st, &err);
    for (int i = 0; i < md->n; i++) {
        G[i] = 0;
        for (size_t v = 0; !rc && v < n3; v++) G[i] += st->f[v] * md->u[(size_t)i * n3 + v];
    }
    if (!rc) {
        tt_uvlm_steady_free(st);
        tt_mat_free(A0);
        tt_mat_free(A0w);
    }
    memcpy(lat->zeta, keep, sizeof(double) * n3);
    free(keep);
}

/* The linearisation is the derivative of the steady solution: on a loaded
 * high stabiliser yawing about a vertical axis and rolling about the fin
 * root, H(0) (quadratic components off) equals the central difference of
 * the steady generalised forces with the whole lattice moved along each
 * mode, the wake trailing from the moved trailing edge. The frozen wake
 * (option wake_motion off) misses the rolling moment of the displaced wake. */
static void check_steady_consistency(void)
{
    tt_err err;
    tt_uvlm_opts o;
    tt_uvlm_lattice *lat;
    tt_surface ht = wing("htp", -8, 8, 6, 2, 16, 4);
    const tt_surface *wp[] = {&ht};
    tt_uvlm_opts_init(&o);
    o.aoa = 4;
    o.wake = 30;
    int rc = tt_uvlm_lattice_build(wp, 1, NULL, &o, &lat, &err);
    tt_uvlm_modal *md = tt_uvlm_modal_alloc(2, lat->nv, 0);
    md->omega[0] = md->omega[1] = 1;
    for (int v = 0; v < lat->nv; v++) {
        const double *r = lat->zeta + 3 * v;
        double *u0 = md->u + 3 * v, *u1 = md->u + 3 * (lat->nv + v);
        u0[0] = -r[1]; u0[1] = r[0] - 0.5;      /* yaw about x = 0.5, y = 0 */
        u1[1] = -r[2]; u1[2] = r[1];            /* roll about the x axis */
    }
    double Hs[2][2], Gp[2], Gm[2], e = 1e-4;
    for (int j = 0; j < 2; j++) {
        moved_steady_forces(lat, md, j, e, Gp);
        moved_steady_forces(lat, md, j, -e, Gm);
        for (int i = 0; i < 2; i++) Hs[i][j] = (Gp[i] - Gm[i]) / (2 * e);
    }
    const char *name[2][2] = {{"yaw on yaw", "yaw due to roll"}, {"roll due to yaw", "roll on roll"}};
    for (int frozen = 0; frozen < 2; frozen++) {
        tt_uvlm_sys *S = NULL;
        tt_cmat *H = tt_cmat_alloc(2, 2);
        o.wake_motion = !frozen;
        rc = rc || tt_uvlm_linearise(lat, md, &o, &S, &err) || tt_uvlm_transfer(S, 0, 0, H, &err);
        OK(rc == 0 && S->st->loaded, "loaded high stabiliser linearised (%s wake)", frozen ? "frozen" : "convected");
        double scale = fabs(Hs[1][1]);
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                double got = creal(TT_AT(H, i, j)), want = Hs[i][j];
                if (!frozen)
                    OK(fabs(got - want) <= 2e-3 * scale + 1e-3 * fabs(want),
                       "convected wake: H(0) %s = derivative of the steady solution (%.6g, %.6g)", name[i][j], got, want);
                else if (i == 1 && j == 1)
                    OK(fabs(got - want) > 0.05 * scale,
                       "frozen wake: H(0) roll on roll misses the displaced wake's moment (%.6g, %.6g)", got, want);
            }
        tt_cmat_free(H);
        tt_uvlm_sys_free(S);
    }
    o.wake_motion = 1;
    tt_uvlm_modal_free(md);
    tt_uvlm_lattice_free(lat);
}

/* The same on a T-tail (a fin under the loaded HTP, at 8 deg aoa, with and
 * without the floor's image) for
 * three displacement fields: a rigid yaw about the fin axis, a fin
 * bending that carries the HTP sideways, and a roll about the fin root
 * growing with height: every entry of H(0), the terms second order in the
 * load included, is the derivative of the steady solution. */
static void check_steady_consistency_ttail(int floor)
{
    tt_err err;
    tt_uvlm_opts o;
    tt_uvlm_lattice *lat;
    tt_surface fin = wing("fin", 0, 0, 0, 2, 6, 4), htp = wing("htp", -4, 4, 6, 2, 8, 4);
    fin.le[1][2] = 6;
    const tt_surface *tp[] = {&fin, &htp};
    tt_uvlm_opts_init(&o);
    o.aoa = 8;
    o.wake = 20;
    o.floor = floor;
    int rc = tt_uvlm_lattice_build(tp, 2, NULL, &o, &lat, &err);
    int nm = 3;
    tt_uvlm_modal *md = tt_uvlm_modal_alloc(nm, lat->nv, 0);
    for (int j = 0; j < nm; j++) md->omega[j] = 1;
    for (int v = 0; v < lat->nv; v++) {
        const double *r = lat->zeta + 3 * v;
        double *u0 = md->u + 3 * v, *u1 = md->u + 3 * (lat->nv + v), *u2 = md->u + 3 * (2 * (size_t)lat->nv + v);
        double eta = r[2] / 6;
        u0[0] = -r[1]; u0[1] = r[0] - 0.5;
        u1[1] = eta * eta;
        u2[1] = -r[2] * eta; u2[2] = r[1] * eta;
    }
    double Hs[3][3], Gp[3], Gm[3], e = 1e-4;
    for (int j = 0; j < nm; j++) {
        moved_steady_forces(lat, md, j, e, Gp);
        moved_steady_forces(lat, md, j, -e, Gm);
        for (int i = 0; i < nm; i++) Hs[i][j] = (Gp[i] - Gm[i]) / (2 * e);
    }
    tt_uvlm_sys *S = NULL;
    tt_cmat *H = tt_cmat_alloc(nm, nm);
    rc = rc || tt_uvlm_linearise(lat, md, &o, &S, &err) || tt_uvlm_transfer(S, 0, 0, H, &err);
    OK(rc == 0 && S->st->loaded, "loaded T-tail linearised (%s)", rc ? err.msg : "ok");
    double scale = 0;
    for (int i = 0; i < nm; i++)
        for (int j = 0; j < nm; j++) scale = fmax(scale, fabs(Hs[i][j]));
    double worst = 0;
    for (int i = 0; i < nm; i++)
        for (int j = 0; j < nm; j++) {
            worst = fmax(worst, fabs(creal(TT_AT(H, i, j)) - Hs[i][j]));
            tap_diag("  H(0)[%d][%d] %.6g, steady derivative %.6g", i + 1, j + 1, creal(TT_AT(H, i, j)), Hs[i][j]);
        }
    OK(worst <= 2e-3 * scale, "T-tail, floor %s: H(0) = derivative of the steady solution (worst %.3g of %.3g)",
       floor ? "on" : "off", worst, scale);
    tt_cmat_free(H);
    tt_uvlm_sys_free(S);
    tt_uvlm_modal_free(md);
    tt_uvlm_lattice_free(lat);
}

int main(void)
{
    check_segment_jacobian();
    check_lift_slope();
    check_wagner();
    check_dense_eigenvalues();
    check_section_flutter();
    check_theodorsen_order();
    check_loaded_pitch();
    check_loaded_surge();
    check_steady_consistency();
    check_steady_consistency_ttail(0);
    check_steady_consistency_ttail(1);
    check_junction();
    return tap_done();
}
