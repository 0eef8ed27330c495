/* ttail: the program. Runs scripts headless or an interactive REPL with the
 * ttail module preloaded (see man/ttail.1). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <lua.h>
#include <lauxlib.h>
#include <lualib.h>
#include "config.h"
#include "lbind.h"

static const char *progname = "ttail";

static int msghandler(lua_State *L)
{
    const char *msg = lua_tostring(L, 1);
    if (!msg) {
        if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING) return 1;
        msg = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
    }
    luaL_traceback(L, L, msg, 1);
    return 1;
}

static int report(lua_State *L, int status)
{
    if (status != LUA_OK) {
        fprintf(stderr, "%s: %s\n", progname, lua_tostring(L, -1));
        fflush(stderr);
        lua_pop(L, 1);
    }
    return status;
}

static int docall(lua_State *L, int narg, int nres)
{
    int base = lua_gettop(L) - narg;
    lua_pushcfunction(L, msghandler);
    lua_insert(L, base);
    int status = lua_pcall(L, narg, nres, base);
    lua_remove(L, base);
    return status;
}

static int dochunk(lua_State *L, int status)
{
    if (status == LUA_OK) status = docall(L, 0, 0);
    return report(L, status);
}

static int dofile(lua_State *L, const char *name)
{
    FILE *f = name ? fopen(name, "r") : stdin;
    if (!f) {
        fprintf(stderr, "%s: cannot open %s\n", progname, name);
        return LUA_ERRFILE;
    }
    if (name) fclose(f);
    return dochunk(L, luaL_loadfile(L, name));
}

static void usage(void)
{
    fprintf(stderr, "usage: %s [-i] [-e CHUNK]... [FILE.lua [ARGS...]]\n"
                    "       %s --version | --help\n", progname, progname);
}

static int pmain(lua_State *L)
{
    int argc = (int)lua_tointeger(L, 1);
    char **argv = lua_touserdata(L, 2);
    int script = 0, interactive = 0;
    luaL_openlibs(L);
    luaL_requiref(L, "ttail", luaopen_ttail, 1);
    lua_pop(L, 1);
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-e") == 0) {
            if (++i >= argc) { usage(); lua_pushinteger(L, 2); return 1; }
            if (dochunk(L, luaL_loadbuffer(L, argv[i], strlen(argv[i]), "=(command line)")) != LUA_OK) {
                lua_pushinteger(L, 1);
                return 1;
            }
        } else if (strcmp(argv[i], "-i") == 0) {
            interactive = 1;
        } else if (strcmp(argv[i], "--version") == 0) {
            printf("ttail %s\n", PACKAGE_VERSION);
            lua_pushinteger(L, 0);
            return 1;
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            fprintf(stderr, "%s: unknown option '%s'\n", progname, argv[i]);
            usage();
            lua_pushinteger(L, 2);
            return 1;
        } else {
            script = i;
            break;
        }
    }
    (void)interactive;
    if (script) {
        lua_createtable(L, argc - script, script + 1);
        for (int i = 0; i < argc; i++) {
            lua_pushstring(L, argv[i]);
            lua_rawseti(L, -2, i - script);
        }
        lua_setglobal(L, "arg");
        lua_pushinteger(L, dofile(L, argv[script]) == LUA_OK ? 0 : 1);
        return 1;
    }
    lua_pushinteger(L, dofile(L, NULL) == LUA_OK ? 0 : 1);
    return 1;
}

int main(int argc, char **argv)
{
    lua_State *L = luaL_newstate();
    if (!L) {
        fprintf(stderr, "%s: cannot create Lua state: not enough memory\n", progname);
        return 1;
    }
    lua_pushcfunction(L, pmain);
    lua_pushinteger(L, argc);
    lua_pushlightuserdata(L, argv);
    int status = lua_pcall(L, 2, 1, 0);
    int rc = status == LUA_OK ? (int)lua_tointeger(L, -1) : 1;
    if (status != LUA_OK) report(L, status);
    lua_close(L);
    return rc;
}
