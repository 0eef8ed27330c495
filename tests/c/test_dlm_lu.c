/* The LU path of the DLM: tt_clu against the LAPACK drivers, the AIC of a
 * list of k against one k at a time (bit for bit), solves with the factors
 * against Qjj = -A^-1, results independent of the thread count, progress
 * of tt_aero_gaf per k, and Ctrl-C inside the assembly. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include "model/model.h"
#include "aero/aero.h"
#include "structure/structure.h"
#include "tap.h"

static double rnd(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffff) / 65536.0 - 0.5;
}

static double maxdiff(const tt_cmat *A, const tt_cmat *B, double *amax)
{
    double d = 0, m = 0;
    for (size_t i = 0; i < (size_t)A->rows * A->cols; i++) {
        d = fmax(d, cabs(A->a[i] - B->a[i]));
        m = fmax(m, cabs(B->a[i]));
    }
    if (amax) *amax = m;
    return d;
}

static void clu_basics(void)
{
    unsigned seed = 7;
    int n = 6;
    tt_cmat *A = tt_cmat_alloc(n, n), *B = tt_cmat_alloc(n, 2);
    for (int i = 0; i < n * n; i++) A->a[i] = rnd(&seed) + I * rnd(&seed) + (i % (n + 1) == 0 ? 3 : 0);
    for (int i = 0; i < 2 * n; i++) B->a[i] = rnd(&seed) + I * rnd(&seed);
    tt_err err = { 0 };
    tt_clu *lu = tt_clu_alloc(n);
    tt_cmat *X = tt_cmat_copy(B);
    tap_ok(tt_clu_solve(lu, 'N', X, &err) == TT_EINVAL && strstr(err.msg, "before the factorisation"),
           "solve before the factorisation: %s", err.msg);
    tap_ok(tt_clu_set(lu, A, &err) == TT_OK && tt_clu_factor(lu, &err) == TT_OK, "factor a 6 x 6 matrix");
    tt_clu_solve(lu, 'N', X, &err);
    tt_cmat *Ac = tt_cmat_copy(A), *Y = tt_cmat_copy(B);
    tt_linalg_csolve(Ac, Y, &err);
    tap_ok(maxdiff(X, Y, NULL) < 1e-14, "A X = B by the factors agrees with ZGESV");
    /* A^T X = B: check the residual */
    tt_cmat *Z = tt_cmat_copy(B), *R = tt_cmat_alloc(n, 2);
    tt_clu_solve(lu, 'T', Z, &err);
    tt_linalg_zgemm('T', 'N', 1, A, Z, 0, R);
    tap_ok(maxdiff(R, B, NULL) < 1e-13, "A^T X = B: residual below 1e-13");
    tt_cmat *Ai = tt_cmat_alloc(n, n), *Aj = tt_cmat_copy(A);
    tt_clu_inverse(lu, Ai, &err);
    tt_linalg_cinv(Aj, &err);
    tap_ok(maxdiff(Ai, Aj, NULL) == 0, "inverse from the factors = tt_linalg_cinv, bit for bit");
    tap_ok(tt_clu_solve(lu, 'X', Z, &err) == TT_EINVAL, "unknown op refused: %s", err.msg);
    tt_cmat *S = tt_cmat_alloc(n, n);   /* zero: singular */
    tt_clu_set(lu, S, &err);
    tap_ok(tt_clu_factor(lu, &err) == TT_ESING && !lu->factored, "a singular matrix: %s", err.msg);
    tt_clu_free(NULL);
    tt_clu_free(lu);
    tt_cmat_free(A); tt_cmat_free(B); tt_cmat_free(X); tt_cmat_free(Ac); tt_cmat_free(Y);
    tt_cmat_free(Z); tt_cmat_free(R); tt_cmat_free(Ai); tt_cmat_free(Aj); tt_cmat_free(S);
}

/* a wing with dihedral and taper plus a fin, off the floor plane */
static tt_aero *config(int ns, int nc)
{
    tt_aero *a = tt_aero_alloc();
    tt_err err = { 0 };
    tt_surface s;
    memset(&s, 0, sizeof s);
    strcpy(s.name, "wing");
    double le[2][3] = { { 0, -1.5, 0.4 }, { 0.3, 1.5, 0.6 } };
    memcpy(s.le, le, sizeof le);
    s.chord[0] = 1; s.chord[1] = 0.6;
    s.nspan = ns; s.nchord = nc;
    tt_aero_add_surface(a, &s, &err);
    strcpy(s.name, "fin");
    double lf[2][3] = { { 2, 0, 0.5 }, { 2.4, 0, 1.5 } };
    memcpy(s.le, lf, sizeof lf);
    s.chord[0] = 0.8; s.chord[1] = 0.5;
    s.nspan = ns / 2; s.nchord = nc;
    tt_aero_add_surface(a, &s, &err);
    return a;
}

static void ajj_list(void)
{
    tt_aero *a = config(10, 4);
    tt_err err = { 0 };
    tt_aero_opts o = { 0 };
    o.floor = 1;
    for (int quartic = 0; quartic < 2; quartic++) {
        o.quartic = quartic;
        o.mach = quartic ? 0.6 : 0;
        tt_boxes *b;
        tt_aero_boxes(a, &o, &b, &err);
        double kd[3] = { 0.7, 0, 2.5 };
        tt_cmat *A[3], *B = tt_cmat_alloc(b->n, b->n);
        for (int i = 0; i < 3; i++) A[i] = tt_cmat_alloc(b->n, b->n);
        tap_ok(tt_dlm_ajj_list(b, kd, 3, &o, A, &err) == TT_OK, "%s: AICs of three k together",
               quartic ? "quartic, M 0.6" : "parabolic");
        int same = 1;
        for (int i = 0; i < 3; i++) {
            tt_dlm_ajj(b, kd[i], &o, B, &err);
            same &= maxdiff(A[i], B, NULL) == 0;
        }
        tap_ok(same, "each equals the AIC of its k alone, bit for bit");
        /* the factors against Qjj */
        tt_clu *lu;
        tap_ok(tt_dlm_factor(b, kd[2], &o, &lu, &err) == TT_OK, "factors at k = %g", kd[2]);
        tt_cmat *Q;
        tt_dlm_qjj(b, kd[2], &o, &Q, &err);
        tt_cmat *W = tt_cmat_alloc(b->n, 3), *X, *QW = tt_cmat_alloc(b->n, 3);
        unsigned seed = 3;
        for (int i = 0; i < 3 * b->n; i++) W->a[i] = rnd(&seed) + I * rnd(&seed);
        X = tt_cmat_copy(W);
        tt_clu_solve(lu, 'N', X, &err);
        for (int i = 0; i < 3 * b->n; i++) X->a[i] = -X->a[i];
        tt_linalg_zgemm('N', 'N', 1, Q, W, 0, QW);
        double m, d = maxdiff(X, QW, &m);
        tap_ok(d <= 1e-12 * m, "-A^-1 w by the factors = Qjj w (max |d| / max = %.2g)", d / m);
        tt_clu_free(lu);
        tt_cmat_free(Q); tt_cmat_free(W); tt_cmat_free(X); tt_cmat_free(QW);
        for (int i = 0; i < 3; i++) tt_cmat_free(A[i]);
        tt_cmat_free(B);
        tt_boxes_free(b);
    }
    tt_aero_free(a);
}

/* above the threshold for a parallel assembly */
static void threads(void)
{
#ifdef _OPENMP
    tt_aero *a = config(24, 8);
    tt_err err = { 0 };
    tt_aero_opts o = { 0 };
    o.floor = 1;
    tt_boxes *b;
    tt_aero_boxes(a, &o, &b, &err);
    tt_cmat *A1 = tt_cmat_alloc(b->n, b->n), *A2 = tt_cmat_alloc(b->n, b->n);
    int nt = omp_get_max_threads();
    omp_set_num_threads(1);
    tt_dlm_ajj(b, 0.9, &o, A1, &err);
    omp_set_num_threads(2);
    tt_dlm_ajj(b, 0.9, &o, A2, &err);
    omp_set_num_threads(nt);
    tap_ok(maxdiff(A1, A2, NULL) == 0, "%d boxes: the same AIC with 1 and 2 threads, bit for bit", b->n);
    tt_interrupt_raise();
    int rc = tt_dlm_ajj(b, 0.9, &o, A1, &err);
    tt_interrupt_clear();
    tap_ok(rc == TT_EINTR && strcmp(err.msg, "interrupted") == 0, "Ctrl-C in the assembly: %s", err.msg);
    tt_cmat_free(A1); tt_cmat_free(A2);
    tt_boxes_free(b);
    tt_aero_free(a);
#else
    tap_skip("no OpenMP", "threads");
#endif
}

/* progress of tt_aero_gaf: stage "GAFs", 0 then one step per k */
static int calls, last_done, last_total, bad_stage;

static void progress(void *ctx, const char *stage, int done, int total)
{
    (void)ctx;
    calls++;
    if (strcmp(stage, "GAFs") != 0 || done < last_done) bad_stage = 1;
    last_done = done;
    last_total = total;
}

static void gaf_progress(void)
{
    tt_model *m = tt_model_alloc("w", 0.5);
    tt_err err = { 0 };
    double hub[3] = { 0.25, 0, 1 }, J[6] = { 1, 2, 3, 0, 0, 0 }, cg[3] = { 0 };
    double kk[6] = { 0, 0, 1000, 0, 500, 0 };
    int node = tt_struct_add_node(m->st, "hub", hub, &err);
    tt_struct_add_mass(m->st, node, 10, J, cg, &err);
    tt_struct_add_spring(m->st, "s", node, kk, &err);
    tt_struct_clamp(m->st, node, 1 | 2 | 8 | 32, &err);
    tt_surface s;
    memset(&s, 0, sizeof s);
    strcpy(s.name, "wing");
    double le[2][3] = { { 0, -2, 1 }, { 0, 2, 1 } };
    memcpy(s.le, le, sizeof le);
    s.chord[0] = s.chord[1] = 1;
    s.nspan = 16; s.nchord = 4;
    strcpy(s.structure, "hub");
    tt_aero_add_surface(m->aero, &s, &err);
    tt_modes *md;
    if (tt_modes_compute(m->st, 2, &md, &err)) { tap_ok(0, "modes: %s", err.msg); return; }
    tt_aero_opts o = { 0 };
    o.progress = (tt_progress){ progress, NULL };
    double k[5] = { 0, 0.1, 0.2, 0.5, 1 };
    tt_cmat *Q[5];
    int rc = tt_model_gaf(m, md, 2, k, 5, &o, Q, &err);
    tap_ok(rc == TT_OK && calls == 6 && last_done == 5 && last_total == 5 && !bad_stage,
           "progress: stage GAFs, 0 then one step per k (%d calls, %d of %d)", calls, last_done, last_total);
    /* one k at a time gives the same GAFs (a fresh model revision: no cache) */
    int same = 1;
    tt_model_touch(m);
    for (int i = 0; i < 5 && rc == TT_OK; i++) {
        tt_cmat *Qi;
        tt_model_gaf(m, md, 2, &k[i], 1, &o, &Qi, &err);
        same &= maxdiff(Qi, Q[i], NULL) == 0;
        tt_cmat_free(Qi);
    }
    tap_ok(same, "GAFs of a list of k = one k at a time, bit for bit");
    /* the wing is mirror symmetric: tt_aero_gaf solves the two halves of A;
     * the full factors give the same GAFs */
    tt_boxes *b;
    tt_boxmodes *bm;
    tt_aero_boxes(m->aero, &o, &b, &err);
    tt_aero_spline(m->aero, m->st, b, md, 2, &bm, &err);
    double worst = 0;
    for (int i = 0; i < 5; i++) {
        tt_clu *lu;
        tt_cmat *Qf;
        tt_dlm_factor(b, k[i] / m->bref, &o, &lu, &err);
        tt_aero_gaf_from_lu(b, bm, lu, k[i] / m->bref, &Qf, &err);
        double qm, d = maxdiff(Q[i], Qf, &qm);
        worst = fmax(worst, d / qm);
        tt_clu_free(lu);
        tt_cmat_free(Qf);
    }
    tap_ok(worst <= 1e-12, "mirror-symmetric wing: halves of A = full factors (max |d| / max = %.2g)", worst);
    tt_boxmodes_free(bm);
    tt_boxes_free(b);
    o.batch_bytes = 1;   /* one AIC at a time */
    tt_model_touch(m);
    tt_cmat *Q1[5];
    tt_model_gaf(m, md, 2, k, 5, &o, Q1, &err);
    same = 1;
    for (int i = 0; i < 5; i++) { same &= maxdiff(Q1[i], Q[i], NULL) == 0; tt_cmat_free(Q1[i]); }
    tap_ok(same && tt_aero_gaf_batch(1000, 12, &o) == 1, "batches of one AIC: the same GAFs");
    int nt = 1;
#ifdef _OPENMP
    nt = omp_get_max_threads();
#endif
    int b288 = tt_aero_gaf_batch(288, 12, NULL), b2560 = tt_aero_gaf_batch(2560, 12, NULL);
    tap_ok(b288 == (nt > 3 ? (nt < 12 ? nt : 12) : 3) && b2560 == (nt < 12 ? nt : 12),
           "default batch: %d AICs of 288 boxes, %d of 2560 (%d threads)", b288, b2560, nt);
    for (int i = 0; i < 5; i++) tt_cmat_free(Q[i]);
    tt_modes_free(md);
    tt_model_free(m);
}

int main(void)
{
    clu_basics();
    ajj_list();
    threads();
    gaf_progress();
    return tap_done();
}
