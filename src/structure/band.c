/* Banded symmetric matrices (lower storage, see structure_priv.h): product,
 * LDL^T factorisation that flags mechanisms, and solution with the factor. */
#include <math.h>
#include "structure_priv.h"

void tt_band_matvec(const tt_band *B, const double *x, double *y)
{
    int n = B->n, w = B->kd + 1;
    for (int i = 0; i < n; i++) y[i] = 0;
    for (int j = 0; j < n; j++) {
        const double *c = B->a + (size_t)j * w;
        y[j] += c[0] * x[j];
        int top = j + B->kd < n - 1 ? j + B->kd : n - 1;
        for (int i = j + 1; i <= top; i++) {
            y[i] += c[i - j] * x[j];
            y[j] += c[i - j] * x[i];
        }
    }
}

/* In-place LDL^T without pivoting. A pivot below tol times the original
 * diagonal is a mechanism: it is replaced by the largest diagonal (a ground
 * spring on that DOF), counted and reported in which[]. */
int tt_band_ldlt(tt_band *B, double tol, int *which, int maxwhich)
{
    int n = B->n, kd = B->kd, nz = 0;
    double dmax = 0;
    for (int j = 0; j < n; j++) dmax = fmax(dmax, *tt_band_at(B, j, j));
    if (!(dmax > 0)) dmax = 1;
    for (int j = 0; j < n; j++) {
        int lo = j - kd > 0 ? j - kd : 0;
        double orig = *tt_band_at(B, j, j), d = orig;
        for (int k = lo; k < j; k++) {
            double l = *tt_band_at(B, j, k);
            d -= l * l * *tt_band_at(B, k, k);
        }
        if (!(d > tol * orig) || orig <= 0) {
            if (nz < maxwhich) which[nz] = j;
            nz++;
            d = dmax;
        }
        *tt_band_at(B, j, j) = d;
        int hi = j + kd < n - 1 ? j + kd : n - 1;
        for (int i = j + 1; i <= hi; i++) {
            double s = *tt_band_at(B, i, j);
            int lo2 = i - kd > lo ? i - kd : lo;
            for (int k = lo2; k < j; k++) s -= *tt_band_at(B, i, k) * *tt_band_at(B, j, k) * *tt_band_at(B, k, k);
            *tt_band_at(B, i, j) = s / d;
        }
    }
    return nz;
}

void tt_band_solve(tt_band *F, double *x)
{
    int n = F->n, kd = F->kd;
    for (int j = 0; j < n; j++) {
        int hi = j + kd < n - 1 ? j + kd : n - 1;
        for (int i = j + 1; i <= hi; i++) x[i] -= *tt_band_at(F, i, j) * x[j];
    }
    for (int j = 0; j < n; j++) x[j] /= *tt_band_at(F, j, j);
    for (int j = n - 1; j >= 0; j--) {
        int hi = j + kd < n - 1 ? j + kd : n - 1;
        double s = x[j];
        for (int i = j + 1; i <= hi; i++) s -= *tt_band_at(F, i, j) * x[i];
        x[j] = s;
    }
}
