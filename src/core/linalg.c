#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include "config.h"
#include "linalg.h"

#ifdef HAVE_OPENBLAS
/* Threaded OpenBLAS rounds differently for each thread count (LU, solves
 * and products alike), and takes its count from OMP_NUM_THREADS: results
 * would change with it. One BLAS thread keeps every result independent of
 * the thread count; the engine's parallelism is its own OpenMP loops, and
 * the large DLM inversion is no slower for it on a loaded two-core host. */
void openblas_set_num_threads(int);
__attribute__((constructor)) static void blas_single_thread(void) { openblas_set_num_threads(1); }
#endif

/* Fortran LAPACK/BLAS entry points (checked at configure time). Character
 * arguments carry gfortran's hidden length arguments (size_t, after the
 * others): leaving them out is undefined behaviour that recent compilers
 * really exploit in the Fortran callee. */
void dgemm_(const char *, const char *, const int *, const int *, const int *, const double *,
            const double *, const int *, const double *, const int *, const double *, double *,
            const int *, size_t, size_t);
void zgemm_(const char *, const char *, const int *, const int *, const int *,
            const double complex *, const double complex *, const int *, const double complex *,
            const int *, const double complex *, double complex *, const int *, size_t, size_t);
void dgesv_(const int *, const int *, double *, const int *, int *, double *, const int *, int *);
void zgesv_(const int *, const int *, double complex *, const int *, int *, double complex *,
            const int *, int *);
void dgetrf_(const int *, const int *, double *, const int *, int *, int *);
void dgetri_(const int *, double *, const int *, const int *, double *, const int *, int *);
void dgetrs_(const char *, const int *, const int *, const double *, const int *, const int *, double *,
             const int *, int *, size_t);
void zgetrf_(const int *, const int *, double complex *, const int *, int *, int *);
void zgetrs_(const char *, const int *, const int *, const double complex *, const int *,
             const int *, double complex *, const int *, int *, size_t);
void zgetri_(const int *, double complex *, const int *, const int *, double complex *,
             const int *, int *);
void dsygvx_(const int *, const char *, const char *, const char *, const int *, double *,
             const int *, double *, const int *, const double *, const double *, const int *,
             const int *, const double *, int *, double *, double *, const int *, double *,
             const int *, int *, int *, int *, size_t, size_t, size_t);
void dgeev_(const char *, const char *, const int *, double *, const int *, double *, double *,
            double *, const int *, double *, const int *, double *, const int *, int *, size_t, size_t);
void zgeev_(const char *, const char *, const int *, double complex *, const int *,
            double complex *, double complex *, const int *, double complex *, const int *,
            double complex *, const int *, double *, int *, size_t, size_t);
void zggev_(const char *, const char *, const int *, double complex *, const int *,
            double complex *, const int *, double complex *, double complex *, double complex *,
            const int *, double complex *, const int *, double complex *, const int *, double *,
            int *, size_t, size_t);

/* LAPACK and BLAS report an illegal argument by calling xerbla_, whose
 * library versions print to the terminal. This one replaces them (the
 * program's definition interposes the shared library's) and only records
 * the first report of the call in progress, which the wrapper then returns
 * as a TT_ELAPACK message. Thread-local, not global: the flutter sweeps
 * call LAPACK from several OpenMP threads at once. */
static _Thread_local struct { char routine[16]; int param; } xerbla_report;

void xerbla_(const char *routine, const int *param, size_t len);

void xerbla_(const char *routine, const int *param, size_t len)
{
    if (xerbla_report.param) return;
    size_t n = 0;
    while (n < len && n + 1 < sizeof xerbla_report.routine && routine[n] && routine[n] != ' ') {
        xerbla_report.routine[n] = (char)toupper((unsigned char)routine[n]);
        n++;
    }
    xerbla_report.routine[n] = '\0';
    xerbla_report.param = *param;
}

static void lapack_begin(void) { xerbla_report.param = 0; }

/* After a LAPACK call: TT_ELAPACK with the routine and parameter that
 * xerbla_ recorded, or with the driver's own negative info when a LAPACK
 * built without an interposable xerbla_ reported only that. */
static int lapack_illegal(const char *who, const char *driver, int info, tt_err *err)
{
    if (xerbla_report.param)
        return TT_ERR(err, TT_ELAPACK, "%s: LAPACK %s: parameter %d had an illegal value", who,
                      xerbla_report.routine, xerbla_report.param);
    if (info < 0)
        return TT_ERR(err, TT_ELAPACK, "%s: LAPACK %s: parameter %d had an illegal value", who,
                      driver, -info);
    return TT_OK;
}

/* tt_mat and tt_cmat differ only in their element type: one definition of
 * tt_mat_alloc/_free/_copy/_zero and tt_cmat_alloc/_free/_copy/_zero. One
 * element more than needed, so that a 0 x n matrix still owns storage. */
#define TT_MATRIX_BASICS(T)                                                        \
    T *T##_alloc(int rows, int cols)                                               \
    {                                                                              \
        if (rows < 0 || cols < 0) return NULL;                                     \
        T *A = malloc(sizeof *A);                                                  \
        if (!A) return NULL;                                                       \
        A->rows = rows;                                                            \
        A->cols = cols;                                                            \
        A->a = calloc((size_t)rows * (size_t)cols + 1, sizeof *A->a);              \
        if (!A->a) { free(A); return NULL; }                                       \
        return A;                                                                  \
    }                                                                              \
    void T##_free(T *A)                                                            \
    {                                                                              \
        if (!A) return;                                                            \
        free(A->a);                                                                \
        free(A);                                                                   \
    }                                                                              \
    T *T##_copy(const T *A)                                                        \
    {                                                                              \
        T *B = T##_alloc(A->rows, A->cols);                                        \
        if (B) memcpy(B->a, A->a, (size_t)A->rows * (size_t)A->cols * sizeof *A->a); \
        return B;                                                                  \
    }                                                                              \
    void T##_zero(T *A) { memset(A->a, 0, (size_t)A->rows * (size_t)A->cols * sizeof *A->a); }

TT_MATRIX_BASICS(tt_mat)
TT_MATRIX_BASICS(tt_cmat)

static int lda(int rows) { return rows > 0 ? rows : 1; }

/* Large matrices on transparent huge pages where the system offers them:
 * the first touch of a fresh 4 KB page is a page fault, which on virtual
 * machines costs more than assembling the entries it holds. */
#define HUGE_ALIGN ((size_t)2 << 20)

tt_cmat *tt_cmat_alloc_huge(int rows, int cols)
{
    size_t bytes = ((size_t)(rows > 0 ? rows : 0) * (size_t)(cols > 0 ? cols : 0) + 1) * sizeof(double complex);
#ifdef MADV_HUGEPAGE
    if (rows >= 0 && cols >= 0 && bytes >= 2 * HUGE_ALIGN) {
        tt_cmat *A = malloc(sizeof *A);
        void *p = NULL;
        if (A && posix_memalign(&p, HUGE_ALIGN, bytes) == 0) {
            madvise(p, bytes, MADV_HUGEPAGE);   /* advice only: failure is harmless */
            memset(p, 0, bytes);
            A->rows = rows;
            A->cols = cols;
            A->a = p;
            return A;
        }
        free(A);
    }
#endif
    return tt_cmat_alloc(rows, cols);
}

void tt_linalg_gemm(char ta, char tb, double alpha, const tt_mat *A, const tt_mat *B,
                    double beta, tt_mat *C)
{
    int m = C->rows, n = C->cols, k = (ta == 'N') ? A->cols : A->rows;
    int la = lda(A->rows), lb = lda(B->rows), lc = lda(C->rows);
    if (m == 0 || n == 0) return;
    dgemm_(&ta, &tb, &m, &n, &k, &alpha, A->a, &la, B->a, &lb, &beta, C->a, &lc, 1, 1);
}

void tt_linalg_zgemm(char ta, char tb, double complex alpha, const tt_cmat *A,
                     const tt_cmat *B, double complex beta, tt_cmat *C)
{
    int m = C->rows, n = C->cols, k = (ta == 'N') ? A->cols : A->rows;
    int la = lda(A->rows), lb = lda(B->rows), lc = lda(C->rows);
    if (m == 0 || n == 0) return;
    zgemm_(&ta, &tb, &m, &n, &k, &alpha, A->a, &la, B->a, &lb, &beta, C->a, &lc, 1, 1);
}

static int check_square(const char *who, int rows, int cols, tt_err *err)
{
    if (rows != cols)
        return TT_ERR(err, TT_EINVAL, "%s: matrix is %d x %d, not square", who, rows, cols);
    return TT_OK;
}

/* The eigen drivers balance the matrix first, and LAPACK's balancing
 * rejects a NaN through xerbla_ and then carries on with its output indices
 * unset; so non-finite entries are refused before the call. `what` names
 * the matrix, `vals` holds rows x cols entries of `per` doubles each. */
static int check_finite(const char *who, const char *what, const double *vals, int rows, int cols,
                        int per, tt_err *err)
{
    size_t n = (size_t)rows * (size_t)cols * (size_t)per;
    for (size_t k = 0; k < n; k++)
        if (!isfinite(vals[k])) {
            size_t e = k / (size_t)per;
            return TT_ERR(err, TT_EINVAL, "%s: entry (%zu, %zu) of %s is not finite", who,
                          e % (size_t)rows + 1, e / (size_t)rows + 1, what);
        }
    return TT_OK;
}

/* tt_linalg_solve (DGESV) and tt_linalg_csolve (ZGESV): one body. */
#define TT_LINALG_SOLVE(NAME, T, GESV, GESV_NAME)                                                    \
    int NAME(T *A, T *B, tt_err *err)                                                                \
    {                                                                                                \
        int n = A->rows, nrhs = B->cols, info, l = lda(n), lb = lda(B->rows);                        \
        if (check_square("solve", A->rows, A->cols, err)) return err->code;                          \
        if (B->rows != n)                                                                            \
            return TT_ERR(err, TT_EINVAL, "solve: right-hand side has %d rows, expected %d", B->rows, n); \
        if (n == 0) return TT_OK;                                                                    \
        int *ipiv = malloc((size_t)n * sizeof *ipiv);                                                \
        if (!ipiv) return TT_ERR(err, TT_ENOMEM, "solve: out of memory");                            \
        lapack_begin();                                                                              \
        GESV(&n, &nrhs, A->a, &l, ipiv, B->a, &lb, &info);                                           \
        free(ipiv);                                                                                  \
        if (lapack_illegal("solve", GESV_NAME, info, err)) return err->code;                         \
        if (info > 0) return TT_ERR(err, TT_ESING, "solve: matrix is singular (pivot %d is zero)", info); \
        return TT_OK;                                                                                \
    }

TT_LINALG_SOLVE(tt_linalg_solve, tt_mat, dgesv_, "DGESV")
TT_LINALG_SOLVE(tt_linalg_csolve, tt_cmat, zgesv_, "ZGESV")

int tt_linalg_inv(tt_mat *A, tt_err *err)
{
    int n = A->rows, info, l = lda(n), lwork = -1;
    double q;
    if (check_square("inverse", A->rows, A->cols, err)) return err->code;
    if (n == 0) return TT_OK;
    int *ipiv = malloc((size_t)n * sizeof *ipiv);
    if (!ipiv) return TT_ERR(err, TT_ENOMEM, "inverse: out of memory");
    lapack_begin();
    dgetrf_(&n, &n, A->a, &l, ipiv, &info);
    if (lapack_illegal("inverse", "DGETRF", info, err)) { free(ipiv); return err->code; }
    if (info > 0) { free(ipiv); return TT_ERR(err, TT_ESING, "inverse: matrix is singular"); }
    dgetri_(&n, A->a, &l, ipiv, &q, &lwork, &info);
    lwork = (int)q;
    double *work = malloc((size_t)(lwork > 1 ? lwork : 1) * sizeof *work);
    if (!work) { free(ipiv); return TT_ERR(err, TT_ENOMEM, "inverse: out of memory"); }
    dgetri_(&n, A->a, &l, ipiv, work, &lwork, &info);
    free(work);
    free(ipiv);
    if (lapack_illegal("inverse", "DGETRI", info, err)) return err->code;
    if (info != 0) return TT_ERR(err, TT_ESING, "inverse: matrix is singular");
    return TT_OK;
}

/* The inverse as LU factors and solves for blocks of the identity's
 * columns, polling Ctrl-C between blocks: a large inverse then answers an
 * interrupt within one factorisation plus one block, where DGETRI is one
 * call of seconds on the finest lattices. */
int tt_linalg_inv_polled(tt_mat *A, tt_err *err)
{
    enum { BLOCK = 128 };
    int n = A->rows, info, l = lda(n);
    if (check_square("inverse", A->rows, A->cols, err)) return err->code;
    if (n == 0) return TT_OK;
    int *ipiv = malloc((size_t)n * sizeof *ipiv);
    tt_mat *LU = tt_mat_copy(A);
    if (!ipiv || !LU) { free(ipiv); tt_mat_free(LU); return TT_ERR(err, TT_ENOMEM, "inverse: out of memory"); }
    lapack_begin();
    dgetrf_(&n, &n, LU->a, &l, ipiv, &info);
    int rc = TT_OK;
    if (lapack_illegal("inverse", "DGETRF", info, err)) rc = err->code;
    else if (info > 0) rc = TT_ERR(err, TT_ESING, "inverse: matrix is singular");
    tt_mat_zero(A);
    for (int j0 = 0; !rc && j0 < n; j0 += BLOCK) {
        if (tt_interrupt_pending()) { rc = TT_ERR(err, TT_EINTR, "interrupted"); break; }
        int nb = n - j0 < BLOCK ? n - j0 : BLOCK;
        for (int j = j0; j < j0 + nb; j++) A->a[(size_t)j * l + j] = 1;
        dgetrs_("N", &n, &nb, LU->a, &l, ipiv, A->a + (size_t)j0 * l, &l, &info, 1);
        if (lapack_illegal("inverse", "DGETRS", info, err)) rc = err->code;
    }
    free(ipiv);
    tt_mat_free(LU);
    return rc;
}

int tt_linalg_cinv(tt_cmat *A, tt_err *err)
{
    int n = A->rows, info, l = lda(n), lwork = -1;
    double complex q;
    if (check_square("inverse", A->rows, A->cols, err)) return err->code;
    if (n == 0) return TT_OK;
    int *ipiv = malloc((size_t)n * sizeof *ipiv);
    if (!ipiv) return TT_ERR(err, TT_ENOMEM, "inverse: out of memory");
    lapack_begin();
    zgetrf_(&n, &n, A->a, &l, ipiv, &info);
    if (lapack_illegal("inverse", "ZGETRF", info, err)) { free(ipiv); return err->code; }
    if (info > 0) { free(ipiv); return TT_ERR(err, TT_ESING, "inverse: matrix is singular"); }
    zgetri_(&n, A->a, &l, ipiv, &q, &lwork, &info);
    lwork = (int)creal(q);
    double complex *work = malloc((size_t)(lwork > 1 ? lwork : 1) * sizeof *work);
    if (!work) { free(ipiv); return TT_ERR(err, TT_ENOMEM, "inverse: out of memory"); }
    zgetri_(&n, A->a, &l, ipiv, work, &lwork, &info);
    free(work);
    free(ipiv);
    if (lapack_illegal("inverse", "ZGETRI", info, err)) return err->code;
    if (info != 0) return TT_ERR(err, TT_ESING, "inverse: matrix is singular");
    return TT_OK;
}

tt_clu *tt_clu_alloc(int n)
{
    if (n < 0) return NULL;
    tt_clu *lu = calloc(1, sizeof *lu);
    if (!lu) return NULL;
    lu->n = n;
    lu->A = tt_cmat_alloc_huge(n, n);
    lu->ipiv = malloc((size_t)(n > 0 ? n : 1) * sizeof *lu->ipiv);
    if (!lu->A || !lu->ipiv) { tt_clu_free(lu); return NULL; }
    return lu;
}

void tt_clu_free(tt_clu *lu)
{
    if (!lu) return;
    tt_cmat_free(lu->A);
    free(lu->ipiv);
    free(lu);
}

int tt_clu_set(tt_clu *lu, const tt_cmat *A, tt_err *err)
{
    if (A->rows != lu->n || A->cols != lu->n)
        return TT_ERR(err, TT_EINVAL, "LU: matrix must be %d x %d (got %d x %d)", lu->n, lu->n,
                      A->rows, A->cols);
    memcpy(lu->A->a, A->a, (size_t)lu->n * (size_t)lu->n * sizeof *A->a);
    lu->factored = 0;
    return TT_OK;
}

int tt_clu_factor(tt_clu *lu, tt_err *err)
{
    int n = lu->n, l = lda(n), info;
    lu->factored = 0;
    if (n == 0) { lu->factored = 1; return TT_OK; }
    lapack_begin();
    zgetrf_(&n, &n, lu->A->a, &l, lu->ipiv, &info);
    if (lapack_illegal("LU", "ZGETRF", info, err)) return err->code;
    if (info > 0) return TT_ERR(err, TT_ESING, "LU: matrix is singular (pivot %d is zero)", info);
    lu->factored = 1;
    return TT_OK;
}

int tt_clu_solve(const tt_clu *lu, char op, tt_cmat *B, tt_err *err)
{
    if (!lu->factored) return TT_ERR(err, TT_EINVAL, "LU: solve before the factorisation");
    if (op != 'N' && op != 'T' && op != 'C')
        return TT_ERR(err, TT_EINVAL, "LU: op must be N, T or C (got %c)", op);
    if (B->rows != lu->n)
        return TT_ERR(err, TT_EINVAL, "LU: right-hand side must have %d rows (got %d)", lu->n, B->rows);
    int n = lu->n, nrhs = B->cols, l = lda(n), info;
    if (n == 0 || nrhs == 0) return TT_OK;
    lapack_begin();
    zgetrs_(&op, &n, &nrhs, lu->A->a, &l, lu->ipiv, B->a, &l, &info, 1);
    if (lapack_illegal("LU", "ZGETRS", info, err)) return err->code;
    return TT_OK;
}

int tt_clu_inverse(const tt_clu *lu, tt_cmat *Ainv, tt_err *err)
{
    if (!lu->factored) return TT_ERR(err, TT_EINVAL, "LU: inverse before the factorisation");
    if (Ainv->rows != lu->n || Ainv->cols != lu->n)
        return TT_ERR(err, TT_EINVAL, "LU: inverse must be %d x %d", lu->n, lu->n);
    int n = lu->n, l = lda(n), info, lwork = -1;
    if (n == 0) return TT_OK;
    memcpy(Ainv->a, lu->A->a, (size_t)n * (size_t)n * sizeof *Ainv->a);
    double complex q;
    lapack_begin();
    zgetri_(&n, Ainv->a, &l, lu->ipiv, &q, &lwork, &info);
    lwork = (int)creal(q);
    double complex *work = malloc((size_t)(lwork > 1 ? lwork : 1) * sizeof *work);
    if (!work) return TT_ERR(err, TT_ENOMEM, "inverse: out of memory");
    zgetri_(&n, Ainv->a, &l, lu->ipiv, work, &lwork, &info);
    free(work);
    if (lapack_illegal("inverse", "ZGETRI", info, err)) return err->code;
    if (info != 0) return TT_ERR(err, TT_ESING, "inverse: matrix is singular");
    return TT_OK;
}

/* The routines below make one allocation for their fixed-size scratch and one
 * for the LAPACK workspace (sized by a single lwork = -1 query), so calling
 * them in a loop costs two malloc/free pairs per call and no reallocations. */

int tt_linalg_sygv_lowest(const tt_mat *K, const tt_mat *M, int n, double *w, tt_mat *V,
                          tt_err *err)
{
    int N = K->rows, itype = 1, il = 1, iu = n, m = 0, info, l = lda(N), lwork = -1;
    /* abstol = 2 * safe minimum: the most accurate small eigenvalues
     * (dsygvx documentation), which matter for low frequencies next to
     * stiff local modes. */
    double vl = 0, vu = 0, abstol = 2 * DBL_MIN, q;
    if (check_square("eigen", K->rows, K->cols, err)) return err->code;
    if (M->rows != N || M->cols != N)
        return TT_ERR(err, TT_EINVAL, "eigen: mass matrix is %d x %d, stiffness %d x %d", M->rows, M->cols, N, N);
    if (n < 1 || n > N) return TT_ERR(err, TT_EINVAL, "eigen: asked for %d pairs of a %d-DOF system", n, N);
    if (V->rows != N || V->cols < n) return TT_ERR(err, TT_EINVAL, "eigen: vector matrix has the wrong size");
    if (check_finite("eigen", "the stiffness matrix", K->a, N, N, 1, err) ||
        check_finite("eigen", "the mass matrix", M->a, N, N, 1, err))
        return err->code;
    size_t nn = (size_t)N * N;
    double *blk = malloc((2 * nn + N) * sizeof *blk), *work = NULL;
    int *iblk = malloc((size_t)6 * N * sizeof *iblk);
    int rc = TT_OK;
    if (!blk || !iblk) { rc = TT_ERR(err, TT_ENOMEM, "eigen: out of memory"); goto done; }
    double *A = blk, *B = blk + nn, *wall = blk + 2 * nn;
    int *iwork = iblk, *ifail = iblk + 5 * N;
    memcpy(A, K->a, nn * sizeof *A);
    memcpy(B, M->a, nn * sizeof *B);
    lapack_begin();
    dsygvx_(&itype, "V", "I", "U", &N, A, &l, B, &l, &vl, &vu, &il, &iu, &abstol, &m, wall,
            V->a, &l, &q, &lwork, iwork, ifail, &info, 1, 1, 1);
    if (lapack_illegal("eigen", "DSYGVX", info, err)) { rc = err->code; goto done; }
    lwork = (int)q;
    work = malloc((size_t)(lwork > 1 ? lwork : 1) * sizeof *work);
    if (!work) { rc = TT_ERR(err, TT_ENOMEM, "eigen: out of memory"); goto done; }
    dsygvx_(&itype, "V", "I", "U", &N, A, &l, B, &l, &vl, &vu, &il, &iu, &abstol, &m, wall,
            V->a, &l, work, &lwork, iwork, ifail, &info, 1, 1, 1);
    if (lapack_illegal("eigen", "DSYGVX", info, err)) rc = err->code;
    else if (info > N) rc = TT_ERR(err, TT_EINVAL, "eigen: mass matrix is not positive definite (minor %d)", info - N);
    else if (info > 0) rc = TT_ERR(err, TT_ECONV, "eigen: %d eigenvectors failed to converge", info);
    else memcpy(w, wall, (size_t)n * sizeof *w);
done:
    free(blk);
    free(iblk);
    free(work);
    return rc;
}

int tt_linalg_eig(const tt_mat *A, double complex *w, tt_cmat *V, tt_err *err)
{
    int n = A->rows, info, l = lda(n), lwork = -1, one = 1;
    double q;
    if (check_square("eig", A->rows, A->cols, err)) return err->code;
    if (n == 0) return TT_OK;
    if (V && (V->rows != n || V->cols != n)) return TT_ERR(err, TT_EINVAL, "eig: vector matrix has the wrong size");
    if (check_finite("eig", "the matrix", A->a, n, n, 1, err)) return err->code;
    size_t nn = (size_t)n * n;
    double *blk = malloc(((V ? 2 : 1) * nn + 2 * (size_t)n) * sizeof *blk), *work = NULL;
    int rc = TT_OK;
    const char *jobv = V ? "V" : "N";
    int ldv = V ? l : 1;
    if (!blk) return TT_ERR(err, TT_ENOMEM, "eig: out of memory");
    double *B = blk, *wr = blk + nn, *wi = wr + n, *vr = V ? wi + n : NULL;
    memcpy(B, A->a, nn * sizeof *B);
    lapack_begin();
    dgeev_("N", jobv, &n, B, &l, wr, wi, NULL, &one, vr, &ldv, &q, &lwork, &info, 1, 1);
    if (lapack_illegal("eig", "DGEEV", info, err)) { rc = err->code; goto done; }
    lwork = (int)q;
    work = malloc((size_t)(lwork > 1 ? lwork : 1) * sizeof *work);
    if (!work) { rc = TT_ERR(err, TT_ENOMEM, "eig: out of memory"); goto done; }
    dgeev_("N", jobv, &n, B, &l, wr, wi, NULL, &one, vr, &ldv, work, &lwork, &info, 1, 1);
    if (lapack_illegal("eig", "DGEEV", info, err)) { rc = err->code; goto done; }
    if (info > 0) { rc = TT_ERR(err, TT_ECONV, "eig: QR algorithm failed to converge"); goto done; }
    for (int j = 0; j < n; j++) w[j] = wr[j] + I * wi[j];
    if (V) {
        /* dgeev packs a conjugate pair as two real columns (re, im). */
        for (int j = 0; j < n; j++) {
            if (wi[j] != 0 && j + 1 < n) {
                for (int i = 0; i < n; i++) {
                    double re = vr[i + (size_t)j * n], im = vr[i + (size_t)(j + 1) * n];
                    TT_AT(V, i, j) = re + I * im;
                    TT_AT(V, i, j + 1) = re - I * im;
                }
                j++;
            } else {
                for (int i = 0; i < n; i++) TT_AT(V, i, j) = vr[i + (size_t)j * n];
            }
        }
    }
done:
    free(blk);
    free(work);
    return rc;
}

int tt_linalg_ceig(const tt_cmat *A, double complex *w, tt_cmat *V, tt_err *err)
{
    int n = A->rows, info, l = lda(n), lwork = -1, one = 1;
    double complex q;
    if (check_square("eig", A->rows, A->cols, err)) return err->code;
    if (n == 0) return TT_OK;
    if (V && (V->rows != n || V->cols != n)) return TT_ERR(err, TT_EINVAL, "eig: vector matrix has the wrong size");
    if (check_finite("eig", "the matrix", (const double *)A->a, n, n, 2, err)) return err->code;
    size_t nn = (size_t)n * n;
    /* One block: the copy of A, then 2n reals of rwork (n complex slots). */
    double complex *B = malloc((nn + n) * sizeof *B), *work = NULL;
    double *rwork = (double *)(B + nn);
    const char *jobv = V ? "V" : "N";
    int ldv = V ? l : 1, rc = TT_OK;
    if (!B) return TT_ERR(err, TT_ENOMEM, "eig: out of memory");
    memcpy(B, A->a, nn * sizeof *B);
    lapack_begin();
    zgeev_("N", jobv, &n, B, &l, w, NULL, &one, V ? V->a : NULL, &ldv, &q, &lwork, rwork, &info, 1, 1);
    if (lapack_illegal("eig", "ZGEEV", info, err)) { rc = err->code; goto done; }
    lwork = (int)creal(q);
    work = malloc((size_t)(lwork > 1 ? lwork : 1) * sizeof *work);
    if (!work) { rc = TT_ERR(err, TT_ENOMEM, "eig: out of memory"); goto done; }
    zgeev_("N", jobv, &n, B, &l, w, NULL, &one, V ? V->a : NULL, &ldv, work, &lwork, rwork, &info, 1, 1);
    if (lapack_illegal("eig", "ZGEEV", info, err)) rc = err->code;
    else if (info > 0) rc = TT_ERR(err, TT_ECONV, "eig: QR algorithm failed to converge");
done:
    free(B);
    free(work);
    return rc;
}

int tt_linalg_cggev(const tt_cmat *A, const tt_cmat *B, double complex *alpha,
                    double complex *beta, tt_cmat *V, tt_err *err)
{
    int n = A->rows, info, l = lda(n), lwork = -1, one = 1;
    double complex q;
    if (check_square("eig", A->rows, A->cols, err)) return err->code;
    if (B->rows != n || B->cols != n) return TT_ERR(err, TT_EINVAL, "eig: B is %d x %d, A is %d x %d", B->rows, B->cols, n, n);
    if (n == 0) return TT_OK;
    if (V && (V->rows != n || V->cols != n)) return TT_ERR(err, TT_EINVAL, "eig: vector matrix has the wrong size");
    if (check_finite("eig", "A", (const double *)A->a, n, n, 2, err) ||
        check_finite("eig", "B", (const double *)B->a, n, n, 2, err))
        return err->code;
    size_t nn = (size_t)n * n;
    /* One block: copies of A and B, then 8n reals of rwork (4n complex). */
    double complex *A2 = malloc((2 * nn + 4 * (size_t)n) * sizeof *A2), *work = NULL;
    double complex *B2 = A2 + nn;
    double *rwork = (double *)(A2 + 2 * nn);
    const char *jobv = V ? "V" : "N";
    int ldv = V ? l : 1, rc = TT_OK;
    if (!A2) return TT_ERR(err, TT_ENOMEM, "eig: out of memory");
    memcpy(A2, A->a, nn * sizeof *A2);
    memcpy(B2, B->a, nn * sizeof *B2);
    lapack_begin();
    zggev_("N", jobv, &n, A2, &l, B2, &l, alpha, beta, NULL, &one, V ? V->a : NULL, &ldv,
           &q, &lwork, rwork, &info, 1, 1);
    if (lapack_illegal("eig", "ZGGEV", info, err)) { rc = err->code; goto done; }
    lwork = (int)creal(q);
    work = malloc((size_t)(lwork > 1 ? lwork : 1) * sizeof *work);
    if (!work) { rc = TT_ERR(err, TT_ENOMEM, "eig: out of memory"); goto done; }
    zggev_("N", jobv, &n, A2, &l, B2, &l, alpha, beta, NULL, &one, V ? V->a : NULL, &ldv,
           work, &lwork, rwork, &info, 1, 1);
    if (lapack_illegal("eig", "ZGGEV", info, err)) { rc = err->code; goto done; }
    if (info > 0) { rc = TT_ERR(err, TT_ECONV, "eig: QZ iteration failed (info %d)", info); goto done; }
    if (V) {
        /* zggev scales each vector to |re| + |im| = 1 in its largest
         * component; rescale to unit 2-norm like tt_linalg_eig. */
        for (int j = 0; j < n; j++) {
            double s = 0;
            for (int i = 0; i < n; i++) s += creal(TT_AT(V, i, j)) * creal(TT_AT(V, i, j)) +
                                             cimag(TT_AT(V, i, j)) * cimag(TT_AT(V, i, j));
            if (s > 0) {
                s = 1 / sqrt(s);
                for (int i = 0; i < n; i++) TT_AT(V, i, j) *= s;
            }
        }
    }
done:
    free(A2);
    free(work);
    return rc;
}
