/* Dense real and complex matrices (column-major, 0-based) and the LAPACK
 * solvers the engine needs. Every routine that can fail returns a tt_status
 * and fills the tt_err. */
#ifndef TT_LINALG_H
#define TT_LINALG_H

#include <complex.h>
#include <stddef.h>
#include "error.h"

typedef struct tt_mat {
    int rows, cols;
    double *a;              /* a[i + j*rows] */
} tt_mat;

typedef struct tt_cmat {
    int rows, cols;
    double complex *a;
} tt_cmat;

#define TT_AT(A, i, j) ((A)->a[(size_t)(j) * (size_t)(A)->rows + (size_t)(i)])

tt_mat *tt_mat_alloc(int rows, int cols);          /* zero-filled; NULL on failure */
void tt_mat_free(tt_mat *A);
tt_mat *tt_mat_copy(const tt_mat *A);
void tt_mat_zero(tt_mat *A);
tt_cmat *tt_cmat_alloc(int rows, int cols);
void tt_cmat_free(tt_cmat *A);
tt_cmat *tt_cmat_copy(const tt_cmat *A);
/* tt_cmat_alloc for large matrices (zero-filled, tt_cmat_free): on
 * transparent huge pages where the system offers them. */
tt_cmat *tt_cmat_alloc_huge(int rows, int cols);
void tt_cmat_zero(tt_cmat *A);

/* C = alpha op(A) op(B) + beta C, op = 'N' or 'T' ('C' conjugate-transposes
 * complex). The caller makes the shapes conform (C is rows(op A) x cols(op B)). */
void tt_linalg_gemm(char ta, char tb, double alpha, const tt_mat *A, const tt_mat *B,
                    double beta, tt_mat *C);
void tt_linalg_zgemm(char ta, char tb, double complex alpha, const tt_cmat *A,
                     const tt_cmat *B, double complex beta, tt_cmat *C);

/* Solve A X = B in place: A is overwritten by its LU factors, B by X. */
int tt_linalg_solve(tt_mat *A, tt_mat *B, tt_err *err);
int tt_linalg_csolve(tt_cmat *A, tt_cmat *B, tt_err *err);
/* Invert in place. */
int tt_linalg_cinv(tt_cmat *A, tt_err *err);
int tt_linalg_inv(tt_mat *A, tt_err *err);
/* The same inverse by block solves, returning TT_EINTR soon after Ctrl-C. */
int tt_linalg_inv_polled(tt_mat *A, tt_err *err);

/* LU factors of a square complex matrix, made once and reused for any
 * number of solves (the AIC at one k: GAFs, steady loads, T-tail terms).
 * Fill lu->A (n x n, allocated by tt_clu_alloc), factor it in place with
 * tt_clu_factor (LAPACK ZGETRF, partial pivoting), then solve with
 * tt_clu_solve as often as needed; tt_clu_set copies a matrix in first. */
typedef struct tt_clu {
    int n;
    tt_cmat *A;             /* the matrix, then its L and U factors */
    int *ipiv;              /* row interchanges */
    int factored;
} tt_clu;

tt_clu *tt_clu_alloc(int n);                        /* NULL on failure */
void tt_clu_free(tt_clu *lu);
int tt_clu_set(tt_clu *lu, const tt_cmat *A, tt_err *err);   /* copy A in (n x n) */
int tt_clu_factor(tt_clu *lu, tt_err *err);          /* TT_ESING when singular */
/* B = op(A)^-1 B in place, op = 'N' (A), 'T' (A^T) or 'C' (A^H); B is
 * n x nrhs. */
int tt_clu_solve(const tt_clu *lu, char op, tt_cmat *B, tt_err *err);
/* Ainv = A^-1 from the factors (ZGETRI; the factors are kept), for callers
 * who need the matrix itself: the same result as tt_linalg_cinv. */
int tt_clu_inverse(const tt_clu *lu, tt_cmat *Ainv, tt_err *err);

/* K v = w M v with K, M symmetric and M positive definite: the lowest n
 * eigenpairs in ascending order, vectors M-normalised (V is N x n). */
int tt_linalg_sygv_lowest(const tt_mat *K, const tt_mat *M, int n, double *w, tt_mat *V,
                          tt_err *err);

/* General eigenproblems. V may be NULL (no vectors); otherwise it holds the
 * right eigenvectors as complex columns, each of unit 2-norm. */
int tt_linalg_eig(const tt_mat *A, double complex *w, tt_cmat *V, tt_err *err);
int tt_linalg_ceig(const tt_cmat *A, double complex *w, tt_cmat *V, tt_err *err);
/* A v = lambda B v: lambda = alpha/beta (beta may be 0 for infinite ones);
 * V as above (unit 2-norm columns) or NULL. */
int tt_linalg_cggev(const tt_cmat *A, const tt_cmat *B, double complex *alpha,
                    double complex *beta, tt_cmat *V, tt_err *err);

#endif
