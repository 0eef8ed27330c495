/* Biot-Savart law for straight vortex segments, rings with their floor
 * images, and the normal-wash influence coefficients of the lattice. */
#include <math.h>
#include <stdlib.h>
#include "uvlm.h"

void tt_uvlm_segment(const double a[3], const double b[3], const double p[3], double core,
                     double u[3])
{
    double r1[3], r2[3], r0[3], c[3];
    for (int k = 0; k < 3; k++) {
        r1[k] = p[k] - a[k];
        r2[k] = p[k] - b[k];
        r0[k] = b[k] - a[k];
    }
    c[0] = r1[1] * r2[2] - r1[2] * r2[1];
    c[1] = r1[2] * r2[0] - r1[0] * r2[2];
    c[2] = r1[0] * r2[1] - r1[1] * r2[0];
    double c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    double l2 = r0[0] * r0[0] + r0[1] * r0[1] + r0[2] * r0[2];
    double n1 = sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]);
    double n2 = sqrt(r2[0] * r2[0] + r2[1] * r2[1] + r2[2] * r2[2]);
    /* inside the vortex core (or on the segment's line) the velocity is zero */
    if (c2 <= core * core * l2 || n1 < core || n2 < core) return;
    double f = ((r0[0] * r1[0] + r0[1] * r1[1] + r0[2] * r1[2]) / n1 -
                (r0[0] * r2[0] + r0[1] * r2[1] + r0[2] * r2[2]) / n2) / (4 * M_PI * c2);
    for (int k = 0; k < 3; k++) u[k] += f * c[k];
}

void tt_uvlm_ring_vel(const double q[4][3], const double p[3], double core, int floor, double u[3])
{
    for (int e = 0; e < 4; e++) tt_uvlm_segment(q[e], q[(e + 1) % 4], p, core, u);
    if (!floor) return;
    /* Image in z = 0: mirrored geometry with opposite circulation, i.e. the
     * velocity of the real ring at the mirrored point, mirrored back. */
    double pm[3] = {p[0], p[1], -p[2]}, v[3] = {0, 0, 0};
    for (int e = 0; e < 4; e++) tt_uvlm_segment(q[e], q[(e + 1) % 4], pm, core, v);
    u[0] += v[0];
    u[1] += v[1];
    u[2] -= v[2];
}

static void bound_ring(const tt_uvlm_lattice *lat, const double *zeta, int r, double q[4][3])
{
    int c[4];
    tt_uvlm_ring_corners(lat, r, c);
    for (int e = 0; e < 4; e++)
        for (int k = 0; k < 3; k++) q[e][k] = zeta[3 * c[e] + k];
}

int tt_uvlm_aic(const tt_uvlm_lattice *lat, tt_mat **A0p, tt_mat **A0wp, tt_err *err)
{
    int K = lat->K, Kw = tt_uvlm_nwake(lat);
    tt_mat *A0 = tt_mat_alloc(K, K), *A0w = tt_mat_alloc(K, Kw);
    double *cp = malloc(sizeof(double) * 6 * (size_t)K);
    if (!A0 || !A0w || !cp) {
        tt_mat_free(A0);
        tt_mat_free(A0w);
        free(cp);
        return TT_ERR(err, TT_ENOMEM, "uvlm: out of memory for %d x %d influence coefficients", K, K + Kw);
    }
    for (int i = 0; i < K; i++) tt_uvlm_ring_geom(lat, lat->zeta, i, cp + 6 * i, cp + 6 * i + 3, NULL);
#pragma omp parallel for schedule(dynamic, 8)
    for (int r = 0; r < K + Kw; r++) {
        double q[4][3];
        if (r < K) bound_ring(lat, lat->zeta, r, q);
        else tt_uvlm_wake_ring(lat, lat->zeta, (r - K) / lat->nstrip, (r - K) % lat->nstrip, q);
        for (int i = 0; i < K; i++) {
            double u[3] = {0, 0, 0};
            tt_uvlm_ring_vel(q, cp + 6 * i, lat->core, lat->floor, u);
            double w = u[0] * cp[6 * i + 3] + u[1] * cp[6 * i + 4] + u[2] * cp[6 * i + 5];
            if (r < K) TT_AT(A0, i, r) = w;
            else TT_AT(A0w, i, r - K) = w;
        }
    }
    free(cp);
    *A0p = A0;
    *A0wp = A0w;
    return TT_OK;
}
