/* T-tail terms of the loaded equilibrium on top of the standard DLM
 * (ttail-methods(7) 4.1-4.7, both unconfirmed reconstructions): the entry
 * point, its cache in the model, and the steady consistency check.
 *
 * basis.c builds the loaded equilibrium per unit angle (the linearised
 * steady VLM on the boxes without incidence and aoa and every field made
 * from it: loads, circulations, the induced velocity v0 and its changes
 * with the modes); coef.c the per-k coefficients of Q as a polynomial of
 * degree 2 in the angles (AiM: Kutta-Joukowski loads of the steady lattice
 * in the lifting-line flow and the circulation following the airspeed, 4.2,
 * and the paper's variant; CSIR: enhanced boundary condition and
 * Kutta-Joukowski loads, 4.3-4.4); the quadratic-mode term is in the basis. Here: Q(angles, toggles) is a sum
 * of cached coefficient matrices.
 *
 * The cache (one per model, in its slot "tterms") holds bases keyed by
 * revision, modes, nmodes, Mach, floor and scheme, and under each basis the
 * coefficients per k and method; an edit (a new revision) drops them all. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/vec3.h"
#include "model/model.h"
#include "tterms_priv.h"

#define MAX_BASES 4
#define MAX_COEFS 256   /* per basis, the oldest dropped first */

void tt_tterms_opts_init(tt_tterms_opts *o)
{
    memset(o, 0, sizeof *o);
    o->method = TT_TTERMS_CSIR;
    o->quadratic = 1;
    o->chordwise = 1;
    o->cv = 2;
    o->paper = 0;
    o->cache = 1;
}

/* ---- the cache -------------------------------------------------------------- */

typedef struct coef_entry {
    double k;
    int method;
    tt_coef *c;
} coef_entry;

typedef struct basis_entry {
    unsigned long revision;
    unsigned long long mhash;
    int nmodes, floor, quartic;
    double mach;
    tt_basis *b;
    int nc;
    coef_entry c[MAX_COEFS];
} basis_entry;

typedef struct tcache {
    int nb;
    basis_entry *e[MAX_BASES];
    unsigned long hits, misses, basis_builds;
} tcache;

static void entry_free(basis_entry *e)
{
    if (!e) return;
    for (int i = 0; i < e->nc; i++) tt_tterms_coef_free(e->c[i].c);
    tt_tterms_basis_free(e->b);
    free(e);
}

static void cache_free(void *data)
{
    tcache *c = data;
    if (!c) return;
    for (int i = 0; i < c->nb; i++) entry_free(c->e[i]);
    free(c);
}

/* The model's cache without the entries of older revisions; NULL when
 * there is none and it cannot be made. */
static tcache *cache_of(const tt_model *m)
{
    tt_model_slot *slot = tt_model_slot_of(m, "tterms");
    if (!slot) return NULL;
    if (!slot->data) {
        if (!(slot->data = calloc(1, sizeof(tcache)))) return NULL;
        slot->free = cache_free;
    }
    tcache *c = slot->data;
    int w = 0;
    for (int i = 0; i < c->nb; i++) {
        if (c->e[i]->revision != m->revision) { entry_free(c->e[i]); continue; }
        c->e[w++] = c->e[i];
    }
    c->nb = w;
    return c;
}

/* A basis for these settings; for CSIR (csir) one with its fields, of
 * the published model (4.8) or not as published says. */
static basis_entry *basis_find(tcache *c, const basis_entry *key, int csir, int published)
{
    for (int i = 0; i < c->nb; i++) {
        basis_entry *e = c->e[i];
        if (e->mhash == key->mhash && e->nmodes == key->nmodes && e->floor == key->floor &&
            e->quartic == key->quartic && e->mach == key->mach &&
            (!csir || (e->b->csir && e->b->published == published)))
            return e;
    }
    return NULL;
}

/* Keeps e (the cache owns it from now on), dropping the oldest basis when full. */
static basis_entry *basis_add(tcache *c, basis_entry *e)
{
    if (c->nb == MAX_BASES) {
        entry_free(c->e[0]);
        memmove(c->e, c->e + 1, (size_t)(c->nb - 1) * sizeof *c->e);
        c->nb--;
    }
    c->e[c->nb++] = e;
    return e;
}

static const tt_coef *coef_find(const basis_entry *e, double k, int method)
{
    for (int i = 0; i < e->nc; i++)
        if (e->c[i].k == k && e->c[i].method == method) return e->c[i].c;
    return NULL;
}

static void coef_add(basis_entry *e, double k, int method, tt_coef *cf)
{
    if (e->nc == MAX_COEFS) {
        tt_tterms_coef_free(e->c[0].c);
        memmove(e->c, e->c + 1, (size_t)(e->nc - 1) * sizeof *e->c);
        e->nc--;
    }
    e->c[e->nc++] = (coef_entry){ k, method, cf };
}

void tt_tterms_cache_stats(const struct tt_model *m, tt_tterms_stats *s)
{
    memset(s, 0, sizeof *s);
    tcache *c = cache_of(m);
    if (!c) return;
    s->bases = c->nb;
    for (int i = 0; i < c->nb; i++) s->coefs += c->e[i]->nc;
    s->hits = c->hits;
    s->misses = c->misses;
    s->basis_builds = c->basis_builds;
}

/* ---- Q(k) -------------------------------------------------------------------- */

/* The angle vector of o (aoa, then incidence by surface), checked as
 * tt_aero_boxes does, and the number of pivoted surfaces. */
static int angles_of(const tt_model *m, const tt_aero_opts *o, double *ang, tt_err *err)
{
    int ns = tt_aero_nsurfaces(m->aero);
    if (o->nincidence > ns)
        return TT_ERR(err, TT_EINVAL, "incidence: %d values for %d surfaces", o->nincidence, ns);
    ang[0] = o->aoa;
    int npivot = 0;
    for (int s = 0; s < ns; s++) {
        const tt_surface *sf = tt_aero_surface(m->aero, s);
        ang[1 + s] = (o->incidence && s < o->nincidence) ? o->incidence[s] : 0;
        if (ang[1 + s] != 0 && !sf->has_pivot)
            return TT_ERR(err, TT_EINVAL, "incidence: surface '%s' has no pivot", sf->name);
        npivot += sf->has_pivot;
    }
    if (1 + npivot > TT_TTERMS_MAXDIR)
        return TT_ERR(err, TT_EINVAL, "at most %d surfaces with a pivot", TT_TTERMS_MAXDIR - 1);
    return TT_OK;
}

/* The unit directions of the cache (aoa, then each pivoted surface's
 * incidence, 1 deg each) into dirs, and the weights of ang on them into
 * alpha (either may be NULL); returns their number. */
static int unit_directions(const tt_model *m, const double *ang, double *dirs, double *alpha)
{
    int ns = tt_aero_nsurfaces(m->aero), a = 0;
    if (dirs) memset(dirs, 0, (size_t)TT_TTERMS_MAXDIR * (1 + ns) * sizeof *dirs);
    if (dirs) dirs[0] = 1;
    if (alpha) alpha[0] = ang[0];
    for (int s = 0; s < ns; s++)
        if (tt_aero_surface(m->aero, s)->has_pivot) {
            a++;
            if (dirs) dirs[(size_t)a * (1 + ns) + 1 + s] = 1;
            if (alpha) alpha[a] = ang[1 + s];
        }
    return a + 1;
}

/* Directly at the angles: a basis of the one direction ang, weight 1. */
static int gaf_direct(const tt_model *m, const tt_modes *md, int nm, const double *k, int nk,
                      const tt_aero_opts *o, const tt_tterms_opts *t, const double *ang, tt_cmat **Q,
                      tt_err *err)
{
    int csir = t->method == TT_TTERMS_CSIR, done = 0;
    int total = tt_tterms_basis_steps(nm, csir) + nk;
    double one = 1;
    tt_basis *b;
    if (tt_tterms_basis_build(m, md, nm, o, csir, t->published, ang, 1, &t->progress, &done, total, &b, err))
        return err->code;
    int rc = TT_OK;
    for (int i = 0; i < nk && !rc; i++) {
        tt_coef *c;
        if (tt_interrupt_pending()) { rc = TT_ERR(err, TT_EINTR, "interrupted"); break; }
        if ((rc = tt_tterms_coef(b, k[i] / m->bref, o, t->method, NULL, &c, err))) break;
        if ((Q[i] = tt_cmat_alloc(nm, nm))) tt_tterms_combine(b, c, &one, t, Q[i]);
        else rc = TT_ERR(err, TT_ENOMEM, "out of memory");
        tt_tterms_coef_free(c);
        tt_progress_report(&t->progress, TT_TTERMS_STAGE, ++done, total);
    }
    tt_tterms_basis_free(b);
    return rc;
}

/* The basis entry of the cache for these settings, built when missing. */
static basis_entry *cached_basis(const tt_model *m, const tt_modes *md, int nm, const tt_aero_opts *o,
                                 const tt_tterms_opts *t, tcache *c, int nnew, int *done, int *total,
                                 tt_err *err)
{
    int csir = t->method == TT_TTERMS_CSIR, ns = tt_aero_nsurfaces(m->aero);
    basis_entry key = { .revision = m->revision, .mhash = tt_modes_hash(md, nm), .nmodes = nm,
                        .floor = o->floor, .quartic = o->quartic, .mach = o->mach };
    basis_entry *e = basis_find(c, &key, csir, t->published);
    *total = nnew;
    *done = 0;
    if (e) return e;
    double *dirs = malloc((size_t)TT_TTERMS_MAXDIR * (1 + ns) * sizeof *dirs);
    e = malloc(sizeof *e);
    if (!dirs || !e) {
        free(dirs); free(e);
        TT_ERR(err, TT_ENOMEM, "out of memory");
        return NULL;
    }
    *e = key;
    int na = unit_directions(m, NULL, dirs, NULL);
    *total += tt_tterms_basis_steps(nm, csir);
    int rc = tt_tterms_basis_build(m, md, nm, o, csir, t->published, dirs, na, &t->progress, done, *total,
                                   &e->b, err);
    free(dirs);
    if (rc) { free(e); return NULL; }
    c->basis_builds++;
    /* a CSIR basis serves AiM too: one for AiM alone gives way to it */
    basis_entry *old = basis_find(c, &key, 0, 0);
    if (old && !old->b->csir) {
        memcpy(e->c, old->c, (size_t)old->nc * sizeof *old->c);
        e->nc = old->nc;
        old->nc = 0;
        for (int i = 0; i < c->nb; i++)
            if (c->e[i] == old) { entry_free(old); c->e[i] = e; return e; }
    }
    return basis_add(c, e);
}

static int gaf_cached(const tt_model *m, const tt_modes *md, int nm, const double *k, int nk,
                      const tt_aero_opts *o, const tt_tterms_opts *t, const double *ang, tcache *c,
                      tt_cmat **Q, tt_err *err)
{
    int done, total, nnew = 0;
    double alpha[TT_TTERMS_MAXDIR];
    unit_directions(m, ang, NULL, alpha);
    basis_entry key = { .mhash = tt_modes_hash(md, nm), .nmodes = nm, .floor = o->floor,
                        .quartic = o->quartic, .mach = o->mach };
    basis_entry *e = basis_find(c, &key, t->method == TT_TTERMS_CSIR, t->published);
    for (int i = 0; i < nk; i++) nnew += !(e && coef_find(e, k[i], t->method));
    if (!(e = cached_basis(m, md, nm, o, t, c, nnew, &done, &total, err))) return err->code;
    for (int i = 0; i < nk; i++) {
        const tt_coef *cf = coef_find(e, k[i], t->method);
        if (cf) c->hits++;
        else {
            tt_coef *nc;
            const tt_clu *lu;
            tt_clu *own;
            TT_CHECK_INTERRUPT(err);
            /* the DLM's factors depend on the geometry alone: kept across
             * an edit of the structure (tt_model_lu_kept) */
            if (tt_model_lu_kept(m, e->b->boxes, k[i] / m->bref, o, &lu, &own, err)) return err->code;
            int rc = tt_tterms_coef(e->b, k[i] / m->bref, o, t->method, lu, &nc, err);
            tt_clu_free(own);
            if (rc) return rc;
            coef_add(e, k[i], t->method, nc);
            cf = nc;
            c->misses++;
            tt_progress_report(&t->progress, TT_TTERMS_STAGE, ++done, total);
        }
        if (!(Q[i] = tt_cmat_alloc(nm, nm))) return TT_ERR(err, TT_ENOMEM, "out of memory");
        tt_tterms_combine(e->b, cf, alpha, t, Q[i]);
    }
    return TT_OK;
}

int tt_tterms_gaf(const struct tt_model *m, const struct tt_modes *md, int nmodes,
                  const double *k, int nk, const tt_aero_opts *o, const tt_tterms_opts *t,
                  tt_cmat **Q, tt_err *err)
{
    for (int i = 0; i < nk; i++) Q[i] = NULL;
    if (t->method != TT_TTERMS_AIM && t->method != TT_TTERMS_CSIR)
        return TT_ERR(err, TT_EINVAL, "unknown T-tail terms method %d", t->method);
    if (nmodes < 1 || nmodes > md->n)
        return TT_ERR(err, TT_EINVAL, "nmodes must be in 1..%d (got %d)", md->n, nmodes);
    if (o->ysym) return TT_ERR(err, TT_EINVAL, "half models (sym) are not supported");
    if (!(o->mach >= 0 && o->mach < 1))
        return TT_ERR(err, TT_EINVAL, "mach must be in [0, 1): subsonic only (got %g)", o->mach);
    for (int i = 0; i < nk; i++)
        if (!(k[i] >= 0)) return TT_ERR(err, TT_EINVAL, "k must be >= 0 (got %g)", k[i]);
    int ns = tt_aero_nsurfaces(m->aero), rc;
    double *ang = malloc((size_t)(1 + ns) * sizeof *ang);
    if (!ang) return TT_ERR(err, TT_ENOMEM, "out of memory");
    tcache *c = NULL;
    if ((rc = angles_of(m, o, ang, err)) || (rc = tt_aero_resolve(m->aero, m->st, err))) goto done;
    if (t->cache && !(c = cache_of(m))) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto done; }
    rc = c ? gaf_cached(m, md, nmodes, k, nk, o, t, ang, c, Q, err)
           : gaf_direct(m, md, nmodes, k, nk, o, t, ang, Q, err);
done:
    free(ang);
    if (rc)
        for (int i = 0; i < nk; i++) { tt_cmat_free(Q[i]); Q[i] = NULL; }
    return rc;
}

/* ---- steady consistency check ------------------------------------------------- */

int tt_tterms_steady_gforce(const struct tt_model *m, const struct tt_modes *md, int nmodes,
                            const tt_aero_opts *o, int mode, double eps, double *G, tt_err *err)
{
    if (nmodes < 1 || nmodes > md->n || mode < 0 || mode >= md->n)
        return TT_ERR(err, TT_EINVAL, "mode %d / nmodes %d out of range 1..%d",
                      mode + 1, nmodes, md->n);
    if (tt_aero_resolve(m->aero, m->st, err)) return err->code;
    tt_boxes *b0 = NULL, *b = NULL;
    tt_boxmodes *bm = NULL;
    int rc;
    if ((rc = tt_aero_boxes(m->aero, o, &b0, err)) || (rc = tt_aero_boxes(m->aero, o, &b, err)) ||
        (rc = tt_aero_spline(m->aero, m->st, b0, md, nmodes, &bm, err)))
        goto done;
    for (int p = 0; p < b->n; p++) {
        tt_attach at = tt_aero_surface(m->aero, b->surf[p])->attach;
        if (at.kind == TT_ATTACH_NONE) continue;
        for (int q = 0; q < 4; q++) {
            double u[3], th[3];
            if ((rc = tt_modes_point(m->st, md, mode, at, b0->corner[p][q], u, th, err))) goto done;
            for (int d = 0; d < 3; d++) b->corner[p][q][d] += eps * u[d];
        }
    }
    if ((rc = tt_boxes_finish(b, err))) goto done;
    int n = b->n;
    tt_mat *D = tt_mat_alloc(n, n), *w = tt_mat_alloc(n, 1);
    if (!D || !w) {
        tt_mat_free(D); tt_mat_free(w);
        rc = TT_ERR(err, TT_ENOMEM, "out of memory");
        goto done;
    }
    for (int p = 0; p < n; p++) w->a[p] = -b->normal[p][0];
    if (!(rc = tt_vlm_d0(b, o, D, err)) && !(rc = tt_linalg_solve(D, w, err))) {
        for (int j = 0; j < nmodes; j++) {
            G[j] = 0;
            for (int p = 0; p < n; p++)
                G[j] += w->a[p] * b->area[p] * tt_v3_dot(b->normal[p], bm->ul[(size_t)j * n + p]);
        }
    }
    tt_mat_free(D);
    tt_mat_free(w);
done:
    tt_boxes_free(b0);
    tt_boxes_free(b);
    tt_boxmodes_free(bm);
    return rc;
}
