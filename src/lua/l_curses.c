/* The terminal screen of the explorer (lua/ttail/explore.lua), over
 * ncursesw. Mechanism only: the layout, the keys and the computations are
 * Lua. require("ttail.curses") gives
 *
 *   curses.isatty()                  stdin and stdout are both terminals
 *   curses.open() -> screen          full-screen mode (raw keys, no echo);
 *                                    nil, message when the terminal type is
 *                                    unusable
 *   s:size() -> lines, cols
 *   s:erase(), s:refresh()
 *   s:put(y, x, text [, attr])       text clipped at the right edge; attr a
 *                                    string of words: bold reverse dim
 *                                    underline, c1..c7 (colours)
 *   s:key(ms) -> name | nil          ms < 0 blocks, 0 polls; printable keys
 *                                    as themselves, else "up" "down" "left"
 *                                    "right" "enter" "backspace" "delete"
 *                                    "home" "end" "pgup" "pgdn" "tab" "esc"
 *                                    "resize" "ctrl-c" (raw mode: no SIGINT)
 *   s:busy(y, x, fn, ...) -> cancelled, ok, results...
 *                                    fn(...) under pcall while a watcher
 *                                    thread spins a mark at (y, x) and
 *                                    raises the engine's interrupt flag as
 *                                    soon as a key arrives or the window
 *                                    is resized: the engine unwinds with
 *                                    "interrupted" and the key waits for
 *                                    s:key. cancelled says the watcher
 *                                    fired (the flag is cleared again).
 *                                    stderr is /dev/null meanwhile, so no
 *                                    progress bar draws over the screen.
 *   s:close()                        also __close and __gc: back to the
 *                                    normal terminal
 *
 * The watcher (io/watch.h) never calls curses (not thread-safe): it only
 * polls stdin, reads the window size and writes the spinner with cursor
 * save/restore sequences prepared here; curses redraws that line
 * afterwards. */
#include <curses.h>
#include <term.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <lua.h>
#include <lauxlib.h>
#include "lutil.h"
#include "io/watch.h"

#define TT_SCREEN_MT "ttail.screen"

typedef struct { SCREEN *scr; int open; } screen_ud;

static screen_ud *checkscreen(lua_State *L)
{
    screen_ud *u = luaL_checkudata(L, 1, TT_SCREEN_MT);
    if (!u->open) luaL_error(L, "the ttail.screen is closed");
    return u;
}

static int l_isatty(lua_State *L)
{
    lua_pushboolean(L, isatty(STDIN_FILENO) && isatty(STDOUT_FILENO));
    return 1;
}

static int l_open(lua_State *L)
{
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        luaL_pushfail(L);
        lua_pushliteral(L, "needs a terminal");
        return 2;
    }
    screen_ud *u = lua_newuserdatauv(L, sizeof *u, 0);
    u->open = 0;
    luaL_setmetatable(L, TT_SCREEN_MT);
    /* The terminal's own size (ioctl) before LINES and COLUMNS, which a
     * shell or readline may have exported at another size: else a resize
     * keeps the old layout. */
    use_tioctl(TRUE);
    /* newterm, not initscr: an unknown TERM is a message, not an exit. */
    u->scr = newterm(NULL, stdout, stdin);
    if (!u->scr) {
        const char *t = getenv("TERM");
        luaL_pushfail(L);
        lua_pushfstring(L, "cannot use the terminal type '%s'", t ? t : "");
        return 2;
    }
    u->open = 1;
    set_term(u->scr);
    raw();
    noecho();
    nonl();
    keypad(stdscr, TRUE);
    curs_set(0);
    set_escdelay(25);
    if (has_colors()) {
        start_color();
        use_default_colors();
        for (short i = 1; i <= 7; i++) init_pair(i, i, -1);
    }
    return 1;
}

static int l_close(lua_State *L)
{
    screen_ud *u = luaL_checkudata(L, 1, TT_SCREEN_MT);
    if (u->open) {
        set_term(u->scr);
        curs_set(1);
        endwin();
        delscreen(u->scr);
        u->open = 0;
    }
    return 0;
}

static int l_tostring(lua_State *L)
{
    screen_ud *u = luaL_checkudata(L, 1, TT_SCREEN_MT);
    if (!u->open) lua_pushliteral(L, "ttail.screen (closed)");
    else lua_pushfstring(L, "ttail.screen (%dx%d)", COLS, LINES);
    return 1;
}

static int l_size(lua_State *L)
{
    checkscreen(L);
    lua_pushinteger(L, LINES);
    lua_pushinteger(L, COLS);
    return 2;
}

static int l_erase(lua_State *L)
{
    checkscreen(L);
    erase();
    return 0;
}

static int l_refresh(lua_State *L)
{
    checkscreen(L);
    refresh();
    return 0;
}

static attr_t parse_attr(lua_State *L, int idx)
{
    const char *s = luaL_optstring(L, idx, "");
    attr_t a = A_NORMAL;
    char w[16];
    while (*s) {
        size_t n = strcspn(s, " ");
        if (n > 0 && n < sizeof w) {
            memcpy(w, s, n);
            w[n] = '\0';
            if (strcmp(w, "bold") == 0) a |= A_BOLD;
            else if (strcmp(w, "reverse") == 0) a |= A_REVERSE;
            else if (strcmp(w, "dim") == 0) a |= A_DIM;
            else if (strcmp(w, "underline") == 0) a |= A_UNDERLINE;
            else if (w[0] == 'c' && w[1] >= '1' && w[1] <= '7' && !w[2]) {
                if (has_colors()) a |= COLOR_PAIR(w[1] - '0');
            } else luaL_error(L, "s:put: unknown attribute '%s'", w);
        } else if (n > 0) luaL_error(L, "s:put: unknown attribute");
        s += n;
        while (*s == ' ') s++;
    }
    return a;
}

static int l_put(lua_State *L)
{
    checkscreen(L);
    int y = (int)luaL_checkinteger(L, 2), x = (int)luaL_checkinteger(L, 3);
    size_t len;
    const char *text = luaL_checklstring(L, 4, &len);
    attr_t a = parse_attr(L, 5);
    if (y < 0 || y >= LINES || x >= COLS) return 0;
    if (x < 0) {
        if ((size_t)-x >= len) return 0;
        text += -x;
        len -= (size_t)-x;
        x = 0;
    }
    int room = COLS - x;
    /* The bottom-right cell would scroll a full screen: leave it. */
    if (y == LINES - 1) room--;
    if (room <= 0) return 0;
    attron(a);
    mvaddnstr(y, x, text, (int)len < room ? (int)len : room);
    attroff(a);
    return 0;
}

static const struct { int code; const char *name; } keynames[] = {
    { KEY_UP, "up" }, { KEY_DOWN, "down" }, { KEY_LEFT, "left" }, { KEY_RIGHT, "right" },
    { KEY_ENTER, "enter" }, { KEY_BACKSPACE, "backspace" }, { KEY_DC, "delete" },
    { KEY_HOME, "home" }, { KEY_END, "end" }, { KEY_PPAGE, "pgup" }, { KEY_NPAGE, "pgdn" },
    { KEY_RESIZE, "resize" }, { '\r', "enter" }, { '\n', "enter" }, { '\t', "tab" },
    { 27, "esc" }, { 127, "backspace" }, { 8, "backspace" }, { 3, "ctrl-c" }, { 0, NULL } };

static int l_key(lua_State *L)
{
    checkscreen(L);
    int ms = (int)luaL_optinteger(L, 2, -1);
    timeout(ms < 0 ? -1 : ms);
    int c = getch();
    if (c == ERR) return 0;
    for (int i = 0; keynames[i].name; i++)
        if (keynames[i].code == c) {
            lua_pushstring(L, keynames[i].name);
            return 1;
        }
    if (c >= 32 && c < 127) {
        char s[2] = { (char)c, 0 };
        lua_pushstring(L, s);
        return 1;
    }
    lua_pushfstring(L, "key%d", c);
    return 1;
}

/* ---- the watcher (io/watch.h) ---- */

/* The escape sequences that put the spinner at (y, x) and come back
 * (terminfo sc, cup, rc); empty when the terminal has none. */
static void prepare_mark(char pre[64], char post[16], int y, int x)
{
    pre[0] = post[0] = '\0';
    const char *sc = tigetstr("sc"), *rc = tigetstr("rc"), *cup = tigetstr("cup");
    if (!sc || sc == (char *)-1 || !rc || rc == (char *)-1 || !cup || cup == (char *)-1) return;
    if (y < 0 || x < 0 || y >= LINES || x >= COLS) return;
    const char *to = tiparm(cup, y, x);
    size_t nsc = strlen(sc), nto = to ? strlen(to) : 0, nrc = strlen(rc);
    if (!to || nsc + nto >= 64 || nrc >= 16) return;
    memcpy(pre, sc, nsc);
    memcpy(pre + nsc, to, nto + 1);
    memcpy(post, rc, nrc + 1);
}

static int l_busy(lua_State *L)
{
    checkscreen(L);
    int y = (int)luaL_checkinteger(L, 2), x = (int)luaL_checkinteger(L, 3);
    luaL_checktype(L, 4, LUA_TFUNCTION);
    refresh();
    char pre[64], post[16];
    prepare_mark(pre, post, y, x);
    tt_watch *w;
    tt_err err;
    if (tt_watch_start(&w, pre, post, &err)) return luaL_error(L, "s:busy: %s", err.msg);
    fflush(stderr);
    int saved = dup(STDERR_FILENO), null = open("/dev/null", O_WRONLY);
    if (saved >= 0 && null >= 0) dup2(null, STDERR_FILENO);
    if (null >= 0) close(null);
    int nargs = lua_gettop(L) - 4;
    int status = lua_pcall(L, nargs, LUA_MULTRET, 0);
    int fired = tt_watch_stop(w);
    fflush(stderr);
    if (saved >= 0) { dup2(saved, STDERR_FILENO); close(saved); }
    if (y >= 0 && y < LINES) wredrawln(stdscr, y, 1);
    int nres = lua_gettop(L) - 3;
    lua_pushboolean(L, fired);
    lua_pushboolean(L, status == LUA_OK);
    lua_rotate(L, 4, 2);
    return nres + 2;
}

/* curses.winsize() -> rows, cols of the terminal on stdout, or nil off
 * one: the width the REPL wraps its tables to. */
static int l_winsize(lua_State *L)
{
    unsigned short r, c;
    tt_watch_winsize(&r, &c);
    if (r == 0 || c == 0) { luaL_pushfail(L); return 1; }
    lua_pushinteger(L, r);
    lua_pushinteger(L, c);
    return 2;
}

int luaopen_ttail_curses(lua_State *L)
{
    static const luaL_Reg meta[] = {
        { "__gc", l_close }, { "__close", l_close }, { "__tostring", l_tostring }, { NULL, NULL } };
    static const luaL_Reg methods[] = {
        { "size", l_size }, { "erase", l_erase }, { "refresh", l_refresh }, { "put", l_put },
        { "key", l_key }, { "busy", l_busy }, { "close", l_close }, { NULL, NULL } };
    tt_l_newclass(L, TT_SCREEN_MT, meta, methods);
    lua_pop(L, 1);
    static const luaL_Reg fns[] = { { "isatty", l_isatty }, { "open", l_open }, { "winsize", l_winsize },
        { NULL, NULL } };
    luaL_newlib(L, fns);
    return 1;
}
