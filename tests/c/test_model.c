/* The model area's registry of the caches the areas above keep with a
 * model (model/model.h): a slot per key, the same slot for the same key,
 * at most TT_MODEL_SLOTS keys, each freed with its model, and a
 * repanelled copy with slots of its own. */
#include <stdlib.h>
#include <string.h>
#include "model/model.h"
#include "tap.h"

static int freed;
static void count_free(void *data)
{
    freed++;
    free(data);
}

int main(void)
{
    tt_model *m = tt_model_alloc("m", 0.5);
    tap_ok(m != NULL, "a model");
    tt_model_slot *a = tt_model_slot_of(m, "tterms"), *b = tt_model_slot_of(m, "uvlm");
    tap_ok(a && b && a != b, "two keys, two slots");
    tap_ok(a && !a->data && !a->free, "a new slot is empty");
    tap_ok(tt_model_slot_of(m, "tterms") == a, "the same key, the same slot");
    char key[16] = "tterms";
    tap_ok(tt_model_slot_of(m, key) == a, "keys compare by their text, not their address");
    a->data = malloc(8);
    a->free = count_free;
    b->data = malloc(8);
    b->free = count_free;

    tt_err err = { 0 };
    tt_model *c = NULL;
    tap_ok(tt_model_repanel(m, 1, 1, &c, &err) == TT_OK && c, "a repanelled copy");
    tt_model_slot *ca = c ? tt_model_slot_of(c, "tterms") : NULL;
    tap_ok(ca && ca != a && !ca->data, "the copy's slot is its own and empty");

    static const char *const more[] = { "k3", "k4", "k5", "k6", "k7", "k8" };
    int claimed = 1;
    for (int i = 0; i < TT_MODEL_SLOTS - 2; i++) claimed = claimed && tt_model_slot_of(m, more[i]);
    tap_ok(claimed, "%d keys in all", TT_MODEL_SLOTS);
    tap_ok(tt_model_slot_of(m, "one more") == NULL, "one key more: no slot (the owner keeps no cache)");
    tap_ok(tt_model_slot_of(m, "uvlm") == b, "the slots claimed stay");

    tt_model_free(c);
    tap_ok(freed == 0, "freeing the copy frees none of the original's caches");
    tt_model_free(m);
    tap_ok(freed == 2, "freeing the model frees each cache once (%d)", freed);
    return tap_done();
}
