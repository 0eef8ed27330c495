/* Q(k) of AiM and CSIR at one k as a polynomial of degree 2 in the
 * direction weights of a basis (ttail-methods(7) 4.7): every quantity is
 * carried as its constant part (slot 0) and its parts per direction
 * (slots 1..na), products go to the monomial alpha_s alpha_t. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/vec3.h"
#include "tterms_priv.h"

void tt_tterms_coef_free(tt_coef *c)
{
    if (!c) return;
    free(c->dlm);
    free(c->grp);
    free(c);
}

/* The coefficient matrix of group g at the monomial alpha_s alpha_t. */
static double complex *mono(const tt_coef *c, int g, int s, int t)
{
    int S = c->na + 1;
    if (s > t) { int x = s; s = t; t = x; }
    return c->grp + (((size_t)g * S + s) * S + t) * (size_t)c->nm * c->nm;
}

static void ccross(const double complex a[3], const double b[3], double complex r[3])
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

/* Q[j][i] += phi_j(point) . f (f the force of mode i), the x part into X
 * and the rest into Y. */
static void gen_add(double complex *X, double complex *Y, int nm, int i, const double (*u)[3],
                    size_t stride, size_t idx, const double complex f[3])
{
    for (int j = 0; j < nm; j++) {
        const double *phi = u[(size_t)j * stride + idx];
        double complex x = phi[0] * f[0], yz = phi[1] * f[1] + phi[2] * f[2];
        X[j + (size_t)nm * i] += x;
        Y[j + (size_t)nm * i] += yz;
    }
}

/* The normalwash of slot s (0: the DLM's; a + 1: direction a's enhanced
 * part, ttail-methods(7) 4.3) into columns s nm .. of W, negated (dcp = -A^-1 w). */
static int normalwash(const tt_basis *b, double kd, int nslot, tt_cmat *W, tt_err *err)
{
    int n = b->n, nm = b->nm;
    tt_mat *W1 = tt_mat_alloc(n, nm), *W2 = tt_mat_alloc(n, nm);
    if (!W1 || !W2) { tt_mat_free(W1); tt_mat_free(W2); return TT_ERR(err, TT_ENOMEM, "out of memory"); }
    tt_aero_normalwash(b->boxes, b->bm, W1, W2);
    for (int h = 0; h < nm; h++)
        for (int p = 0; p < n; p++) {
            TT_AT(W, p, h) = -(TT_AT(W1, p, h) + I * kd * TT_AT(W2, p, h));
            for (int s = 1; s < nslot; s++) {
                size_t a = (size_t)s - 1;
                /* the surface inclined on the structure by its incidence: the
                 * motion's normal component -u'.(N_inc - n) */
                double wx = -tt_v3_dot(b->dN[a * n + p], b->bm->uj[(size_t)h * n + p]);
                TT_AT(W, p, s * nm + h) = -(I * kd * wx + b->dw[a * nm * n + (size_t)h * n + p]);
            }
        }
    tt_mat_free(W1);
    tt_mat_free(W2);
    return TT_OK;
}

/* R (nm x nm) = L^T P(:, col..col+nm), L_pj = A_p N_p . u_j(l_p). */
static void project(const tt_basis *b, const tt_cmat *P, int col, double complex *R)
{
    int n = b->n, nm = b->nm;
    for (int i = 0; i < nm; i++)
        for (int j = 0; j < nm; j++) {
            double complex s = 0;
            for (int p = 0; p < n; p++)
                s += b->boxes->area[p] * tt_v3_dot(b->boxes->normal[p], b->bm->ul[(size_t)j * n + p]) *
                     TT_AT(P, p, col + i);
            R[j + (size_t)nm * i] += s;
        }
}

/* One point of the Kutta-Joukowski loads (ttail-methods(7) 4.4), every
 * slot pair: dgam[s], V0[s] (V0[0] = ex), vel[s] (vel[0] with -i kd u),
 * gam0[t] (t >= 1). */
typedef struct kj_point {
    const double *l, *th;
    double complex dgam[TT_TTERMS_MAXDIR + 1], vel[TT_TTERMS_MAXDIR + 1][3];
    double gam0[TT_TTERMS_MAXDIR + 1], V0[TT_TTERMS_MAXDIR + 1][3];
} kj_point;

static void kj_add(tt_coef *c, const kj_point *k, int i, const double (*u)[3], size_t stride, size_t idx)
{
    int S = c->na + 1;
    for (int t = 1; t < S; t++) {
        double Vl[3], tl[3];
        tt_v3_cross(k->V0[t], k->l, Vl);
        tt_v3_cross(k->th, k->l, tl);
        for (int s = 0; s < S; s++) {
            if (k->gam0[t] == 0 && k->dgam[s] == 0) continue;
            double complex ul[3], f[3];
            double rot[3];
            ccross(k->vel[s], k->l, ul);
            tt_v3_cross(k->V0[s], tl, rot);
            for (int d = 0; d < 3; d++) f[d] = 2 * k->dgam[s] * Vl[d] + 2 * k->gam0[t] * (ul[d] + rot[d]);
            gen_add(mono(c, TT_GRP_KJ_X, s, t), mono(c, TT_GRP_KJ_YZ, s, t), c->nm, i, u, stride, idx, f);
        }
    }
}

/* The bound circulation DG (per unit V) of every box and column of P, and
 * the unsteady-Bernoulli part NC of its pressure: the DLM's box pressure is
 * dcp = 2 (gamma + i kd Phi), Phi the potential jump (the circulation bound
 * upstream, taken at the box's mid chord), so the circulation that the
 * Kutta-Joukowski loads and the induced velocities need is
 * dcp dx / 2 - i kd dx Phi, and NC = 2 i kd Phi is the pressure that acts
 * along the surface's normal, not across the flow (ttail-methods(7) 4.4).
 * ACC: the circulation bound up to and including the box, which the
 * chordwise segments at its sides carry. */
static void circulation_split(const tt_basis *b, const tt_cmat *P, int ncol, double kd, double complex *DG,
                              double complex *NC, double complex *ACC)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n;
    for (int c = 0; c < ncol; c++) {
        double complex up = 0;
        for (int p = 0; p < n; p++) {
            if (bx->row[p] == 0) up = 0;
            double dx = bx->dx[p];
            double complex g = (TT_AT(P, p, c) * dx / 2 - I * kd * dx * up) / (1 + I * kd * dx / 2);
            DG[(size_t)c * n + p] = g;
            NC[(size_t)c * n + p] = 2 * I * kd * (up + g / 2);
            up += g;
            ACC[(size_t)c * n + p] = up;
        }
    }
}

/* dV = U dB with dB the circulation changes per box of every slot and mode. */
static int induced_changes(const tt_basis *b, const double complex *DG, int ncol, tt_mat **dVr, tt_mat **dVi,
                           tt_err *err)
{
    int n = b->n, R = 3 * (n + b->nseg);
    tt_mat *Dr = tt_mat_alloc(n, ncol), *Di = tt_mat_alloc(n, ncol);
    *dVr = tt_mat_alloc(R, ncol);
    *dVi = tt_mat_alloc(R, ncol);
    if (!Dr || !Di || !*dVr || !*dVi) {
        tt_mat_free(Dr); tt_mat_free(Di); tt_mat_free(*dVr); tt_mat_free(*dVi);
        *dVr = *dVi = NULL;
        return TT_ERR(err, TT_ENOMEM, "out of memory");
    }
    for (int c = 0; c < ncol; c++)
        for (int p = 0; p < n; p++) {
            double complex db = DG[(size_t)c * n + p];
            TT_AT(Dr, p, c) = creal(db);
            TT_AT(Di, p, c) = cimag(db);
        }
    tt_mat U = { R, n, b->unit };
    tt_linalg_gemm('N', 'N', 1, &U, Dr, 0, *dVr);
    tt_linalg_gemm('N', 'N', 1, &U, Di, 0, *dVi);
    tt_mat_free(Dr);
    tt_mat_free(Di);
    return TT_OK;
}

/* The unsteady-Bernoulli pressure NC of the first nslot slots along the
 * normal's change by each direction's incidences (the inclined surface). */
static void add_tilted_pressure(const tt_basis *b, const double complex *NC, int nslot, tt_coef *c)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n, nm = b->nm, S = b->na + 1;
    for (int i = 0; i < nm; i++)
        for (int s = 0; s < nslot; s++)
            for (int t = 1; t < S; t++)
                for (int p = 0; p < n; p++) {
                    const double *dN = b->dN[(size_t)(t - 1) * n + p];
                    if (dN[0] == 0 && dN[1] == 0 && dN[2] == 0) continue;
                    double complex nc = NC[((size_t)s * nm + i) * n + p] * bx->area[p], f[3];
                    for (int d = 0; d < 3; d++) f[d] = nc * dN[d];
                    gen_add(mono(c, TT_GRP_KJ_X, s, t), mono(c, TT_GRP_KJ_YZ, s, t), nm, i, b->bm->ul,
                            (size_t)n, (size_t)p, f);
                }
}

/* The Kutta-Joukowski loads of ttail-methods(7) 4.4 on every bound and
 * chordwise segment in the steady flow Vinf + v0, for the first nslot
 * slots of the circulation split (DG, ACC of circulation_split), the
 * induced velocity of their circulation change in dVr, dVi. With moving
 * (CSIR) the perturbation velocity has the change of v0 with the moving
 * horseshoes too; without (AiM, 4.2) not, and the bound segments' held
 * circulation is add_aim's strip form. */
static void add_kj(const tt_basis *b, const double complex *DG, const double complex *ACC, int nslot,
                   const tt_mat *dVr, const tt_mat *dVi, int moving, double kd, tt_coef *c)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n, nm = b->nm, S = b->na + 1;
    size_t ns = (size_t)b->nseg;
    for (int i = 0; i < nm; i++) {
        for (int q = 0; q < n + b->nseg; q++) {
            int load = q < n, p = load ? q : (q - n) / 2, g = q - n;
            size_t ix = load ? (size_t)i * n + p : (size_t)i * ns + g;
            const double *u = load ? b->bm->ul[ix] : b->seg_u[ix];
            double lb[3];
            kj_point k;
            if (load) tt_v3_sub(bx->P3[p], bx->P1[p], lb);
            k.l = load ? lb : b->seg_l[g];
            k.th = load ? b->bm->tl[ix] : b->seg_th[ix];
            for (int s = 0; s < S; s++) {
                size_t col = (size_t)s * nm + i;
                k.dgam[s] = s < nslot ? (load ? DG : ACC)[col * n + p] : 0;
                for (int d = 0; d < 3; d++) {
                    k.vel[s][d] = s < nslot ? TT_AT(dVr, 3 * q + d, col) + I * TT_AT(dVi, 3 * q + d, col) : 0;
                    if (s == 0) {
                        k.vel[s][d] += -I * kd * u[d];
                        k.V0[s][d] = d == 0;
                        continue;
                    }
                    size_t a = (size_t)s - 1;
                    k.V0[s][d] = b->fs[a][d] + (load ? b->v0_load[a * n + p][d] : b->v0_seg[a * ns + g][d]);
                    if (moving)
                        k.vel[s][d] += load ? b->dv0_load[a * nm * n + ix][d] : b->dv0_seg[a * nm * ns + ix][d];
                }
                k.gam0[s] = s == 0 ? 0 : load ? b->g0[(s - 1) * (size_t)n + p] : b->seg_g0[(s - 1) * ns + g];
                /* AiM: the held circulation of the bound segments is add_aim's strip form */
                if (load && !moving) k.gam0[s] = 0;
            }
            kj_add(c, &k, i, load ? b->bm->ul : (const double (*)[3])b->seg_u, load ? (size_t)n : ns,
                   load ? (size_t)p : (size_t)g);
        }
    }
}

/* CSIR's published model (4.8): the whole box pressure taken as
 * circulation, DG = dcp dx / 2, no unsteady-Bernoulli part (NC = 0); ACC
 * as circulation_split. */
static void pressure_as_circulation(const tt_basis *b, const tt_cmat *P, int ncol, double complex *DG,
                                    double complex *NC, double complex *ACC)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n;
    for (int c = 0; c < ncol; c++) {
        double complex up = 0;
        for (int p = 0; p < n; p++) {
            if (bx->row[p] == 0) up = 0;
            double complex g = TT_AT(P, p, c) * bx->dx[p] / 2;
            DG[(size_t)c * n + p] = g;
            NC[(size_t)c * n + p] = 0;
            up += g;
            ACC[(size_t)c * n + p] = up;
        }
    }
}

/* The circulation split of the first nslot slots of P into one block:
 * DG, NC, ACC (n x nslot nm each), of the published model when published;
 * NULL when out of memory. */
static double complex *split(const tt_basis *b, const tt_cmat *P, int nslot, double kd, int published)
{
    size_t nb = (size_t)b->n * nslot * b->nm;
    double complex *DG = malloc(3 * nb * sizeof *DG);
    if (DG && published) pressure_as_circulation(b, P, nslot * b->nm, DG, DG + nb, DG + 2 * nb);
    else if (DG) circulation_split(b, P, nslot * b->nm, kd, DG, DG + nb, DG + 2 * nb);
    return DG;
}

/* The CSIR terms beyond the DLM: added pressure load and Kutta-Joukowski loads. */
static int add_csir(const tt_basis *b, const tt_cmat *P, double kd, tt_coef *c, tt_err *err)
{
    int n = b->n, nm = b->nm, S = b->na + 1;
    for (int s = 1; s < S; s++) project(b, P, s * nm, mono(c, TT_GRP_PRESS, 0, s));
    tt_mat *dVr, *dVi;
    size_t nb = (size_t)n * S * nm;
    double complex *DG = split(b, P, S, kd, b->published);
    if (!DG) return TT_ERR(err, TT_ENOMEM, "out of memory");
    if (!b->published) add_tilted_pressure(b, DG + nb, S, c);
    if (induced_changes(b, DG, S * nm, &dVr, &dVi, err)) {
        free(DG);
        return err->code;
    }
    add_kj(b, DG, DG + 2 * nb, S, dVr, dVi, 1, kd, c);
    free(DG);
    tt_mat_free(dVr);
    tt_mat_free(dVi);
    return TT_OK;
}

/* AiM's paper variant, terms (1)-(3) of ttail-methods(7) 4.2 as the paper
 * describes them: the steady load F0 turned by the rotation, F0 scaled by
 * the fore-aft velocity (weight cv on every load), and the normal force of
 * the lateral flow across the chordwise segments. */
static void add_aim_paper(const tt_basis *b, double kd, tt_coef *c)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n, nm = b->nm, na = b->na;
    size_t ns = (size_t)b->nseg;
    for (int i = 0; i < nm; i++) {
        for (int p = 0; p < n; p++)
            for (int a = 0; a < na; a++) {
                const double *F0 = b->F0[(size_t)a * n + p];
                if (b->g0[(size_t)a * n + p] == 0) continue;
                size_t ix = (size_t)i * n + p;
                double tilt[3];
                tt_v3_cross(b->bm->tl[ix], F0, tilt);
                double complex f[3], fv[3];
                for (int d = 0; d < 3; d++) { f[d] = tilt[d]; fv[d] = F0[d] * (-I * kd * b->bm->ul[ix][0]); }
                gen_add(mono(c, TT_GRP_PAPER_X, 0, a + 1), mono(c, TT_GRP_PAPER_YZ, 0, a + 1), nm, i, b->bm->ul,
                        (size_t)n, (size_t)p, f);
                gen_add(mono(c, TT_GRP_PAPER_CV_X, 0, a + 1), mono(c, TT_GRP_PAPER_CV_YZ, 0, a + 1), nm, i,
                        b->bm->ul, (size_t)n, (size_t)p, fv);
            }
        for (size_t g = 0; g < ns; g++) {
            size_t ix = (size_t)i * ns + g;
            const double *N = bx->normal[g / 2], *l = b->seg_l[g], *u = b->seg_u[ix], *t = b->seg_th[ix];
            /* sideslip: the change of the relative flow in the surface's axes,
             * -i kd u - theta x Vinf, across the segment (unit s = N x l / |l|) */
            double sv[3], ll = sqrt(tt_v3_dot(l, l)), sl[3], ex[3] = { 1, 0, 0 };
            tt_v3_cross(N, l, sv);
            for (int d = 0; d < 3; d++) sv[d] /= ll;
            tt_v3_cross(sv, l, sl);
            double slN = tt_v3_dot(sl, N);
            for (int s = 0; s <= na; s++) {
                double tx[3];
                tt_v3_cross(t, s ? b->fs[s - 1] : ex, tx);
                double complex beta = 0;
                for (int d = 0; d < 3; d++) beta += ((s ? 0 : -I * kd * u[d]) - tx[d]) * sv[d];
                for (int a = 0; a < na; a++) {
                    double g0 = b->seg_g0[(size_t)a * ns + g];
                    if (g0 == 0) continue;
                    double complex fn = 2 * g0 * beta * slN, f[3];
                    for (int d = 0; d < 3; d++) f[d] = fn * N[d];
                    gen_add(mono(c, TT_GRP_PAPER_X, s, a + 1), mono(c, TT_GRP_PAPER_YZ, s, a + 1), nm, i,
                            b->seg_u, ns, g, f);
                }
            }
        }
    }
}

/* AiM's terms (ttail-methods(7) 4.2): the strip-theory set (the steady
 * circulation held in the relative flow on every bound and chordwise
 * segment, the DLM's circulation change in the steady free stream beyond
 * ex and its unsteady-Bernoulli pressure along the inclined normal, and
 * the circulation of the incidences' load following the airspeed, group
 * CV), and the paper variant. */
static int add_aim(const tt_basis *b, const tt_cmat *P, double kd, tt_coef *c, tt_err *err)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n, nm = b->nm, na = b->na;
    size_t nb = (size_t)n * nm;
    tt_mat *dVr, *dVi;
    double complex *DG = split(b, P, 1, kd, 0);
    if (!DG) return TT_ERR(err, TT_ENOMEM, "out of memory");
    if (induced_changes(b, DG, nm, &dVr, &dVi, err)) {
        free(DG);
        return err->code;
    }
    add_tilted_pressure(b, DG + nb, 1, c);
    add_kj(b, DG, DG + 2 * nb, 1, dVr, dVi, 0, kd, c);
    free(DG);
    for (int i = 0; i < nm; i++)
        for (int p = 0; p < n; p++)
            for (int a = 0; a < na; a++) {
                const double *F0 = b->F0[(size_t)a * n + p], *F = b->F0inc[(size_t)a * n + p];
                if (b->g0[(size_t)a * n + p] == 0) continue;
                size_t ix = (size_t)i * n + p;
                const double *u = b->bm->ul[ix], *N = bx->normal[p];
                /* the held circulation on the bound segment of an unswept strip
                 * (8.3-8.5) in the relative flow v = -i kd u + dv (the motion and
                 * the induced velocity of the circulation change, lifting-line
                 * theory): the load turned with the box, scaled by the fore-aft
                 * relative airspeed, and tilted by the normal velocity (T3) */
                double complex v[3];
                for (int d = 0; d < 3; d++)
                    v[d] = -I * kd * u[d] + TT_AT(dVr, 3 * p + d, i) + I * TT_AT(dVi, 3 * p + d, i);
                double tilt[3], L = tt_v3_dot(F0, N);
                tt_v3_cross(b->bm->tl[ix], F0, tilt);
                double complex vn = v[0] * N[0] + v[1] * N[1] + v[2] * N[2], f[3], fv[3];
                for (int d = 0; d < 3; d++) {
                    f[d] = tilt[d] + v[0] * F0[d] - (d == 0 ? vn * L : 0);
                    fv[d] = -I * kd * u[0] * F[d];
                }
                gen_add(mono(c, TT_GRP_KJ_X, 0, a + 1), mono(c, TT_GRP_KJ_YZ, 0, a + 1), nm, i, b->bm->ul,
                        (size_t)n, (size_t)p, f);
                gen_add(mono(c, TT_GRP_CV_X, 0, a + 1), mono(c, TT_GRP_CV_YZ, 0, a + 1), nm, i, b->bm->ul,
                        (size_t)n, (size_t)p, fv);
                /* at aoa the steady force 2 gamma0 (Vinf ^ l) leans back with the
                 * free stream, and turns with the box too (yaw: a side force) */
                double lb[3];
                tt_v3_sub(bx->P3[p], bx->P1[p], lb);
                for (int e = 0; e < na; e++) {
                    double Fa[3], ta[3];
                    if (b->fs[e][2] == 0) continue;
                    tt_v3_cross(b->fs[e], lb, Fa);
                    for (int d = 0; d < 3; d++) Fa[d] *= 2 * b->g0[(size_t)a * n + p];
                    tt_v3_cross(b->bm->tl[ix], Fa, ta);
                    double complex ft[3] = { ta[0], ta[1], ta[2] };
                    gen_add(mono(c, TT_GRP_KJ_X, e + 1, a + 1), mono(c, TT_GRP_KJ_YZ, e + 1, a + 1), nm, i,
                            b->bm->ul, (size_t)n, (size_t)p, ft);
                }
            }
    tt_mat_free(dVr);
    tt_mat_free(dVi);
    add_aim_paper(b, kd, c);
    return TT_OK;
}

int tt_tterms_coef(const tt_basis *b, double kd, const tt_aero_opts *o, int method, const tt_clu *lu,
                   tt_coef **out, tt_err *err)
{
    *out = NULL;
    int n = b->n, nm = b->nm, S = b->na + 1, csir = method == TT_TTERMS_CSIR;
    if (csir && !b->csir) return TT_ERR(err, TT_EINVAL, "the basis has no CSIR fields");
    tt_coef *c = calloc(1, sizeof *c);
    if (!c) return TT_ERR(err, TT_ENOMEM, "out of memory");
    c->nm = nm;
    c->na = b->na;
    c->dlm = calloc((size_t)nm * nm, sizeof *c->dlm);
    c->grp = calloc((size_t)TT_NGRP * S * S * nm * nm, sizeof *c->grp);
    int nslot = csir ? S : 1;
    tt_cmat *A = lu ? NULL : tt_cmat_alloc(n, n), *P = tt_cmat_alloc(n, nslot * nm);
    int rc;
    if (!c->dlm || !c->grp || (!lu && !A) || !P) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto done; }
    /* dcp = -A^-1 w for the DLM's normalwash and each direction's enhanced part at once */
    if ((rc = normalwash(b, kd, nslot, P, err))) goto done;
    rc = lu ? tt_clu_solve(lu, 'N', P, err)
            : (tt_dlm_ajj(b->boxes, kd, o, A, err) || tt_linalg_csolve(A, P, err)) ? err->code : TT_OK;
    if (rc) goto done;
    project(b, P, 0, c->dlm);
    rc = csir ? add_csir(b, P, kd, c, err) : add_aim(b, P, kd, c, err);
done:
    tt_cmat_free(A);
    tt_cmat_free(P);
    if (rc) tt_tterms_coef_free(c);
    else *out = c;
    return rc;
}

void tt_tterms_combine(const tt_basis *b, const tt_coef *c, const double *alpha, const tt_tterms_opts *t,
                       tt_cmat *Q)
{
    int nm = c->nm, S = c->na + 1;
    size_t nn = (size_t)nm * nm;
    double ch = t->chordwise ? 1 : 0;
    /* AiM's paper variant, or the strip-theory terms whose fore-aft group is
     * the circulation following the airspeed (cv - 1); CSIR has neither */
    int paper = t->method == TT_TTERMS_AIM && t->paper;
    int gy = paper ? TT_GRP_PAPER_YZ : TT_GRP_KJ_YZ, gx = paper ? TT_GRP_PAPER_X : TT_GRP_KJ_X;
    int vgy = paper ? TT_GRP_PAPER_CV_YZ : TT_GRP_CV_YZ, vgx = paper ? TT_GRP_PAPER_CV_X : TT_GRP_CV_X;
    double cv = paper ? t->cv : t->cv - 1;
    for (size_t e = 0; e < nn; e++) Q->a[e] = c->dlm[e];
    for (int s = 0; s < S; s++)
        for (int u = s; u < S; u++) {
            double w = (s ? alpha[s - 1] : 1) * (u ? alpha[u - 1] : 1);
            if (w == 0) continue;
            const double complex *pr = mono(c, TT_GRP_PRESS, s, u), *ky = mono(c, gy, s, u),
                                 *kx = mono(c, gx, s, u), *vy = mono(c, vgy, s, u), *vx = mono(c, vgx, s, u);
            for (size_t e = 0; e < nn; e++)
                Q->a[e] += w * (pr[e] + ky[e] + ch * kx[e] + cv * (vy[e] + ch * vx[e]));
        }
    if (!t->quadratic) return;
    for (int a = 0; a < c->na; a++) {
        if (alpha[a] == 0) continue;
        const double *qx = b->quad_x + (size_t)a * nn, *qy = b->quad_yz + (size_t)a * nn;
        for (size_t e = 0; e < nn; e++) Q->a[e] += alpha[a] * (qy[e] + ch * qx[e]);
    }
}
