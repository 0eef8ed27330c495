/* Mode tracking: eigenvector correlation (MAC) combined with eigenvalue
 * proximity, so modes keep their identity through frequency crossings
 * (shapes differ) and veering (roots stay apart). */
#include <math.h>
#include <stdlib.h>
#include "flutter_priv.h"

double tt_track_mac(const double complex *a, const double complex *b, int n)
{
    double complex ab = 0;
    double aa = 0, bb = 0;
    for (int i = 0; i < n; i++) {
        ab += conj(a[i]) * b[i];
        aa += creal(a[i] * conj(a[i]));
        bb += creal(b[i] * conj(b[i]));
    }
    if (aa <= 0 || bb <= 0) return 0;
    return creal(ab * conj(ab)) / (aa * bb);
}

double tt_track_score(const double complex *vref, const double complex *v, int n,
                      double complex ppred, double complex p, double scale)
{
    double mac = vref ? tt_track_mac(vref, v, n) : 1;
    return mac - cabs(p - ppred) / scale;
}

void tt_track_assign(const double *score, int nm, int nc, int *assign, int *used)
{
    for (int i = 0; i < nm; i++) assign[i] = -1;
    for (int j = 0; j < nc; j++) used[j] = 0;
    for (int step = 0; step < nm && step < nc; step++) {
        double best = -INFINITY;
        int bi = -1, bj = -1;
        for (int i = 0; i < nm; i++) {
            if (assign[i] >= 0) continue;
            for (int j = 0; j < nc; j++) {
                if (used[j]) continue;
                double s = score[i + (size_t)j * nm];
                if (s > best) { best = s; bi = i; bj = j; }
            }
        }
        if (bi < 0) break;
        assign[bi] = bj;
        used[bj] = 1;
    }
}
