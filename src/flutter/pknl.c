/* PKNL (ttail-methods(7) 6.13): Nastran's p-k without looping. Point i is
 * the density rho_i and the speed V_i, paired; each point is solved by the
 * p-k iteration of 6.2 at its own density, each mode starting from its root
 * at the point before (the in-vacuo modes at the first), so the modes are
 * followed along the list as p-k follows them along the speeds. A damping
 * sign change between two points is refined along the straight line between
 * them in (density, speed). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "flutter_priv.h"

/* The point a fraction t of the way from point i to point i+1. */
static void between(const tt_flutter_opts *o, int i, double t, double *rho, double *V)
{
    *rho = o->rho_pt[i] + t * (o->rho_pt[i + 1] - o->rho_pt[i]);
    *V = o->V[i] + t * (o->V[i + 1] - o->V[i]);
}

/* Solve root j at density rho and speed V: w->sys points at a copy with
 * that density while the iteration runs. */
static int solve_at(tt_flutter_ws *w, double rho, double V, double complex pp, const double complex *vref,
                    const double complex *claimed, int nclaimed, tt_flutter_root *rt, tt_err *err)
{
    const tt_flutter_sys *base = w->sys;
    tt_flutter_sys s = *base;
    s.rho = rho;
    w->sys = &s;
    int rc = tt_flutter_pk_iterate(w, V, pp, vref, claimed, nclaimed, rt, err);
    w->sys = base;
    return rc;
}

/* The refinement between points ia and ia+1: the bracket's variable is t;
 * its "speed" is the equivalent airspeed V sqrt(rho / rho_a), which moves
 * along a line of constant true speed too, so the bracket closes on the
 * dynamic pressure. */
typedef struct pbracket {
    tt_flutter_ws *w;
    int ia;
    double complex pa, pb, *va, *vb;
    tt_flutter_root trial;
    double rho, V;
    int allconv;
} pbracket;

static int pbracket_solve(void *ctx, double x, double t, double *g, double *Vout, tt_err *err)
{
    pbracket *br = ctx;
    const tt_flutter_opts *o = br->w->o;
    between(o, br->ia, x, &br->rho, &br->V);
    int rc = solve_at(br->w, br->rho, br->V, br->pa + t * (br->pb - br->pa), t < 0.5 ? br->va : br->vb,
                      NULL, 0, &br->trial, err);
    if (rc) return rc;
    br->allconv &= br->trial.converged;
    *g = br->trial.g;
    *Vout = br->V * sqrt(br->rho / o->rho_pt[br->ia]);
    return TT_OK;
}

static void pbracket_keep(void *ctx, int end)
{
    pbracket *br = ctx;
    *(end ? &br->pb : &br->pa) = br->trial.p;
    memcpy(end ? br->vb : br->va, br->trial.vec, (size_t)br->w->n * sizeof *br->va);
}

static int refine(tt_flutter_ws *w, tt_flutter_result *r, int j, int ia, tt_err *err)
{
    int n = w->n, rc;
    const tt_flutter_opts *o = w->o;
    const tt_flutter_curve *c = &r->curves[j];
    double complex *va = malloc((size_t)3 * n * sizeof *va);
    if (!va) return TT_ERR(err, TT_ENOMEM, "out of memory");
    pbracket br = { .w = w, .ia = ia, .pa = c->p[ia], .pb = c->p[ia + 1], .va = va, .vb = va + n,
                    .trial = { .vec = va + 2 * n }, .allconv = 1 };
    memcpy(br.va, c->vec + (size_t)ia * n, (size_t)n * sizeof *va);
    memcpy(br.vb, c->vec + (size_t)(ia + 1) * n, (size_t)n * sizeof *va);
    tt_flutter_refine rf = { pbracket_solve, pbracket_keep, &br, o->vtol };
    double eb = o->V[ia + 1] * sqrt(o->rho_pt[ia + 1] / o->rho_pt[ia]);
    tt_flutter_end a = { 0, c->g[ia], o->V[ia] }, b = { 1, c->g[ia + 1], eb };
    double ts;
    int conv;
    if (!(rc = tt_flutter_refine_root(&rf, a, b, &ts, &conv, err))) {
        const tt_flutter_root *m = &br.trial;
        tt_flutter_point pt = {
            .speed = br.V, .rho = br.rho, .frequency = fabs(cimag(m->p)) / (2 * M_PI), .k = m->k, .mode = j,
            .kind = tt_flutter_is_divergence(m->p, w->omega0[j]) ? TT_POINT_DIVERGENCE : TT_POINT_FLUTTER,
            .restabilising = c->g[ia] >= 0 && c->g[ia + 1] < 0,
            .converged = conv && br.allconv,
        };
        rc = tt_flutter_result_add_point(r, &pt, err);
    }
    free(va);
    return rc;
}

static void store(tt_flutter_result *r, int j, int i, const tt_flutter_root *rt)
{
    tt_flutter_curve *c = &r->curves[j];
    c->V[i] = rt->V;
    c->g[i] = rt->g;
    c->f[i] = fabs(cimag(rt->p)) / (2 * M_PI);
    c->k[i] = rt->k;
    c->p[i] = rt->p;
    memcpy(c->vec + (size_t)i * c->nvec, rt->vec, (size_t)c->nvec * sizeof *c->vec);
    if (!rt->converged) r->nonconverged++;
}

int tt_flutter_pknl_sweep(tt_flutter_ws *w, tt_flutter_result *r, tt_err *err)
{
    const tt_flutter_opts *o = w->o;
    int n = w->n, rc = TT_OK;
    r->rho_pt = malloc((size_t)(o->nV > 0 ? o->nV : 1) * sizeof *r->rho_pt);
    double complex *claimed = malloc((size_t)n * sizeof *claimed);
    double complex *vec = malloc((size_t)n * sizeof *vec);
    if (!r->rho_pt || !claimed || !vec) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto out; }
    memcpy(r->rho_pt, o->rho_pt, (size_t)o->nV * sizeof *r->rho_pt);
    for (int i = 0; i < o->nV; i++) {
        for (int j = 0; j < n; j++) {
            const tt_flutter_curve *c = &r->curves[j];
            double complex pp = i == 0 ? I * w->omega0[j] : c->p[i - 1];
            const double complex *vref = i == 0 ? w->phi0 + (size_t)j * n : c->vec + (size_t)(i - 1) * n;
            tt_flutter_root rt = { .vec = vec };
            if ((rc = solve_at(w, o->rho_pt[i], o->V[i], pp, vref, claimed, j, &rt, err))) goto out;
            claimed[j] = rt.p;
            store(r, j, i, &rt);
        }
        tt_progress_report(&o->progress, "points", i + 1, o->nV);
    }
    for (int j = 0; j < n; j++)
        for (int i = 0; i + 1 < o->nV; i++)
            if (tt_flutter_crosses(r->curves[j].g[i], r->curves[j].g[i + 1]))
                if ((rc = refine(w, r, j, i, err))) goto out;
out:
    free(claimed);
    free(vec);
    return rc;
}
