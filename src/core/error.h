/* Error reporting for the engine: functions return a code and fill a tt_err
 * with a message; the engine never exits or aborts. */
#ifndef TT_ERROR_H
#define TT_ERROR_H

enum tt_status {
    TT_OK = 0,
    TT_EINVAL,    /* bad argument: the message names it */
    TT_ENOMEM,    /* allocation failed */
    TT_ESING,     /* singular system */
    TT_ECONV,     /* iteration did not converge */
    TT_EIO,       /* file or pipe error */
    TT_EINTR,     /* interrupted by the user (Ctrl-C) */
    TT_ELAPACK    /* LAPACK reported a failure */
};

typedef struct tt_err {
    int code;
    const char *file;
    int line;
    char msg[512];
} tt_err;

int tt_err_set_at(tt_err *e, int code, const char *file, int line, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
#define TT_ERR(e, code, ...) tt_err_set_at((e), (code), __FILE__, __LINE__, __VA_ARGS__)
void tt_err_clear(tt_err *e);

/* Ctrl-C: the REPL's signal handler sets the flag; long loops poll it and
 * return TT_EINTR so the computation unwinds cleanly. */
void tt_interrupt_raise(void);
void tt_interrupt_clear(void);
int tt_interrupt_pending(void);
#define TT_CHECK_INTERRUPT(e) \
    do { if (tt_interrupt_pending()) return TT_ERR((e), TT_EINTR, "interrupted"); } while (0)

#endif
