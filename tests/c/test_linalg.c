/* Unit tests of src/core/linalg.c against matrices with known answers. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "core/linalg.h"
#include "tap.h"

static const double PI = 3.14159265358979323846;

/* Deterministic pseudo-random numbers in [-1, 1). */
static double rnd(void)
{
    static unsigned long s = 12345;
    s = s * 6364136223846793005UL + 1442695040888963407UL;
    return (double)(s >> 11) / 4503599627370496.0 - 1.0;
}

static tt_mat *mat_rows(int r, int c, const double *rowmajor)
{
    tt_mat *A = tt_mat_alloc(r, c);
    for (int i = 0; i < r; i++)
        for (int j = 0; j < c; j++) TT_AT(A, i, j) = rowmajor[i * c + j];
    return A;
}

static tt_cmat *cmat_rows(int r, int c, const double complex *rowmajor)
{
    tt_cmat *A = tt_cmat_alloc(r, c);
    for (int i = 0; i < r; i++)
        for (int j = 0; j < c; j++) TT_AT(A, i, j) = rowmajor[i * c + j];
    return A;
}

static tt_mat *mat_random(int r, int c)
{
    tt_mat *A = tt_mat_alloc(r, c);
    for (size_t k = 0; k < (size_t)r * c; k++) A->a[k] = rnd();
    return A;
}

static tt_cmat *cmat_random(int r, int c)
{
    tt_cmat *A = tt_cmat_alloc(r, c);
    for (size_t k = 0; k < (size_t)r * c; k++) A->a[k] = rnd() + I * rnd();
    return A;
}

static double opd(char t, const tt_mat *A, int i, int k) { return t == 'N' ? TT_AT(A, i, k) : TT_AT(A, k, i); }

static double complex opz(char t, const tt_cmat *A, int i, int k)
{
    if (t == 'N') return TT_AT(A, i, k);
    return t == 'T' ? TT_AT(A, k, i) : conj(TT_AT(A, k, i));
}

static void test_gemm(void)
{
    static const double a[] = { 1, 2, 3, 4, 5, 6 }, b[] = { 7, 8, 9, 10, 11, 12 };
    tt_mat *A = mat_rows(2, 3, a), *B = mat_rows(3, 2, b), *C = tt_mat_alloc(2, 2);
    tt_linalg_gemm('N', 'N', 1.0, A, B, 0.0, C);
    tap_ok(TT_AT(C, 0, 0) == 58 && TT_AT(C, 0, 1) == 64 && TT_AT(C, 1, 0) == 139 && TT_AT(C, 1, 1) == 154,
           "gemm: [1 2 3; 4 5 6] [7 8; 9 10; 11 12] = [58 64; 139 154]");
    tt_mat_free(A); tt_mat_free(B); tt_mat_free(C);

    /* Every transpose combination against a plain triple loop, with alpha
     * and beta both active. */
    const int m = 3, n = 4, k = 5;
    const char ops[] = "NT";
    for (int x = 0; x < 2; x++)
        for (int y = 0; y < 2; y++) {
            char ta = ops[x], tb = ops[y];
            tt_mat *P = ta == 'N' ? mat_random(m, k) : mat_random(k, m);
            tt_mat *Q = tb == 'N' ? mat_random(k, n) : mat_random(n, k);
            tt_mat *R = mat_random(m, n), *R0 = tt_mat_copy(R);
            tt_linalg_gemm(ta, tb, 2.0, P, Q, -0.5, R);
            double dev = 0;
            for (int i = 0; i < m; i++)
                for (int j = 0; j < n; j++) {
                    double s = 0;
                    for (int l = 0; l < k; l++) s += opd(ta, P, i, l) * opd(tb, Q, l, j);
                    dev = fmax(dev, fabs(TT_AT(R, i, j) - (2.0 * s - 0.5 * TT_AT(R0, i, j))));
                }
            tap_ok(dev < 1e-13, "gemm %c%c: 2 op(A) op(B) - C/2 matches the loop (dev %.2g)", ta, tb, dev);
            tt_mat_free(P); tt_mat_free(Q); tt_mat_free(R); tt_mat_free(R0);
        }

    const char zops[] = "NTC";
    const double complex alpha = 1.5 - 0.5 * I, beta = 0.25 + I;
    for (int x = 0; x < 3; x++)
        for (int y = 0; y < 3; y++) {
            char ta = zops[x], tb = zops[y];
            tt_cmat *P = ta == 'N' ? cmat_random(m, k) : cmat_random(k, m);
            tt_cmat *Q = tb == 'N' ? cmat_random(k, n) : cmat_random(n, k);
            tt_cmat *R = cmat_random(m, n), *R0 = tt_cmat_copy(R);
            tt_linalg_zgemm(ta, tb, alpha, P, Q, beta, R);
            double dev = 0;
            for (int i = 0; i < m; i++)
                for (int j = 0; j < n; j++) {
                    double complex s = 0;
                    for (int l = 0; l < k; l++) s += opz(ta, P, i, l) * opz(tb, Q, l, j);
                    dev = fmax(dev, cabs(TT_AT(R, i, j) - (alpha * s + beta * TT_AT(R0, i, j))));
                }
            tap_ok(dev < 1e-13, "zgemm %c%c: alpha op(A) op(B) + beta C matches the loop (dev %.2g)",
                   ta, tb, dev);
            tt_cmat_free(P); tt_cmat_free(Q); tt_cmat_free(R); tt_cmat_free(R0);
        }
}

static void test_solve(void)
{
    tt_err err;
    static const double a[] = { 4, -2, 1, -2, 4, -2, 1, -2, 4 };
    /* B = A [1 0; 2 1; 3 -1], worked by hand. */
    static const double b[] = { 3, -3, 0, 6, 9, -6 }, x[] = { 1, 0, 2, 1, 3, -1 };
    tt_mat *A = mat_rows(3, 3, a), *B = mat_rows(3, 2, b);
    int rc = tt_linalg_solve(A, B, &err);
    double dev = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 2; j++) dev = fmax(dev, fabs(TT_AT(B, i, j) - x[i * 2 + j]));
    tap_ok(rc == TT_OK && dev < 1e-14, "solve: 3x3 system, two right-hand sides (dev %.2g)", dev);
    tt_mat_free(A); tt_mat_free(B);

    /* (2+i  1; -1  3-2i) (1-i; 2i) = (3+i; 3+7i) */
    static const double complex ca[] = { 2 + I, 1, -1, 3 - 2 * I }, cb[] = { 3 + I, 3 + 7 * I };
    tt_cmat *CA = cmat_rows(2, 2, ca), *CB = cmat_rows(2, 1, cb);
    rc = tt_linalg_csolve(CA, CB, &err);
    tap_ok(rc == TT_OK && cabs(CB->a[0] - (1 - I)) < 1e-14 && cabs(CB->a[1] - 2 * I) < 1e-14,
           "csolve: 2x2 complex system gives (1-i, 2i)");
    tt_cmat_free(CA); tt_cmat_free(CB);

    /* A larger diagonally dominant system: residual check. */
    const int n = 60;
    tt_cmat *G = cmat_random(n, n), *X = cmat_random(n, 3);
    for (int i = 0; i < n; i++) TT_AT(G, i, i) += n;
    tt_cmat *R = tt_cmat_alloc(n, 3), *LU = tt_cmat_copy(G);
    tt_linalg_zgemm('N', 'N', 1, G, X, 0, R);
    rc = tt_linalg_csolve(LU, R, &err);
    dev = 0;
    for (size_t k = 0; k < (size_t)n * 3; k++) dev = fmax(dev, cabs(R->a[k] - X->a[k]));
    tap_ok(rc == TT_OK && dev < 1e-12, "csolve: 60x60 system recovers X (dev %.2g)", dev);
    tt_cmat_free(G); tt_cmat_free(X); tt_cmat_free(R); tt_cmat_free(LU);

    tt_mat *Z = tt_mat_alloc(0, 0), *Zb = tt_mat_alloc(0, 1);
    tap_ok(tt_linalg_solve(Z, Zb, &err) == TT_OK, "solve: 0x0 system is a no-op");
    tt_mat_free(Z); tt_mat_free(Zb);
}

static void test_inverse(void)
{
    tt_err err;
    static const double a[] = { 4, 7, 2, 6 }, ai[] = { 0.6, -0.7, -0.2, 0.4 };
    tt_mat *A = mat_rows(2, 2, a);
    int rc = tt_linalg_inv(A, &err);
    double dev = 0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) dev = fmax(dev, fabs(TT_AT(A, i, j) - ai[i * 2 + j]));
    tap_ok(rc == TT_OK && dev < 1e-15, "inv: [4 7; 2 6]^-1 = [0.6 -0.7; -0.2 0.4] (dev %.2g)", dev);
    tt_mat_free(A);

    static const double complex ca[] = { 1, I, 0, 2 }, cai[] = { 1, -0.5 * I, 0, 0.5 };
    tt_cmat *CA = cmat_rows(2, 2, ca);
    rc = tt_linalg_cinv(CA, &err);
    dev = 0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) dev = fmax(dev, cabs(TT_AT(CA, i, j) - cai[i * 2 + j]));
    tap_ok(rc == TT_OK && dev < 1e-15, "cinv: [1 i; 0 2]^-1 = [1 -i/2; 0 1/2] (dev %.2g)", dev);
    tt_cmat_free(CA);

    const int n = 40;
    tt_mat *G = mat_random(n, n), *Gi, *P = tt_mat_alloc(n, n);
    for (int i = 0; i < n; i++) TT_AT(G, i, i) += 4;
    Gi = tt_mat_copy(G);
    rc = tt_linalg_inv(Gi, &err);
    tt_linalg_gemm('N', 'N', 1, G, Gi, 0, P);
    dev = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) dev = fmax(dev, fabs(TT_AT(P, i, j) - (i == j)));
    tap_ok(rc == TT_OK && dev < 1e-12, "inv: A A^-1 = I for a 40x40 matrix (dev %.2g)", dev);
    tt_mat_free(G); tt_mat_free(Gi); tt_mat_free(P);

    /* the polled inverse: more than one block of columns, the same inverse */
    const int m = 300;
    G = mat_random(m, m);
    for (int i = 0; i < m; i++) TT_AT(G, i, i) += 20;
    Gi = tt_mat_copy(G);
    tt_mat *Gp = tt_mat_copy(G);
    rc = tt_linalg_inv(Gi, &err) || tt_linalg_inv_polled(Gp, &err);
    double big = 0;
    dev = 0;
    for (int q = 0; q < m * m; q++) { dev = fmax(dev, fabs(Gp->a[q] - Gi->a[q])); big = fmax(big, fabs(Gi->a[q])); }
    tap_ok(rc == TT_OK && dev < 1e-12 * big, "inv_polled: equals inv on a 300x300 matrix (max |d| %.2g)", dev);
    tt_interrupt_raise();
    rc = tt_linalg_inv_polled(Gp, &err);
    tt_interrupt_clear();
    tap_ok(rc == TT_EINTR && strcmp(err.msg, "interrupted") == 0, "inv_polled: Ctrl-C between blocks gives "
           "TT_EINTR \"interrupted\" (%d %s)", rc, err.msg);
    tt_mat *R = tt_mat_alloc(2, 3);
    tap_ok(tt_linalg_inv_polled(R, &err) == TT_EINVAL, "inv_polled: non-square is TT_EINVAL");
    tt_mat_free(R); tt_mat_free(G); tt_mat_free(Gi); tt_mat_free(Gp);
}

/* Checks K v = w M v, V^T M V = I and the ascending closed-form values. */
static void check_sygv(const char *what, const tt_mat *K, const tt_mat *M, int n, const double *want,
                       double **shape)
{
    tt_err err;
    int N = K->rows;
    double *w = malloc((size_t)n * sizeof *w);
    tt_mat *V = tt_mat_alloc(N, n), *MV = tt_mat_alloc(N, n), *KV = tt_mat_alloc(N, n);
    tt_mat *G = tt_mat_alloc(n, n);
    int rc = tt_linalg_sygv_lowest(K, M, n, w, V, &err);
    tap_ok(rc == TT_OK, "%s: sygv_lowest succeeds", what);
    double dev = 0;
    for (int j = 0; j < n; j++) dev = fmax(dev, fabs(w[j] - want[j]) / want[j]);
    tap_ok(dev < 1e-10, "%s: lowest %d eigenvalues match the closed form (rel dev %.2g)", what, n, dev);
    tt_linalg_gemm('N', 'N', 1, M, V, 0, MV);
    tt_linalg_gemm('N', 'N', 1, K, V, 0, KV);
    tt_linalg_gemm('T', 'N', 1, V, MV, 0, G);
    dev = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) dev = fmax(dev, fabs(TT_AT(G, i, j) - (i == j)));
    tap_ok(dev < 1e-12, "%s: vectors are M-normalised, V^T M V = I (dev %.2g)", what, dev);
    dev = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < N; i++) dev = fmax(dev, fabs(TT_AT(KV, i, j) - w[j] * TT_AT(MV, i, j)) / w[j]);
    tap_ok(dev < 1e-10, "%s: K v = w M v (dev %.2g)", what, dev);
    if (shape) {
        /* Each vector is a multiple of the analytic shape. */
        dev = 0;
        for (int j = 0; j < n; j++) {
            double vs = 0, ss = 0, vv = 0;
            for (int i = 0; i < N; i++) {
                vs += TT_AT(V, i, j) * shape[j][i];
                ss += shape[j][i] * shape[j][i];
                vv += TT_AT(V, i, j) * TT_AT(V, i, j);
            }
            dev = fmax(dev, 1 - fabs(vs) / sqrt(ss * vv));
        }
        tap_ok(dev < 1e-10, "%s: vectors are the analytic mode shapes (1 - |cos| = %.2g)", what, dev);
    }
    free(w);
    tt_mat_free(V); tt_mat_free(MV); tt_mat_free(KV); tt_mat_free(G);
}

static void test_sygv(void)
{
    /* Fixed-free chain of N equal masses m and springs k:
     * omega_j^2 = 4 k/m sin^2((2j-1) pi / (2 (2N+1))). */
    const int N = 12, n = 4;
    const double k = 2.0e4, m = 3.5;
    tt_mat *K = tt_mat_alloc(N, N), *M = tt_mat_alloc(N, N);
    for (int i = 0; i < N; i++) {
        TT_AT(K, i, i) = i < N - 1 ? 2 * k : k;
        if (i + 1 < N) TT_AT(K, i, i + 1) = TT_AT(K, i + 1, i) = -k;
        TT_AT(M, i, i) = m;
    }
    double want[8];
    for (int j = 1; j <= n; j++) {
        double s = sin((2 * j - 1) * PI / (2.0 * (2 * N + 1)));
        want[j - 1] = 4 * k / m * s * s;
    }
    check_sygv("spring-mass chain", K, M, n, want, NULL);
    tt_mat_free(K); tt_mat_free(M);

    /* Fixed-fixed bar in linear elements with a consistent (non-diagonal)
     * mass matrix; both matrices are tridiagonal Toeplitz, so the discrete
     * modes are sin(i theta_j), theta_j = j pi/(N+1), with
     * w_j = (EA/h)(2 - 2cos) / ((rhoA h/6)(4 + 2cos)). */
    const int Nb = 30, nb = 5;
    const double EA = 7.0e7, rhoA = 2.7, L = 1.5, h = L / (Nb + 1);
    K = tt_mat_alloc(Nb, Nb);
    M = tt_mat_alloc(Nb, Nb);
    for (int i = 0; i < Nb; i++) {
        TT_AT(K, i, i) = 2 * EA / h;
        TT_AT(M, i, i) = 4 * rhoA * h / 6;
        if (i + 1 < Nb) {
            TT_AT(K, i, i + 1) = TT_AT(K, i + 1, i) = -EA / h;
            TT_AT(M, i, i + 1) = TT_AT(M, i + 1, i) = rhoA * h / 6;
        }
    }
    double wb[8], shapes[8][30], *sp[8];
    for (int j = 1; j <= nb; j++) {
        double th = j * PI / (Nb + 1), c = cos(th);
        wb[j - 1] = (EA / h) * (2 - 2 * c) / ((rhoA * h / 6) * (4 + 2 * c));
        for (int i = 0; i < Nb; i++) shapes[j - 1][i] = sin((i + 1) * th);
        sp[j - 1] = shapes[j - 1];
    }
    check_sygv("consistent-mass bar", K, M, nb, wb, sp);
    /* The continuum bar: omega_1 = (pi/L) sqrt(EA/rhoA); 30 elements are
     * within 0.2 %. */
    double w1[1];
    tt_mat *V1 = tt_mat_alloc(Nb, 1);
    tt_err err;
    tt_linalg_sygv_lowest(K, M, 1, w1, V1, &err);
    tap_near(sqrt(w1[0]), PI / L * sqrt(EA / rhoA), 2e-3, "consistent-mass bar: omega_1 near the continuum value");
    tt_mat_free(V1);

    /* Error paths. */
    tt_mat *V = tt_mat_alloc(Nb, Nb);
    double w[64];
    tap_ok(tt_linalg_sygv_lowest(K, M, Nb + 1, w, V, &err) == TT_EINVAL && strstr(err.msg, "31"),
           "sygv_lowest: more pairs than DOFs is TT_EINVAL (%s)", err.msg);
    tt_mat *Mneg = tt_mat_copy(M);
    TT_AT(Mneg, 3, 3) = -1;
    int rc = tt_linalg_sygv_lowest(K, Mneg, 2, w, V, &err);
    tap_ok(rc != TT_OK && strstr(err.msg, "positive definite"),
           "sygv_lowest: indefinite mass matrix is refused (%s)", err.msg);
    tt_mat *Kr = tt_mat_alloc(Nb, Nb - 1);
    tap_ok(tt_linalg_sygv_lowest(Kr, M, 2, w, V, &err) == TT_EINVAL, "sygv_lowest: non-square K is TT_EINVAL");
    tt_mat_free(Kr); tt_mat_free(Mneg); tt_mat_free(V);
    tt_mat_free(K); tt_mat_free(M);
}

/* max over columns of |A v - w v| for a complex A. */
static double eig_residual(const tt_cmat *A, const double complex *w, const tt_cmat *V, double *normdev)
{
    int n = A->rows;
    double dev = 0, nd = 0;
    for (int j = 0; j < n; j++) {
        double nrm = 0;
        for (int i = 0; i < n; i++) {
            double complex s = 0;
            for (int l = 0; l < n; l++) s += TT_AT(A, i, l) * TT_AT(V, l, j);
            dev = fmax(dev, cabs(s - w[j] * TT_AT(V, i, j)));
            nrm += creal(TT_AT(V, i, j) * conj(TT_AT(V, i, j)));
        }
        nd = fmax(nd, fabs(sqrt(nrm) - 1));
    }
    *normdev = nd;
    return dev;
}

/* Every wanted value is found among the n computed ones (a permutation). */
static double match_values(int n, const double complex *got, const double complex *want)
{
    double dev = 0;
    int used[16] = { 0 };
    for (int i = 0; i < n; i++) {
        int best = -1;
        for (int j = 0; j < n; j++)
            if (!used[j] && (best < 0 || cabs(got[j] - want[i]) < cabs(got[best] - want[i]))) best = j;
        used[best] = 1;
        dev = fmax(dev, cabs(got[best] - want[i]));
    }
    return dev;
}

static tt_cmat *cmat_of(const tt_mat *A)
{
    tt_cmat *C = tt_cmat_alloc(A->rows, A->cols);
    for (size_t k = 0; k < (size_t)A->rows * A->cols; k++) C->a[k] = A->a[k];
    return C;
}

static void test_eig(void)
{
    tt_err err;
    /* Companion matrix of (x^2 - 2x + 5)(x - 3)(x + 0.5)
     * = x^4 - 4.5 x^3 + 8.5 x^2 - 9.5 x - 7.5: roots 1 +- 2i, 3, -0.5. */
    static const double a[] = { 4.5, -8.5, 9.5, 7.5, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
    const double complex want[] = { 1 + 2 * I, 1 - 2 * I, 3, -0.5 };
    tt_mat *A = mat_rows(4, 4, a);
    double complex w[4], w2[4];
    tt_cmat *V = tt_cmat_alloc(4, 4), *CA = cmat_of(A);
    int rc = tt_linalg_eig(A, w, V, &err);
    double dev = match_values(4, w, want), nd;
    tap_ok(rc == TT_OK && dev < 1e-12, "eig: companion matrix roots 1+-2i, 3, -0.5 (dev %.2g)", dev);
    dev = eig_residual(CA, w, V, &nd);
    tap_ok(dev < 1e-12, "eig: A v = w v for the complex pair and the real roots (dev %.2g)", dev);
    tap_ok(nd < 1e-13, "eig: vectors have unit 2-norm (dev %.2g)", nd);
    int pairs = 0;
    for (int j = 0; j + 1 < 4; j++)
        if (cimag(w[j]) != 0 && cabs(w[j + 1] - conj(w[j])) < 1e-12) {
            double d = 0;
            for (int i = 0; i < 4; i++) d = fmax(d, cabs(TT_AT(V, i, j + 1) - conj(TT_AT(V, i, j))));
            pairs += d < 1e-15;
            j++;
        }
    tap_ok(pairs == 1, "eig: the conjugate pair has conjugate vectors");
    rc = tt_linalg_eig(A, w2, NULL, &err);
    tap_ok(rc == TT_OK && match_values(4, w2, want) < 1e-12, "eig: values only (V = NULL)");
    tt_cmat_free(V); tt_cmat_free(CA);
    tt_mat_free(A);

    /* Complex: A = S T S^-1 with T upper triangular; eigenvalues diag(T). */
    const int n = 5;
    const double complex tw[] = { 1 + I, 2 - I, -1, 0.5 * I, -2 + 3 * I };
    tt_cmat *T = cmat_random(n, n), *S = cmat_random(n, n), *Si, *ST = tt_cmat_alloc(n, n);
    tt_cmat *CZ = tt_cmat_alloc(n, n);
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < i; j++) TT_AT(T, i, j) = 0;
        TT_AT(T, i, i) = tw[i];
        TT_AT(S, i, i) += 3;
    }
    Si = tt_cmat_copy(S);
    tt_linalg_cinv(Si, &err);
    tt_linalg_zgemm('N', 'N', 1, S, T, 0, ST);
    tt_linalg_zgemm('N', 'N', 1, ST, Si, 0, CZ);
    double complex cw[5];
    tt_cmat *CV = tt_cmat_alloc(n, n);
    rc = tt_linalg_ceig(CZ, cw, CV, &err);
    dev = match_values(n, cw, tw);
    tap_ok(rc == TT_OK && dev < 1e-11, "ceig: eigenvalues of S T S^-1 are diag(T) (dev %.2g)", dev);
    dev = eig_residual(CZ, cw, CV, &nd);
    tap_ok(dev < 1e-11 && nd < 1e-13, "ceig: A v = w v, unit vectors (dev %.2g, norm dev %.2g)", dev, nd);

    /* Generalised: A = B S T S^-1, so A v = lambda B v with lambda = diag(T). */
    tt_cmat *B = cmat_random(n, n), *AB = tt_cmat_alloc(n, n);
    for (int i = 0; i < n; i++) TT_AT(B, i, i) += 3;
    tt_linalg_zgemm('N', 'N', 1, B, CZ, 0, AB);
    double complex al[5], be[5], lam[5];
    tt_cmat *GV = tt_cmat_alloc(n, n);
    rc = tt_linalg_cggev(AB, B, al, be, GV, &err);
    for (int j = 0; j < n; j++) lam[j] = al[j] / be[j];
    dev = match_values(n, lam, tw);
    tap_ok(rc == TT_OK && dev < 1e-11, "cggev: alpha/beta = diag(T) (dev %.2g)", dev);
    dev = 0;
    nd = 0;
    for (int j = 0; j < n; j++) {
        double nrm = 0;
        for (int i = 0; i < n; i++) {
            double complex av = 0, bv = 0;
            for (int l = 0; l < n; l++) {
                av += TT_AT(AB, i, l) * TT_AT(GV, l, j);
                bv += TT_AT(B, i, l) * TT_AT(GV, l, j);
            }
            dev = fmax(dev, cabs(be[j] * av - al[j] * bv));
            nrm += creal(TT_AT(GV, i, j) * conj(TT_AT(GV, i, j)));
        }
        nd = fmax(nd, fabs(sqrt(nrm) - 1));
    }
    tap_ok(dev < 1e-11, "cggev: beta A v = alpha B v (dev %.2g)", dev);
    tap_ok(nd < 1e-13, "cggev: vectors have unit 2-norm (dev %.2g)", nd);
    rc = tt_linalg_cggev(AB, B, al, be, NULL, &err);
    for (int j = 0; j < n; j++) lam[j] = al[j] / be[j];
    tap_ok(rc == TT_OK && match_values(n, lam, tw) < 1e-11, "cggev: values only (V = NULL)");

    /* A singular B gives an infinite eigenvalue: beta = 0. */
    static const double complex ia[] = { 1, 0, 0, 1 }, ib[] = { 1, 0, 0, 0 };
    tt_cmat *IA = cmat_rows(2, 2, ia), *IB = cmat_rows(2, 2, ib);
    rc = tt_linalg_cggev(IA, IB, al, be, NULL, &err);
    int inf = (cabs(be[0]) < 1e-14) + (cabs(be[1]) < 1e-14);
    int fin = (cabs(be[0]) > 0.1 && cabs(al[0] / be[0] - 1) < 1e-14) ||
              (cabs(be[1]) > 0.1 && cabs(al[1] / be[1] - 1) < 1e-14);
    tap_ok(rc == TT_OK && inf == 1 && fin, "cggev: B = diag(1, 0) gives lambda = 1 and beta = 0");

    tt_cmat_free(T); tt_cmat_free(S); tt_cmat_free(Si); tt_cmat_free(ST); tt_cmat_free(CZ);
    tt_cmat_free(CV); tt_cmat_free(B); tt_cmat_free(AB); tt_cmat_free(GV);
    tt_cmat_free(IA); tt_cmat_free(IB);
}

static void test_errors(void)
{
    tt_err err;
    static const double s[] = { 1, 2, 2, 4 };
    tt_mat *A = mat_rows(2, 2, s), *B = tt_mat_alloc(2, 1);
    int rc = tt_linalg_solve(A, B, &err);
    tap_ok(rc == TT_ESING && strstr(err.msg, "singular"), "solve: singular matrix is TT_ESING (%s)", err.msg);
    tt_mat_free(A);
    A = mat_rows(2, 2, s);
    rc = tt_linalg_inv(A, &err);
    tap_ok(rc == TT_ESING && strstr(err.msg, "singular"), "inv: singular matrix is TT_ESING (%s)", err.msg);
    tt_mat_free(A);

    static const double complex cs[] = { 1, I, I, -1 };
    tt_cmat *CA = cmat_rows(2, 2, cs), *CB = tt_cmat_alloc(2, 1);
    rc = tt_linalg_csolve(CA, CB, &err);
    tap_ok(rc == TT_ESING && strstr(err.msg, "singular"), "csolve: singular complex matrix is TT_ESING");
    tt_cmat_free(CA);
    CA = cmat_rows(2, 2, cs);
    tap_ok(tt_linalg_cinv(CA, &err) == TT_ESING, "cinv: singular complex matrix is TT_ESING");
    tt_cmat_free(CA);

    tt_mat *R = tt_mat_alloc(2, 3);
    tt_cmat *CR = tt_cmat_alloc(2, 3), *CV = tt_cmat_alloc(2, 2);
    double complex w[3], be[3];
    rc = tt_linalg_solve(R, B, &err);
    tap_ok(rc == TT_EINVAL && strstr(err.msg, "2 x 3"), "solve: non-square is TT_EINVAL (%s)", err.msg);
    tap_ok(tt_linalg_csolve(CR, CB, &err) == TT_EINVAL, "csolve: non-square is TT_EINVAL");
    tap_ok(tt_linalg_inv(R, &err) == TT_EINVAL, "inv: non-square is TT_EINVAL");
    tap_ok(tt_linalg_cinv(CR, &err) == TT_EINVAL, "cinv: non-square is TT_EINVAL");
    tap_ok(tt_linalg_eig(R, w, NULL, &err) == TT_EINVAL, "eig: non-square is TT_EINVAL");
    tap_ok(tt_linalg_ceig(CR, w, NULL, &err) == TT_EINVAL, "ceig: non-square is TT_EINVAL");
    tap_ok(tt_linalg_cggev(CR, CR, w, be, NULL, &err) == TT_EINVAL, "cggev: non-square is TT_EINVAL");
    tap_ok(tt_linalg_cggev(CV, CR, w, be, NULL, &err) == TT_EINVAL, "cggev: B of another size is TT_EINVAL");
    tt_mat *B3 = tt_mat_alloc(3, 1), *S2 = tt_mat_alloc(2, 2);
    rc = tt_linalg_solve(S2, B3, &err);
    tap_ok(rc == TT_EINVAL && strstr(err.msg, "3 rows"), "solve: mismatched right-hand side is TT_EINVAL (%s)",
           err.msg);
    tt_mat_free(R); tt_mat_free(B); tt_mat_free(B3); tt_mat_free(S2);
    tt_cmat_free(CR); tt_cmat_free(CB); tt_cmat_free(CV);
}

/* Standard output and error both go to a temporary file until
 * quiet_end, which returns how many bytes were written meanwhile. */
static int saved_fd[2];
static FILE *quiet_file;

static void quiet_begin(void)
{
    fflush(stdout);
    fflush(stderr);
    quiet_file = tmpfile();
    for (int k = 0; k < 2; k++) {
        saved_fd[k] = dup(k + 1);
        dup2(fileno(quiet_file), k + 1);
    }
}

static long quiet_end(void)
{
    fflush(stdout);
    fflush(stderr);
    for (int k = 0; k < 2; k++) {
        dup2(saved_fd[k], k + 1);
        close(saved_fd[k]);
    }
    fseek(quiet_file, 0, SEEK_END);
    long n = ftell(quiet_file);
    fclose(quiet_file);
    return n;
}

/* LAPACK's complaints come back as messages and never reach the terminal:
 * an illegal argument passes through the program's xerbla_, a NaN is
 * refused before the eigen drivers see it. */
static void test_lapack_quiet(void)
{
    tt_err err;
    tt_mat *A = tt_mat_alloc(2, 2);
    TT_AT(A, 0, 0) = TT_AT(A, 1, 1) = 1;
    double buf[4] = { 0 };
    tt_mat B = { 2, -1, buf };      /* a negative number of right-hand sides */
    quiet_begin();
    int rc = tt_linalg_solve(A, &B, &err);
    long printed = quiet_end();
    tap_ok(rc == TT_ELAPACK && strcmp(err.msg, "solve: LAPACK DGESV: parameter 2 had an illegal value") == 0,
           "solve: an illegal argument is TT_ELAPACK naming the routine and parameter (%s)", err.msg);
    tap_ok(printed == 0, "solve: LAPACK printed nothing (%ld bytes)", printed);

    tt_cmat *W = tt_cmat_alloc(2, 2);
    double complex w[2], beta[2];
    TT_AT(A, 0, 1) = NAN;
    quiet_begin();
    int rce = tt_linalg_eig(A, w, NULL, &err);
    tt_err cerr;
    TT_AT(W, 1, 0) = INFINITY * I;
    int rcc = tt_linalg_cggev(W, W, w, beta, NULL, &cerr);
    printed = quiet_end();
    tap_ok(rce == TT_EINVAL && strcmp(err.msg, "eig: entry (1, 2) of the matrix is not finite") == 0,
           "eig: a NaN entry is refused with its position (%s)", err.msg);
    tap_ok(rcc == TT_EINVAL && strcmp(cerr.msg, "eig: entry (2, 1) of A is not finite") == 0,
           "cggev: an infinite imaginary part is refused (%s)", cerr.msg);
    tap_ok(printed == 0, "eig: LAPACK printed nothing (%ld bytes)", printed);
    tt_mat_free(A);
    tt_cmat_free(W);
}

int main(void)
{
    test_gemm();
    test_solve();
    test_inverse();
    test_sygv();
    test_eig();
    test_errors();
    test_lapack_quiet();
    return tap_done();
}
