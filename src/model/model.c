#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include "model.h"
#include "structure/structure.h"

/* The registry of the areas' caches: a slot per key, claimed on first use. */
struct tt_model_slots {
    int n;
    const char *key[TT_MODEL_SLOTS];   /* string literals of the owners */
    tt_model_slot slot[TT_MODEL_SLOTS];
};

static void slots_free(struct tt_model_slots *t)
{
    if (!t) return;
    for (int i = 0; i < t->n; i++)
        if (t->slot[i].free) t->slot[i].free(t->slot[i].data);
    free(t);
}

tt_model_slot *tt_model_slot_of(const tt_model *m, const char *key)
{
    struct tt_model_slots *t = m->slots;
    if (!t) return NULL;
    for (int i = 0; i < t->n; i++)
        if (!strcmp(t->key[i], key)) return &t->slot[i];
    if (t->n == TT_MODEL_SLOTS) return NULL;
    t->key[t->n] = key;
    return &t->slot[t->n++];
}

tt_model *tt_model_alloc(const char *name, double bref)
{
    tt_model *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    snprintf(m->name, sizeof m->name, "%s", name ? name : "");
    m->bref = bref;
    m->st = tt_struct_alloc();
    m->aero = tt_aero_alloc();
    m->slots = calloc(1, sizeof *m->slots);
    if (!m->st || !m->aero || !m->slots) { tt_model_free(m); return NULL; }
    return m;
}

void tt_model_free(tt_model *m)
{
    if (!m) return;
    if (m->copies) { m->released = 1; return; }   /* its copies still use the structure */
    tt_model *owner = m->st_owner;
    if (!owner) tt_struct_free(m->st);
    else
        for (tt_model **p = &owner->copies; *p; p = &(*p)->next_copy)
            if (*p == m) { *p = m->next_copy; break; }
    tt_aero_free(m->aero);
    slots_free(m->slots);
    free(m);
    if (owner && !owner->copies && owner->released) {
        owner->released = 0;
        tt_model_free(owner);
    }
}

/* Any edit: the aerodynamic geometry's caches (aero_revision) and, through
 * tt_model_touch_structure, every model sharing the structure. */
void tt_model_touch(tt_model *m)
{
    m->aero_revision++;
    tt_model_touch_structure(m);
}

/* An edit of structural properties alone keeps the caches of the
 * aerodynamic geometry; the structure is shared with every repanelled
 * copy, so their revisions move too. */
void tt_model_touch_structure(tt_model *m)
{
    tt_model *owner = m->st_owner ? m->st_owner : m;
    owner->revision++;
    for (tt_model *c = owner->copies; c; c = c->next_copy) c->revision++;
}

int tt_model_repanel(tt_model *m, double fchord, double fspan, tt_model **out, tt_err *err)
{
    *out = NULL;
    tt_model *c = calloc(1, sizeof *c);
    if (!c) return TT_ERR(err, TT_ENOMEM, "out of memory");
    snprintf(c->name, sizeof c->name, "%s", m->name);
    c->bref = m->bref;
    c->slots = calloc(1, sizeof *c->slots);
    int rc = !c->slots ? TT_ERR(err, TT_ENOMEM, "out of memory")
                                     : tt_aero_repanel(m->aero, fchord, fspan, &c->aero, err);
    if (rc) {
        tt_model_free(c);     /* no owner yet: frees its NULL structure only */
        return rc;
    }
    /* the structure's true owner, so that a copy of a copy shares it too */
    tt_model *owner = m->st_owner ? m->st_owner : m;
    c->st = owner->st;
    c->st_owner = owner;
    c->next_copy = owner->copies;
    owner->copies = c;
    *out = c;
    return TT_OK;
}

tt_aero_src tt_model_aero_src(const tt_model *m)
{
    return (tt_aero_src){ m->aero, m->st, m->bref, m->revision, m->aero_revision };
}

int tt_model_gaf(const tt_model *m, const struct tt_modes *md, int nmodes,
                 const double *k, int nk, const tt_aero_opts *opts, tt_cmat **Q, tt_err *err)
{
    tt_aero_src s = tt_model_aero_src(m);
    return tt_aero_gaf(&s, md, nmodes, k, nk, opts, Q, err);
}

int tt_model_lu_kept(const tt_model *m, const tt_boxes *b, double kdim, const tt_aero_opts *o,
                     const tt_clu **lu, tt_clu **own, tt_err *err)
{
    tt_aero_src s = tt_model_aero_src(m);
    return tt_aero_lu_kept(&s, b, kdim, o, lu, own, err);
}
