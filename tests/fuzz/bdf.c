/* libFuzzer target for the Nastran bulk-data reader (src/io/bdf.c): each
 * input is parsed from memory as a deck, and every card and field of a
 * deck that parses is visited. A finding is a crash, a hang, a sanitizer
 * report, or an error without a message. Built by `make fuzz-bdf`
 * (mk/fuzz.am). */
#include <stddef.h>
#include <stdint.h>
#include "core/error.h"
#include "io/bdf.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void visit(const tt_bdf *d)
{
    for (int i = 0; i < tt_bdf_ncards(d); i++) {
        int file, line, nfields;
        if (!tt_bdf_card(d, i, &file, &line, &nfields)) __builtin_trap();
        for (int k = 1; k <= nfields; k++) {
            int fl;
            const char *text = tt_bdf_field(d, i, k, &fl);
            long long iv;
            double xv;
            if (text) (void)tt_bdf_value(text, &iv, &xv);
        }
    }
    for (int i = 0; i < tt_bdf_ncase(d); i++) {
        int line;
        (void)tt_bdf_case(d, i, &line);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    tt_bdf *d = NULL;
    tt_err err;
    tt_err_clear(&err);
    if (tt_bdf_read_buffer("fuzz.bdf", (const char *)data, size, &d, &err) == TT_OK) visit(d);
    else if (!err.msg[0]) __builtin_trap();   /* every error says what went wrong */
    tt_bdf_free(d);
    return 0;
}
