/* Helpers shared by the Lua binding files: strict option tables, field
 * readers with messages that name the argument, and the fail convention. */
#ifndef TT_LUTIL_H
#define TT_LUTIL_H

#include <lua.h>
#include <lauxlib.h>
#include "core/error.h"

/* Raise "FUNC: unknown option 'KEY'" when the table at idx has a string key
 * that is not in the NULL-terminated list `known` (non-string keys are
 * allowed only when allow_array is set). */
void tt_l_checkopts(lua_State *L, int idx, const char *func, const char *const known[],
                    int allow_array);

/* Field readers: raise "FUNC: option 'KEY' must be ..." on a wrong type. */
double tt_l_optnum(lua_State *L, int idx, const char *func, const char *key, double def);
double tt_l_reqnum(lua_State *L, int idx, const char *func, const char *key);
int tt_l_optint(lua_State *L, int idx, const char *func, const char *key, int def);
int tt_l_optbool(lua_State *L, int idx, const char *func, const char *key, int def);
const char *tt_l_optstr(lua_State *L, int idx, const char *func, const char *key, const char *def);
/* Reads {x,y,z} at field key into v; returns 0 when the field is absent. */
int tt_l_optvec3(lua_State *L, int idx, const char *func, const char *key, double v[3]);
void tt_l_pushvec3(lua_State *L, const double v[3]);

/* The session toggles: value of ttail.options[key] as a boolean/string. */
int tt_l_session_bool(lua_State *L, const char *key, int def);
const char *tt_l_session_str(lua_State *L, const char *key, const char *def);

/* The one mapper of engine errors to Lua. The message becomes "FUNC: msg"
 * (the engine's messages are neutral; the binding names the Lua function,
 * e.g. "m:flutter"). TT_EINVAL (misuse) and TT_ENOMEM raise; numerical
 * failures push nil, message and return 2; TT_EINTR raises "interrupted".
 * func is NULL only while an engine message still carries its own prefix. */
int tt_l_fail(lua_State *L, const char *func, const tt_err *err);

/* Standard userdata metatable set-up: methods table as __index, plus the
 * given metamethods. Leaves the metatable on the stack. */
void tt_l_newclass(lua_State *L, const char *tname, const luaL_Reg *meta, const luaL_Reg *methods);

#endif
