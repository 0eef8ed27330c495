/* GAFs from box motions (ttail-methods(7) 3.2, 3.9) with rigid modes built here:
 * heave and pitch of a rectangular wing. Q(k -> 0) against the steady VLM
 * derivatives, the regression CL/Cm of validation/reference, GAF tables. */
#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/qtab.h"
#include "aero/aero.h"
#include "tap.h"


static tt_aero *wing(double AR, int ns, int nc)
{
    tt_aero *a = tt_aero_alloc();
    tt_surface s;
    memset(&s, 0, sizeof s);
    strcpy(s.name, "wing");
    double le[2][3] = { { 0, -AR / 2, 0 }, { 0, AR / 2, 0 } };
    memcpy(s.le, le, sizeof le);
    s.chord[0] = s.chord[1] = 1;
    s.nspan = ns; s.nchord = nc;
    s.has_pivot = 1;
    s.pivot[0] = 0.25;
    tt_err err = { 0 };
    tt_aero_add_surface(a, &s, &err);
    return a;
}

/* mode 0: heave +z (1 m); mode 1: pitch nose up (1 rad) about x = xp */
static tt_boxmodes *rigid(const tt_boxes *b, double xp)
{
    tt_boxmodes *bm = tt_boxmodes_alloc(b->n, 2);
    for (int j = 0; j < b->n; j++) {
        const double *pts[3] = { b->ctrl[j], b->load[j], b->mid[j] };
        double (*u[3])[3] = { bm->uj, bm->ul, bm->uk }, (*t[3])[3] = { bm->tj, bm->tl, bm->tk };
        for (int p = 0; p < 3; p++) {
            u[p][j][2] = 1;
            t[p][b->n + j][1] = 1;
            /* theta x (p - pivot) with theta = (0, 1, 0) */
            u[p][b->n + j][0] = pts[p][2];
            u[p][b->n + j][2] = -(pts[p][0] - xp);
        }
    }
    return bm;
}

/* The PanelAero T-tail ttail_10_12_8 (validation/panelaero/README.md):
 * fin 10 x 8, HTP 2 x 12 x 8, five rigid modes, GAF tables at k 0, 0.1, 0.5. */
static void ttail_gaf(void)
{
    const double d2r = M_PI / 180, h = 0.497, cr = 0.425, lam = 0.276;
    const double xt = h * tan(33.1 * d2r), bh = 5.4 * cr * (1 + lam) / 2;
    const double xht = xt + bh / 2 * tan(36.5 * d2r);
    tt_aero *a = tt_aero_alloc();
    tt_err err = { 0 };
    tt_surface s;
    memset(&s, 0, sizeof s);
    strcpy(s.name, "fin");
    double fin[2][3] = { { 0, 0, 0 }, { xt, 0, h } };
    memcpy(s.le, fin, sizeof fin);
    s.chord[0] = s.chord[1] = cr;
    s.nspan = 10; s.nchord = 8;
    tt_aero_add_surface(a, &s, &err);
    strcpy(s.name, "htp_left");
    double hl[2][3] = { { xht, -bh / 2, h }, { xt, 0, h } };
    memcpy(s.le, hl, sizeof hl);
    s.chord[0] = lam * cr; s.chord[1] = cr;
    s.nspan = 12;
    tt_aero_add_surface(a, &s, &err);
    strcpy(s.name, "htp_right");
    double hr[2][3] = { { xt, 0, h }, { xht, bh / 2, h } };
    memcpy(s.le, hr, sizeof hr);
    s.chord[0] = cr; s.chord[1] = lam * cr;
    tt_aero_add_surface(a, &s, &err);
    tt_aero_opts o = { 0 };
    tt_boxes *b;
    tt_aero_boxes(a, &o, &b, &err);
    int n = b->n, nfin = 80;
    tt_boxmodes *bm = tt_boxmodes_alloc(n, 5);
    const double pref[3] = { 0.43024, 0, h }, yref[3] = { 0.10625, 0, 0 }, org[3] = { 0, 0, 0 };
    for (int j = 0; j < n; j++) {
        const double *pts[3] = { b->ctrl[j], b->load[j], b->mid[j] };
        double (*u[3])[3] = { bm->uj, bm->ul, bm->uk }, (*t[3])[3] = { bm->tj, bm->tl, bm->tk };
        for (int p = 0; p < 3; p++) {
            const double *x = pts[p];
            u[p][j][2] = 1;                                   /* heave_z */
            if (j >= nfin) {                                  /* pitch_htp */
                t[p][n + j][1] = 1;
                u[p][n + j][0] = x[2] - pref[2];
                u[p][n + j][2] = -(x[0] - pref[0]);
            }
            u[p][2 * n + j][1] = 1;                           /* sway_y */
            t[p][3 * n + j][0] = 1;                           /* roll_x about the origin */
            u[p][3 * n + j][1] = -(x[2] - org[2]);
            u[p][3 * n + j][2] = x[1] - org[1];
            t[p][4 * n + j][2] = 1;                           /* yaw_z */
            u[p][4 * n + j][0] = -(x[1] - yref[1]);
            u[p][4 * n + j][1] = x[0] - yref[0];
        }
    }
    /* README tables, rows i = generalised force, columns j = excitation */
    static const double ref[3][5][10] = {
        { { 0, 0, 1.58336, 0, 0, 0, 0, 0, 0, 0 }, { 0, 0, -0.32624, 0, 0, 0, 0, 0, -0.00000, 0 },
          { 0, 0, 0, 0, 0, 0, 0, 0, -0.50799, 0 }, { 0, 0, 0, 0, 0, 0, 0, 0, 0.21876, 0 },
          { 0, 0, 0, 0, 0, 0, 0, 0, -0.09145, 0 } },
        { { -0.01361, -0.73134, 1.56158, 0.22315, 0, 0, 0, 0, 0, 0 },
          { 0.00273, 0.15044, -0.32096, -0.05694, 0, 0, 0, 0, 0, 0 },
          { 0, 0, 0, 0, 0.01427, -0.23775, -0.00355, 0.07891, -0.50189, -0.12625 },
          { 0, 0, 0, 0, 0.00181, 0.10148, 0.00067, -0.11307, 0.21677, 0.03889 },
          { 0, 0, 0, 0, 0.00424, -0.04276, -0.00133, 0.01769, -0.08955, -0.03283 } },
        { { 0.31464, -3.13363, 1.30262, 1.22189, 0, 0, 0, 0, 0, 0 },
          { -0.07918, 0.63498, -0.25291, -0.30820, 0, 0, 0, 0, 0, 0 },
          { 0, 0, 0, 0, 0.42614, -1.10224, -0.11460, 0.36197, -0.35811, -0.62637 },
          { 0, 0, 0, 0, -0.04360, 0.40885, 0.05660, -0.51295, 0.16735, 0.19313 },
          { 0, 0, 0, 0, 0.12120, -0.19459, -0.03893, 0.08095, -0.04415, -0.16277 } } };
    const double kr[3] = { 0, 0.1, 0.5 };
    for (int c = 0; c < 3; c++) {
        tt_cmat *Qjj, *Q;
        double kd = kr[c] / 0.2125;
        tt_dlm_qjj(b, kd, &o, &Qjj, &err);
        tt_aero_gaf_from_qjj(b, bm, Qjj, kd, &Q, &err);
        double d = 0;
        for (int i = 0; i < 5; i++)
            for (int j = 0; j < 5; j++) {
                double complex r = ref[c][i][2 * j] + I * ref[c][i][2 * j + 1];
                d = fmax(d, cabs(TT_AT(Q, i, j) - r));
            }
        tap_ok(d < 1e-5 + 1e-9, "T-tail 272 boxes, rigid modes, k_red %.1f: GAFs as the PanelAero table "
           "(max abs diff %.2g, table printed to 5 decimals)", kr[c], d);
        tt_cmat_free(Qjj);
        tt_cmat_free(Q);
    }
    tt_boxmodes_free(bm);
    tt_boxes_free(b);
    tt_aero_free(a);
}

int main(void)
{
    tt_err err = { 0 };
    /* Q(k -> 0) equals the steady VLM derivatives */
    tt_aero *a = wing(4, 16, 4);
    tt_aero_opts o = { 0 };
    tt_boxes *b;
    tt_aero_boxes(a, &o, &b, &err);
    tt_boxmodes *bm = rigid(b, 0.25);
    tt_cmat *Qjj, *Q0, *Qs;
    tt_dlm_qjj(b, 0, &o, &Qjj, &err);
    tt_aero_gaf_from_qjj(b, bm, Qjj, 0, &Q0, &err);
    tt_cmat_free(Qjj);
    tt_dlm_qjj(b, 1e-5, &o, &Qjj, &err);
    tt_aero_gaf_from_qjj(b, bm, Qjj, 1e-5, &Qs, &err);
    tt_cmat_free(Qjj);
    double inc = 1e-3;           /* degrees: linear range */
    o.incidence = &inc;
    o.nincidence = 1;
    tt_steady *st;
    tt_vlm_steady(a, &o, 10, 1.2, &st, &err);
    double d = inc * M_PI / 180, q = st->q;
    /* moment about the pivot (0.25, 0, 0): M - pivot x F */
    double Mp = st->smoment[0][1] - (0 * st->sforce[0][0] - 0.25 * st->sforce[0][2]);
    double dL = st->sforce[0][2] / (q * d), dM = Mp / (q * d);
    tap_ok(fabs(creal(TT_AT(Q0, 0, 1)) - dL) < 1e-6 * fabs(dL),
       "Q(0) heave force due to pitch = steady dL/dtheta / q: %.8f vs %.8f", creal(TT_AT(Q0, 0, 1)), dL);
    tap_ok(fabs(creal(TT_AT(Q0, 1, 1)) - dM) < 1e-6 * fabs(dL),
       "Q(0) pitch moment due to pitch = steady dM/dtheta / q about the pivot: %.8f vs %.8f",
       creal(TT_AT(Q0, 1, 1)), dM);
    tap_ok(cabs(TT_AT(Q0, 0, 0)) < 1e-14 && cabs(TT_AT(Q0, 1, 0)) < 1e-14, "Q(0): steady heave gives no force");
    double dd = 0;
    for (int i = 0; i < 4; i++) dd = fmax(dd, cabs(Qs->a[i] - Q0->a[i]));
    tap_ok(dd < 1e-4 * fabs(dL), "Q(k -> 0) tends to Q(0) (|Q(1e-5) - Q(0)| = %.2g)", dd);
    tt_steady_free(st);
    tt_cmat_free(Q0); tt_cmat_free(Qs);
    tt_boxmodes_free(bm); tt_boxes_free(b); tt_aero_free(a);

    /* regression: rect AR2 4x8, M = 0, k_red = 0.5: heave h = b and pitch about the LE */
    a = wing(2, 8, 4);
    memset(&o, 0, sizeof o);
    tt_aero_boxes(a, &o, &b, &err);
    bm = rigid(b, 0);
    double kd = 0.5 / 0.5;
    tt_dlm_qjj(b, kd, &o, &Qjj, &err);
    tt_cmat *Q;
    tt_aero_gaf_from_qjj(b, bm, Qjj, kd, &Q, &err);
    double complex CLh = 0.5 * TT_AT(Q, 0, 0) / 2, CLp = TT_AT(Q, 0, 1) / 2, Cmp = TT_AT(Q, 1, 1) / 2;
    double complex rCLh = 0.5202342399 - 1.234023161 * I, rCLp = 1.972311696 + 2.975564244 * I;
    double complex rCmp = -0.2237633662 - 1.298509012 * I;
    tap_ok(cabs(CLh - rCLh) < 1e-8 && cabs(CLp - rCLp) < 1e-8 && cabs(Cmp - rCmp) < 1e-8,
       "rect AR2 4x8 k 0.5: CL(heave h=b) %.6f%+.6fi, CL/Cm(pitch about LE) as the regression table",
       creal(CLh), cimag(CLh));
    tt_cmat_free(Q);

    /* GAF tables over k */
    double ks[6] = { 0, 0.1, 0.2, 0.4, 0.7, 1.0 };
    tt_cmat *Qk[6];
    for (int i = 0; i < 6; i++) {
        tt_cmat *J;
        tt_dlm_qjj(b, ks[i] / 0.5, &o, &J, &err);
        tt_aero_gaf_from_qjj(b, bm, J, ks[i] / 0.5, &Qk[i], &err);
        tt_cmat_free(J);
    }
    tt_qtab *tl = tt_qtab_alloc(2, 6, ks, Qk, TT_QTAB_LINEAR, &err);
    tt_qtab *ts = tt_qtab_alloc(2, 6, ks, Qk, TT_QTAB_SPLINE, &err);
    tt_cmat *E = tt_cmat_alloc(2, 2), *X;
    tt_qtab_eval(ts, 0.4, E, NULL);
    dd = 0;
    for (int i = 0; i < 4; i++) dd = fmax(dd, cabs(E->a[i] - Qk[3]->a[i]));
    tap_ok(dd < 1e-12, "spline table reproduces its nodes");
    double kt = 0.55;
    tt_cmat *J;
    tt_dlm_qjj(b, kt / 0.5, &o, &J, &err);
    tt_aero_gaf_from_qjj(b, bm, J, kt / 0.5, &X, &err);
    tt_cmat_free(J);
    double el = 0, es = 0, sc = 0;
    tt_qtab_eval(tl, kt, E, NULL);
    for (int i = 0; i < 4; i++) el = fmax(el, cabs(E->a[i] - X->a[i]));
    tt_qtab_eval(ts, kt, E, NULL);
    for (int i = 0; i < 4; i++) { es = fmax(es, cabs(E->a[i] - X->a[i])); sc = fmax(sc, cabs(X->a[i])); }
    tap_ok(es < el && es < 0.01 * sc, "between nodes the spline (err %.2g) beats linear (err %.2g)", es / sc, el / sc);
    tt_qtab_eval(tl, 0.05, E, NULL);
    dd = 0;
    for (int i = 0; i < 4; i++) dd = fmax(dd, cabs(E->a[i] - 0.5 * (Qk[0]->a[i] + Qk[1]->a[i])));
    tap_ok(dd < 1e-14, "linear table interpolates linearly");
    double kbad[2] = { 0.2, 0.2 };
    tap_ok(tt_qtab_alloc(2, 2, kbad, Qk, TT_QTAB_LINEAR, &err) == NULL && strstr(err.msg, "twice"),
       "table refuses a repeated k: %s", err.msg);
    tt_qtab_free(tl); tt_qtab_free(ts);
    tt_cmat_free(E); tt_cmat_free(X);
    for (int i = 0; i < 6; i++) tt_cmat_free(Qk[i]);
    tt_cmat_free(Qjj);
    tt_boxmodes_free(bm); tt_boxes_free(b); tt_aero_free(a);
    ttail_gaf();
    return tap_done();
}
