#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include "error.h"

int tt_err_set_at(tt_err *e, int code, const char *file, int line, const char *fmt, ...)
{
    if (e) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->msg, sizeof e->msg, fmt, ap);
        va_end(ap);
        e->code = code;
        e->file = file;
        e->line = line;
    }
    return code;
}

void tt_err_clear(tt_err *e)
{
    e->code = TT_OK;
    e->file = NULL;
    e->line = 0;
    e->msg[0] = '\0';
}

static volatile sig_atomic_t interrupted;

void tt_interrupt_raise(void) { interrupted = 1; }
void tt_interrupt_clear(void) { interrupted = 0; }
int tt_interrupt_pending(void) { return interrupted != 0; }
