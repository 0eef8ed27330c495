/* The loaded equilibrium of the T-tail terms per direction in angle space
 * (ttail-methods(7) 4.1, 4.7): the linearised steady VLM on the boxes
 * without incidence and aoa, and every field built from it, each linear in
 * the direction's angles. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/vec3.h"
#include "model/model.h"
#include "tterms_priv.h"

#define DEG (3.14159265358979323846 / 180)

/* Central differences of the steady field: the step of the modal
 * coordinate when the horseshoes move with a mode, and that of the
 * gradient at a control point as a fraction of its box chord. Small
 * against the field's variation, so the O(h^2) error is ~1e-6 and 1e-8 of
 * it, and large enough that rounding (1e-16 / h) stays below that. */
static const double TT_TTERMS_MODE_STEP = 1e-3;
static const double TT_TTERMS_GRAD_STEP = 1e-4;

void tt_tterms_basis_free(tt_basis *b)
{
    if (!b) return;
    tt_boxes_free(b->boxes);
    tt_boxmodes_free(b->bm);
    free(b->block);
    free(b->unit);
    free(b);
}

int tt_tterms_basis_steps(int nm, int csir) { return csir ? 3 + nm : 2; }

static double *carve(double **p, size_t n)
{
    double *r = *p;
    *p += n;
    return r;
}

static int basis_alloc(tt_basis *b)
{
    size_t n = (size_t)b->n, ns = (size_t)b->nseg, nm = (size_t)b->nm, na = (size_t)b->na;
    size_t total = 3 * 2 * n + 3 * 2 * ns + 3 * 2 * ns * nm + na * (n + ns + 3 * n + 3 * n + 3 + 3 * n) +
                   2 * na * nm * nm;
    total += na * (3 * n + 3 * ns);
    if (b->csir) total += na * (n * nm + 3 * n * nm + 3 * ns * nm);
    double *p = b->block = calloc(total, sizeof(double));
    if (!p) return 0;
    b->eL = (double (*)[3])carve(&p, 3 * n);
    b->eR = (double (*)[3])carve(&p, 3 * n);
    b->seg_l = (double (*)[3])carve(&p, 3 * ns);
    b->seg_mid = (double (*)[3])carve(&p, 3 * ns);
    b->seg_u = (double (*)[3])carve(&p, 3 * ns * nm);
    b->seg_th = (double (*)[3])carve(&p, 3 * ns * nm);
    b->g0 = carve(&p, na * n);
    b->seg_g0 = carve(&p, na * ns);
    b->F0 = (double (*)[3])carve(&p, 3 * na * n);
    b->F0inc = (double (*)[3])carve(&p, 3 * na * n);
    b->fs = (double (*)[3])carve(&p, 3 * na);
    b->dN = (double (*)[3])carve(&p, 3 * na * n);
    b->quad_x = carve(&p, na * nm * nm);
    b->quad_yz = carve(&p, na * nm * nm);
    b->unit = malloc(3 * (n + ns) * n * sizeof(double));
    b->v0_load = (double (*)[3])carve(&p, 3 * na * n);
    b->v0_seg = (double (*)[3])carve(&p, 3 * na * ns);
    if (!b->csir) return b->unit != NULL;
    b->dw = carve(&p, na * n * nm);
    b->dv0_load = (double (*)[3])carve(&p, 3 * na * n * nm);
    b->dv0_seg = (double (*)[3])carve(&p, 3 * na * ns * nm);
    return b->unit != NULL;
}

/* Unit chordwise direction of box s's left (side 0) or right (side 1) edge. */
static void edge_dir(const tt_boxes *b, int s, int side, double e[3])
{
    const double (*c)[3] = (const double (*)[3])b->corner[s];
    tt_v3_sub(side ? c[2] : c[1], side ? c[3] : c[0], e);
    double l = sqrt(tt_v3_dot(e, e));
    for (int d = 0; d < 3; d++) e[d] /= l;
}

/* The steady loads of each direction: the linearised VLM, D0 dcp = -w with
 * w = dN_lin . ex, dN_lin = (aoa ey + inc_s k_s) x N (both small rotations
 * of the normal, k_s the unit hinge of the surface, tt_surface_hinge); the free stream's
 * own change (0, 0, aoa) and the normal change by the incidences alone, and
 * the load of the incidences alone (columns na.. of the solve). */
static int steady_loads(const tt_model *m, const tt_aero_opts *o, const double *dirs, tt_basis *b,
                        tt_err *err)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n, na = b->na, nsurf = tt_aero_nsurfaces(m->aero);
    tt_mat *D = tt_mat_alloc(n, n), *w = tt_mat_alloc(n, 2 * na);
    if (!D || !w) { tt_mat_free(D); tt_mat_free(w); return TT_ERR(err, TT_ENOMEM, "out of memory"); }
    for (int a = 0; a < na; a++) {
        const double *ang = dirs + (size_t)a * (1 + nsurf);
        double ey[3] = { 0, 1, 0 };
        b->fs[a][0] = b->fs[a][1] = 0;
        b->fs[a][2] = ang[0] * DEG;
        for (int p = 0; p < n; p++) {
            const tt_surface *s = tt_aero_surface(m->aero, bx->surf[p]);
            double k[3], kn[3], yn[3];
            tt_surface_hinge(s, k);
            tt_v3_cross(k, bx->normal[p], kn);
            tt_v3_cross(ey, bx->normal[p], yn);
            double inc = ang[1 + bx->surf[p]] * DEG;
            for (int d = 0; d < 3; d++) b->dN[(size_t)a * n + p][d] = inc * kn[d];
            TT_AT(w, p, a) = -(b->dN[(size_t)a * n + p][0] + ang[0] * DEG * yn[0]);
            TT_AT(w, p, na + a) = -b->dN[(size_t)a * n + p][0];
        }
    }
    int rc = tt_vlm_d0(bx, o, D, err) || tt_linalg_solve(D, w, err);
    if (!rc)
        for (int a = 0; a < na; a++)
            for (int p = 0; p < n; p++) {
                double dcp = TT_AT(w, p, a), dci = TT_AT(w, p, na + a);
                size_t i = (size_t)a * n + p;
                b->g0[i] = dcp * bx->dx[p] / 2;
                for (int d = 0; d < 3; d++) {
                    b->F0[i][d] = dcp * bx->area[p] * bx->normal[p][d];
                    b->F0inc[i][d] = dci * bx->area[p] * bx->normal[p][d];
                }
            }
    tt_mat_free(D);
    tt_mat_free(w);
    return rc ? err->code : TT_OK;
}

/* The strip edges between consecutive bound vortices (the last one to the
 * trailing edge), on the lines of the horseshoe legs, with the summed
 * gamma0 of their strip's horseshoes up to the box. */
static void chordwise_segments(tt_basis *b)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n;
    for (int p = 0; p < n; p++) {
        int last = p + 1 >= n || bx->surf[p + 1] != bx->surf[p] || bx->strip[p + 1] != bx->strip[p];
        const double *eL = last ? bx->corner[p][1] : bx->P1[p + 1];
        const double *eR = last ? bx->corner[p][2] : bx->P3[p + 1];
        /* left edge: the vortex runs upstream into P1; right edge: downstream from P3 */
        tt_v3_sub(bx->P1[p], eL, b->seg_l[2 * p]);
        tt_v3_sub(eR, bx->P3[p], b->seg_l[2 * p + 1]);
        for (int d = 0; d < 3; d++) {
            b->seg_mid[2 * p][d] = 0.5 * (bx->P1[p][d] + eL[d]);
            b->seg_mid[2 * p + 1][d] = 0.5 * (bx->P3[p][d] + eR[d]);
        }
        edge_dir(bx, p, 0, b->eL[p]);
        edge_dir(bx, p, 1, b->eR[p]);
        for (int a = 0; a < b->na; a++) {
            double *sg = b->seg_g0 + (size_t)a * b->nseg;
            double sum = b->g0[(size_t)a * n + p] + (bx->row[p] > 0 ? sg[2 * (p - 1)] : 0);
            sg[2 * p] = sg[2 * p + 1] = sum;
        }
    }
}

static int segment_motion(const tt_model *m, const tt_modes *md, tt_basis *b, tt_err *err)
{
    size_t ns = (size_t)b->nseg;
    for (int h = 0; h < b->nm; h++)
        for (int g = 0; g < b->nseg; g++) {
            tt_attach at = tt_aero_surface(m->aero, b->boxes->surf[g / 2])->attach;
            size_t i = (size_t)h * ns + g;
            if (at.kind != TT_ATTACH_NONE &&
                tt_modes_point(m->st, md, h, at, b->seg_mid[g], b->seg_u[i], b->seg_th[i], err))
                return err->code;
        }
    return TT_OK;
}

/* sum_p F0_p . psi_ij(l_p) per direction, split into the x part and the rest. */
static int quadratic_term(const tt_model *m, const tt_modes *md, tt_basis *b, tt_err *err)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n, nm = b->nm;
    for (int p = 0; p < n; p++) {
        int loaded = 0;
        for (int a = 0; a < b->na; a++) loaded |= b->g0[(size_t)a * n + p] != 0;
        tt_attach at = tt_aero_surface(m->aero, bx->surf[p])->attach;
        if (!loaded || at.kind == TT_ATTACH_NONE) continue;
        for (int i = 0; i < nm; i++)
            for (int j = i; j < nm; j++) {
                double psi[3];
                if (tt_modes_quadratic(m->st, md, i, j, at, bx->load[p], psi, err)) return err->code;
                for (int a = 0; a < b->na; a++) {
                    const double *F = b->F0[(size_t)a * n + p];
                    double vx = F[0] * psi[0], vyz = F[1] * psi[1] + F[2] * psi[2];
                    double *qx = b->quad_x + (size_t)a * nm * nm, *qy = b->quad_yz + (size_t)a * nm * nm;
                    qx[i + nm * j] += vx; qy[i + nm * j] += vyz;
                    if (j != i) { qx[j + nm * i] += vx; qy[j + nm * i] += vyz; }
                }
            }
    }
    return TT_OK;
}

/* ---- CSIR: the steady field and how it changes with the modes ---------------- */

/* In a parallel loop: skip the rest once Ctrl-C has been seen (*stop set). */
static int stopped(int *stop)
{
    int s;
    #pragma omp atomic read
    s = *stop;
    if (!s && tt_interrupt_pending()) {
        #pragma omp atomic write
        *stop = 1;
        s = 1;
    }
    return s;
}

/* Unit horseshoe velocities at the load and segment points, and v0 there
 * per direction (their sums with gamma0). */
static int unit_velocities(tt_basis *b, tt_err *err)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n, np = n + b->nseg, R = 3 * np, stop = 0;
    #pragma omp parallel for schedule(dynamic, 8)
    for (int q = 0; q < np; q++) {
        if (stopped(&stop)) continue;
        const double *x = q < n ? bx->load[q] : b->seg_mid[q - n];
        for (int s = 0; s < n; s++) {
            double v[3];
            tt_tterms_hs_unit(bx, (const double (*)[3])b->eL, (const double (*)[3])b->eR, s, b->floor, x, v);
            for (int d = 0; d < 3; d++) b->unit[(size_t)s * R + 3 * q + d] = v[d];
        }
    }
    if (stop) return TT_ERR(err, TT_EINTR, "interrupted");
    tt_mat U = { R, n, b->unit }, G = { n, b->na, b->g0 }, *V = tt_mat_alloc(R, b->na);
    if (!V) return TT_ERR(err, TT_ENOMEM, "out of memory");
    tt_linalg_gemm('N', 'N', 1, &U, &G, 0, V);
    for (int a = 0; a < b->na; a++)
        for (int q = 0; q < np; q++) {
            double *v = q < n ? b->v0_load[(size_t)a * n + q] : b->v0_seg[(size_t)a * b->nseg + q - n];
            for (int d = 0; d < 3; d++) v[d] = TT_AT(V, 3 * q + d, a);
        }
    tt_mat_free(V);
    return TT_OK;
}

/* The published model's horseshoes (4.8): the bound ends displaced by
 * +hg, -hg times mode h and the legs turned whole with the surface, along
 * e + hg theta x e from there. pts: 8 n points. */
static int turn_horseshoes(const tt_model *m, const tt_modes *md, const tt_basis *b, int h, double hg,
                           double (*pts)[3], tt_hs hs[2], tt_err *err)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n;
    for (int q = 0; q < 2; q++) {
        hs[q] = (tt_hs){ (const double (*)[3])(pts + (4 * q) * n), (const double (*)[3])(pts + (4 * q + 1) * n),
                         NULL, NULL, (const double (*)[3])(pts + (4 * q + 2) * n),
                         (const double (*)[3])(pts + (4 * q + 3) * n) };
    }
    for (int p = 0; p < n; p++) {
        tt_attach at = tt_aero_surface(m->aero, bx->surf[p])->attach;
        double u1[3] = { 0, 0, 0 }, u3[3] = { 0, 0, 0 }, t1[3] = { 0, 0, 0 }, t3[3] = { 0, 0, 0 }, tL[3], tR[3];
        if (at.kind != TT_ATTACH_NONE &&
            (tt_modes_point(m->st, md, h, at, bx->P1[p], u1, t1, err) ||
             tt_modes_point(m->st, md, h, at, bx->P3[p], u3, t3, err)))
            return err->code;
        tt_v3_cross(t1, b->eL[p], tL);
        tt_v3_cross(t3, b->eR[p], tR);
        for (int q = 0; q < 2; q++) {
            double e = q ? -hg : hg;
            for (int d = 0; d < 3; d++) {
                pts[4 * q * n + p][d] = bx->P1[p][d] + e * u1[d];
                pts[(4 * q + 1) * n + p][d] = bx->P3[p][d] + e * u3[d];
                pts[(4 * q + 2) * n + p][d] = b->eL[p][d] + e * tL[d];
                pts[(4 * q + 3) * n + p][d] = b->eR[p][d] + e * tR[d];
            }
        }
    }
    return TT_OK;
}

/* The steady horseshoes carried by mode h by +hg (hs[0]) and -hg (hs[1]):
 * bound ends and the strips' trailing-edge points displaced with the
 * surface, the trailing legs along the free stream from there. pts: 8 n
 * points. */
static int move_horseshoes(const tt_model *m, const tt_modes *md, const tt_basis *b, int h, double hg,
                           double (*pts)[3], tt_hs hs[2], tt_err *err)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n;
    if (b->published) return turn_horseshoes(m, md, b, h, hg, pts, hs, err);
    for (int q = 0; q < 2; q++) {
        hs[q].EL = hs[q].ER = NULL;
        hs[q].P1 = (const double (*)[3])(pts + (4 * q) * n);
        hs[q].P3 = (const double (*)[3])(pts + (4 * q + 1) * n);
        hs[q].TL = (const double (*)[3])(pts + (4 * q + 2) * n);
        hs[q].TR = (const double (*)[3])(pts + (4 * q + 3) * n);
    }
    double u[4][3] = { { 0 } }, t[3];
    const double *at_pt[4] = { NULL };
    for (int p = 0, last = 0; p < n; p++) {
        tt_attach at = tt_aero_surface(m->aero, bx->surf[p])->attach;
        at_pt[0] = bx->P1[p];
        at_pt[1] = bx->P3[p];
        /* the strip's trailing-edge points: once per strip, at its first box */
        int first = p == 0 || bx->surf[p - 1] != bx->surf[p] || bx->strip[p - 1] != bx->strip[p];
        if (first) {
            last = p;
            while (last + 1 < n && bx->surf[last + 1] == bx->surf[p] && bx->strip[last + 1] == bx->strip[p]) last++;
            at_pt[2] = bx->corner[last][1];
            at_pt[3] = bx->corner[last][2];
        }
        for (int c = 0; c < (first ? 4 : 2); c++) {
            memset(u[c], 0, sizeof u[c]);
            if (at.kind != TT_ATTACH_NONE && tt_modes_point(m->st, md, h, at, at_pt[c], u[c], t, err))
                return err->code;
        }
        for (int q = 0; q < 2; q++) {
            double e = q ? -hg : hg;
            for (int c = 0; c < 4; c++)
                for (int d = 0; d < 3; d++) pts[(4 * q + c) * n + p][d] = at_pt[c][d] + e * u[c][d];
        }
    }
    return TT_OK;
}

/* Central difference of v0 (every direction) at x moving by u (NULL:
 * fixed) while the horseshoes move as hs; p0 as for tt_tterms_hs_field. */
static void dv0_moving(const tt_basis *b, const tt_hs hs[2], double hg, const double x[3],
                       const double *u, const double *p0, double (*dv)[3])
{
    int na = b->na;
    double v[2][na][3];
    for (int q = 0; q < 2; q++) {
        double xq[3];
        for (int d = 0; d < 3; d++) xq[d] = u ? x[d] + (q ? -hg : hg) * u[d] : x[d];
        tt_tterms_hs_field(b->boxes, (const double (*)[3])b->eL, (const double (*)[3])b->eR, &hs[q],
                           b->g0, na, b->floor, xq, p0, v[q]);
    }
    for (int a = 0; a < na; a++)
        for (int d = 0; d < 3; d++) dv[a][d] = (v[0][a][d] - v[1][a][d]) / (2 * hg);
}

/* The change of v0 when the steady horseshoes move with each mode: at the
 * fixed control points (into dw), at the load and segment points moving
 * with the mode as well. */
static int moving_horseshoes(const tt_model *m, const tt_modes *md, tt_basis *b, const tt_progress *pr,
                             int *done, int total, tt_err *err)
{
    const tt_boxes *bx = b->boxes;
    int n = b->n, ns = b->nseg, nm = b->nm, na = b->na, rc = TT_OK;
    const double hg = TT_TTERMS_MODE_STEP;
    double (*pts)[3] = malloc(8 * (size_t)n * sizeof *pts);
    if (!pts) return TT_ERR(err, TT_ENOMEM, "out of memory");
    for (int h = 0; h < nm && !rc; h++) {
        tt_hs hs[2];
        if ((rc = move_horseshoes(m, md, b, h, hg, pts, hs, err))) break;
        int stop = 0;
        #pragma omp parallel for schedule(dynamic, 8)
        for (int q = 0; q < 2 * n + ns; q++) {
            if (stopped(&stop)) continue;
            double dv[na][3];
            if (q < n) {
                dv0_moving(b, hs, hg, bx->ctrl[q], NULL, NULL, dv);
                for (int a = 0; a < na; a++)
                    b->dw[(size_t)a * nm * n + (size_t)h * n + q] = tt_v3_dot(bx->normal[q], dv[a]);
            } else if (q < 2 * n) {
                int p = q - n;
                dv0_moving(b, hs, hg, bx->load[p], b->bm->ul[(size_t)h * n + p], bx->load[p], dv);
                for (int a = 0; a < na; a++)
                    memcpy(b->dv0_load[(size_t)a * nm * n + (size_t)h * n + p], dv[a], sizeof dv[a]);
            } else {
                int g = q - 2 * n;
                dv0_moving(b, hs, hg, b->seg_mid[g], b->seg_u[(size_t)h * ns + g], b->seg_mid[g], dv);
                for (int a = 0; a < na; a++)
                    memcpy(b->dv0_seg[(size_t)a * nm * ns + (size_t)h * ns + g], dv[a], sizeof dv[a]);
            }
        }
        if (stop) rc = TT_ERR(err, TT_EINTR, "interrupted");
        else tt_progress_report(pr, TT_TTERMS_STAGE, ++*done, total);
    }
    free(pts);
    return rc;
}

/* Enhanced boundary condition: dw += (v0 + Vinf - ex) . (theta x N) +
 * ((grad v0) u) . N, the gradient by central differences at the control points. */
static int enhanced_bc(tt_basis *b, tt_err *err)
{
    const tt_boxes *bx = b->boxes;
    tt_hs own = { (const double (*)[3])bx->P1, (const double (*)[3])bx->P3, NULL, NULL, NULL, NULL };
    int n = b->n, nm = b->nm, na = b->na, stop = 0;
    #pragma omp parallel for schedule(dynamic, 8)
    for (int p = 0; p < n; p++) {
        if (stopped(&stop)) continue;
        double hd = TT_TTERMS_GRAD_STEP * fabs(bx->dx[p]), v0[na][3], G[na][3][3];
        const double (*eL)[3] = (const double (*)[3])b->eL, (*eR)[3] = (const double (*)[3])b->eR;
        tt_tterms_hs_field(bx, eL, eR, &own, b->g0, na, b->floor, bx->ctrl[p], NULL, v0);
        for (int e = 0; e < 3; e++) {
            double xp[3], xm[3], vp[na][3], vm[na][3];
            memcpy(xp, bx->ctrl[p], sizeof xp);
            memcpy(xm, bx->ctrl[p], sizeof xm);
            xp[e] += hd;
            xm[e] -= hd;
            tt_tterms_hs_field(bx, eL, eR, &own, b->g0, na, b->floor, xp, NULL, vp);
            tt_tterms_hs_field(bx, eL, eR, &own, b->g0, na, b->floor, xm, NULL, vm);
            for (int a = 0; a < na; a++)
                for (int d = 0; d < 3; d++) G[a][d][e] = (vp[a][d] - vm[a][d]) / (2 * hd);
        }
        const double *N = bx->normal[p];
        for (int h = 0; h < nm; h++) {
            size_t i = (size_t)h * n + p;
            const double *u = b->bm->uj[i], *t = b->bm->tj[i];
            double tn[3];
            tt_v3_cross(t, N, tn);
            for (int a = 0; a < na; a++) {
                /* the steady flow beyond U ex: induced, and the free stream's
                 * own components in the surface's axes (aoa: along the fin's span) */
                double V[3] = { v0[a][0] + b->fs[a][0], v0[a][1] + b->fs[a][1], v0[a][2] + b->fs[a][2] };
                double w = tt_v3_dot(V, tn);
                for (int d = 0; d < 3; d++)
                    w += N[d] * (G[a][d][0] * u[0] + G[a][d][1] * u[1] + G[a][d][2] * u[2]);
                b->dw[(size_t)a * nm * n + i] += w;
            }
        }
    }
    return stop ? TT_ERR(err, TT_EINTR, "interrupted") : TT_OK;
}

static int csir_fields(const tt_model *m, const tt_modes *md, tt_basis *b, const tt_progress *pr,
                       int *done, int total, tt_err *err)
{
    int rc;
    if ((rc = moving_horseshoes(m, md, b, pr, done, total, err)) || (rc = enhanced_bc(b, err))) return rc;
    tt_progress_report(pr, TT_TTERMS_STAGE, ++*done, total);
    return TT_OK;
}

int tt_tterms_basis_build(const tt_model *m, const tt_modes *md, int nm, const tt_aero_opts *o,
                          int csir, int published, const double *dirs, int na, const tt_progress *pr, int *done,
                          int total, tt_basis **out, tt_err *err)
{
    *out = NULL;
    tt_basis *b = calloc(1, sizeof *b);
    if (!b) return TT_ERR(err, TT_ENOMEM, "out of memory");
    tt_aero_opts flat = *o;
    flat.aoa = 0;
    flat.nincidence = 0;
    flat.incidence = NULL;
    int rc;
    if ((rc = tt_aero_resolve(m->aero, m->st, err)) || (rc = tt_aero_boxes(m->aero, &flat, &b->boxes, err)))
        goto fail;
    b->n = b->boxes->n;
    b->nseg = 2 * b->n;
    b->nm = nm;
    b->na = na;
    b->csir = csir;
    b->published = csir && published;
    b->floor = o->floor;
    if ((rc = tt_aero_spline(m->aero, m->st, b->boxes, md, nm, &b->bm, err))) goto fail;
    if (!basis_alloc(b)) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto fail; }
    if ((rc = steady_loads(m, o, dirs, b, err))) goto fail;
    chordwise_segments(b);
    if ((rc = segment_motion(m, md, b, err)) || (rc = quadratic_term(m, md, b, err))) goto fail;
    tt_progress_report(pr, TT_TTERMS_STAGE, ++*done, total);
    /* the unit horseshoe velocities: the induced velocity of the circulation
     * change at the loaded segments, both methods (4.2, 4.4) */
    if ((rc = unit_velocities(b, err))) goto fail;
    tt_progress_report(pr, TT_TTERMS_STAGE, ++*done, total);
    if (csir && (rc = csir_fields(m, md, b, pr, done, total, err))) goto fail;
    *out = b;
    return TT_OK;
fail:
    tt_tterms_basis_free(b);
    return rc;
}
