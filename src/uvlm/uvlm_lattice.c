/* Vortex-ring lattice of the UVLM built from the surface descriptions:
 * box grid, incidence about the pivot, the fin-HTP junction remedy, rings
 * shifted a quarter box aft, wake geometry and the intersection check. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/vec3.h"
#include "uvlm.h"

void tt_uvlm_opts_default(tt_uvlm_opts *o)
{
    o->wake = 10.0;
    o->floor = 0;
    o->aoa = 0.0;
    o->chordwise = 1;
    o->quadratic = 0;
    o->order = 2;
    o->scheme = TT_UVLM_EXACT;
    o->newmark_damp = 0.0;
    o->core = 1e-6;
}


/* Rodrigues rotation of p about the axis (unit e) through o by angle t. */
static void rotate(double p[3], const double o[3], const double e[3], double t)
{
    double d[3], exd[3], r[3], c = cos(t), s = sin(t);
    tt_v3_sub(p, o, d);
    tt_v3_cross(e, d, exd);
    double ed = tt_v3_dot(e, d);
    for (int k = 0; k < 3; k++) r[k] = d[k] * c + exd[k] * s + e[k] * ed * (1 - c);
    for (int k = 0; k < 3; k++) p[k] = o[k] + r[k];
}

static double frac(const double *f, int i, int n) { return f ? f[i] : (double)i / n; }

/* Box grid of one surface: G[3*(i*(N+1)+j)], i chordwise, j spanwise. */
static void surface_grid(const tt_surface *s, double *G)
{
    int M = s->nchord, N = s->nspan;
    for (int j = 0; j <= N; j++) {
        double f = frac(s->span_frac, j, N), le[3];
        double c = s->chord[0] + f * (s->chord[1] - s->chord[0]);
        for (int k = 0; k < 3; k++) le[k] = s->le[0][k] + f * (s->le[1][k] - s->le[0][k]);
        for (int i = 0; i <= M; i++) {
            double *g = G + 3 * (i * (N + 1) + j);
            g[0] = le[0] + frac(s->chord_frac, i, M) * c;
            g[1] = le[1];
            g[2] = le[2];
        }
    }
}

/* Unit span direction and normal (x cross span) of a surface description. */
static void surface_axes(const tt_surface *s, double sd[3], double nd[3])
{
    static const double ex[3] = {1, 0, 0};
    tt_v3_sub(s->le[1], s->le[0], sd);
    double l = tt_v3_norm(sd);
    for (int k = 0; k < 3; k++) sd[k] /= l;
    tt_v3_cross(ex, sd, nd);
    l = tt_v3_norm(nd);
    for (int k = 0; k < 3; k++) nd[k] /= l;
}

/* Is p inside the planar quad q (corners in order, plane normal nrm) with margin tol? */
static int inside_quad(const double q[4][3], const double nrm[3], const double p[3], double tol)
{
    for (int e = 0; e < 4; e++) {
        double a[3], b[3], c[3], len;
        tt_v3_sub(q[(e + 1) % 4], q[e], a);
        tt_v3_sub(p, q[e], b);
        tt_v3_cross(a, b, c);
        len = tt_v3_norm(a);
        if (tt_v3_dot(c, nrm) / len < tol) return 0;
    }
    return 1;
}

static void outline(const double *G, int M, int N, double q[4][3])
{
    memcpy(q[0], G, 3 * sizeof(double));
    memcpy(q[1], G + 3 * (M * (N + 1)), 3 * sizeof(double));
    memcpy(q[2], G + 3 * (M * (N + 1) + N), 3 * sizeof(double));
    memcpy(q[3], G + 3 * N, 3 * sizeof(double));
}

static void quad_normal(const double q[4][3], double n[3])
{
    double d1[3], d2[3];
    tt_v3_sub(q[2], q[0], d1);
    tt_v3_sub(q[3], q[1], d2);
    tt_v3_cross(d1, d2, n);
    double l = tt_v3_norm(n);
    for (int k = 0; k < 3; k++) n[k] /= l;
}

/* Does surface A pass through the interior of flat surface B? A must have
 * grid points strictly on both sides of B's plane, and one of the points
 * where A meets that plane must lie strictly inside B (a junction along
 * B's edge, or A ending on B, is no crossing). */
static int crosses(const double *GA, int MA, int NA, const double *GB, int MB, int NB, double tol)
{
    double q[4][3], n[3], dmin = 0, dmax = 0;
    outline(GB, MB, NB, q);
    quad_normal(q, n);
    int np = (MA + 1) * (NA + 1);
    for (int v = 0; v < np; v++) {
        double d[3];
        tt_v3_sub(GA + 3 * v, q[0], d);
        double s = tt_v3_dot(d, n);
        dmin = fmin(dmin, s);
        dmax = fmax(dmax, s);
    }
    if (!(dmax > tol && dmin < -tol)) return 0;
    for (int i = 0; i <= MA; i++)
        for (int j = 0; j <= NA; j++)
            for (int dir = 0; dir < 3; dir++) {
                int i2 = i + (dir == 1), j2 = j + (dir == 2);
                if (i2 > MA || j2 > NA) continue;
                const double *a = GA + 3 * (i * (NA + 1) + j), *b = GA + 3 * (i2 * (NA + 1) + j2);
                double da[3], db[3], p[3];
                tt_v3_sub(a, q[0], da);
                tt_v3_sub(b, q[0], db);
                double sa = tt_v3_dot(da, n), sb = tt_v3_dot(db, n);
                if (dir == 0) {            /* the grid point itself */
                    if (fabs(sa) > tol) continue;
                    for (int k = 0; k < 3; k++) p[k] = a[k];
                } else {
                    if (!((sa > tol && sb < -tol) || (sa < -tol && sb > tol))) continue;
                    double t = sa / (sa - sb);
                    for (int k = 0; k < 3; k++) p[k] = a[k] + t * (b[k] - a[k]);
                }
                if (inside_quad(q, n, p, tol)) return 1;
            }
    return 0;
}

void tt_uvlm_lattice_free(tt_uvlm_lattice *lat)
{
    if (!lat) return;
    free(lat->s);
    free(lat->zeta);
    free(lat);
}

int tt_uvlm_nwake(const tt_uvlm_lattice *lat) { return lat->mw * lat->nstrip; }

int tt_uvlm_lattice_build(const tt_surface *const *surf, int nsurf, const double *incidence,
                          const tt_uvlm_opts *o, tt_uvlm_lattice **out, tt_err *err)
{
    *out = NULL;
    if (nsurf <= 0) return TT_ERR(err, TT_EINVAL, "uvlm: the model has no surfaces");
    if (!(o->wake >= 2.0))
        return TT_ERR(err, TT_EINVAL, "uvlm: wake of %g chords is shorter than two chords", o->wake);
    if (o->order != 1 && o->order != 2)
        return TT_ERR(err, TT_EINVAL, "uvlm: order must be 1 or 2, not %d", o->order);
    tt_uvlm_lattice *lat = calloc(1, sizeof *lat);
    double **G = calloc((size_t)nsurf, sizeof *G);
    int rc = TT_OK;
    if (!lat || !G) { rc = TT_ERR(err, TT_ENOMEM, "uvlm: out of memory"); goto fail; }
    lat->nsurf = nsurf;
    lat->floor = o->floor;
    lat->s = calloc((size_t)nsurf, sizeof *lat->s);
    if (!lat->s) { rc = TT_ERR(err, TT_ENOMEM, "uvlm: out of memory"); goto fail; }
    double cref = 0, dxw = INFINITY;
    for (int s = 0; s < nsurf; s++) {
        const tt_surface *S = surf[s];
        int M = S->nchord, N = S->nspan;
        if (M < 1 || N < 1) { rc = TT_ERR(err, TT_EINVAL, "uvlm: surface '%s' has no boxes", S->name); goto fail; }
        G[s] = malloc(sizeof(double) * 3 * (size_t)(M + 1) * (N + 1));
        if (!G[s]) { rc = TT_ERR(err, TT_ENOMEM, "uvlm: out of memory"); goto fail; }
        surface_grid(S, G[s]);
        for (int k = 0; k < 2; k++) {
            if (S->chord[k] > cref) cref = S->chord[k];
            for (int i = 0; i < M; i++) {
                double d = S->chord[k] * (frac(S->chord_frac, i + 1, M) - frac(S->chord_frac, i, M));
                if (d < dxw) dxw = d;
            }
        }
        tt_uvlm_surf *ls = &lat->s[s];
        snprintf(ls->name, sizeof ls->name, "%s", S->name);
        ls->M = M;
        ls->N = N;
        ls->src = s;
        ls->v0 = lat->nv;
        ls->r0 = lat->K;
        ls->t0 = lat->nstrip;
        lat->nv += (M + 1) * (N + 1);
        lat->K += M * N;
        lat->nstrip += N;
    }
    if (!(dxw > 0)) { rc = TT_ERR(err, TT_EINVAL, "uvlm: a surface has a box of zero chord"); goto fail; }
    double tol = 1e-9 * cref;
    /* Incidence rotates about the surface's own span axis le[0] -> le[1]
     * (the convention of tt_aero_boxes): positive moves the trailing edge
     * against the normal, nose up for a wing defined left to right. */
    int *rot = calloc((size_t)nsurf, sizeof *rot);
    if (!rot) { rc = TT_ERR(err, TT_ENOMEM, "uvlm: out of memory"); goto fail; }
    double (*G0)[4][3] = malloc(sizeof *G0 * (size_t)nsurf);   /* unrotated outlines */
    if (!G0) { free(rot); rc = TT_ERR(err, TT_ENOMEM, "uvlm: out of memory"); goto fail; }
    for (int s = 0; s < nsurf; s++) outline(G[s], surf[s]->nchord, surf[s]->nspan, G0[s]);
    for (int s = 0; s < nsurf; s++) {
        const tt_surface *S = surf[s];
        double th = incidence ? incidence[s] : 0.0;
        if (th == 0.0 || !S->has_pivot) continue;
        double sd[3], nd[3];
        surface_axes(S, sd, nd);
        int nvs = (S->nchord + 1) * (S->nspan + 1);
        for (int v = 0; v < nvs; v++) rotate(G[s] + 3 * v, S->pivot, sd, th * M_PI / 180.0);
        rot[s] = 1;
    }
    /* The paper's remedy for the gap a rotated surface opens at a junction:
     * a side edge that lay on the unrotated surface is carried along by the
     * rotation, so it meets the rotated surface again vertex for vertex. */
    for (int a = 0; a < nsurf; a++) {
        if (rot[a]) continue;
        const tt_surface *SA = surf[a];
        int M = SA->nchord, N = SA->nspan;
        for (int b = 0; b < nsurf; b++) {
            if (!rot[b] || b == a) continue;
            const tt_surface *SB = surf[b];
            double n0[3], sd[3], nd[3];
            quad_normal(G0[b], n0);
            surface_axes(SB, sd, nd);
                for (int side = 0; side < 2; side++) {
                int j = side ? N : 0, touch = 1;
                for (int i = 0; i <= M && touch; i++) {
                    const double *g = G[a] + 3 * (i * (N + 1) + j);
                    double d[3];
                    tt_v3_sub(g, G0[b][0], d);
                    if (fabs(tt_v3_dot(d, n0)) > 1e3 * tol || !inside_quad(G0[b], n0, g, -1e3 * tol)) touch = 0;
                }
                if (!touch) continue;
                for (int i = 0; i <= M; i++)
                    rotate(G[a] + 3 * (i * (N + 1) + j), SB->pivot, sd, incidence[b] * M_PI / 180.0);
            }
        }
    }
    free(rot);
    free(G0);
    for (int a = 0; a < nsurf; a++)
        for (int b = 0; b < nsurf; b++)
            if (a != b && crosses(G[a], surf[a]->nchord, surf[a]->nspan, G[b], surf[b]->nchord,
                                  surf[b]->nspan, tol)) {
                rc = TT_ERR(err, TT_EINVAL, "uvlm: surfaces '%s' and '%s' intersect", surf[a]->name,
                            surf[b]->name);
                goto fail;
            }
    lat->zeta = malloc(sizeof(double) * 3 * (size_t)lat->nv);
    if (!lat->zeta) { rc = TT_ERR(err, TT_ENOMEM, "uvlm: out of memory"); goto fail; }
    for (int s = 0; s < nsurf; s++) {
        tt_uvlm_surf *ls = &lat->s[s];
        int M = ls->M, N = ls->N;
        for (int i = 0; i <= M; i++)
            for (int j = 0; j <= N; j++) {
                const double *g = G[s] + 3 * (i * (N + 1) + j);
                const double *h = (i < M) ? g + 3 * (N + 1) : g - 3 * (N + 1);
                double w = (i < M) ? 0.25 : -0.25;
                double *z = lat->zeta + 3 * (ls->v0 + i * (N + 1) + j);
                for (int k = 0; k < 3; k++) z[k] = g[k] + w * (h[k] - g[k]);
            }
        double d[3];
        tt_v3_sub(G[s] + 3 * (M * (N + 1)), G[s], d);
        double l = tt_v3_norm(d);
        for (int k = 0; k < 3; k++) ls->cdir[k] = d[k] / l;
    }
    double al = o->aoa * M_PI / 180.0;
    lat->uinf[0] = cos(al);
    lat->uinf[1] = 0;
    lat->uinf[2] = sin(al);
    lat->cref = cref;
    lat->dxw = dxw;
    lat->mw = (int)ceil(o->wake * cref / dxw - 1e-9);
    lat->core = o->core * cref;
    for (int s = 0; s < nsurf; s++) free(G[s]);
    free(G);
    *out = lat;
    return TT_OK;
fail:
    if (G) for (int s = 0; s < nsurf; s++) free(G[s]);
    free(G);
    tt_uvlm_lattice_free(lat);
    return rc;
}

void tt_uvlm_ring_corners(const tt_uvlm_lattice *lat, int r, int c[4])
{
    int s = 0;
    while (s + 1 < lat->nsurf && lat->s[s + 1].r0 <= r) s++;
    const tt_uvlm_surf *ls = &lat->s[s];
    int i = (r - ls->r0) / ls->N, j = (r - ls->r0) % ls->N, N1 = ls->N + 1;
    c[0] = ls->v0 + i * N1 + j;
    c[1] = c[0] + 1;
    c[2] = c[0] + N1 + 1;
    c[3] = c[0] + N1;
}

void tt_uvlm_wake_ring(const tt_uvlm_lattice *lat, const double *zeta, int m, int t, double q[4][3])
{
    int s = 0;
    while (s + 1 < lat->nsurf && lat->s[s + 1].t0 <= t) s++;
    const tt_uvlm_surf *ls = &lat->s[s];
    int j = t - ls->t0, base = ls->v0 + ls->M * (ls->N + 1);
    /* Row 0 is attached to the (moving) trailing edge; the rest of the wake
     * is frozen on the steady trailing edge. */
    const double *te0 = lat->zeta + 3 * (base + j), *te1 = lat->zeta + 3 * (base + j + 1);
    for (int k = 0; k < 3; k++) {
        double d0 = m * lat->dxw * lat->uinf[k], d1 = (m + 1) * lat->dxw * lat->uinf[k];
        q[0][k] = (m == 0 ? zeta[3 * (base + j) + k] : te0[k] + d0);
        q[1][k] = (m == 0 ? zeta[3 * (base + j + 1) + k] : te1[k] + d0);
        q[2][k] = te1[k] + d1;
        q[3][k] = te0[k] + d1;
    }
}

void tt_uvlm_ring_geom(const tt_uvlm_lattice *lat, const double *zeta, int r, double c[3],
                       double n[3], double *area)
{
    int v[4];
    tt_uvlm_ring_corners(lat, r, v);
    const double *a = zeta + 3 * v[0], *b = zeta + 3 * v[1], *cc = zeta + 3 * v[2], *d = zeta + 3 * v[3];
    double d1[3], d2[3], x[3];
    for (int k = 0; k < 3; k++) c[k] = 0.25 * (a[k] + b[k] + cc[k] + d[k]);
    tt_v3_sub(cc, a, d1);
    tt_v3_sub(d, b, d2);
    /* corners run (i,j) (i,j+1) (i+1,j+1) (i+1,j): d1 x d2 points along +normal */
    tt_v3_cross(d2, d1, x);
    double l = tt_v3_norm(x);
    for (int k = 0; k < 3; k++) n[k] = x[k] / l;
    if (area) *area = 0.5 * l;
}
