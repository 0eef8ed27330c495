/* DLM/VLM AICs against the PanelAero reference matrices (validation/panelaero)
 * and the simplewing reference (validation/reference), at the C level. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "aero.h"

static int ntest, nfail;
static void ok(int c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
#include <stdarg.h>
static void ok(int c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    printf("%s %d - ", c ? "ok" : "not ok", ++ntest);
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
    if (!c) nfail++;
}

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
    if (!b) { printf("ok %d - %s # SKIP no reference data\n", ++ntest, name); return; }
    tt_err err = { 0 };
    ok(tt_boxes_finish(b, &err) == 0, "%s: %d boxes", name, b->n);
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
    ok(g < 1e-9, "%s: normals, areas, chords, control and load points (max diff %.2g)", name, g);
    const double kr[3] = { 0.0, 0.1, 0.5 };
    for (int i = 0; i < 3; i++) {
        tt_cmat *Qr = read_q(name, kr[i], b->n), *Q = NULL;
        if (!Qr) { printf("ok %d - %s k %.1f # SKIP no reference data\n", ++ntest, name, kr[i]); continue; }
        tt_aero_opts o = { 0 };
        int rc = tt_dlm_qjj(b, kr[i] / bref, &o, &Q, &err);
        double d = rc ? 1 : maxrel(Q, Qr);
        ok(rc == 0 && d < 1e-6, "%s k_red %.1f: Qjj max relative difference %.3g (< 1e-6)", name, kr[i], d);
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
        printf("ok %d - simplewing # SKIP no reference data\n", ++ntest);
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
    ok(g < 1e-12, "simplewing: box geometry (max diff %.2g)", g);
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
        if (rc) { ok(0, "%s: %s", name, err.msg); continue; }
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
        ok(d < 1e-6, "%s: CL %.10f%+.10fi, Cm, Q00, Q01, Q199, Q5_205 (max rel diff %.3g < 1e-6)",
           name, creal(CL), cimag(CL), d);
        int col = 11 + 2 * cs;
        double dd = 0, sc = 0;
        for (int j = 0; j < n; j++) {
            double complex r = dg[j][col] + I * dg[j][col + 1];
            dd = fmax(dd, cabs(TT_AT(Q, j, j) - r));
            sc = fmax(sc, cabs(r));
        }
        ok(dd / sc < 1e-6, "%s: Qjj diagonal (max rel diff %.3g < 1e-6)", name, dd / sc);
        tt_cmat_free(Q);
    }
    fclose(f);
    free(dg);
    tt_boxes_free(b);
}

int main(void)
{
    const char *top = getenv("top_srcdir");
    snprintf(vdir, sizeof vdir, "%s/../shared/validation", top ? top : ".");
    panelaero_case("rect_AR2_8x4", 0.5);
    panelaero_case("ttail_4_4_4", 0.2125);
    simplewing();
    printf("1..%d\n", ntest);
    return nfail ? 1 : 0;
}
