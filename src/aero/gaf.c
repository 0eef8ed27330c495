/* Generalised aerodynamic forces of the standard DLM for a model's modes,
 * cached per model revision, modes, Mach, toggles and k (tables over k are
 * core/qtab.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "aero_priv.h"
#include "core/model.h"

/* ---- cache ---------------------------------------------------------------- */

typedef struct gaf_entry {
    unsigned long revision;
    unsigned long long modes_hash;
    int nmodes;
    tt_aero_opts o;         /* incidence pointer cleared; values in inc[] */
    double inc[16];
    int ninc;
    double k;
    tt_cmat *Q;
} gaf_entry;

struct tt_gaf_cache {
    int n, cap;
    gaf_entry *e;
};

#define GAF_CACHE_MAX 512

void tt_gaf_cache_free(struct tt_gaf_cache *c)
{
    if (!c) return;
    for (int i = 0; i < c->n; i++) tt_cmat_free(c->e[i].Q);
    free(c->e);
    free(c);
}

static unsigned long long hash_bytes(unsigned long long h, const void *p, size_t n)
{
    const unsigned char *s = p;
    for (size_t i = 0; i < n; i++) { h ^= s[i]; h *= 1099511628211ULL; }
    return h;
}

static unsigned long long modes_hash(const tt_modes *md, int nmodes)
{
    unsigned long long h = 14695981039346656037ULL;
    h = hash_bytes(h, &md->nnodes, sizeof md->nnodes);
    h = hash_bytes(h, md->omega, (size_t)nmodes * sizeof(double));
    h = hash_bytes(h, md->phi->a, (size_t)md->phi->rows * (size_t)nmodes * sizeof(double));
    return h;
}

/* The cache key holds the incidences by value; models with more surfaces
 * than inc[] holds are not cached. */
static int key_fill(gaf_entry *e, unsigned long rev, unsigned long long mh, int nmodes,
                    const tt_aero_opts *o, double k)
{
    memset(e, 0, sizeof *e);
    e->revision = rev;
    e->modes_hash = mh;
    e->nmodes = nmodes;
    if (o) e->o = *o;
    e->o.incidence = NULL;
    e->ninc = o ? o->nincidence : 0;
    if (e->ninc > 16) return 0;
    for (int i = 0; i < e->ninc; i++) e->inc[i] = o->incidence ? o->incidence[i] : 0;
    e->o.nincidence = 0;
    e->k = k;
    return 1;
}

static int key_eq(const gaf_entry *a, const gaf_entry *b)
{
    if (a->revision != b->revision || a->modes_hash != b->modes_hash || a->nmodes != b->nmodes ||
        a->k != b->k || a->ninc != b->ninc)
        return 0;
    if (a->o.mach != b->o.mach || a->o.floor != b->o.floor || a->o.quartic != b->o.quartic ||
        a->o.aoa != b->o.aoa || a->o.ysym != b->o.ysym)
        return 0;
    for (int i = 0; i < a->ninc; i++)
        if (a->inc[i] != b->inc[i]) return 0;
    return 1;
}

static const tt_cmat *cache_find(tt_aero *a, const gaf_entry *key, unsigned long rev)
{
    struct tt_gaf_cache *c = a->cache;
    if (!c) return NULL;
    /* a model edit invalidates everything */
    int w = 0;
    for (int i = 0; i < c->n; i++) {
        if (c->e[i].revision != rev) { tt_cmat_free(c->e[i].Q); continue; }
        c->e[w++] = c->e[i];
    }
    c->n = w;
    for (int i = 0; i < c->n; i++)
        if (key_eq(&c->e[i], key)) return c->e[i].Q;
    return NULL;
}

static void cache_add(tt_aero *a, const gaf_entry *key, const tt_cmat *Q)
{
    if (!a->cache && !(a->cache = calloc(1, sizeof *a->cache))) return;
    struct tt_gaf_cache *c = a->cache;
    if (c->n == GAF_CACHE_MAX) {   /* drop the oldest */
        tt_cmat_free(c->e[0].Q);
        memmove(c->e, c->e + 1, (size_t)(c->n - 1) * sizeof *c->e);
        c->n--;
    }
    if (c->n == c->cap) {
        int cap = c->cap ? 2 * c->cap : 16;
        gaf_entry *ne = realloc(c->e, (size_t)cap * sizeof *ne);
        if (!ne) return;
        c->e = ne;
        c->cap = cap;
    }
    tt_cmat *copy = tt_cmat_copy(Q);
    if (!copy) return;
    c->e[c->n] = *key;
    c->e[c->n++].Q = copy;
}

int tt_aero_gaf(const struct tt_model *m, const struct tt_modes *md, int nmodes,
                const double *k, int nk, const tt_aero_opts *opts, tt_cmat **Q, tt_err *err)
{
    for (int i = 0; i < nk; i++) Q[i] = NULL;
    tt_aero *a = m->aero;
    if (nmodes < 1 || nmodes > md->n)
        return TT_ERR(err, TT_EINVAL, "nmodes must be in 1..%d (got %d)", md->n, nmodes);
    double M = opts ? opts->mach : 0;
    if (!(M >= 0 && M < 1))
        return TT_ERR(err, TT_EINVAL, "mach must be in [0, 1): subsonic only (got %g)", M);
    for (int i = 0; i < nk; i++)
        if (!(k[i] >= 0)) return TT_ERR(err, TT_EINVAL, "k must be >= 0 (got %g)", k[i]);
    if (tt_aero_resolve(a, m->st, err)) return err->code;
    unsigned long long mh = modes_hash(md, nmodes);
    int uncached = 0;
    for (int i = 0; i < nk; i++) {
        gaf_entry key;
        const tt_cmat *c = key_fill(&key, m->revision, mh, nmodes, opts, k[i])
                               ? cache_find(a, &key, m->revision) : NULL;
        if (c && !(Q[i] = tt_cmat_copy(c))) goto nomem;
        if (!c) uncached++;
    }
    if (uncached) {
        tt_boxes *b = NULL;
        tt_boxmodes *bm = NULL;
        if (tt_aero_boxes(a, opts, &b, err) || tt_aero_spline(a, m->st, b, md, nmodes, &bm, err)) {
            tt_boxes_free(b);
            goto fail;
        }
        for (int i = 0; i < nk; i++) {
            if (Q[i]) continue;
            tt_cmat *Qjj;
            double kd = k[i] / m->bref;
            int rc = tt_dlm_qjj(b, kd, opts, &Qjj, err) || tt_aero_gaf_from_qjj(b, bm, Qjj, kd, &Q[i], err);
            tt_cmat_free(Qjj);
            if (rc) { tt_boxes_free(b); tt_boxmodes_free(bm); goto fail; }
            gaf_entry key;
            if (key_fill(&key, m->revision, mh, nmodes, opts, k[i])) cache_add(a, &key, Q[i]);
        }
        tt_boxes_free(b);
        tt_boxmodes_free(bm);
    }
    return TT_OK;
nomem:
    TT_ERR(err, TT_ENOMEM, "out of memory");
fail:
    for (int i = 0; i < nk; i++) { tt_cmat_free(Q[i]); Q[i] = NULL; }
    return err->code;
}
