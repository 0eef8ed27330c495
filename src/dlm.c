/* Steady horseshoe VLM (D0) and the doublet-lattice increment (D1 + D2),
 * physics.md §1.4-1.8, with image systems for the floor (z = 0) and for
 * half models (y = 0). The kernel is written for speed: per-sender data
 * precomputed in structure-of-arrays form, one exponential per kernel point
 * for the exponential fit (the terms are its powers), rows assembled in
 * parallel. */
#define _GNU_SOURCE   /* sincos */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "aero_priv.h"

/* Exponential fits of 1 - u/sqrt(1+u^2) (physics.md §1.5). */
static const double laschka_a[11] = { 0.24186198, -2.7918027, 24.991079, -111.59196, 271.43549,
    -305.75288, -41.183630, 545.98537, -644.78155, 328.72755, -64.279511 };
static const double laschka_c = 0.372;
static const double desm_a[12] = { 0.000319759140, -0.000055461471, 0.002726074362,
    0.005749551566, 0.031455895072, 0.106031126212, 0.406838011567, 0.798112357155,
    -0.417749229098, 0.077480713894, -0.012677284771, 0.001787032960 };
static const double desm_b = 0.009054814793;

typedef struct fit {
    int n;
    int quartic;            /* powers 2^n (Desmarais) instead of n (Laschka) */
    double a[12], p[12], p2[12];
    double base;            /* e^{-p_n u} = (e^{-base u})^(n or 2^n) */
} fit;

static void fit_init(fit *f, int quartic)
{
    f->quartic = quartic;
    f->n = quartic ? 12 : 11;
    for (int i = 0; i < f->n; i++) {
        f->a[i] = quartic ? desm_a[i] : laschka_a[i];
        f->p[i] = quartic ? desm_b * ldexp(1.0, i + 1) : laschka_c * (i + 1);
        f->p2[i] = f->p[i] * f->p[i];
    }
    f->base = quartic ? 2 * desm_b : laschka_c;
}

/* Incremental kernel numerators P1, P2 at one doublet point (physics.md
 * §1.4-1.5), in real arithmetic. The phases are passed in factored form:
 * ex = e^{-i k x0} and ph = e^{i k x0 / beta^2}, both products of a
 * receiver and a sender factor, so e^{-i k1 u1} = ph e^{-i k M R / beta^2}
 * needs no trigonometric call at M = 0. The fit terms e^{-p_n u} are powers
 * of one exponential. */
static inline void kernel(const fit *f, double x0, double yp, double zb, double T1, double T2,
                          double k, double M, double b2, double exr, double exi,
                          double phr, double phi, double P[4])
{
    double r1sq = yp * yp + zb * zb, r1 = sqrt(r1sq);
    if (r1 <= 1e-12 * fabs(x0) || r1 == 0) {
        P[0] = x0 >= 0 ? 2 * T1 * (exr - 1) : 0;
        P[1] = x0 >= 0 ? 2 * T1 * exi : 0;
        P[2] = P[3] = 0;
        return;
    }
    double R = sqrt(x0 * x0 + b2 * r1sq);
    double u1 = (M * R - x0) / (b2 * r1);
    double k1 = k * r1, k12 = k1 * k1, u = fabs(u1);
    /* E = e^{-i k1 u1} */
    double Er = phr, Ei = phi;
    if (M != 0) {
        double sn, cs;
        sincos(k * M * R / b2, &sn, &cs);
        Er = phr * cs + phi * sn;
        Ei = phi * cs - phr * sn;
    }
    /* sums of the fit: S0 = sum t, S1 = sum t p, S2 = sum t (p^2-k1^2)/d,
     * S3 = sum t p/d, t = a_n e^{-p_n u}/d, d = p_n^2 + k1^2; Z* at u = 0 */
    double S0 = 0, S1 = 0, S2 = 0, S3 = 0, Z0 = 0, Z2 = 0;
    double q = exp(-f->base * u), qn = q;
    if (u1 >= 0) {
        for (int n = 0; n < f->n; n++) {
            double p = f->p[n], inv = 1.0 / (f->p2[n] + k12);
            double t = f->a[n] * qn * inv;
            S0 += t; S1 += t * p; S2 += t * inv * (f->p2[n] - k12); S3 += t * inv * p;
            qn = f->quartic ? qn * qn : qn * q;
        }
    } else {
        for (int n = 0; n < f->n; n++) {
            double p = f->p[n], inv = 1.0 / (f->p2[n] + k12);
            double t0 = f->a[n] * inv, t = t0 * qn, w = inv * (f->p2[n] - k12);
            S0 += t; S1 += t * p; S2 += t * w; S3 += t * inv * p;
            Z0 += t0; Z2 += t0 * w;
            qn = f->quartic ? qn * qn : qn * q;
        }
    }
    double s = sqrt(1 + u * u), g = 1 - u / s;
    /* I1 = (g - i k1 I0) e^{-i k1 u}, I0 = S1 - i k1 S0 */
    double a1r = g - k12 * S0, a1i = -k1 * S1;
    /* 3 I2 = ((2 + i k1 u) g - u/s^3 - i k1 I0 + k1^2 J0) e^{-i k1 u},
     * J0 = S2 + u S1 - i k1 (2 S3 + u S0) */
    double a2r = 2 * g - u / (s * s * s) - k12 * S0 + k12 * (S2 + u * S1);
    double a2i = k1 * u * g - k1 * S1 - k12 * k1 * (2 * S3 + u * S0);
    /* e^{-i k1 |u1|} = E (u1 >= 0) or conj(E) */
    double cr = Er, ci = u1 >= 0 ? Ei : -Ei;
    double I1r = a1r * cr - a1i * ci, I1i = a1r * ci + a1i * cr;
    double I2r = a2r * cr - a2i * ci, I2i = a2r * ci + a2i * cr;
    if (u1 < 0) {   /* reflection (Rodden 1971 A.5, A.9) */
        I1r = 2 * (1 - k12 * Z0) - I1r;
        I2r = 2 * (2 - k12 * Z0 + k12 * Z2) - I2r;
    }
    double K1r = I1r, K1i = I1i, K2r = -I2r, K2i = -I2i;
    if (M != 0) {
        double u2 = 1 + u1 * u1, c1 = M * r1 / (R * s);
        K1r += c1 * Er; K1i += c1 * Ei;
        double c2 = k1 * M * M * r1sq / (R * R * s);       /* -i c2 E */
        K2r += c2 * Ei; K2i -= c2 * Er;
        double c3 = M * r1 * (u2 * b2 * r1sq / (R * R) + 2 + M * r1 * u1 / R) / (R * u2 * s);
        K2r -= c3 * Er; K2i -= c3 * Ei;
    }
    double xr = x0 / R;
    double K10 = 1 + xr, K20 = -2 - xr * (2 + b2 * r1sq / (R * R));
    P[0] = (K1r * exr - K1i * exi - K10) * T1;
    P[1] = (K1r * exi + K1i * exr) * T1;
    P[2] = (K2r * exr - K2i * exi - K20) * T2;
    P[3] = (K2r * exi + K2i * exr) * T2;
}

/* Per-sending-box data (the real boxes and their images). */
typedef struct senders {
    int n;                          /* real + image boxes */
    int *owner;                     /* column of the AIC it adds to */
    double *fac;                    /* +1, or -1 for antisymmetric images */
    double *xs, *ys, *zs;           /* sending point (doublet-line midpoint) */
    double *e, *cg, *sg, *tl, *dx;  /* semi-width, cos/sin dihedral, tan sweep, chord */
    double (*P1)[3], (*P3)[3];      /* doublet-line ends */
} senders;

static void senders_free(senders *s)
{
    free(s->owner); free(s->fac); free(s->xs); free(s->ys); free(s->zs); free(s->e);
    free(s->cg); free(s->sg); free(s->tl); free(s->dx); free(s->P1); free(s->P3);
}

static void line_data(const double P1[3], const double P3[3], double *e, double *cg, double *sg,
                      double *tl)
{
    double dy = P3[1] - P1[1], dz = P3[2] - P1[2];
    *e = 0.5 * sqrt(dy * dy + dz * dz);
    *cg = dy / (2 * *e);
    *sg = dz / (2 * *e);
    *tl = (P3[0] - P1[0]) / (2 * *e);
}

/* The image of a box in the plane coordinate c = 0 (1 = y, 2 = z) is the
 * reflected box with its sides swapped, so it stays a proper box whose
 * normal is the reflected normal (physics of an impermeable plane). */
static int senders_build(const tt_boxes *b, const tt_aero_opts *o, senders *s, tt_err *err)
{
    int nz = o && o->floor ? 2 : 1, ny = o && o->ysym ? 2 : 1;
    int n = b->n * nz * ny;
    memset(s, 0, sizeof *s);
    s->n = n;
    s->owner = malloc((size_t)n * sizeof(int));
    s->fac = malloc((size_t)n * sizeof(double));
    double **arr[] = { &s->xs, &s->ys, &s->zs, &s->e, &s->cg, &s->sg, &s->tl, &s->dx };
    int bad = !s->owner || !s->fac;
    for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) {
        *arr[i] = malloc((size_t)n * sizeof(double));
        bad |= !*arr[i];
    }
    s->P1 = malloc((size_t)n * sizeof *s->P1);
    s->P3 = malloc((size_t)n * sizeof *s->P3);
    if (bad || !s->P1 || !s->P3) {
        senders_free(s);
        return TT_ERR(err, TT_ENOMEM, "aic: out of memory");
    }
    int m = 0;
    for (int iz = 0; iz < nz; iz++)
        for (int iy = 0; iy < ny; iy++)
            for (int j = 0; j < b->n; j++, m++) {
                double P1[3], P3[3];
                memcpy(P1, b->P1[j], sizeof P1);
                memcpy(P3, b->P3[j], sizeof P3);
                if (iz) { P1[2] = -P1[2]; P3[2] = -P3[2]; }
                if (iy) { P1[1] = -P1[1]; P3[1] = -P3[1]; }
                if ((iz + iy) % 2) {   /* one reflection: swap the sides */
                    double t[3];
                    memcpy(t, P1, sizeof t); memcpy(P1, P3, sizeof t); memcpy(P3, t, sizeof t);
                }
                s->owner[m] = j;
                s->fac[m] = (iy && o->ysym < 0) ? -1 : 1;
                memcpy(s->P1[m], P1, sizeof P1);
                memcpy(s->P3[m], P3, sizeof P3);
                s->xs[m] = 0.5 * (P1[0] + P3[0]);
                s->ys[m] = 0.5 * (P1[1] + P3[1]);
                s->zs[m] = 0.5 * (P1[2] + P3[2]);
                line_data(P1, P3, &s->e[m], &s->cg[m], &s->sg[m], &s->tl[m]);
                s->dx[m] = b->dx[j];
                if (!(s->e[m] > 0)) {
                    senders_free(s);
                    return TT_ERR(err, TT_EINVAL, "box %d: doublet line of zero span in the y-z plane",
                                  j + 1);
                }
            }
    return TT_OK;
}

/* Velocity at p induced by a unit vortex segment a->b (Biot-Savart). */
static void seg(const double p[3], const double a[3], const double b[3], double v[3])
{
    double r1[3], r2[3], r0[3], c[3];
    tt_v3_sub(p, a, r1); tt_v3_sub(p, b, r2); tt_v3_sub(b, a, r0);
    tt_v3_cross(r1, r2, c);
    double c2 = tt_v3_dot(c, c), l1 = sqrt(tt_v3_dot(r1, r1)), l2 = sqrt(tt_v3_dot(r2, r2));
    double cut = 1e-5;
    if (l1 < cut || l2 < cut || c2 < cut * cut * tt_v3_dot(r0, r0)) { v[0] = v[1] = v[2] = 0; return; }
    double f = (tt_v3_dot(r0, r1) / l1 - tt_v3_dot(r0, r2) / l2) / (4 * M_PI * c2);
    v[0] = f * c[0]; v[1] = f * c[1]; v[2] = f * c[2];
}

/* Unit semi-infinite vortex from a to +infinity along x. */
static void leg(const double p[3], const double a[3], double v[3])
{
    double r[3];
    tt_v3_sub(p, a, r);
    double c2 = r[1] * r[1] + r[2] * r[2], l = sqrt(tt_v3_dot(r, r));
    double cut = 1e-5;
    if (c2 < cut * cut) { v[0] = v[1] = v[2] = 0; return; }
    double f = (1 + r[0] / l) / (4 * M_PI * c2);
    /* e_x cross r = (0, -r_z, r_y) */
    v[0] = 0; v[1] = -f * r[2]; v[2] = f * r[1];
}

/* D0 of receiver point p (x already stretched), normal n, from sender m. */
static double vlm_d0(const senders *s, int m, const double p[3], const double n[3], double ib)
{
    double a[3] = { s->P1[m][0] * ib, s->P1[m][1], s->P1[m][2] };
    double b[3] = { s->P3[m][0] * ib, s->P3[m][1], s->P3[m][2] };
    double v1[3], v2[3], v3[3];
    seg(p, a, b, v1);
    leg(p, a, v2);
    leg(p, b, v3);
    double vy = v1[1] - v2[1] + v3[1], vz = v1[2] - v2[2] + v3[2];
    return (vy * n[1] + vz * n[2]) * s->dx[m] / 2;
}

static int check_mach(const tt_aero_opts *o, tt_err *err)
{
    double M = o ? o->mach : 0;
    if (!(M >= 0 && M < 1))
        return TT_ERR(err, TT_EINVAL, "mach must be in [0, 1): subsonic only (got %g)", M);
    return TT_OK;
}

int tt_vlm_d0(const tt_boxes *b, const tt_aero_opts *o, tt_mat *D0, tt_err *err)
{
    if (check_mach(o, err)) return err->code;
    if (D0->rows != b->n || D0->cols != b->n)
        return TT_ERR(err, TT_EINVAL, "vlm: D0 must be %d x %d", b->n, b->n);
    senders s;
    if (senders_build(b, o, &s, err)) return err->code;
    double M = o ? o->mach : 0, ib = 1 / sqrt(1 - M * M);
    int n = b->n;
    tt_mat_zero(D0);
    #pragma omp parallel for schedule(dynamic, 4)
    for (int r = 0; r < n; r++) {
        double p[3] = { b->ctrl[r][0] * ib, b->ctrl[r][1], b->ctrl[r][2] };
        for (int m = 0; m < s.n; m++)
            TT_AT(D0, r, s.owner[m]) += s.fac[m] * vlm_d0(&s, m, p, b->normal[r], ib);
    }
    senders_free(&s);
    return TT_OK;
}

/* Spanwise integration, parabolic scheme (physics.md §1.6). */
static double complex para(double yb, double zb, double e, double dx, const double complex P1[3],
                           const double complex P2[3])
{
    double e2 = e * e, y2 = yb * yb, z2 = zb * zb, az = fabs(zb);
    double den = y2 + z2 - e2;
    double L = log(((yb - e) * (yb - e) + z2) / ((yb + e) * (yb + e) + z2));
    double complex A1 = (P1[0] - 2 * P1[1] + P1[2]) / (2 * e2);
    double complex B1 = (P1[2] - P1[0]) / (2 * e);
    double complex C1 = P1[1];
    int planar = az / e <= 0.001;
    double F, alpha = 0, rho = 0;
    int near = 0;
    if (planar) {
        F = 2 * e / (y2 - e2);
    } else {
        rho = 2 * e * az / den;
        if (fabs(rho) <= 0.3) {
            near = 1;
            double r2 = rho * rho, s = 0, rp = 1;
            for (int n = 2; n <= 7; n++) {
                s += ((n % 2) ? -1.0 : 1.0) * rp / (2 * n - 1);
                rp *= r2;
            }
            alpha = 4 * e2 * e2 / (den * den) * s;
            F = 2 * e / den * (1 - alpha * z2 / e2);
        } else {
            F = atan2(2 * e * az, den) / az;
        }
    }
    double complex D = dx / (8 * M_PI) * (((y2 - z2) * A1 + yb * B1 + C1) * F
                                          + (B1 / 2 + yb * A1) * L + 2 * e * A1);
    if (planar) return D;
    double complex A2 = (P2[0] - 2 * P2[1] + P2[2]) / (2 * e2);
    double complex B2 = (P2[2] - P2[0]) / (2 * e);
    double complex C2 = P2[1];
    double yp = (yb + e) * (yb + e) + z2, ym = (yb - e) * (yb - e) + z2;
    if (fabs(1 / rho) <= 0.1) {
        D += dx / (16 * M_PI * z2) * (((y2 + z2) * A2 + yb * B2 + C2) * F
            + (((y2 + z2) * yb + (y2 - z2) * e) * A2 + (y2 + z2 + yb * e) * B2 + (yb + e) * C2) / yp
            - (((y2 + z2) * yb - (y2 - z2) * e) * A2 + (y2 + z2 - yb * e) * B2 + (yb - e) * C2) / ym);
    } else {
        if (!near) alpha = (1 - F * den / (2 * e)) * e2 / z2;
        D += dx * e / (8 * M_PI * den) * ((2 * (y2 + z2 + e2) * (e2 * A2 + C2) + 4 * yb * e2 * B2)
                                          / (yp * ym) - (alpha / e2) * ((y2 + z2) * A2 + yb * B2 + C2));
    }
    return D;
}

/* Quartic scheme (physics.md §1.6): D1 as stated there; D2 by exact
 * integration of the quartic numerator over ((ybar-eta)^2 + zbar^2)^2. */
static double complex quart(double yb, double zb, double e, double dx, const double complex P1[5],
                            const double complex P2[5])
{
    double e2 = e * e, y2 = yb * yb, z2 = zb * zb, az = fabs(zb);
    double den = y2 + z2 - e2;
    double L = log(((yb - e) * (yb - e) + z2) / ((yb + e) * (yb + e) + z2));
    const double complex *P = P1;
    double complex A = -(P[0] - 16 * P[1] + 30 * P[2] - 16 * P[3] + P[4]) / (6 * e2);
    double complex B = (P[0] - 8 * P[1] + 8 * P[3] - P[4]) / (6 * e);
    double complex C = P[2];
    double complex Dq = -2 * (P[0] - 2 * P[1] + 2 * P[3] - P[4]) / (3 * e2 * e);
    double complex E = 2 * (P[0] - 4 * P[1] + 6 * P[2] - 4 * P[3] + P[4]) / (3 * e2 * e2);
    int planar = az / e <= 0.001;
    double d1, d2;
    if (den > 0) { d1 = 1; d2 = 0; } else if (den == 0) { d1 = 0; d2 = 0.5; } else { d1 = 1; d2 = 1; }
    double F;
    if (planar) {
        F = d1 * 2 * e / (y2 - e2);
    } else {
        double rho = 2 * e * az / den, eps;
        if (fabs(rho) <= 0.3) {
            double r2 = rho * rho, s = 0, rp = 1;
            for (int n = 2; n <= 7; n++) {
                s += ((n % 2) ? -1.0 : 1.0) * rp / (2 * n - 1);
                rp *= r2;
            }
            eps = 4 * e2 * e2 / (den * den) * s;
        } else {
            eps = e2 / z2 * (1 - atan(rho) / rho);
        }
        F = d1 * 2 * e / den * (1 - eps * z2 / e2) + d2 * M_PI / az;
    }
    double complex D = dx / (8 * M_PI) * (
        ((y2 - z2) * A + yb * B + C + yb * (y2 - 3 * z2) * Dq + (y2 * y2 - 6 * y2 * z2 + z2 * z2) * E) * F
        + (B / 2 + yb * A + 0.5 * (3 * y2 - z2) * Dq + 2 * yb * (y2 - z2) * E) * L
        + 2 * e * (A + 2 * yb * Dq + (3 * y2 - z2 + e2 / 3) * E));
    if (planar) return D;
    P = P2;
    A = -(P[0] - 16 * P[1] + 30 * P[2] - 16 * P[3] + P[4]) / (6 * e2);
    B = (P[0] - 8 * P[1] + 8 * P[3] - P[4]) / (6 * e);
    C = P[2];
    Dq = -2 * (P[0] - 2 * P[1] + 2 * P[3] - P[4]) / (3 * e2 * e);
    E = 2 * (P[0] - 4 * P[1] + 6 * P[2] - 4 * P[3] + P[4]) / (3 * e2 * e2);
    /* numerator in t = eta - ybar: sum c_m t^m */
    double complex c0 = C + B * yb + A * y2 + Dq * y2 * yb + E * y2 * y2;
    double complex c1 = B + 2 * A * yb + 3 * Dq * y2 + 4 * E * y2 * yb;
    double complex c2 = A + 3 * Dq * yb + 6 * E * y2;
    double complex c3 = Dq + 4 * E * yb;
    double complex c4 = E;
    double ta = -e - yb, tb = e - yb;
    double qa = ta * ta + z2, qb = tb * tb + z2;
    double th = atan2(2 * e * az, den);          /* atan(tb/|z|) - atan(ta/|z|) */
    double J0 = (tb / qb - ta / qa) / (2 * z2) + th / (2 * z2 * az);
    double J1 = -0.5 * (1 / qb - 1 / qa);
    double J2 = -0.5 * (tb / qb - ta / qa) + th / (2 * az);
    double J3 = 0.5 * log(qb / qa) + 0.5 * z2 * (1 / qb - 1 / qa);
    double J4 = (tb - ta) - 2 * z2 * J2 - z2 * z2 * J0;
    return D + dx / (8 * M_PI) * (c0 * J0 + c1 * J1 + c2 * J2 + c3 * J3 + c4 * J4);
}

int tt_dlm_ajj(const tt_boxes *b, double kdim, const tt_aero_opts *o, tt_cmat *A, tt_err *err)
{
    if (check_mach(o, err)) return err->code;
    if (!(kdim >= 0)) return TT_ERR(err, TT_EINVAL, "k must be >= 0 (got %g)", kdim);
    int n = b->n;
    if (A->rows != n || A->cols != n) return TT_ERR(err, TT_EINVAL, "aic: A must be %d x %d", n, n);
    senders s;
    if (senders_build(b, o, &s, err)) return err->code;
    double M = o ? o->mach : 0, b2 = 1 - M * M, ib = 1 / sqrt(b2);
    int quartic = o && o->quartic;
    fit f;
    fit_init(&f, quartic);
    int npt = quartic ? 5 : 3;
    /* sender phase factors at the doublet points: e^{+i k xs}, e^{-i k xs/beta^2} */
    double *ph = malloc((size_t)s.n * (size_t)npt * 4 * sizeof *ph);
    double complex *row = malloc((size_t)n * (size_t)n * sizeof *row);
    if (!row || !ph) {
        free(row); free(ph); senders_free(&s);
        return TT_ERR(err, TT_ENOMEM, "aic: out of memory");
    }
    for (int m = 0; m < s.n && kdim > 0; m++)
        for (int i = 0; i < npt; i++) {
            double eta = s.e[m] * (quartic ? -1 + 0.5 * i : -1 + i);
            double xs = s.xs[m] + eta * s.tl[m], *q = ph + ((size_t)m * npt + i) * 4;
            sincos(kdim * xs, &q[1], &q[0]);
            sincos(-kdim * xs / b2, &q[3], &q[2]);
        }
    #pragma omp parallel for schedule(dynamic, 4)
    for (int r = 0; r < n; r++) {
        double complex *Ar = row + (size_t)r * n;
        for (int j = 0; j < n; j++) Ar[j] = 0;
        double er, cgr, sgr, tlr;   /* receiver dihedral from its own doublet line */
        line_data(b->P1[r], b->P3[r], &er, &cgr, &sgr, &tlr);
        const double *pr = b->ctrl[r];
        double ps[3] = { pr[0] * ib, pr[1], pr[2] };
        double ers, erc, frs, frc;
        sincos(-kdim * pr[0], &ers, &erc);
        sincos(kdim * pr[0] / b2, &frs, &frc);
        for (int m = 0; m < s.n; m++) {
            double complex D = vlm_d0(&s, m, ps, b->normal[r], ib);
            if (kdim > 0) {
                double dxr = pr[0] - s.xs[m], dyr = pr[1] - s.ys[m], dzr = pr[2] - s.zs[m];
                double cg = s.cg[m], sg = s.sg[m], e = s.e[m], tl = s.tl[m];
                double yb = dyr * cg + dzr * sg, zb = dzr * cg - dyr * sg;
                double cd = cgr * cg + sgr * sg;     /* cos(gr - gs) */
                double sd = sgr * cg - cgr * sg;     /* sin(gr - gs) */
                double complex P1[5], P2[5];
                const double *q = ph + (size_t)m * npt * 4;
                for (int i = 0; i < npt; i++, q += 4) {
                    double eta = e * (quartic ? -1 + 0.5 * i : -1 + i);
                    double yp = yb - eta, P[4];
                    kernel(&f, dxr - eta * tl, yp, zb, cd, zb * (zb * cd - yp * sd), kdim, M, b2,
                           erc * q[0] - ers * q[1], erc * q[1] + ers * q[0],
                           frc * q[2] - frs * q[3], frc * q[3] + frs * q[2], P);
                    P1[i] = CMPLX(P[0], P[1]);
                    P2[i] = CMPLX(P[2], P[3]);
                }
                D += quartic ? quart(yb, zb, e, s.dx[m], P1, P2) : para(yb, zb, e, s.dx[m], P1, P2);
            }
            Ar[s.owner[m]] += s.fac[m] * D;
        }
    }
    for (int r = 0; r < n; r++)
        for (int j = 0; j < n; j++) TT_AT(A, r, j) = row[(size_t)r * n + j];
    free(row);
    free(ph);
    senders_free(&s);
    return TT_OK;
}

int tt_dlm_qjj(const tt_boxes *b, double kdim, const tt_aero_opts *o, tt_cmat **Q, tt_err *err)
{
    *Q = NULL;
    tt_cmat *A = tt_cmat_alloc(b->n, b->n);
    if (!A) return TT_ERR(err, TT_ENOMEM, "aic: out of memory");
    if (tt_dlm_ajj(b, kdim, o, A, err) || tt_linalg_cinv(A, err)) {
        tt_cmat_free(A);
        return err->code;
    }
    size_t nn = (size_t)b->n * (size_t)b->n;
    for (size_t i = 0; i < nn; i++) A->a[i] = -A->a[i];
    *Q = A;
    return TT_OK;
}
