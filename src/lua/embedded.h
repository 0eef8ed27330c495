/* The Lua files of lua/, compiled into the binary by build-aux/embed.awk. */
#ifndef TT_EMBEDDED_H
#define TT_EMBEDDED_H

struct tt_embedded {
    const char *module;     /* "ttail.report" for lua/ttail/report.lua */
    const char *path;       /* source path, for error messages */
    const char *source;
};

extern const struct tt_embedded tt_embedded_lua[];

#endif
