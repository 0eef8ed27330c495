/* libFuzzer target for ttail.read_f06 (lua/ttail/flutter.lua): each input is
 * written to a temporary file and read back through the Lua API. A finding
 * is a crash, a hang, or a message (raised or returned) that is not a clean
 * "ttail.read_f06: ..." one.
 *
 * The reader is Lua code, which the compiler's coverage does not see: a
 * line hook feeds libFuzzer's extra counters with the Lua lines executed
 * (each line paired with the previous one, so branches count), which is
 * what guides the search. Built by `make fuzz-f06` (mk/fuzz.am). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <lua.h>
#include <lauxlib.h>
#include <lualib.h>
#include "lua/lbind.h"

#define NCOUNTERS 65536
__attribute__((section("__libfuzzer_extra_counters"))) static uint8_t lua_lines[NCOUNTERS];

static lua_State *L;
static char path[64];
static uint32_t previous_line;

static void line_hook(lua_State *S, lua_Debug *ar)
{
    lua_getinfo(S, "S", ar);
    uint32_t h = 2166136261u;
    for (const char *s = ar->source; *s; s++) h = (h ^ (uint8_t)*s) * 16777619u;
    h ^= (uint32_t)ar->currentline * 2654435761u;
    uint32_t slot = (h ^ (previous_line >> 1)) % NCOUNTERS;
    if (lua_lines[slot] < 255) lua_lines[slot]++;
    previous_line = h;
}

static void set_up(void)
{
    const char *tmp = getenv("TMPDIR");
    snprintf(path, sizeof path, "%s/ttail-f06.XXXXXX", tmp && strlen(tmp) < 40 ? tmp : "/tmp");
    int fd = mkstemp(path);
    if (fd < 0) { perror("fuzz-f06: mkstemp"); exit(2); }
    close(fd);
    L = luaL_newstate();
    luaL_openlibs(L);
    luaL_requiref(L, "ttail", luaopen_ttail, 1);
    lua_pop(L, 1);
    lua_sethook(L, line_hook, LUA_MASKLINE, 0);
}

static void tear_down(void) { unlink(path); }

/* A message is clean when it starts with the function's name. */
static void check_message(const char *how, const char *msg)
{
    if (msg && strncmp(msg, "ttail.read_f06: ", 16) == 0) return;
    fprintf(stderr, "fuzz-f06: %s an unclear message: %s\n", how, msg ? msg : "(not a string)");
    abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!L) { set_up(); atexit(tear_down); }
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(data, 1, size, f) != size || fclose(f) != 0) { perror("fuzz-f06: writing the input"); exit(2); }
    previous_line = 0;
    int top = lua_gettop(L);
    lua_getglobal(L, "ttail");
    lua_getfield(L, -1, "read_f06");
    lua_pushstring(L, path);
    if (lua_pcall(L, 1, 2, 0) != LUA_OK) check_message("raised", lua_tostring(L, -1));
    else if (lua_isnil(L, -2)) check_message("returned", lua_tostring(L, -1));
    lua_settop(L, top);
    lua_gc(L, LUA_GCCOLLECT);
    return 0;
}
