/* The infinite plate spline of Harder and Desmarais (ttail-methods(7)
 * section 3.2; Nastran's SPLINE1): the normal displacement of a point
 * interpolated from the normal displacements of a set of nodes as the
 * deflection of an infinite plate bent through them,
 *   w(x, y) = a0 + a1 x + a2 y + sum_i F_i K(r_i),  K(r) = r^2 ln r^2,
 * with sum F_i = sum F_i x_i = sum F_i y_i = 0, in the plane fitted to the
 * nodes. A plane of nodes moving rigidly is interpolated exactly. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "structure_priv.h"

/* The nodes of a plate spline span a plane when the middle eigenvalue of
 * their scatter is above this fraction of the largest (a
 * collinear set leaves rounding, about 1e-16). */
static const double TT_IPS_FLAT = 1e-12;

static double kernel(double r2) { return r2 > 0 ? r2 * log(r2) : 0; }

/* The plane: centroid and the eigenvectors of the nodes' scatter (the
 * smallest the normal). */
static int fit_plane(const tt_struct *st, const int *node, int n, double c[3], double e[3][3], tt_err *err)
{
    for (int k = 0; k < 3; k++) {
        c[k] = 0;
        for (int i = 0; i < n; i++) c[k] += st->nodes[node[i]].x[k] / n;
    }
    tt_mat *S = tt_mat_alloc(3, 3), *Id = tt_mat_alloc(3, 3), *V = tt_mat_alloc(3, 3);
    int rc = TT_OK;
    if (!S || !Id || !V) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto done; }
    for (int a = 0; a < 3; a++) {
        TT_AT(Id, a, a) = 1;
        for (int b = 0; b < 3; b++)
            for (int i = 0; i < n; i++)
                TT_AT(S, a, b) += (st->nodes[node[i]].x[a] - c[a]) * (st->nodes[node[i]].x[b] - c[b]);
    }
    double w[3];
    if ((rc = tt_linalg_sygv_lowest(S, Id, 3, w, V, err))) goto done;
    /* ascending: the normal is the first, the in-plane axes the other two */
    for (int k = 0; k < 3; k++) {
        e[2][k] = TT_AT(V, k, 0);
        e[0][k] = TT_AT(V, k, 2);
    }
    tt_v3_cross(e[2], e[0], e[1]);
    if (!(w[1] > TT_IPS_FLAT * w[2]))
        rc = TT_ERR(err, TT_EINVAL, "the nodes of a plate spline lie on a line (they must span a plane)");
done:
    tt_mat_free(S);
    tt_mat_free(Id);
    tt_mat_free(V);
    return rc;
}

int tt_struct_add_ips(tt_struct *st, const char *name, const int *node, int n, tt_err *err)
{
    if (!name || !*name || strlen(name) >= 64) return TT_ERR(err, TT_EINVAL, "a plate spline needs a name (under 64 characters)");
    tt_attach at;
    tt_err e2;
    if (tt_struct_attach(st, name, &at, &e2) == TT_OK)
        return TT_ERR(err, TT_EINVAL, "'%s' is already a name of the model", name);
    if (n < 3) return TT_ERR(err, TT_EINVAL, "a plate spline needs at least 3 nodes (got %d)", n);
    for (int i = 0; i < n; i++) {
        if (node[i] < 0 || node[i] >= st->nnodes) return TT_ERR(err, TT_EINVAL, "unknown node %d", node[i]);
        for (int j = 0; j < i; j++)
            if (node[i] == node[j]) return TT_ERR(err, TT_EINVAL, "a plate spline lists a node twice");
    }
    tt_ips s;
    memset(&s, 0, sizeof s);
    snprintf(s.name, sizeof s.name, "%s", name);
    if (fit_plane(st, node, n, s.c, s.e, err)) return err->code;
    int N = n + 3;
    s.n = n;
    s.node = malloc((size_t)n * sizeof *s.node);
    s.xy = malloc((size_t)2 * n * sizeof *s.xy);
    tt_mat *G = tt_mat_alloc(N, N);
    if (st->nips == st->capips) {
        int cap = st->capips ? 2 * st->capips : 4;
        tt_ips *g = realloc(st->ips, (size_t)cap * sizeof *g);
        if (g) st->ips = g, st->capips = cap;
    }
    if (!s.node || !s.xy || !G || st->nips == st->capips) {
        free(s.node); free(s.xy); tt_mat_free(G);
        return TT_ERR(err, TT_ENOMEM, "out of memory");
    }
    memcpy(s.node, node, (size_t)n * sizeof *node);
    double L = 0;
    for (int i = 0; i < n; i++) {
        double r[3];
        tt_v3_sub(st->nodes[node[i]].x, s.c, r);
        s.xy[2 * i] = tt_v3_dot(r, s.e[0]);
        s.xy[2 * i + 1] = tt_v3_dot(r, s.e[1]);
        L = fmax(L, fmax(fabs(s.xy[2 * i]), fabs(s.xy[2 * i + 1])));
    }
    /* coordinates scaled by the set's size: the kernel's log then stays
     * well conditioned (the scale only adds a plane, which a0..a2 absorb) */
    s.L = L;
    for (int i = 0; i < 2 * n; i++) s.xy[i] /= L;
    for (int i = 0; i < n; i++) {
        TT_AT(G, 3 + i, 0) = TT_AT(G, 0, 3 + i) = 1;
        TT_AT(G, 3 + i, 1) = TT_AT(G, 1, 3 + i) = s.xy[2 * i];
        TT_AT(G, 3 + i, 2) = TT_AT(G, 2, 3 + i) = s.xy[2 * i + 1];
        for (int j = 0; j < n; j++) {
            double dx = s.xy[2 * i] - s.xy[2 * j], dy = s.xy[2 * i + 1] - s.xy[2 * j + 1];
            TT_AT(G, 3 + i, 3 + j) = kernel(dx * dx + dy * dy);
        }
    }
    if (tt_linalg_inv(G, err)) {
        free(s.node); free(s.xy); tt_mat_free(G);
        return TT_ERR(err, TT_EINVAL, "the nodes of plate spline '%s' do not determine it (coincident in its plane?)", name);
    }
    s.Ginv = G;
    st->ips[st->nips++] = s;
    st->rev++;
    return TT_OK;
}

int tt_struct_find_ips(const tt_struct *st, const char *name)
{
    for (int i = 0; i < st->nips; i++)
        if (strcmp(st->ips[i].name, name) == 0) return i;
    return -1;
}

void tt_ips_free_all(tt_struct *st)
{
    for (int i = 0; i < st->nips; i++) {
        free(st->ips[i].node);
        free(st->ips[i].xy);
        tt_mat_free(st->ips[i].Ginv);
    }
    free(st->ips);
}

/* Normal displacement and rotation at p for mode column j of phi. */
void tt_ips_point(const tt_ips *s, const tt_mat *phi, int j, const double p[3], double u[3], double theta[3])
{
    int n = s->n, N = n + 3;
    double r[3];
    tt_v3_sub(p, s->c, r);
    double x = tt_v3_dot(r, s->e[0]) / s->L, y = tt_v3_dot(r, s->e[1]) / s->L;
    /* h: the value and the two slopes of each basis function at p */
    double w = 0, wx = 0, wy = 0;
    for (int a = 0; a < N; a++) {
        double h, hx, hy;
        if (a == 0) h = 1, hx = 0, hy = 0;
        else if (a == 1) h = x, hx = 1, hy = 0;
        else if (a == 2) h = y, hx = 0, hy = 1;
        else {
            double dx = x - s->xy[2 * (a - 3)], dy = y - s->xy[2 * (a - 3) + 1], r2 = dx * dx + dy * dy;
            h = kernel(r2);
            double g = r2 > 0 ? 2 * (log(r2) + 1) : 0;
            hx = g * dx, hy = g * dy;
        }
        /* coefficient a = row a of Ginv times the nodes' normal displacements */
        double c = 0;
        for (int i = 0; i < n; i++) {
            int nd = s->node[i];
            double wn = 0;
            for (int k = 0; k < 3; k++) wn += TT_AT(phi, 6 * nd + k, j) * s->e[2][k];
            c += TT_AT(s->Ginv, a, 3 + i) * wn;
        }
        w += c * h, wx += c * hx, wy += c * hy;
    }
    wx /= s->L, wy /= s->L;
    for (int k = 0; k < 3; k++) {
        u[k] = w * s->e[2][k];
        theta[k] = wy * s->e[0][k] - wx * s->e[1][k];
    }
}
