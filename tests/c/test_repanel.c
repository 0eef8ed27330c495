/* tt_aero_repanel and tt_model_repanel (ttail-methods(7) 6.12): scaled box
 * counts, the box edges of a halved even count a subset of the original's
 * (non-uniform ones too), nothing but the counts and edges changed, the
 * structure shared and freed once whichever model goes first (run it
 * under the sanitizers), and the misuse message. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "model/model.h"
#include "aero/aero.h"
#include "structure/structure.h"
#include "tap.h"

static tt_model *model(void)
{
    tt_model *m = tt_model_alloc("wing", 0.5);
    tt_err err = { 0 };
    tt_surface s;
    memset(&s, 0, sizeof s);
    strcpy(s.name, "wing");
    double le[2][3] = { { 0, 0, 0 }, { 0.3, 4, 0 } };
    memcpy(s.le, le, sizeof le);
    s.chord[0] = 1;
    s.chord[1] = 0.6;
    s.nspan = 6;
    s.nchord = 4;
    double span[7] = { 0, 0.05, 0.15, 0.3, 0.5, 0.75, 1 };
    double chord[5] = { 0, 0.1, 0.4, 0.7, 1 };
    s.span_frac = span;
    s.chord_frac = chord;
    s.has_pivot = 1;
    s.pivot[0] = 0.25;
    strcpy(s.structure, "beam");
    if (tt_aero_add_surface(m->aero, &s, &err)) tap_diag("add_surface: %s", err.msg);
    return m;
}

int main(void)
{
    tt_err err = { 0 };
    tt_model *m = model();
    tt_model *c = NULL, *c2 = NULL;
    tap_ok(tt_model_repanel(m, 0.5, 0.5, &c, &err) == TT_OK && c, "halved");
    const tt_surface *s = tt_aero_surface(m->aero, 0), *h = tt_aero_surface(c->aero, 0);
    tap_ok(h->nchord == 2 && h->nspan == 3, "2 x 3 boxes from 4 x 6 (got %d x %d)", h->nchord, h->nspan);
    int nested = 1;
    for (int i = 0; i <= h->nspan; i++) nested &= h->span_frac[i] == s->span_frac[2 * i];
    for (int i = 0; i <= h->nchord; i++) nested &= h->chord_frac[i] == s->chord_frac[2 * i];
    tap_ok(nested, "every other edge of the non-uniform original");
    tap_ok(strcmp(h->name, s->name) == 0 && strcmp(h->structure, s->structure) == 0 && h->has_pivot &&
           h->pivot[0] == 0.25 && h->chord[1] == 0.6 && h->le[1][1] == 4, "name, planform, pivot, structure kept");
    tap_ok(c->st == m->st && c->bref == 0.5 && strcmp(c->name, "wing") == 0, "the structure shared, bref and name");
    tap_ok(tt_model_repanel(c, 1.5, 1, &c2, &err) == TT_OK, "a copy of the copy");
    h = tt_aero_surface(c2->aero, 0);
    tap_ok(h->nchord == 3 && h->nspan == 3 && c2->st == m->st, "3 x 3 boxes, the same structure");
    tap_near(h->chord_frac[1], 0.4 * 2.0 / 3.0, 1e-15, "edge 1 of 3 at two thirds of the coarse first box");
    tap_ok(tt_aero_scaled_count(1, 0.5) == 1 && tt_aero_scaled_count(7, 0.5) == 4 && tt_aero_scaled_count(8, 0.25) == 2,
           "counts: at least 1, the nearest whole number");
    unsigned long r0 = m->revision, r1 = c->revision, r2 = c2->revision;
    tt_model_touch(c2);
    tap_ok(m->revision == r0 + 1 && c->revision == r1 + 1 && c2->revision == r2 + 1,
           "an edit through a copy touches every model sharing the structure");
    /* the original first: the copies keep the structure alive */
    tt_model_free(m);
    char buf[64];
    tt_struct_describe(c->st, buf, sizeof buf);
    tap_ok(strlen(buf) > 0, "the structure outlives its original: %s", buf);
    tt_model_free(c);
    tt_struct_describe(c2->st, buf, sizeof buf);
    tap_ok(strlen(buf) > 0, "and the first copy");
    tt_model_free(c2);
    tt_model *m2 = model(), *bad = NULL;
    tap_ok(tt_model_repanel(m2, 0, 1, &bad, &err) == TT_EINVAL && !bad &&
           strcmp(err.msg, "the box count factors must be positive and finite (got 0, 1)") == 0,
           "a zero factor: %s", err.msg);
    tt_model_free(m2);
    return tap_done();
}
