/* ttail: the program. Runs scripts headless or an interactive REPL with the
 * ttail module preloaded (see man/ttail.1). Exit status: 0 on success, 1
 * when a chunk raised an error, 2 for bad command-line usage. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <lua.h>
#include <lauxlib.h>
#include <lualib.h>
#include "config.h"
#include "lua/lbind.h"
#include "repl.h"

enum { EXIT_USAGE = 2 };

static void usage(FILE *f)
{
    fprintf(f, "usage: %s [-i] [-e CHUNK]... [--shard I/N] [FILE.lua [ARGS...]]\n"
               "       %s --merge DIR [OUT.csv]\n"
               "       %s --version | --help\n", tt_progname, tt_progname, tt_progname);
}

static void help(void)
{
    usage(stdout);
    printf("\n"
           "Without FILE, read Lua from stdin: the REPL on a terminal, a script otherwise.\n"
           "  -e CHUNK    run CHUNK (repeatable; in order, before FILE or the REPL)\n"
           "  -i          enter the REPL after FILE and the -e chunks\n"
           "  --shard I/N the studies of FILE run only the points with (id - 1) mod N = I\n"
           "  --merge DIR merge the study shards in DIR into OUT.csv (default: DIR, .shards\n"
           "              replaced by .csv)\n"
           "  -v, --version  print the version\n"
           "  -h, --help  print this help\n"
           "  --          end of options; the next argument is FILE\n"
           "FILE - reads the script from stdin. See ttail(1).\n");
}

/* Run the function loaded with `status`, below its narg arguments. */
static int run_chunk(lua_State *L, int status, int narg)
{
    if (status == LUA_OK) status = tt_repl_docall(L, narg, 0, 1);
    return tt_repl_report(L, status);
}

/* The script: FILE (or stdin for NULL), with the script's arguments as
 * its `...`. */
static int run_script(lua_State *L, const char *name, char **args, int nargs)
{
    if (name) {
        FILE *f = fopen(name, "r");
        if (!f) {
            fprintf(stderr, "%s: cannot open %s\n", tt_progname, name);
            return LUA_ERRFILE;
        }
        fclose(f);
    }
    int status = luaL_loadfile(L, name);
    if (status != LUA_OK) return tt_repl_report(L, status);
    luaL_checkstack(L, nargs, "too many script arguments");
    for (int i = 0; i < nargs; i++) lua_pushstring(L, args[i]);
    return run_chunk(L, status, nargs);
}

/* Lines of REPL commands and Lua, as in the REPL but silent and stopping
 * at the first error: ttail.commands.batch(text, chunkname). */
static int run_batch(lua_State *L, const char *text, size_t len, const char *name)
{
    lua_getglobal(L, "require");
    lua_pushliteral(L, "ttail.commands");
    int status = tt_repl_docall(L, 1, 1, 1);
    if (status != LUA_OK) return tt_repl_report(L, status);
    lua_getfield(L, -1, "batch");
    lua_remove(L, -2);
    lua_pushlstring(L, text, len);
    lua_pushstring(L, name);
    status = tt_repl_report(L, tt_repl_docall(L, 2, 2, 1));
    if (status != LUA_OK) return status;
    int ok = lua_toboolean(L, -2);
    if (!ok) {
        lua_remove(L, -2);
        return tt_repl_report(L, LUA_ERRRUN);
    }
    lua_pop(L, 2);
    return LUA_OK;
}

/* Piped stdin: read it all, then run it as a batch. */
static int run_stdin(lua_State *L)
{
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, stdin)) > 0) luaL_addlstring(&b, buf, n);
    luaL_pushresult(&b);
    size_t len;
    const char *text = lua_tolstring(L, -1, &len);
    int status = run_batch(L, text, len, "=stdin");
    lua_pop(L, 1);
    return status;
}

/* The global `arg` as in lua.c: arg[0] the script, arg[1..] its
 * arguments, negative indices the options before it. */
static void set_arg(lua_State *L, char **argv, int argc, int script)
{
    int at = script ? script : argc;
    lua_createtable(L, argc - at, at + 1);
    for (int i = 0; i < argc; i++) {
        lua_pushstring(L, argv[i]);
        lua_rawseti(L, -2, i - at);
    }
    lua_setglobal(L, "arg");
}

struct cmdline {
    int interactive, version, help, has_e;
    int script;             /* index of FILE in argv, 0 for none */
    const char *shard, *merge, *merge_out;   /* ttail.study (lua/ttail/study.lua) */
};

/* Returns 0, or prints the problem with the usage and returns EXIT_USAGE. */
static int parse(int argc, char **argv, struct cmdline *c)
{
    memset(c, 0, sizeof *c);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (a[0] != '-' || strcmp(a, "-") == 0) { c->script = i; return 0; }
        if (strcmp(a, "--") == 0) { c->script = i + 1 < argc ? i + 1 : 0; return 0; }
        if (strncmp(a, "-e", 2) == 0) {
            if (a[2] == '\0' && ++i >= argc) {
                fprintf(stderr, "%s: option '-e' needs a Lua chunk\n", tt_progname);
                usage(stderr);
                return EXIT_USAGE;
            }
            c->has_e = 1;
        } else if (strcmp(a, "--shard") == 0 || strcmp(a, "--merge") == 0) {
            if (++i >= argc) {
                fprintf(stderr, "%s: option '%s' needs an argument\n", tt_progname, a);
                usage(stderr);
                return EXIT_USAGE;
            }
            if (a[2] == 's') { c->shard = argv[i]; continue; }
            c->merge = argv[i];
            c->merge_out = i + 1 < argc ? argv[++i] : NULL;
            if (i + 1 < argc) {
                fprintf(stderr, "%s: --merge takes DIR and an optional OUT.csv\n", tt_progname);
                usage(stderr);
                return EXIT_USAGE;
            }
            return 0;
        } else if (strcmp(a, "-i") == 0) {
            c->interactive = 1;
        } else if (strcmp(a, "-v") == 0 || strcmp(a, "--version") == 0) {
            c->version = 1;
        } else if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            c->help = 1;
        } else {
            fprintf(stderr, "%s: unknown option '%s'\n", tt_progname, a);
            usage(stderr);
            return EXIT_USAGE;
        }
    }
    return 0;
}

/* Run the -e chunks in command-line order. */
static int run_e(lua_State *L, int argc, char **argv, int script)
{
    int end = script ? script : argc;
    for (int i = 1; i < end; i++) {
        if (strncmp(argv[i], "-e", 2) != 0) continue;
        const char *chunk = argv[i][2] ? argv[i] + 2 : argv[++i];
        if (run_batch(L, chunk, strlen(chunk), "=(command line)") != LUA_OK) return 1;
    }
    return 0;
}

/* ttail.study's FN(ARGS) for --shard and --merge; LUA_OK or the status. */
static int study_call(lua_State *L, const char *fn, const char *a, const char *b)
{
    lua_getglobal(L, "require");
    lua_pushstring(L, "ttail.study");
    int status = tt_repl_docall(L, 1, 1, 0);
    if (status != LUA_OK) return tt_repl_report(L, status);
    lua_getfield(L, -1, fn);
    lua_remove(L, -2);
    lua_pushstring(L, a);
    if (b) lua_pushstring(L, b);
    else lua_pushnil(L);
    return tt_repl_report(L, tt_repl_docall(L, 2, 0, 0));
}

static int pmain(lua_State *L)
{
    int argc = (int)lua_tointeger(L, 1);
    char **argv = lua_touserdata(L, 2);
    struct cmdline c;
    int rc = parse(argc, argv, &c);
    if (rc != 0 || c.help || c.version) {
        if (rc == 0 && c.help) help();
        else if (rc == 0) printf("%s %s\n", tt_progname, PACKAGE_VERSION);
        lua_pushinteger(L, rc);
        return 1;
    }
    luaL_openlibs(L);
    luaL_requiref(L, "ttail", luaopen_ttail, 1);
    lua_pop(L, 1);
    luaL_getsubtable(L, LUA_REGISTRYINDEX, LUA_PRELOAD_TABLE);
    lua_pushcfunction(L, luaopen_ttail_curses);
    lua_setfield(L, -2, "ttail.curses");
    lua_pop(L, 1);
    if (c.merge) {
        lua_pushinteger(L, study_call(L, "merge", c.merge, c.merge_out) == LUA_OK ? 0 : 1);
        return 1;
    }
    if (c.shard && study_call(L, "set_shard", c.shard, NULL) != LUA_OK) {
        lua_pushinteger(L, EXIT_USAGE);
        return 1;
    }
    set_arg(L, argv, argc, c.script);
    rc = run_e(L, argc, argv, c.script);
    if (rc == 0 && c.script) {
        const char *name = strcmp(argv[c.script], "-") == 0 ? NULL : argv[c.script];
        rc = run_script(L, name, argv + c.script + 1, argc - c.script - 1) == LUA_OK ? 0 : 1;
    }
    if (rc == 0) {
        int terminal = isatty(STDIN_FILENO);
        if (c.interactive) rc = tt_repl_run(L, terminal);
        else if (!c.script && !c.has_e)
            rc = terminal ? tt_repl_run(L, 1) : (run_stdin(L) == LUA_OK ? 0 : 1);
    }
    lua_pushinteger(L, rc);
    return 1;
}

int main(int argc, char **argv)
{
    lua_State *L = luaL_newstate();
    if (!L) {
        fprintf(stderr, "%s: cannot create Lua state: not enough memory\n", tt_progname);
        return 1;
    }
    lua_pushcfunction(L, pmain);
    lua_pushinteger(L, argc);
    lua_pushlightuserdata(L, argv);
    int status = lua_pcall(L, 2, 1, 0);
    int rc = status == LUA_OK ? (int)lua_tointeger(L, -1) : 1;
    if (status != LUA_OK) tt_repl_report(L, status);
    lua_close(L);
    return rc;
}
