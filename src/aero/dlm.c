/* Steady horseshoe VLM (D0) and the doublet-lattice increment (D1 + D2),
 * ttail-methods(7) 3.3-3.8, with image systems for the floor (z = 0) and for
 * half models (y = 0). The kernel is written for speed: per-sender data
 * precomputed in structure-of-arrays form, one exponential per kernel point
 * for the exponential fit (the terms are its powers), rows assembled in
 * parallel. */
#define _GNU_SOURCE   /* sincos */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "aero_priv.h"

/* Exponential fits of 1 - u/sqrt(1+u^2) (ttail-methods(7) 3.5). */
static const double laschka_a[11] = { 0.24186198, -2.7918027, 24.991079, -111.59196, 271.43549,
    -305.75288, -41.183630, 545.98537, -644.78155, 328.72755, -64.279511 };
static const double laschka_c = 0.372;
static const double desm_a[12] = { 0.000319759140, -0.000055461471, 0.002726074362,
    0.005749551566, 0.031455895072, 0.106031126212, 0.406838011567, 0.798112357155,
    -0.417749229098, 0.077480713894, -0.012677284771, 0.001787032960 };
static const double desm_b = 0.009054814793;

/* 1 for x >= 0, 0 for x < 0, without a branch (vectorises) */
static inline double step(double x) { return 0.5 * (1 + copysign(1.0, x)); }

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

/* Incremental kernel numerators P1, P2 (ttail-methods(7) 3.4, 3.5) at all the
 * doublet points of one receiver, in three passes over structure-of-arrays
 * work space: (1) geometry, square roots, the one exponential of the fit
 * (the terms e^{-p_n u} are its powers) and the phases; (2) the fit sums
 * and kernel functions, branch-free so the compiler vectorises it; (3) the
 * points on the line of a doublet (r1 = 0). The phases come factored:
 * e^{-i k x0} and e^{i k x0 / beta^2} are products of a receiver and a point
 * factor, so e^{-i k1 u1} = e^{i k x0/beta^2} e^{-i k M R/beta^2} needs no
 * trigonometric call at M = 0. */
typedef struct kwork {
    double *x0, *r1, *R, *u1, *s, *T1, *T2, *q, *Er, *Ei, *exr, *exi;
    double *p1r, *p1i, *p2r, *p2i, *spec;
    int *special;
    int nspecial;
} kwork;

#define KWORK_ARRAYS 17

static int kwork_alloc(kwork *w, int n)
{
    memset(w, 0, sizeof *w);
    double *buf = malloc((size_t)KWORK_ARRAYS * (size_t)(n > 0 ? n : 1) * sizeof *buf);
    w->special = malloc((size_t)(n > 0 ? n : 1) * sizeof(int));
    if (!buf || !w->special) { free(buf); free(w->special); return -1; }
    double **a[KWORK_ARRAYS] = { &w->x0, &w->r1, &w->R, &w->u1, &w->s, &w->T1, &w->T2, &w->q,
        &w->Er, &w->Ei, &w->exr, &w->exi, &w->p1r, &w->p1i, &w->p2r, &w->p2i, &w->spec };
    for (int i = 0; i < KWORK_ARRAYS; i++) *a[i] = buf + (size_t)i * (size_t)(n > 0 ? n : 1);
    return 0;
}

static void kwork_free(kwork *w)
{
    free(w->x0);   /* the start of the shared buffer */
    free(w->special);
}

/* Pass 2 for NT fit terms (Laschka 11 with powers q^n, Desmarais 12 with
 * q^(2^n)); always inlined into the two clones below so NT is a constant. */
#define KBLOCK 32

static inline __attribute__((always_inline)) void
kernel_sums(const fit *f, const int NT, const int quartic, int n, kwork *w, double k, double M,
            double b2)
{
    for (int i0 = 0; i0 < n; i0 += KBLOCK) {
        int nb = n - i0 < KBLOCK ? n - i0 : KBLOCK;
        double S0[KBLOCK], S1[KBLOCK], S2[KBLOCK], S3[KBLOCK], Z0[KBLOCK], Z2[KBLOCK];
        double qn[KBLOCK], k12[KBLOCK];
        const double *q = w->q + i0, *r1 = w->r1 + i0;
        #pragma omp simd
        for (int i = 0; i < nb; i++) {
            S0[i] = S1[i] = S2[i] = S3[i] = Z0[i] = Z2[i] = 0;
            qn[i] = q[i];
            k12[i] = k * k * r1[i] * r1[i];
        }
        for (int j = 0; j < NT; j++) {
            double p = f->p[j], p2 = f->p2[j], a = f->a[j];
            #pragma omp simd
            for (int i = 0; i < nb; i++) {
                double inv = 1.0 / (p2 + k12[i]);
                double t0 = a * inv, t = t0 * qn[i], wv = inv * (p2 - k12[i]);
                S0[i] += t; S1[i] += t * p; S2[i] += t * wv; S3[i] += t * inv * p;
                Z0[i] += t0; Z2[i] += t0 * wv;
                qn[i] = quartic ? qn[i] * qn[i] : qn[i] * q[i];
            }
        }
        #pragma omp simd
        for (int ii = 0; ii < nb; ii++) {
            int i = i0 + ii;
            double r1i = w->r1[i], R = w->R[i], u1 = w->u1[i], s = w->s[i];
            double k1 = k * r1i, kk = k12[ii], u = fabs(u1);
            double g = 1 - u / s;
            /* I1 = (g - i k1 I0) e^{-i k1 u}, I0 = S1 - i k1 S0;
             * 3 I2 = ((2 + i k1 u) g - u/s^3 - i k1 I0 + k1^2 J0) e^{-i k1 u},
             * J0 = S2 + u S1 - i k1 (2 S3 + u S0) */
            double a1r = g - kk * S0[ii], a1i = -k1 * S1[ii];
            double a2r = 2 * g - u / (s * s * s) - kk * S0[ii] + kk * (S2[ii] + u * S1[ii]);
            double a2i = k1 * u * g - k1 * S1[ii] - kk * k1 * (2 * S3[ii] + u * S0[ii]);
            double Er = w->Er[i], Ei = w->Ei[i];
            double sg = copysign(1.0, u1), pos = 0.5 * (1 + sg);   /* branch-free: vectorised */
            double cr = Er, ci = sg * Ei;                  /* e^{-i k1 |u1|} */
            double I1r = a1r * cr - a1i * ci, I1i = a1r * ci + a1i * cr;
            double I2r = a2r * cr - a2i * ci, I2i = a2r * ci + a2i * cr;
            /* u1 < 0: reflection (Rodden 1971 A.5, A.9) with the values at u = 0 */
            I1r = pos * I1r + (1 - pos) * (2 * (1 - kk * Z0[ii]) - I1r);
            I2r = pos * I2r + (1 - pos) * (2 * (2 - kk * Z0[ii] + kk * Z2[ii]) - I2r);
            double u2 = 1 + u1 * u1, c1 = M * r1i / (R * s);
            double c2 = k1 * M * M * r1i * r1i / (R * R * s);
            double c3 = M * r1i * (u2 * b2 * r1i * r1i / (R * R) + 2 + M * r1i * u1 / R) / (R * u2 * s);
            double K1r = I1r + c1 * Er, K1i = I1i + c1 * Ei;
            double K2r = -I2r + c2 * Ei - c3 * Er, K2i = -I2i - c2 * Er - c3 * Ei;
            double xr = w->x0[i] / R;
            double K10 = 1 + xr, K20 = -2 - xr * (2 + b2 * r1i * r1i / (R * R));
            double exr = w->exr[i], exi = w->exi[i], T1 = w->T1[i], T2 = w->T2[i];
            w->p1r[i] = (K1r * exr - K1i * exi - K10) * T1;
            w->p1i[i] = (K1r * exi + K1i * exr) * T1;
            w->p2r[i] = (K2r * exr - K2i * exi - K20) * T2;
            w->p2i[i] = (K2r * exi + K2i * exr) * T2;
        }
    }
}

typedef struct dpoints dpoints;
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define TT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define TT_CLONES
#endif

TT_CLONES static void kernel_sums_laschka(const fit *f, int n, kwork *w, double k, double M, double b2)
{
    kernel_sums(f, 11, 0, n, w, k, M, b2);
}

TT_CLONES static void kernel_sums_desmarais(const fit *f, int n, kwork *w, double k, double M,
                                            double b2)
{
    kernel_sums(f, 12, 1, n, w, k, M, b2);
}

/* Per-sending-box data (the real boxes and their images). */
typedef struct senders {
    int n;                          /* real + image boxes */
    int *owner;                     /* column of the AIC it adds to */
    double *fac;                    /* +1, or -1 for antisymmetric images */
    double *xs, *ys, *zs;           /* sending point (doublet-line midpoint) */
    double *e, *cg, *sg, *tl, *dx;  /* semi-width, cos/sin dihedral, tan sweep, chord */
    double (*P1)[3], (*P3)[3];      /* doublet-line ends */
    double *ax, *ay, *az, *bx, *by, *bz;   /* the same with x / beta (Prandtl-Glauert), SoA */
} senders;

static void senders_free(senders *s)
{
    free(s->owner); free(s->fac); free(s->xs); free(s->ys); free(s->zs); free(s->e);
    free(s->cg); free(s->sg); free(s->tl); free(s->dx); free(s->P1); free(s->P3);
    free(s->ax); free(s->ay); free(s->az); free(s->bx); free(s->by); free(s->bz);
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
    double **arr[] = { &s->xs, &s->ys, &s->zs, &s->e, &s->cg, &s->sg, &s->tl, &s->dx,
        &s->ax, &s->ay, &s->az, &s->bx, &s->by, &s->bz };
    int bad = !s->owner || !s->fac;
    for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) {
        *arr[i] = malloc((size_t)n * sizeof(double));
        bad |= !*arr[i];
    }
    s->P1 = malloc((size_t)n * sizeof *s->P1);
    s->P3 = malloc((size_t)n * sizeof *s->P3);
    if (bad || !s->P1 || !s->P3) {
        senders_free(s);
        return TT_ERR(err, TT_ENOMEM, "out of memory");
    }
    double M = o ? o->mach : 0, ib = 1 / sqrt(1 - M * M);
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
                s->ax[m] = P1[0] * ib; s->ay[m] = P1[1]; s->az[m] = P1[2];
                s->bx[m] = P3[0] * ib; s->by[m] = P3[1]; s->bz[m] = P3[2];
                if (!(s->e[m] > 0)) {
                    senders_free(s);
                    return TT_ERR(err, TT_EINVAL, "box %d: doublet line of zero span in the y-z plane",
                                  j + 1);
                }
            }
    return TT_OK;
}

/* D0 of receiver point p (x already stretched), normal n, from every
 * sender: the normalwash of a unit horseshoe (bound segment P1->P3 by
 * Biot-Savart, trailing legs to +infinity along x) times dx/2
 * (ttail-methods(7) 3.3). Only the y and z components of the velocity enter. Contributions
 * of a segment closer than 1e-5 to the point are dropped, as in PanelAero.
 * Branch-free over the senders so that it vectorises. */
TT_CLONES static void vlm_row(const senders *s, const double p[3], const double n[3], double *d0)
{
    const double cut2 = 1e-10, f4 = 1 / (4 * M_PI);
    const double px = p[0], py = p[1], pz = p[2], ny = n[1], nz = n[2];
    const double *ax = s->ax, *ay = s->ay, *az = s->az, *bx = s->bx, *by = s->by, *bz = s->bz;
    const double *dx = s->dx;
    #pragma omp simd
    for (int m = 0; m < s->n; m++) {
        double r1x = px - ax[m], r1y = py - ay[m], r1z = pz - az[m];
        double r2x = px - bx[m], r2y = py - by[m], r2z = pz - bz[m];
        double q1 = r1x * r1x + r1y * r1y + r1z * r1z, q2 = r2x * r2x + r2y * r2y + r2z * r2z;
        double ok12 = step(q1 - cut2) * step(q2 - cut2);
        double l1 = sqrt(q1 + (1 - ok12)), l2 = sqrt(q2 + (1 - ok12));   /* no 0/0 when cut */
        double cx = r1y * r2z - r1z * r2y, cy = r1z * r2x - r1x * r2z, cz = r1x * r2y - r1y * r2x;
        double r0x = r1x - r2x, r0y = r1y - r2y, r0z = r1z - r2z;
        double c2 = cx * cx + cy * cy + cz * cz, r02 = r0x * r0x + r0y * r0y + r0z * r0z;
        double okb = ok12 * step(c2 - cut2 * r02);
        double fb = okb * f4 * ((r0x * r1x + r0y * r1y + r0z * r1z) / l1
                                - (r0x * r2x + r0y * r2y + r0z * r2z) / l2) / (c2 + (1 - okb));
        double vy = fb * cy, vz = fb * cz;
        /* leg from P1 (incoming: minus the outgoing leg), leg from P3;
         * e_x x r = (0, -r_z, r_y) */
        double ca = r1y * r1y + r1z * r1z, cb = r2y * r2y + r2z * r2z;
        double oka = step(ca - cut2), okc = step(cb - cut2);
        double la = sqrt(q1 + (1 - oka)), lb = sqrt(q2 + (1 - okc));
        double fa = oka * f4 * (1 + r1x / la) / (ca + (1 - oka));
        double fc = okc * f4 * (1 + r2x / lb) / (cb + (1 - okc));
        vy += fa * r1z - fc * r2z;
        vz += fc * r2y - fa * r1y;
        d0[m] = (vy * ny + vz * nz) * dx[m] / 2;
    }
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
        return TT_ERR(err, TT_EINVAL, "D0 must be %d x %d", b->n, b->n);
    senders s;
    if (senders_build(b, o, &s, err)) return err->code;
    double M = o ? o->mach : 0, ib = 1 / sqrt(1 - M * M);
    int n = b->n;
    tt_mat_zero(D0);
    int fail = 0;
    #pragma omp parallel
    {
        double *d0 = malloc((size_t)s.n * sizeof *d0);
        if (!d0) {
            #pragma omp atomic write
            fail = 1;
        }
        #pragma omp for schedule(dynamic, 4)
        for (int r = 0; r < n; r++) {
            if (!d0) continue;
            double p[3] = { b->ctrl[r][0] * ib, b->ctrl[r][1], b->ctrl[r][2] };
            vlm_row(&s, p, b->normal[r], d0);
            for (int m = 0; m < s.n; m++) TT_AT(D0, r, s.owner[m]) += s.fac[m] * d0[m];
        }
        free(d0);
    }
    if (fail) { senders_free(&s); return TT_ERR(err, TT_ENOMEM, "out of memory"); }
    senders_free(&s);
    return TT_OK;
}

/* (1 - atan(rho)/rho) / rho^2 by its series, for |rho| <= 0.3 where the
 * closed form loses digits to cancellation. */
static double atan_series(double rho)
{
    double r2 = rho * rho, s = 0, rp = 1;
    for (int n = 2; n <= 7; n++) {
        s += ((n % 2) ? -1.0 : 1.0) * rp / (2 * n - 1);
        rp *= r2;
    }
    return s;
}

/* What both spanwise schemes need of a receiver at (ybar, zbar) in the
 * frame of a sender line of half-span e. */
typedef struct { double e2, y2, z2, az, den, L; } span;

static span span_of(double yb, double zb, double e)
{
    span g = { e * e, yb * yb, zb * zb, fabs(zb), 0, 0 };
    g.den = g.y2 + g.z2 - g.e2;
    g.L = log(((yb - e) * (yb - e) + g.z2) / ((yb + e) * (yb + e) + g.z2));
    return g;
}

/* Spanwise integration, parabolic scheme (ttail-methods(7) 3.6). */
static double complex para(double yb, double zb, double e, double dx, const double complex P1[3],
                           const double complex P2[3])
{
    span g = span_of(yb, zb, e);
    double e2 = g.e2, y2 = g.y2, z2 = g.z2, az = g.az, den = g.den, L = g.L;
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
            alpha = 4 * e2 * e2 / (den * den) * atan_series(rho);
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

/* Quartic scheme (ttail-methods(7) 3.6): D1 as stated there; D2 by exact
 * integration of the quartic numerator over ((ybar-eta)^2 + zbar^2)^2. */
static double complex quart(double yb, double zb, double e, double dx, const double complex P1[5],
                            const double complex P2[5])
{
    span g = span_of(yb, zb, e);
    double e2 = g.e2, y2 = g.y2, z2 = g.z2, az = g.az, den = g.den, L = g.L;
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
            eps = 4 * e2 * e2 / (den * den) * atan_series(rho);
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

/* Doublet points at which the kernel is evaluated. Adjacent boxes of a
 * strip row share their doublet-line ends (P3 of one is P1 of the next,
 * bit for bit) and, in the same plane, the kernel value there, so each
 * receiver evaluates the kernel once per distinct point. */
struct dpoints {
    int n;
    double *x, *y, *z, *cg, *sg;
    double *ph;             /* 4 per point: e^{+i k x} and e^{-i k x / beta^2} */
    int *id;                /* per sender and scheme point: index of the point */
};

/* Pass 1 of the kernel for receiver rc = {x, y, z, cos gr, sin gr, cos, sin
 * of -k x} and rf = {cos, sin of k x / beta^2}: local coordinates, square
 * roots and phases at every doublet point, branch-free. Points on the line
 * of a doublet (r1 = 0) are flagged in spec and get harmless values. */
TT_CLONES static void kernel_geometry(const dpoints *dp, const double rc[7], const double rf[2],
                                      double b2, double M, kwork *w)
{
    const double xr = rc[0], yr = rc[1], zr = rc[2], cgr = rc[3], sgr = rc[4];
    const double erc = rc[5], ers = rc[6], frc = rf[0], frs = rf[1];
    const double *px = dp->x, *py = dp->y, *pz = dp->z, *pcg = dp->cg, *psg = dp->sg, *ph = dp->ph;
    #pragma omp simd
    for (int u = 0; u < dp->n; u++) {
        double dy = yr - py[u], dz = zr - pz[u], cg = pcg[u], sg = psg[u];
        double yp = dy * cg + dz * sg, zb = dz * cg - dy * sg;
        double cd = cgr * cg + sgr * sg;     /* cos(gr - gs) */
        double sd = sgr * cg - cgr * sg;     /* sin(gr - gs) */
        const double *q = ph + 4 * u;
        double x0 = xr - px[u], r1sq = yp * yp + zb * zb, r1 = sqrt(r1sq);
        double sp = step(1e-12 * fabs(x0) - r1);   /* r1 <= 1e-12 |x0|, r1 = 0 included */
        r1 = sp + (1 - sp) * r1;
        r1sq = sp + (1 - sp) * r1sq;
        double R = sqrt(x0 * x0 + b2 * r1sq);
        double u1 = (M * R - x0) / (b2 * r1);
        w->spec[u] = sp;
        w->x0[u] = x0;
        w->T1[u] = cd;
        w->T2[u] = zb * (zb * cd - yp * sd);
        w->exr[u] = erc * q[0] - ers * q[1];
        w->exi[u] = erc * q[1] + ers * q[0];
        w->Er[u] = frc * q[2] - frs * q[3];
        w->Ei[u] = frc * q[3] + frs * q[2];
        w->r1[u] = r1; w->R[u] = R; w->u1[u] = u1;
        w->s[u] = sqrt(1 + u1 * u1);
    }
}

typedef struct cand { double p[3]; int c; } cand;

static int cmp_xyz(const void *a, const void *b)
{
    const double *p = ((const cand *)a)->p, *q = ((const cand *)b)->p;
    for (int d = 0; d < 3; d++)
        if (p[d] != q[d]) return p[d] < q[d] ? -1 : 1;
    return 0;
}

static void dpoints_free(dpoints *d)
{
    free(d->x); free(d->y); free(d->z); free(d->cg); free(d->sg); free(d->ph); free(d->id);
}

static int dpoints_build(const senders *s, int npt, double kdim, double b2, dpoints *d)
{
    size_t nc = (size_t)s->n * npt;
    memset(d, 0, sizeof *d);
    d->x = malloc(nc * sizeof(double)); d->y = malloc(nc * sizeof(double));
    d->z = malloc(nc * sizeof(double)); d->cg = malloc(nc * sizeof(double));
    d->sg = malloc(nc * sizeof(double)); d->ph = malloc(4 * nc * sizeof(double));
    d->id = malloc(nc * sizeof(int));
    cand *ord = malloc(nc * sizeof *ord);
    if (!d->x || !d->y || !d->z || !d->cg || !d->sg || !d->ph || !d->id || !ord) {
        free(ord); dpoints_free(d);
        return -1;
    }
    for (int m = 0; m < s->n; m++)
        for (int i = 0; i < npt; i++) {
            size_t c = (size_t)m * npt + i;
            double *p = ord[c].p;
            if (i == 0) memcpy(p, s->P1[m], 3 * sizeof(double));
            else if (i == npt - 1) memcpy(p, s->P3[m], 3 * sizeof(double));
            else {
                double eta = s->e[m] * (npt == 5 ? -1 + 0.5 * i : 0);
                p[0] = s->xs[m] + eta * s->tl[m];
                p[1] = s->ys[m] + eta * s->cg[m];
                p[2] = s->zs[m] + eta * s->sg[m];
            }
            ord[c].c = (int)c;
        }
    qsort(ord, nc, sizeof *ord, cmp_xyz);
    for (size_t g = 0; g < nc;) {
        size_t h = g + 1;
        while (h < nc && cmp_xyz(&ord[g], &ord[h]) == 0) h++;
        /* within a group of equal points, merge those of the same dihedral */
        for (size_t i = g; i < h; i++) {
            int c = ord[i].c, m = c / npt, found = -1;
            for (size_t j = g; j < i && found < 0; j++) {
                int u = d->id[ord[j].c];
                if (fabs(d->cg[u] - s->cg[m]) < 1e-12 && fabs(d->sg[u] - s->sg[m]) < 1e-12) found = u;
            }
            if (found >= 0) { d->id[c] = found; continue; }
            int u = d->n++;
            d->id[c] = u;
            d->x[u] = ord[i].p[0]; d->y[u] = ord[i].p[1]; d->z[u] = ord[i].p[2];
            d->cg[u] = s->cg[m]; d->sg[u] = s->sg[m];
            double *q = d->ph + 4 * (size_t)u;
            sincos(kdim * d->x[u], &q[1], &q[0]);
            sincos(-kdim * d->x[u] / b2, &q[3], &q[2]);
        }
        g = h;
    }
    free(ord);
    return 0;
}

/* In-place transpose of a square matrix, in cache-sized blocks (a plain
 * strided loop costs more than the whole VLM part). */
static void transpose(double complex *a, int n)
{
    const int B = 32;
    #pragma omp parallel for schedule(dynamic, 1)
    for (int ib = 0; ib < n; ib += B)
        for (int jb = ib; jb < n; jb += B)
            for (int i = ib; i < ib + B && i < n; i++)
                for (int j = (jb == ib ? i + 1 : jb); j < jb + B && j < n; j++) {
                    double complex t = a[(size_t)i * n + j];
                    a[(size_t)i * n + j] = a[(size_t)j * n + i];
                    a[(size_t)j * n + i] = t;
                }
}

/* The kernel numerators P1, P2 of receiver point pr at every doublet
 * point, in three passes over the points (geometry, exponential-fit sums,
 * the points on the receiver's own line), kept apart so each vectorises. */
static void row_kernel(const dpoints *dp, const fit *f, const double pr[3], double cgr, double sgr,
                       double kdim, double M, double b2, int quartic, kwork *kw)
{
    double ers, erc, frs, frc;
    sincos(-kdim * pr[0], &ers, &erc);
    sincos(kdim * pr[0] / b2, &frs, &frc);
    kw->nspecial = 0;
    const double rc[7] = { pr[0], pr[1], pr[2], cgr, sgr, erc, ers };
    const double rf[2] = { frc, frs };
    kernel_geometry(dp, rc, rf, b2, M, kw);   /* pass 1 */
    kw->nspecial = 0;
    for (int u = 0; u < dp->n; u++) {
        if (kw->spec[u] != 0) kw->special[kw->nspecial++] = u;
        kw->q[u] = exp(-f->base * fabs(kw->u1[u]));
        if (M != 0) {
            double sn, cs, phr = kw->Er[u], phi = kw->Ei[u];
            sincos(kdim * M * kw->R[u] / b2, &sn, &cs);
            kw->Er[u] = phr * cs + phi * sn;
            kw->Ei[u] = phi * cs - phr * sn;
        }
    }
    if (quartic) kernel_sums_desmarais(f, dp->n, kw, kdim, M, b2);   /* pass 2 */
    else kernel_sums_laschka(f, dp->n, kw, kdim, M, b2);
    for (int i = 0; i < kw->nspecial; i++) {   /* pass 3: r1 = 0 */
        int u = kw->special[i];
        int down = kw->x0[u] >= 0;
        kw->p1r[u] = down ? 2 * kw->T1[u] * (kw->exr[u] - 1) : 0;
        kw->p1i[u] = down ? 2 * kw->T1[u] * kw->exi[u] : 0;
        kw->p2r[u] = kw->p2i[u] = 0;
    }
}

/* Row of A for one receiver: the steady part d0 plus, at k > 0, the
 * spanwise integral of the kernel numerators over every sender line. */
static void row_sum(const senders *s, const dpoints *dp, const kwork *kw, const double pr[3],
                    const double *d0, int quartic, double complex *Ar)
{
    int npt = quartic ? 5 : 3;
    for (int m = 0; m < s->n; m++) {
        double complex D = d0[m];
        if (kw) {
            double dyr = pr[1] - s->ys[m], dzr = pr[2] - s->zs[m];
            double cg = s->cg[m], sg = s->sg[m];
            double yb = dyr * cg + dzr * sg, zb = dzr * cg - dyr * sg;
            double complex P1[5], P2[5];
            const int *id = dp->id + (size_t)m * npt;
            for (int i = 0; i < npt; i++) {
                int u = id[i];
                P1[i] = CMPLX(kw->p1r[u], kw->p1i[u]);
                P2[i] = CMPLX(kw->p2r[u], kw->p2i[u]);
            }
            D += quartic ? quart(yb, zb, s->e[m], s->dx[m], P1, P2)
                         : para(yb, zb, s->e[m], s->dx[m], P1, P2);
        }
        Ar[s->owner[m]] += s->fac[m] * D;
    }
}

int tt_dlm_ajj(const tt_boxes *b, double kdim, const tt_aero_opts *o, tt_cmat *A, tt_err *err)
{
    if (check_mach(o, err)) return err->code;
    if (!(kdim >= 0)) return TT_ERR(err, TT_EINVAL, "k must be >= 0 (got %g)", kdim);
    int n = b->n;
    if (A->rows != n || A->cols != n) return TT_ERR(err, TT_EINVAL, "A must be %d x %d", n, n);
    senders s;
    if (senders_build(b, o, &s, err)) return err->code;
    double M = o ? o->mach : 0, b2 = 1 - M * M, ib = 1 / sqrt(b2);
    int quartic = o && o->quartic;
    fit f;
    fit_init(&f, quartic);
    int npt = quartic ? 5 : 3;
    dpoints dp;
    memset(&dp, 0, sizeof dp);
    if (kdim > 0 && dpoints_build(&s, npt, kdim, b2, &dp)) {
        senders_free(&s);
        return TT_ERR(err, TT_ENOMEM, "out of memory");
    }
    int fail = 0, stop = 0;
    #pragma omp parallel
    {
        kwork kw;
        double *d0 = malloc((size_t)s.n * sizeof *d0);
        double complex *Ar = malloc((size_t)n * sizeof *Ar);   /* one row, then into A */
        int bad = !d0 || !Ar || (kdim > 0 && kwork_alloc(&kw, dp.n));
        if (bad) {
            #pragma omp atomic write
            fail = 1;
        }
        #pragma omp for schedule(dynamic, 4)
        for (int r = 0; r < n; r++) {
            int stopped;
            #pragma omp atomic read
            stopped = stop;
            if (bad || stopped) continue;
            if (tt_interrupt_pending()) {   /* Ctrl-C: skip the remaining rows */
                #pragma omp atomic write
                stop = 1;
                continue;
            }
            for (int j = 0; j < n; j++) Ar[j] = 0;
            double er, cgr, sgr, tlr;   /* receiver dihedral from its own doublet line */
            line_data(b->P1[r], b->P3[r], &er, &cgr, &sgr, &tlr);
            const double *pr = b->ctrl[r];
            double ps[3] = { pr[0] * ib, pr[1], pr[2] };
            vlm_row(&s, ps, b->normal[r], d0);
            if (kdim > 0) row_kernel(&dp, &f, pr, cgr, sgr, kdim, M, b2, quartic, &kw);
            row_sum(&s, &dp, kdim > 0 ? &kw : NULL, pr, d0, quartic, Ar);
            /* row r stored contiguously (A transposed), transposed at the end */
            memcpy(A->a + (size_t)r * n, Ar, (size_t)n * sizeof *Ar);
        }
        if (kdim > 0 && !bad) kwork_free(&kw);
        free(d0);
        free(Ar);
    }
    dpoints_free(&dp);
    senders_free(&s);
    if (fail) return TT_ERR(err, TT_ENOMEM, "out of memory");
    TT_CHECK_INTERRUPT(err);
    transpose(A->a, n);
    return TT_OK;
}

int tt_dlm_qjj_from_ajj(tt_cmat *A, tt_err *err)
{
    if (tt_linalg_cinv(A, err)) return err->code;
    size_t nn = (size_t)A->rows * (size_t)A->cols;
    for (size_t i = 0; i < nn; i++) A->a[i] = -A->a[i];
    return TT_OK;
}

int tt_dlm_qjj(const tt_boxes *b, double kdim, const tt_aero_opts *o, tt_cmat **Q, tt_err *err)
{
    *Q = NULL;
    tt_cmat *A = tt_cmat_alloc(b->n, b->n);
    if (!A) return TT_ERR(err, TT_ENOMEM, "out of memory");
    if (tt_dlm_ajj(b, kdim, o, A, err) || tt_dlm_qjj_from_ajj(A, err)) {
        tt_cmat_free(A);
        return err->code;
    }
    *Q = A;
    return TT_OK;
}
