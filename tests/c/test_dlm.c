/* DLM/VLM AICs against the PanelAero reference matrices (validation/panelaero)
 * and the simplewing reference (validation/reference), at the C level. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "aero/aero.h"
#include "tap.h"


static char vdir[1024];

static tt_boxes *read_panels(const char *name, double **cols)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/panelaero/%s_k0.0_panels.txt", vdir, name);
    FILE *f = fopen(path, "r");
    if (!f) return NULL;
    char line[4096];
    int n = 0;
    double (*v)[24] = NULL;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#') continue;
        v = realloc(v, (size_t)(n + 1) * sizeof *v);
        char *p = line;
        for (int c = 0; c < 24; c++) v[n][c] = strtod(p, &p);
        n++;
    }
    fclose(f);
    tt_boxes *b = tt_boxes_alloc(n);
    for (int j = 0; j < n; j++)
        for (int c = 0; c < 4; c++)
            for (int d = 0; d < 3; d++) b->corner[j][c][d] = v[j][1 + 3 * c + d];
    *cols = (double *)v;
    return b;
}

static tt_cmat *read_q(const char *name, double kred, int n)
{
    tt_cmat *Q = tt_cmat_alloc(n, n);
    for (int part = 0; part < 2; part++) {
        char path[1200];
        snprintf(path, sizeof path, "%s/panelaero/%s_k%.1f_Qjj_%s.txt", vdir, name, kred,
                 part ? "im" : "re");
        FILE *f = fopen(path, "r");
        if (!f) { tt_cmat_free(Q); return NULL; }
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                double x;
                if (fscanf(f, "%lf", &x) != 1) { fclose(f); tt_cmat_free(Q); return NULL; }
                TT_AT(Q, i, j) += part ? I * x : x;
            }
        fclose(f);
    }
    return Q;
}

static double maxrel(const tt_cmat *A, const tt_cmat *B)
{
    double d = 0, s = 0;
    for (int i = 0; i < A->rows * A->cols; i++) {
        d = fmax(d, cabs(A->a[i] - B->a[i]));
        s = fmax(s, cabs(B->a[i]));
    }
    return d / s;
}

static void panelaero_case(const char *name, double bref)
{
    double *cols;
    tt_boxes *b = read_panels(name, &cols);
    if (!b) { tap_skip("no reference data", "%s", name); return; }
    tt_err err = { 0 };
    tap_ok(tt_boxes_finish(b, &err) == 0, "%s: %d boxes", name, b->n);
    double g = 0;
    for (int j = 0; j < b->n; j++) {
        const double *v = cols + 24 * j;
        for (int d = 0; d < 3; d++) {
            g = fmax(g, fabs(b->normal[j][d] - v[13 + d]));
            g = fmax(g, fabs(b->ctrl[j][d] - v[18 + d]));
            g = fmax(g, fabs(b->load[j][d] - v[21 + d]));
        }
        g = fmax(g, fabs(b->area[j] - v[16]));
        g = fmax(g, fabs(b->dx[j] - v[17]));
    }
    tap_ok(g < 1e-9, "%s: normals, areas, chords, control and load points (max diff %.2g)", name, g);
    const double kr[3] = { 0.0, 0.1, 0.5 };
    for (int i = 0; i < 3; i++) {
        tt_cmat *Qr = read_q(name, kr[i], b->n), *Q = NULL;
        if (!Qr) { tap_skip("no reference data", "%s k %.1f", name, kr[i]); continue; }
        tt_aero_opts o = { 0 };
        int rc = tt_dlm_qjj(b, kr[i] / bref, &o, &Q, &err);
        double d = rc ? 1 : maxrel(Q, Qr);
        tap_ok(rc == 0 && d < 1e-6, "%s k_red %.1f: Qjj max relative difference %.3g (< 1e-6)", name, kr[i], d);
        tt_cmat_free(Q);
        tt_cmat_free(Qr);
    }
    tt_boxes_free(b);
    free(cols);
}

/* Simplewing: CAERO1 40 x 10 boxes, chord 0.1, y from -0.552 to 0.552. */
static void simplewing(void)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/reference/panelaero_simplewing_reference_summary.csv", vdir);
    FILE *f = fopen(path, "r");
    snprintf(path, sizeof path, "%s/reference/panelaero_simplewing_geometry_and_Qjj_diagonal.csv", vdir);
    FILE *fd = fopen(path, "r");
    if (!f || !fd) {
        tap_skip("no reference data", "simplewing");
        if (f) fclose(f);
        if (fd) fclose(fd);
        return;
    }
    int n = 400, ns = 40, nc = 10;
    tt_boxes *b = tt_boxes_alloc(n);
    for (int s = 0; s < ns; s++)
        for (int c = 0; c < nc; c++) {
            int j = nc * s + c;
            double y0 = -0.552 + 1.104 * s / ns, y1 = -0.552 + 1.104 * (s + 1) / ns;
            double x0 = 0.1 * c / nc, x1 = 0.1 * (c + 1) / nc;
            double cc[4][3] = { { x0, y0, 0 }, { x1, y0, 0 }, { x1, y1, 0 }, { x0, y1, 0 } };
            memcpy(b->corner[j], cc, sizeof cc);
        }
    tt_err err = { 0 };
    tt_boxes_finish(b, &err);
    /* diagonal file: 23 columns per box */
    char line[8192];
    double (*dg)[23] = malloc((size_t)n * sizeof *dg);
    if (!fgets(line, sizeof line, fd)) return;
    for (int j = 0; j < n && fgets(line, sizeof line, fd); j++) {
        char *p = line;
        for (int c = 0; c < 23; c++) { dg[j][c] = strtod(p, &p); if (*p == ',') p++; }
    }
    fclose(fd);
    double g = 0;
    for (int j = 0; j < n; j++) {
        g = fmax(g, fabs(b->load[j][0] - dg[j][1]) + fabs(b->load[j][1] - dg[j][2]));
        g = fmax(g, fabs(b->ctrl[j][0] - dg[j][3]) + fabs(b->ctrl[j][1] - dg[j][4]));
        g = fmax(g, fabs(b->P1[j][0] - dg[j][5]) + fabs(b->P1[j][1] - dg[j][6]));
        g = fmax(g, fabs(b->P3[j][0] - dg[j][7]) + fabs(b->P3[j][1] - dg[j][8]));
        g = fmax(g, fabs(b->dx[j] - dg[j][9]) + fabs(b->area[j] - dg[j][10]));
    }
    tap_ok(g < 1e-12, "simplewing: box geometry (max diff %.2g)", g);
    if (!fgets(line, sizeof line, f)) return;
    for (int cs = 0; cs < 6 && fgets(line, sizeof line, f); cs++) {
        char name[128];
        char *p = strchr(line, ',');
        memcpy(name, line, (size_t)(p - line)); name[p - line] = 0;
        /* fields: case, Mach, k, k_red, method, 12 numbers, source */
        double v[17];
        p++;
        for (int c = 0; c < 3; c++) { v[c] = strtod(p, &p); p++; }
        p = strchr(p, ',') + 1;        /* method */
        for (int c = 4; c < 16; c++) { v[c] = strtod(p, &p); p++; }
        tt_aero_opts o = { 0 };
        o.mach = v[0];
        o.quartic = strstr(name, "quartic") != NULL;
        tt_cmat *Q = NULL;
        int rc = tt_dlm_qjj(b, v[1], &o, &Q, &err);
        if (rc) { tap_ok(0, "%s: %s", name, err.msg); continue; }
        double complex CL = 0, Cm = 0, S = 0;
        for (int j = 0; j < n; j++) S += b->area[j];
        for (int i = 0; i < n; i++) {
            double complex dcp = 0;
            for (int j = 0; j < n; j++) dcp += TT_AT(Q, i, j);
            CL += b->area[i] * dcp / S;
            Cm += -b->area[i] * dcp * b->load[i][0] / (S * 0.1);
        }
        double complex ref[6] = { v[4] + I * v[5], v[6] + I * v[7], v[8] + I * v[9], v[10] + I * v[11],
                                  v[12] + I * v[13], v[14] + I * v[15] };
        double complex got[6] = { CL, Cm, TT_AT(Q, 0, 0), TT_AT(Q, 0, 1), TT_AT(Q, 199, 199),
                                  TT_AT(Q, 5, 205) };
        double d = 0;
        for (int i = 0; i < 6; i++) d = fmax(d, cabs(got[i] - ref[i]) / cabs(ref[i]));
        tap_ok(d < 1e-6, "%s: CL %.10f%+.10fi, Cm, Q00, Q01, Q199, Q5_205 (max rel diff %.3g < 1e-6)",
           name, creal(CL), cimag(CL), d);
        int col = 11 + 2 * cs;
        double dd = 0, sc = 0;
        for (int j = 0; j < n; j++) {
            double complex r = dg[j][col] + I * dg[j][col + 1];
            dd = fmax(dd, cabs(TT_AT(Q, j, j) - r));
            sc = fmax(sc, cabs(r));
        }
        tap_ok(dd / sc < 1e-6, "%s: Qjj diagonal (max rel diff %.3g < 1e-6)", name, dd / sc);
        tt_cmat_free(Q);
    }
    fclose(f);
    free(dg);
    tt_boxes_free(b);
}

/* Split a CSV line (double-quoted fields may hold commas) in place. */
static int csv_split(char *line, char **f, int max)
{
    int n = 0;
    char *p = line;
    while (n < max && *p && *p != '\n') {
        if (*p == '"') {
            f[n++] = ++p;
            while (*p && *p != '"') p++;
            if (*p) *p++ = 0;
            if (*p == ',') p++;
        } else {
            f[n++] = p;
            while (*p && *p != ',' && *p != '\n') p++;
            if (*p) *p++ = 0;
        }
    }
    return n;
}

static tt_aero *regression_model(int ttail)
{
    tt_aero *a = tt_aero_alloc();
    tt_err err = { 0 };
    tt_surface s;
    memset(&s, 0, sizeof s);
    if (ttail) {
        strcpy(s.name, "fin");
        double fin[2][3] = { { 0, 0, 0 }, { 0, 0, 1.5 } };
        memcpy(s.le, fin, sizeof fin);
        s.chord[0] = s.chord[1] = 1;
        s.nspan = 3; s.nchord = 3;
        tt_aero_add_surface(a, &s, &err);
        strcpy(s.name, "htp");
        double htp[2][3] = { { 0.2, -1, 1.5 }, { 0.2, 1, 1.5 } };
        memcpy(s.le, htp, sizeof htp);
        s.nspan = 6; s.nchord = 3;
    } else {
        strcpy(s.name, "wing");
        double w[2][3] = { { 0, -1, 0 }, { 0, 1, 0 } };
        memcpy(s.le, w, sizeof w);
        s.chord[0] = s.chord[1] = 1;
        s.nspan = 8; s.nchord = 4;
    }
    tt_aero_add_surface(a, &s, &err);
    return a;
}

static void regression(void)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/reference/dlm_regression_cases_computed.csv", vdir);
    FILE *f = fopen(path, "r");
    if (!f) { tap_skip("no reference data", "regression cases"); return; }
    char line[8192];
    if (!fgets(line, sizeof line, f)) { fclose(f); return; }
    double worst[2] = { 0, 0 };
    int rows[2] = { 0, 0 }, fails = 0;
    while (fgets(line, sizeof line, f)) {
        char *fl[16];
        if (csv_split(line, fl, 16) < 11) continue;
        int tt = strncmp(fl[0], "T-tail", 6) == 0;
        double M = atof(fl[1]), kred = atof(fl[2]), kdim = kred / 0.5;
        int quartic = strcmp(fl[3], "quartic") == 0;
        tt_aero *a = regression_model(tt);
        tt_aero_opts o = { 0 };
        o.mach = M; o.quartic = quartic;
        tt_boxes *b; tt_cmat *Q; tt_err err = { 0 };
        if (tt_aero_boxes(a, &o, &b, &err) || tt_dlm_qjj(b, kdim, &o, &Q, &err)) {
            tap_ok(0, "regression %s: %s", fl[0], err.msg);
            continue;
        }
        int n = b->n, nfin = tt ? 9 : 0;
        double complex *w = calloc((size_t)n, sizeof *w), out[3] = { 0, 0, 0 };
        for (int j = 0; j < n; j++) {
            const char *x = fl[4];
            if (!tt) {
                if (strncmp(x, "alpha", 5) == 0) w[j] = 1;
                else if (strncmp(x, "heave", 5) == 0) w[j] = -I * kred;
                else w[j] = 1 + I * kdim * b->ctrl[j][0];
            } else {
                if (strncmp(x, "HTP w=1", 7) == 0) w[j] = j >= nfin;
                else if (strncmp(x, "fin w=1", 7) == 0) w[j] = j < nfin;
                else w[j] = j >= nfin ? b->ctrl[j][1] : 0;
            }
        }
        for (int i = 0; i < n; i++) {
            double complex dcp = 0;
            for (int j = 0; j < n; j++) dcp += TT_AT(Q, i, j) * w[j];
            double fA = b->area[i];
            const double *N = b->normal[i], *l = b->load[i];
            if (!tt) {
                out[0] += dcp * fA / 2;
                out[1] += -dcp * fA * l[0] / 2;
            } else {
                out[0] += dcp * fA * N[2];
                out[1] += dcp * fA * N[1];
                out[2] += dcp * fA * (l[1] * N[2] - l[2] * N[1]);
            }
        }
        double sc = 0, d = 0;
        for (int c = 0; c < 3; c++) {
            if (!*fl[5 + 2 * c]) continue;
            double complex r = atof(fl[5 + 2 * c]) + I * atof(fl[6 + 2 * c]);
            sc = fmax(sc, cabs(r));
            d = fmax(d, cabs(out[c] - r));
        }
        d = sc > 0 ? d / sc : d;
        worst[tt] = fmax(worst[tt], d);
        rows[tt]++;
        if (!(d < 1e-6)) {
            fails++;
            printf("# %s M %g k %g %s %s: rel diff %.3g\n", fl[0], M, kred, fl[3], fl[4], d);
        }
        free(w);
        tt_cmat_free(Q);
        tt_boxes_free(b);
        tt_aero_free(a);
    }
    fclose(f);
    tap_ok(rows[0] > 0 && worst[0] < 1e-6, "regression rect AR2 4x8: %d rows, parabolic and quartic, M 0 and 0.5 (max rel diff %.3g < 1e-6)",
       rows[0], worst[0]);
    tap_ok(rows[1] > 0 && worst[1] < 1e-6, "regression T-tail fin3x3+HTP3x6: %d rows, non-planar parabolic and quartic (max rel diff %.3g < 1e-6)",
       rows[1], worst[1]);
    (void)fails;
}

int main(void)
{
    const char *top = getenv("top_srcdir");
    snprintf(vdir, sizeof vdir, "%s/../shared/validation", top ? top : ".");
    panelaero_case("rect_AR2_8x4", 0.5);
    panelaero_case("ttail_4_4_4", 0.2125);
    simplewing();
    regression();
    return tap_done();
}
