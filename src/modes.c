/* Modal analysis: constraint elimination (clamps, rigid links, rigid beam
 * deformations) by a sparse transformation q = T q_free, banded assembly of
 * the reduced stiffness and mass, a mechanism check on the LDL^T pivots,
 * and the lowest eigenpairs by dense LAPACK or by subspace iteration. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "struct_priv.h"

static const char *const dofname[6] = { "ux", "uy", "uz", "rx", "ry", "rz" };

/* ---- Sparse rows of T ---------------------------------------------------- */

typedef struct { int n, cap; int *c; double *v; } srow;

static int srow_add(srow *r, int c, double v)
{
    for (int k = 0; k < r->n; k++)
        if (r->c[k] == c) { r->v[k] += v; return 0; }
    if (r->n == r->cap) {
        int nc = r->cap ? 2 * r->cap : 4;
        int *ci = realloc(r->c, (size_t)nc * sizeof *ci);
        if (!ci) return -1;
        r->c = ci;
        double *vi = realloc(r->v, (size_t)nc * sizeof *vi);
        if (!vi) return -1;
        r->v = vi;
        r->cap = nc;
    }
    r->c[r->n] = c;
    r->v[r->n++] = v;
    return 0;
}

/* A list of row indices (the rows of T that refer to one variable). */
typedef struct { int n, cap; int *r; } ilist;

static int ilist_add(ilist *l, int r)
{
    if (l->n && l->r[l->n - 1] == r) return 0;
    if (l->n == l->cap) {
        int nc = l->cap ? 2 * l->cap : 2;
        int *p = realloc(l->r, (size_t)nc * sizeof *p);
        if (!p) return -1;
        l->r = p;
        l->cap = nc;
    }
    l->r[l->n++] = r;
    return 0;
}

typedef struct reduction {
    int ndof, nfree;
    srow *T;                /* ndof rows over free indices (after renumbering) */
    int *dof;               /* nfree: original DOF of each free index */
    ilist *users;           /* while eliminating: rows that may refer to each variable */
} reduction;

static void reduction_free(reduction *R)
{
    if (!R) return;
    if (R->T)
        for (int i = 0; i < R->ndof; i++) { free(R->T[i].c); free(R->T[i].v); }
    if (R->users)
        for (int i = 0; i < R->ndof; i++) free(R->users[i].r);
    free(R->T);
    free(R->users);
    free(R->dof);
    free(R);
}

/* One linear constraint sum c_k q_{d_k} = 0 on the full DOF. */
typedef struct { int n; int d[12]; double c[12]; } constraint;

/* Eliminate one constraint: express it in the current free variables and
 * solve it for the variable with a large coefficient (the latest one among
 * those within a factor 2 of the largest, so tip-ward DOF follow root-ward
 * ones and the band stays narrow). Redundant constraints are skipped. */
static int eliminate(reduction *R, const constraint *cn, double *g, int *mark, int *list,
                     char *elim, tt_err *err)
{
    int nl = 0;
    double cref = 0;
    for (int k = 0; k < cn->n; k++) {
        const srow *r = &R->T[cn->d[k]];
        double rmax = 0;
        for (int e = 0; e < r->n; e++) {
            int f = r->c[e];
            if (!mark[f]) { mark[f] = 1; g[f] = 0; list[nl++] = f; }
            g[f] += cn->c[k] * r->v[e];
            rmax = fmax(rmax, fabs(r->v[e]));
        }
        cref = fmax(cref, fabs(cn->c[k]) * fmax(rmax, 1.0));
    }
    double gmax = 0;
    for (int e = 0; e < nl; e++) gmax = fmax(gmax, fabs(g[list[e]]));
    int piv = -1;
    if (gmax > 1e-9 * cref)
        for (int e = 0; e < nl; e++) {
            int f = list[e];
            if (fabs(g[f]) >= 0.5 * gmax && f > piv) piv = f;
        }
    int rc = TT_OK;
    if (piv >= 0) {
        double gp = g[piv];
        elim[piv] = 1;
        ilist *us = &R->users[piv];
        for (int ui = 0; ui < us->n && rc == TT_OK; ui++) {
            int i = us->r[ui];
            srow *r = &R->T[i];
            int at = -1;
            for (int e = 0; e < r->n; e++)
                if (r->c[e] == piv) { at = e; break; }
            if (at < 0) continue;
            double a = r->v[at];
            r->c[at] = r->c[r->n - 1];
            r->v[at] = r->v[r->n - 1];
            r->n--;
            for (int e = 0; e < nl; e++) {
                int f = list[e];
                if (f == piv || g[f] == 0) continue;
                if (srow_add(r, f, -a * g[f] / gp) || ilist_add(&R->users[f], i))
                    rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory");
            }
            /* Drop exact cancellations so rows stay short. */
            for (int e = 0; e < r->n;)
                if (fabs(r->v[e]) < 1e-15) { r->c[e] = r->c[r->n - 1]; r->v[e] = r->v[r->n - 1]; r->n--; }
                else e++;
        }
    }
    for (int e = 0; e < nl; e++) mark[list[e]] = 0;
    return rc;
}

static int build_reduction(const tt_struct *st, reduction **out, tt_err *err)
{
    int ndof = 6 * st->nnodes;
    reduction *R = calloc(1, sizeof *R);
    double *g = calloc((size_t)ndof + 1, sizeof *g);
    int *mark = calloc((size_t)ndof + 1, sizeof *mark), *list = calloc((size_t)ndof + 1, sizeof *list);
    char *elim = calloc((size_t)ndof + 1, 1);
    int rc = TT_OK;
    if (!R || !g || !mark || !list || !elim) { rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory"); goto done; }
    R->ndof = ndof;
    R->T = calloc((size_t)ndof + 1, sizeof *R->T);
    R->users = calloc((size_t)ndof + 1, sizeof *R->users);
    if (!R->T || !R->users) { rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory"); goto done; }
    for (int i = 0; i < ndof; i++)
        if (srow_add(&R->T[i], i, 1.0) || ilist_add(&R->users[i], i)) {
            rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory");
            goto done;
        }
    /* Nodes that nothing touches (a named node left unused) are held fixed. */
    char *used = calloc((size_t)st->nnodes + 1, 1);
    if (!used) { rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory"); goto done; }
    for (int b = 0; b < st->nbeams; b++)
        for (int k = 0; k <= st->beams[b].ne; k++) used[st->beams[b].node[k]] = 1;
    for (int i = 0; i < st->nmasses; i++) used[st->masses[i].node] = 1;
    for (int i = 0; i < st->nsprings; i++) used[st->springs[i].node] = 1;
    for (int i = 0; i < st->nlinks; i++) used[st->links[i].master] = used[st->links[i].slave] = 1;
    for (int d = 0; d < ndof && rc == TT_OK; d++)
        if (!used[d / 6]) {
            constraint cn = { 1, { d }, { 1.0 } };
            rc = eliminate(R, &cn, g, mark, list, elim, err);
        }
    free(used);
    if (rc) goto done;
    for (int c = 0; c < st->nclamps; c++)
        for (int k = 0; k < 6; k++)
            if (st->clamps[c].mask & (1 << k)) {
                int d = 6 * st->clamps[c].node + k;
                if (!elim[d]) {
                    constraint cn = { 1, { d }, { 1.0 } };
                    if ((rc = eliminate(R, &cn, g, mark, list, elim, err))) goto done;
                }
            }
    for (int l = 0; l < st->nlinks; l++) {
        int m = st->links[l].master, s = st->links[l].slave;
        double d[3];
        for (int k = 0; k < 3; k++) d[k] = st->nodes[s].x[k] - st->nodes[m].x[k];
        for (int k = 0; k < 3; k++) {
            /* u_s - u_m - (theta_m x d) = 0, theta_s - theta_m = 0 */
            int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            constraint cu = { 4, { 6 * s + k, 6 * m + k, 6 * m + 3 + k1, 6 * m + 3 + k2 },
                              { 1.0, -1.0, -d[k2], d[k1] } };
            constraint cr = { 2, { 6 * s + 3 + k, 6 * m + 3 + k }, { 1.0, -1.0 } };
            if ((rc = eliminate(R, &cu, g, mark, list, elim, err))) goto done;
            if ((rc = eliminate(R, &cr, g, mark, list, elim, err))) goto done;
        }
    }
    for (int b = 0; b < st->nbeams; b++) {
        const tt_beam *bm = &st->beams[b];
        double B[6][12], D[6][6], Rt[12][12];
        int type[6];
        tt_beam_natural(bm, B, type, D);
        tt_beam_rot12(bm, Rt);
        /* Element by element, so each eliminated DOF depends on the previous
         * node only and the rows of T stay short. */
        for (int e = 0; e < bm->ne; e++)
            for (int r = 0; r < 6; r++) {
                if (!isinf(D[r][r])) continue;
                constraint cn = { 12, { 0 }, { 0 } };
                for (int a = 0; a < 12; a++) {
                    double s = 0;
                    for (int k = 0; k < 12; k++) s += B[r][k] * Rt[k][a];
                    cn.d[a] = 6 * bm->node[e + a / 6] + a % 6;
                    cn.c[a] = s;
                }
                if ((rc = eliminate(R, &cn, g, mark, list, elim, err))) goto done;
            }
    }
    /* Renumber the surviving variables in DOF order. */
    int *map = mark;   /* reuse: old variable -> new index */
    R->nfree = 0;
    R->dof = malloc(((size_t)ndof + 1) * sizeof *R->dof);
    if (!R->dof) { rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory"); goto done; }
    for (int i = 0; i < ndof; i++)
        if (!elim[i]) { map[i] = R->nfree; R->dof[R->nfree++] = i; }
    for (int i = 0; i < ndof; i++)
        for (int e = 0; e < R->T[i].n; e++) R->T[i].c[e] = map[R->T[i].c[e]];
done:
    free(g);
    free(mark);
    free(list);
    free(elim);
    if (rc) { reduction_free(R); R = NULL; }
    *out = R;
    return rc;
}

int tt_struct_nfree(tt_struct *st, int *nfree, tt_err *err)
{
    reduction *R;
    int rc = build_reduction(st, &R, err);
    if (rc) return rc;
    *nfree = R->nfree;
    reduction_free(R);
    return TT_OK;
}

/* ---- Banded symmetric storage (lower): A(i,j), i >= j, at a[(i-j) + j*(kd+1)] ---- */

typedef struct { int n, kd; double *a; } band;

static double *bref(band *B, int i, int j) { return &B->a[(size_t)(i - j) + (size_t)j * (B->kd + 1)]; }

static void band_matvec(const band *B, const double *x, double *y)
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
static int band_ldlt(band *B, double tol, int *which, int maxwhich)
{
    int n = B->n, kd = B->kd, nz = 0;
    double dmax = 0;
    for (int j = 0; j < n; j++) dmax = fmax(dmax, *bref(B, j, j));
    if (!(dmax > 0)) dmax = 1;
    for (int j = 0; j < n; j++) {
        int lo = j - kd > 0 ? j - kd : 0;
        double orig = *bref(B, j, j), d = orig;
        for (int k = lo; k < j; k++) {
            double l = *bref(B, j, k);
            d -= l * l * *bref(B, k, k);
        }
        if (!(d > tol * orig) || orig <= 0) {
            if (nz < maxwhich) which[nz] = j;
            nz++;
            d = dmax;
        }
        *bref(B, j, j) = d;
        int hi = j + kd < n - 1 ? j + kd : n - 1;
        for (int i = j + 1; i <= hi; i++) {
            double s = *bref(B, i, j);
            int lo2 = i - kd > lo ? i - kd : lo;
            for (int k = lo2; k < j; k++) s -= *bref(B, i, k) * *bref(B, j, k) * *bref(B, k, k);
            *bref(B, i, j) = s / d;
        }
    }
    return nz;
}

static void band_ldlt_solve(band *F, double *x)
{
    int n = F->n, kd = F->kd;
    for (int j = 0; j < n; j++) {
        int hi = j + kd < n - 1 ? j + kd : n - 1;
        for (int i = j + 1; i <= hi; i++) x[i] -= *bref(F, i, j) * x[j];
    }
    for (int j = 0; j < n; j++) x[j] /= *bref(F, j, j);
    for (int j = n - 1; j >= 0; j--) {
        int hi = j + kd < n - 1 ? j + kd : n - 1;
        double s = x[j];
        for (int i = j + 1; i <= hi; i++) s -= *bref(F, i, j) * x[i];
        x[j] = s;
    }
}

/* ---- Assembly ------------------------------------------------------------ */

typedef struct {
    int nd;
    int dof[12];
    double K[12][12], M[12][12];
} contrib;

/* Contribution c of the structure (elements, then masses, then springs). */
static int ncontrib(const tt_struct *st)
{
    int n = st->nmasses + st->nsprings;
    for (int b = 0; b < st->nbeams; b++) n += st->beams[b].ne;
    return n;
}

static void get_contrib(const tt_struct *st, int c, contrib *out)
{
    memset(out, 0, sizeof *out);
    for (int b = 0; b < st->nbeams; b++) {
        const tt_beam *bm = &st->beams[b];
        if (c < bm->ne) {
            out->nd = 12;
            for (int a = 0; a < 12; a++) out->dof[a] = 6 * bm->node[c + a / 6] + a % 6;
            tt_beam_element(bm, out->K, out->M);
            return;
        }
        c -= bm->ne;
    }
    out->nd = 6;
    if (c < st->nmasses) {
        const tt_lmass *lm = &st->masses[c];
        for (int a = 0; a < 6; a++) out->dof[a] = 6 * lm->node + a;
        /* u_cg = u + theta x d = u - [d]x theta. */
        double dx[3][3] = { { 0, -lm->d[2], lm->d[1] }, { lm->d[2], 0, -lm->d[0] },
                            { -lm->d[1], lm->d[0], 0 } };
        double J[3][3] = { { lm->J[0], lm->J[3], lm->J[4] }, { lm->J[3], lm->J[1], lm->J[5] },
                           { lm->J[4], lm->J[5], lm->J[2] } };
        for (int i = 0; i < 3; i++) {
            out->M[i][i] = lm->m;
            for (int j = 0; j < 3; j++) {
                out->M[i][3 + j] = -lm->m * dx[i][j];
                out->M[3 + j][i] = -lm->m * dx[i][j];
                double s = 0;
                for (int k = 0; k < 3; k++) s += dx[k][i] * dx[k][j];
                out->M[3 + i][3 + j] = lm->m * s + J[i][j];
            }
        }
        return;
    }
    c -= st->nmasses;
    const tt_spring *sp = &st->springs[c];
    for (int a = 0; a < 6; a++) {
        out->dof[a] = 6 * sp->node + a;
        out->K[a][a] = sp->k[a];
    }
}

static int contrib_band(const reduction *R, const contrib *c)
{
    int lo = R->nfree, hi = -1;
    for (int a = 0; a < c->nd; a++) {
        const srow *r = &R->T[c->dof[a]];
        for (int e = 0; e < r->n; e++) {
            if (r->c[e] < lo) lo = r->c[e];
            if (r->c[e] > hi) hi = r->c[e];
        }
    }
    return hi >= lo ? hi - lo : 0;
}

static void assemble(const reduction *R, const contrib *c, band *K, band *M)
{
    for (int a = 0; a < c->nd; a++) {
        const srow *ra = &R->T[c->dof[a]];
        for (int b = 0; b < c->nd; b++) {
            double k = c->K[a][b], m = c->M[a][b];
            if (k == 0 && m == 0) continue;
            const srow *rb = &R->T[c->dof[b]];
            for (int ea = 0; ea < ra->n; ea++)
                for (int eb = 0; eb < rb->n; eb++) {
                    int i = ra->c[ea], j = rb->c[eb];
                    if (i < j) continue;
                    double w = ra->v[ea] * rb->v[eb];
                    *bref(K, i, j) += w * k;
                    *bref(M, i, j) += w * m;
                }
        }
    }
}

/* ---- Modes ---------------------------------------------------------------- */

typedef struct modes_priv {
    unsigned long rev;
    int nbeams, nnodes, npairs;
    double *psi;            /* 3 per node per mode pair (i <= j: j(j+1)/2 + i) */
    int *par;               /* spanning-tree parent of each node (-1 root) */
} modes_priv;

void tt_modes_opts_default(tt_modes_opts *o)
{
    o->method = TT_MODES_AUTO;
    o->dense_limit = 600;
    o->tol = 1e-12;
    o->maxiter = 500;
}

void tt_modes_free(tt_modes *md)
{
    if (!md) return;
    free(md->omega);
    free(md->freq);
    free(md->genmass);
    tt_mat_free(md->phi);
    if (md->priv) {
        free(((modes_priv *)md->priv)->psi);
        free(((modes_priv *)md->priv)->par);
    }
    free(md->priv);
    free(md);
}

static void dof_label(const tt_struct *st, int dof, char *buf, size_t n)
{
    char nm[80];
    tt_struct_node_name(st, dof / 6, nm, sizeof nm);
    snprintf(buf, n, "node '%s' %s", nm, dofname[dof % 6]);
}

/* Subspace iteration on (K - sigma M)^-1 M with the factor F of K - sigma M. */
static int subspace(band *F, const band *M, double sigma, int n, const tt_modes_opts *o,
                    double *lam, double *X, tt_err *err)
{
    int N = M->n, p = 2 * n > n + 8 ? 2 * n : n + 8;
    if (p > N) p = N;
    int rc = TT_OK;
    tt_mat *Xb = tt_mat_alloc(N, p), *Y = tt_mat_alloc(N, p), *MX = tt_mat_alloc(N, p);
    tt_mat *Kp = tt_mat_alloc(p, p), *Mp = tt_mat_alloc(p, p), *Q = tt_mat_alloc(p, p);
    tt_mat *Xn = tt_mat_alloc(N, p);
    double *mu = malloc((size_t)p * sizeof *mu), *old = malloc((size_t)p * sizeof *old);
    if (!Xb || !Y || !MX || !Kp || !Mp || !Q || !Xn || !mu || !old) {
        rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory");
        goto done;
    }
    /* Deterministic pseudo-random start. */
    unsigned long s = 12345;
    for (int j = 0; j < p; j++)
        for (int i = 0; i < N; i++) {
            s = s * 6364136223846793005UL + 1442695040888963407UL;
            TT_AT(Xn, i, j) = (double)(s >> 11) / 9007199254740992.0 - 0.5;
        }
    for (int j = 0; j < p; j++) band_matvec(M, &TT_AT(Xn, 0, j), &TT_AT(Y, 0, j));
    for (int i = 0; i < p; i++) old[i] = 0;
    int it;
    for (it = 0; it < o->maxiter; it++) {
        if (tt_interrupt_pending()) { rc = TT_ERR(err, TT_EINTR, "interrupted"); goto done; }
        for (int j = 0; j < p; j++) {
            memcpy(&TT_AT(Xb, 0, j), &TT_AT(Y, 0, j), (size_t)N * sizeof(double));
            band_ldlt_solve(F, &TT_AT(Xb, 0, j));
        }
        /* Scale columns to unit M-norm so the projected mass stays well conditioned. */
        for (int j = 0; j < p; j++) {
            band_matvec(M, &TT_AT(Xb, 0, j), &TT_AT(MX, 0, j));
            double nn = 0;
            for (int i = 0; i < N; i++) nn += TT_AT(Xb, i, j) * TT_AT(MX, i, j);
            double sc = nn > 0 ? 1 / sqrt(nn) : 1;
            for (int i = 0; i < N; i++) {
                TT_AT(Xb, i, j) *= sc;
                TT_AT(MX, i, j) *= sc;
                TT_AT(Y, i, j) *= sc;
            }
        }
        tt_linalg_gemm('T', 'N', 1.0, Xb, Y, 0.0, Kp);
        tt_linalg_gemm('T', 'N', 1.0, Xb, MX, 0.0, Mp);
        for (int i = 0; i < p; i++)
            for (int j = 0; j < i; j++) {
                double a = 0.5 * (TT_AT(Kp, i, j) + TT_AT(Kp, j, i));
                double b = 0.5 * (TT_AT(Mp, i, j) + TT_AT(Mp, j, i));
                TT_AT(Kp, i, j) = TT_AT(Kp, j, i) = a;
                TT_AT(Mp, i, j) = TT_AT(Mp, j, i) = b;
            }
        if ((rc = tt_linalg_sygv_lowest(Kp, Mp, p, mu, Q, err))) goto done;
        tt_linalg_gemm('N', 'N', 1.0, Xb, Q, 0.0, Xn);
        tt_linalg_gemm('N', 'N', 1.0, MX, Q, 0.0, Y);
        int conv = 1;
        for (int i = 0; i < n; i++)
            if (!(fabs(mu[i] - old[i]) <= o->tol * fabs(mu[i]))) conv = 0;
        memcpy(old, mu, (size_t)p * sizeof *mu);
        if (conv && it > 0) break;
    }
    if (it == o->maxiter) {
        rc = TT_ERR(err, TT_ECONV, "m:modes: subspace iteration did not converge in %d iterations", o->maxiter);
        goto done;
    }
    for (int i = 0; i < n; i++) {
        lam[i] = mu[i] + sigma;
        memcpy(X + (size_t)i * N, &TT_AT(Xn, 0, i), (size_t)N * sizeof(double));
    }
done:
    tt_mat_free(Xb); tt_mat_free(Y); tt_mat_free(MX);
    tt_mat_free(Kp); tt_mat_free(Mp); tt_mat_free(Q); tt_mat_free(Xn);
    free(mu);
    free(old);
    return rc;
}

/* Dense solution of the inverse problem M x = mu (K - sigma M) x for the
 * largest mu, lambda = sigma + 1/mu: the Cholesky factor is K's, so the
 * lowest modes come out with full relative accuracy however stiff the
 * highest ones are (dsygvx on K x = lambda M x loses eps*lambda_max). A
 * mechanism needs sigma < 0: a first pass finds the first elastic
 * eigenvalue, a second shifts by that amount. */
static int dense_solve(const band *K, const band *M, int nmech, int n, double *lam, double *X,
                       tt_err *err)
{
    int N = K->n, rc = TT_OK;
    tt_mat *A = tt_mat_alloc(N, N), *B = tt_mat_alloc(N, N), *V = tt_mat_alloc(N, n);
    double *nu = malloc((size_t)n * sizeof *nu), *tmp = malloc((size_t)N * sizeof *tmp);
    if (!A || !B || !V || !nu || !tmp) { rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory"); goto done; }
    double sigma = 0;
    if (nmech) {
        double tk = 0, tm = 0;
        for (int j = 0; j < N; j++) { tk += K->a[(size_t)j * (K->kd + 1)]; tm += M->a[(size_t)j * (M->kd + 1)]; }
        sigma = -1e-6 * tk / tm;
    }
    for (int pass = 0; pass < (nmech ? 2 : 1); pass++) {
        for (int j = 0; j < N; j++)
            for (int i = j; i < N; i++) {
                double k = *bref((band *)K, i, j), m = *bref((band *)M, i, j);
                TT_AT(A, i, j) = TT_AT(A, j, i) = -m;
                TT_AT(B, i, j) = TT_AT(B, j, i) = k - sigma * m;
            }
        if ((rc = tt_linalg_sygv_lowest(A, B, n, nu, V, err))) {
            if (rc == TT_EINVAL)
                rc = TT_ERR(err, TT_ESING, "m:modes: the stiffness matrix is not positive definite");
            goto done;
        }
        for (int j = 0; j < n; j++) lam[j] = nu[j] < 0 ? sigma - 1 / nu[j] : INFINITY;
        if (pass == 0 && nmech && nmech < n && lam[nmech] > 0) sigma = -lam[nmech];
        else if (pass == 0 && nmech) break;
    }
    for (int j = 0; j < n; j++) {
        double *x = &TT_AT(V, 0, j), gm = 0;
        band_matvec(M, x, tmp);
        for (int i = 0; i < N; i++) gm += x[i] * tmp[i];
        for (int i = 0; i < N; i++) X[(size_t)j * N + i] = x[i] / sqrt(gm);
    }
done:
    tt_mat_free(A); tt_mat_free(B); tt_mat_free(V);
    free(nu);
    free(tmp);
    return rc;
}

static int quadratic_tables(const tt_struct *st, tt_modes *md, tt_err *err);

int tt_struct_modes(tt_struct *st, int n, tt_modes **out, tt_err *err)
{
    tt_modes_opts o;
    tt_modes_opts_default(&o);
    return tt_struct_modes_opts(st, n, &o, out, err);
}

int tt_struct_modes_opts(tt_struct *st, int n, const tt_modes_opts *o, tt_modes **out,
                         tt_err *err)
{
    *out = NULL;
    if (st->nnodes == 0 || st->nbeams + st->nmasses == 0)
        return TT_ERR(err, TT_EINVAL, "m:modes: the model has no structure (define beams first)");
    reduction *R = NULL;
    band K = { 0, 0, NULL }, M = { 0, 0, NULL }, F = { 0, 0, NULL };
    tt_modes *md = NULL;
    double *lam = NULL, *X = NULL;
    int rc = build_reduction(st, &R, err);
    if (rc) return rc;
    int N = R->nfree;
    if (n < 1) { rc = TT_ERR(err, TT_EINVAL, "m:modes: 'n' must be at least 1 (got %d)", n); goto done; }
    if (n > N) {
        rc = TT_ERR(err, TT_EINVAL, "m:modes: asked for %d modes but the model has only %d degrees of freedom", n, N);
        goto done;
    }
    int nc = ncontrib(st), kd = 0;
    contrib c;
    for (int i = 0; i < nc; i++) {
        get_contrib(st, i, &c);
        int w = contrib_band(R, &c);
        if (w > kd) kd = w;
    }
    int dense = o->method == TT_MODES_DENSE || (o->method == TT_MODES_AUTO && N <= o->dense_limit);
    if (dense) kd = N - 1;
    K.n = M.n = F.n = N;
    K.kd = M.kd = F.kd = kd;
    size_t sz = (size_t)(kd + 1) * N;
    K.a = calloc(sz, sizeof(double));
    M.a = calloc(sz, sizeof(double));
    F.a = malloc(sz * sizeof(double));
    lam = malloc((size_t)n * sizeof *lam);
    X = malloc((size_t)n * N * sizeof *X);
    if (!K.a || !M.a || !F.a || !lam || !X) { rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory (%d DOF, band %d)", N, kd); goto done; }
    for (int i = 0; i < nc; i++) {
        get_contrib(st, i, &c);
        assemble(R, &c, &K, &M);
    }
    double mmax = 0;
    for (int j = 0; j < N; j++) mmax = fmax(mmax, *bref(&M, j, j));
    for (int j = 0; j < N; j++)
        if (!(*bref(&M, j, j) > 1e-14 * mmax)) {
            char lab[128];
            dof_label(st, R->dof[j], lab, sizeof lab);
            rc = TT_ERR(err, TT_EINVAL, "m:modes: %s has no mass (give the beam an inertia or add a mass)", lab);
            goto done;
        }
    memcpy(F.a, K.a, sz * sizeof(double));
    int which[4];
    int nmech = band_ldlt(&F, 1e-11, which, 4);
    if (nmech > N) nmech = N;
    double sigma = 0;
    if (dense) {
        if ((rc = dense_solve(&K, &M, nmech, n, lam, X, err))) goto done;
    } else {
        if (nmech) {
            /* Shift below zero so K - sigma M is positive definite. */
            double tk = 0, tm = 0;
            for (int j = 0; j < N; j++) { tk += *bref(&K, j, j); tm += *bref(&M, j, j); }
            sigma = -1e-6 * tk / tm;
            for (size_t i = 0; i < sz; i++) F.a[i] = K.a[i] - sigma * M.a[i];
            int w2[1];
            band_ldlt(&F, 1e-14, w2, 1);
        }
        if ((rc = subspace(&F, &M, sigma, n, o, lam, X, err))) goto done;
    }
    md = calloc(1, sizeof *md);
    if (!md) { rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory"); goto done; }
    md->n = n;
    md->nnodes = st->nnodes;
    md->omega = malloc((size_t)n * sizeof(double));
    md->freq = malloc((size_t)n * sizeof(double));
    md->genmass = malloc((size_t)n * sizeof(double));
    md->phi = tt_mat_alloc(6 * st->nnodes, n);
    double *tmp = malloc((size_t)N * sizeof *tmp);
    if (!md->omega || !md->freq || !md->genmass || !md->phi || !tmp) {
        free(tmp);
        rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory");
        goto done;
    }
    md->nzero = nmech < n ? nmech : n;
    for (int j = 0; j < n; j++) {
        double l = j < nmech ? 0 : fmax(lam[j], 0);
        md->omega[j] = sqrt(l);
        md->freq[j] = md->omega[j] / (2 * M_PI);
        double *x = X + (size_t)j * N;
        band_matvec(&M, x, tmp);
        double gm = 0;
        for (int i = 0; i < N; i++) gm += x[i] * tmp[i];
        md->genmass[j] = gm;
        /* phi = T x, sign fixed by the largest component. */
        double big = 0;
        for (int d = 0; d < R->ndof; d++) {
            double v = 0;
            const srow *r = &R->T[d];
            for (int e = 0; e < r->n; e++) v += r->v[e] * x[r->c[e]];
            TT_AT(md->phi, d, j) = v;
            if (fabs(v) > fabs(big) * (1 + 1e-9)) big = v;
        }
        if (big < 0)
            for (int d = 0; d < R->ndof; d++) TT_AT(md->phi, d, j) = -TT_AT(md->phi, d, j);
    }
    free(tmp);
    md->warning[0] = '\0';
    if (nmech) {
        char lab[128];
        dof_label(st, R->dof[which[0]], lab, sizeof lab);
        snprintf(md->warning, sizeof md->warning,
                 "the structure is a mechanism: %d zero-frequency mode%s (unrestrained motion "
                 "involving %s); clamp it or add springs", nmech, nmech == 1 ? "" : "s", lab);
    }
    if ((rc = quadratic_tables(st, md, err))) goto done;
done:
    reduction_free(R);
    free(K.a); free(M.a); free(F.a);
    free(lam);
    free(X);
    if (rc) { tt_modes_free(md); md = NULL; }
    *out = md;
    return rc;
}

/* ---- Mode shapes at points ------------------------------------------------ */

static int check_modes(const tt_struct *st, const tt_modes *md, int j, tt_err *err)
{
    const modes_priv *pv = md->priv;
    if (!pv || pv->rev != st->rev)
        return TT_ERR(err, TT_EINVAL, "modes: the structure changed since these modes were computed");
    if (j < 0 || j >= md->n) return TT_ERR(err, TT_EINVAL, "modes: mode %d out of range 1..%d", j + 1, md->n);
    return TT_OK;
}

/* Element of beam b containing the projection of p, local xi, axis point. */
static int locate(const tt_beam *bm, const double p[3], double *xi, double x0[3])
{
    double r[3] = { p[0] - bm->a[0], p[1] - bm->a[1], p[2] - bm->a[2] };
    double s = tt_dot(r, bm->e[0]) / bm->L;
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    int e = (int)(s * bm->ne);
    if (e >= bm->ne) e = bm->ne - 1;
    *xi = s * bm->ne - e;
    for (int k = 0; k < 3; k++) x0[k] = bm->a[k] + s * bm->L * bm->e[0][k];
    return e;
}

static void elem_q(const tt_beam *bm, const tt_modes *md, int e, int j, double q[12])
{
    for (int a = 0; a < 12; a++) q[a] = TT_AT(md->phi, 6 * bm->node[e + a / 6] + a % 6, j);
}

int tt_modes_point(const tt_struct *st, const tt_modes *md, int j, tt_attach at,
                   const double p[3], double u[3], double theta[3], tt_err *err)
{
    if (check_modes(st, md, j, err)) return err->code;
    double x0[3], th[3], u0[3];
    if (at.kind == TT_ATTACH_BEAM) {
        if (at.id < 0 || at.id >= st->nbeams) return TT_ERR(err, TT_EINVAL, "modes: unknown beam %d", at.id);
        const tt_beam *bm = &st->beams[at.id];
        double xi, q[12];
        int e = locate(bm, p, &xi, x0);
        elem_q(bm, md, e, j, q);
        tt_beam_section(bm, q, xi, u0, th);
    } else if (at.kind == TT_ATTACH_NODE) {
        if (at.id < 0 || at.id >= st->nnodes) return TT_ERR(err, TT_EINVAL, "modes: unknown node %d", at.id);
        memcpy(x0, st->nodes[at.id].x, sizeof x0);
        for (int k = 0; k < 3; k++) {
            u0[k] = TT_AT(md->phi, 6 * at.id + k, j);
            th[k] = TT_AT(md->phi, 6 * at.id + 3 + k, j);
        }
    } else {
        for (int k = 0; k < 3; k++) u[k] = theta[k] = 0;
        return TT_OK;
    }
    double d[3] = { p[0] - x0[0], p[1] - x0[1], p[2] - x0[2] }, w[3];
    tt_cross(th, d, w);
    for (int k = 0; k < 3; k++) {
        u[k] = u0[k] + w[k];
        theta[k] = th[k];
    }
    return TT_OK;
}

/* ---- Quadratic components -------------------------------------------------- */

/* 1/2 [a x (b x d) + b x (a x d)] */
static void sym2(const double a[3], const double b[3], const double d[3], double out[3])
{
    double t[3], s1[3], s2[3];
    tt_cross(b, d, t);
    tt_cross(a, t, s1);
    tt_cross(a, d, t);
    tt_cross(b, t, s2);
    for (int k = 0; k < 3; k++) out[k] = 0.5 * (s1[k] + s2[k]);
}

/* Foreshortening of the axis over xi in [0, x] of an element for modes i, j:
 * integral of sym2(theta_i, theta_j, e1) ds (inextensible axis). */
static const double gauss3x[3] = { 0.1127016653792583, 0.5, 0.8872983346207417 };
static const double gauss3w[3] = { 5.0 / 18, 8.0 / 18, 5.0 / 18 };

static void axis_integral(const tt_beam *bm, const double qi[12], const double qj[12],
                          double x, double out[3])
{
    const double *gx = gauss3x, *gw = gauss3w;
    double h = bm->L / bm->ne;
    out[0] = out[1] = out[2] = 0;
    for (int g = 0; g < 3; g++) {
        double u[3], ti[3], tj[3], f[3];
        tt_beam_section(bm, qi, x * gx[g], u, ti);
        tt_beam_section(bm, qj, x * gx[g], u, tj);
        sym2(ti, tj, bm->e[0], f);
        for (int k = 0; k < 3; k++) out[k] += gw[g] * x * h * f[k];
    }
}

static int pair_index(int i, int j) { return i <= j ? j * (j + 1) / 2 + i : i * (i + 1) / 2 + j; }

/* Second-order node displacements along a spanning tree grown from the
 * clamped nodes (node 0 when nothing is clamped): each node inherits its
 * parent's and adds the foreshortening of the element (or the rigid-arm
 * term of the link) that joins them. */
static int quadratic_tables(const tt_struct *st, tt_modes *md, tt_err *err)
{
    int nn = st->nnodes, n = md->n;
    modes_priv *pv = calloc(1, sizeof *pv);
    if (!pv) return TT_ERR(err, TT_ENOMEM, "m:modes: out of memory");
    md->priv = pv;
    pv->rev = st->rev;
    pv->nbeams = st->nbeams;
    pv->nnodes = nn;
    pv->npairs = n * (n + 1) / 2;
    pv->psi = calloc((size_t)3 * nn * pv->npairs, sizeof(double));
    /* Adjacency as edges: elements (kind 0) and links (kind 1). */
    int ne = st->nlinks;
    for (int b = 0; b < st->nbeams; b++) ne += st->beams[b].ne;
    int *ea = malloc((size_t)(ne + 1) * sizeof(int)), *eb = malloc((size_t)(ne + 1) * sizeof(int));
    int *ebeam = malloc((size_t)(ne + 1) * sizeof(int)), *eel = malloc((size_t)(ne + 1) * sizeof(int));
    int *par = pv->par = malloc((size_t)(nn + 1) * sizeof(int)), *pe = malloc((size_t)(nn + 1) * sizeof(int));
    int *order = malloc((size_t)(nn + 1) * sizeof(int));
    int rc = TT_OK;
    if (!pv->psi || !ea || !eb || !ebeam || !eel || !par || !pe || !order) {
        rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory");
        goto done;
    }
    int k = 0;
    for (int b = 0; b < st->nbeams; b++)
        for (int e = 0; e < st->beams[b].ne; e++, k++) {
            ea[k] = st->beams[b].node[e];
            eb[k] = st->beams[b].node[e + 1];
            ebeam[k] = b;
            eel[k] = e;
        }
    for (int l = 0; l < st->nlinks; l++, k++) {
        ea[k] = st->links[l].master;
        eb[k] = st->links[l].slave;
        ebeam[k] = -1;
        eel[k] = l;
    }
    for (int i = 0; i < nn; i++) par[i] = -2;
    int head = 0, tail = 0;
    for (int c = 0; c < st->nclamps; c++) {
        int nd = st->clamps[c].node;
        if (par[nd] == -2) { par[nd] = -1; order[tail++] = nd; }
    }
    /* Clamped roots first, then one root per remaining free component. */
    for (int start = -1; start < nn; start++) {
        if (start >= 0) {
            if (par[start] != -2) continue;
            par[start] = -1;
            order[tail++] = start;
        }
        while (head < tail) {
            int v = order[head++];
            for (int e = 0; e < ne; e++) {
                int w = ea[e] == v ? eb[e] : eb[e] == v ? ea[e] : -1;
                if (w < 0 || par[w] != -2) continue;
                par[w] = v;
                pe[w] = e;
                order[tail++] = w;
            }
        }
    }
    /* Per tree edge: rotations of every mode at the Gauss points (or at the
     * link's master), then the pair sums. */
    double *th = malloc((size_t)9 * (n + 1) * sizeof *th);
    if (!th) { rc = TT_ERR(err, TT_ENOMEM, "m:modes: out of memory"); goto done; }
    for (int t = 0; t < tail; t++) {
        int v = order[t];
        if (par[v] < 0) continue;
        int e = pe[v], u = par[v];
        double tan[3], wgt[3];
        int ng;
        if (ebeam[e] >= 0) {
            const tt_beam *bm = &st->beams[ebeam[e]];
            double h = bm->L / bm->ne, sgn = ea[e] == u ? 1 : -1;
            ng = 3;
            for (int c = 0; c < 3; c++) {
                tan[c] = sgn * bm->e[0][c];
                wgt[c] = h * gauss3w[c];
            }
            for (int j = 0; j < n; j++) {
                double q[12], uu[3];
                elem_q(bm, md, eel[e], j, q);
                for (int g = 0; g < 3; g++) tt_beam_section(bm, q, gauss3x[g], uu, th + 9 * j + 3 * g);
            }
        } else {
            ng = 1;
            wgt[0] = 1;
            for (int c = 0; c < 3; c++) tan[c] = st->nodes[v].x[c] - st->nodes[u].x[c];
            for (int j = 0; j < n; j++)
                for (int c = 0; c < 3; c++) th[9 * j + c] = TT_AT(md->phi, 6 * u + 3 + c, j);
        }
        for (int j = 0; j < n; j++)
            for (int i = 0; i <= j; i++) {
                double *dst = pv->psi + ((size_t)pair_index(i, j) * nn + v) * 3;
                const double *src = pv->psi + ((size_t)pair_index(i, j) * nn + u) * 3;
                double add[3] = { 0, 0, 0 }, f[3];
                for (int g = 0; g < ng; g++) {
                    sym2(th + 9 * i + 3 * g, th + 9 * j + 3 * g, tan, f);
                    for (int c = 0; c < 3; c++) add[c] += wgt[g] * f[c];
                }
                for (int c = 0; c < 3; c++) dst[c] = src[c] + add[c];
            }
    }
    free(th);
done:
    free(ea); free(eb); free(ebeam); free(eel); free(pe); free(order);
    return rc;
}

int tt_modes_quadratic(const tt_struct *st, const tt_modes *md, int i, int j, tt_attach at,
                       const double p[3], double psi[3], tt_err *err)
{
    if (check_modes(st, md, i, err) || check_modes(st, md, j, err)) return err->code;
    const modes_priv *pv = md->priv;
    const double *tab = pv->psi + (size_t)pair_index(i, j) * pv->nnodes * 3;
    double x0[3], ti[3], tj[3], base[3];
    if (at.kind == TT_ATTACH_BEAM) {
        if (at.id < 0 || at.id >= st->nbeams) return TT_ERR(err, TT_EINVAL, "modes: unknown beam %d", at.id);
        const tt_beam *bm = &st->beams[at.id];
        double xi, qi[12], qj[12], u[3], part[3];
        int e = locate(bm, p, &xi, x0);
        elem_q(bm, md, e, i, qi);
        elem_q(bm, md, e, j, qj);
        tt_beam_section(bm, qi, xi, u, ti);
        tt_beam_section(bm, qj, xi, u, tj);
        /* Integrate from whichever end the tree reached first. */
        int na = bm->node[e], nb = bm->node[e + 1];
        axis_integral(bm, qi, qj, xi, part);
        if (pv->par[na] == nb) {
            double full[3];
            axis_integral(bm, qi, qj, 1.0, full);
            for (int c = 0; c < 3; c++) base[c] = tab[3 * nb + c] - (full[c] - part[c]);
        } else {
            for (int c = 0; c < 3; c++) base[c] = tab[3 * na + c] + part[c];
        }
    } else if (at.kind == TT_ATTACH_NODE) {
        if (at.id < 0 || at.id >= st->nnodes) return TT_ERR(err, TT_EINVAL, "modes: unknown node %d", at.id);
        memcpy(x0, st->nodes[at.id].x, sizeof x0);
        for (int c = 0; c < 3; c++) {
            ti[c] = TT_AT(md->phi, 6 * at.id + 3 + c, i);
            tj[c] = TT_AT(md->phi, 6 * at.id + 3 + c, j);
            base[c] = tab[3 * at.id + c];
        }
    } else {
        psi[0] = psi[1] = psi[2] = 0;
        return TT_OK;
    }
    double d[3] = { p[0] - x0[0], p[1] - x0[1], p[2] - x0[2] }, arm[3];
    sym2(ti, tj, d, arm);
    for (int c = 0; c < 3; c++) psi[c] = base[c] + arm[c];
    return TT_OK;
}

/* ---- Strain energy by beam and deformation type ---------------------------- */

int tt_modes_energy(const tt_struct *st, const tt_modes *md, int j, double *E, tt_err *err)
{
    if (check_modes(st, md, j, err)) return err->code;
    int nb = st->nbeams;
    for (int i = 0; i < 4 * nb + 6 * st->nsprings; i++) E[i] = 0;
    for (int b = 0; b < nb; b++) {
        const tt_beam *bm = &st->beams[b];
        double B[6][12], D[6][6], R[12][12];
        int type[6];
        tt_beam_natural(bm, B, type, D);
        tt_beam_rot12(bm, R);
        for (int e = 0; e < bm->ne; e++) {
            double q[12], ql[12], eps[6];
            elem_q(bm, md, e, j, q);
            for (int a = 0; a < 12; a++) {
                double s = 0;
                for (int k = 0; k < 12; k++) s += R[a][k] * q[k];
                ql[a] = s;
            }
            for (int r = 0; r < 6; r++) {
                double s = 0;
                for (int a = 0; a < 12; a++) s += B[r][a] * ql[a];
                eps[r] = s;
            }
            for (int r = 0; r < 6; r++)
                for (int s = 0; s < 6; s++)
                    if (D[r][s] != 0 && !isinf(D[r][s])) E[4 * b + type[r]] += 0.5 * eps[r] * D[r][s] * eps[s];
        }
    }
    for (int s = 0; s < st->nsprings; s++)
        for (int k = 0; k < 6; k++) {
            double q = TT_AT(md->phi, 6 * st->springs[s].node + k, j);
            E[4 * nb + 6 * s + k] = 0.5 * st->springs[s].k[k] * q * q;
        }
    return TT_OK;
}
