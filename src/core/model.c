#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include "model.h"
#include "structure/structure.h"
#include "aero/aero.h"

tt_model *tt_model_alloc(const char *name, double bref)
{
    tt_model *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    snprintf(m->name, sizeof m->name, "%s", name ? name : "");
    m->bref = bref;
    m->st = tt_struct_alloc();
    m->aero = tt_aero_alloc();
    if (!m->st || !m->aero) { tt_model_free(m); return NULL; }
    return m;
}

void tt_model_free(tt_model *m)
{
    if (!m) return;
    if (m->uvlm_cache_free) m->uvlm_cache_free(m->uvlm_cache);
    tt_struct_free(m->st);
    tt_aero_free(m->aero);
    free(m);
}

void tt_model_touch(tt_model *m) { m->revision++; }
