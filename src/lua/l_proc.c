/* Process mechanism for ttail.study (lua/ttail/study.lua): fork, pipes,
 * poll, waitpid, and the append-only result file (one write() per row, then
 * fsync). The study's policy -- which point goes to which worker, resume,
 * sorting -- is Lua; this file only wraps the POSIX calls, so the engine
 * never sees processes. The table of these functions is handed to the
 * study module's attach() and is not a field of ttail. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <lua.h>
#include <lauxlib.h>
#include "lbind.h"
#include "lutil.h"

#define STUDY_MT "ttail.study"

/* nil, "what: strerror" and 2 results: the Lua side names the function. */
static int fail_errno(lua_State *L, const char *what)
{
    int e = errno;
    lua_pushnil(L);
    lua_pushfstring(L, "%s: %s", what, strerror(e));
    return 2;
}

static int checkfd(lua_State *L, int idx)
{
    lua_Integer fd = luaL_checkinteger(L, idx);
    luaL_argcheck(L, fd >= 0 && fd <= INT_MAX, idx, "not a file descriptor");
    return (int)fd;
}

/* fork() -> pid (0 in the child). Buffered output is flushed first so that
 * it is not written twice. */
static int p_fork(lua_State *L)
{
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) return fail_errno(L, "fork");
    lua_pushinteger(L, pid);
    return 1;
}

/* pipe() -> read fd, write fd; both close on exec. */
static int p_pipe(lua_State *L)
{
    int fd[2];
    if (pipe(fd) != 0) return fail_errno(L, "pipe");
    fcntl(fd[0], F_SETFD, FD_CLOEXEC);
    fcntl(fd[1], F_SETFD, FD_CLOEXEC);
    lua_pushinteger(L, fd[0]);
    lua_pushinteger(L, fd[1]);
    return 2;
}

static int p_close(lua_State *L)
{
    int rc = close(checkfd(L, 1));
    lua_pushboolean(L, rc == 0);
    return 1;
}

/* write(fd, s) -> true: all of s, retried over short writes and EINTR.
 * SIGPIPE is ignored for the call, so a dead reader gives nil, message
 * rather than killing the writer. A row of the result file is one call. */
static int p_write(lua_State *L)
{
    int fd = checkfd(L, 1);
    size_t n;
    const char *s = luaL_checklstring(L, 2, &n);
    void (*old)(int) = signal(SIGPIPE, SIG_IGN);
    while (n > 0) {
        ssize_t w = write(fd, s, n);
        if (w < 0 && errno == EINTR) continue;
        if (w < 0) {
            int e = errno;
            signal(SIGPIPE, old);
            errno = e;
            return fail_errno(L, "write");
        }
        s += w;
        n -= (size_t)w;
    }
    signal(SIGPIPE, old);
    lua_pushboolean(L, 1);
    return 1;
}

/* read(fd) -> up to 64 KiB (blocking until some data), nil at end of file. */
static int p_read(lua_State *L)
{
    int fd = checkfd(L, 1);
    char buf[65536];
    ssize_t r;
    do r = read(fd, buf, sizeof buf); while (r < 0 && errno == EINTR && !tt_interrupt_pending());
    if (r < 0) return fail_errno(L, "read");
    if (r == 0) { lua_pushnil(L); return 1; }
    lua_pushlstring(L, buf, (size_t)r);
    return 1;
}

/* poll({fd, ...}, timeout_ms) -> list of the fds that can be read or were
 * closed at the other end; an empty list on timeout or a signal (Ctrl-C
 * then raises through the interrupt hook when Lua resumes). */
static int p_poll(lua_State *L)
{
    luaL_checktype(L, 1, LUA_TTABLE);
    int timeout = (int)luaL_checkinteger(L, 2);
    lua_Integer n = luaL_len(L, 1);
    luaL_argcheck(L, n >= 0 && n <= 4096, 1, "too many descriptors");
    struct pollfd *p = lua_newuserdatauv(L, (size_t)(n ? n : 1) * sizeof *p, 0);
    for (lua_Integer i = 0; i < n; i++) {
        lua_geti(L, 1, i + 1);
        p[i].fd = (int)luaL_checkinteger(L, -1);
        p[i].events = POLLIN;
        p[i].revents = 0;
        lua_pop(L, 1);
    }
    int rc = poll(p, (nfds_t)n, timeout);
    if (rc < 0 && errno != EINTR) return fail_errno(L, "poll");
    lua_newtable(L);
    int k = 0;
    for (lua_Integer i = 0; rc > 0 && i < n; i++) {
        if (!(p[i].revents & (POLLIN | POLLHUP | POLLERR | POLLNVAL))) continue;
        lua_pushinteger(L, p[i].fd);
        lua_rawseti(L, -2, ++k);
    }
    return 1;
}

/* waitpid(pid [, nohang]) -> pid, "exit" | "signal", code; nil when nohang
 * and the child has not ended. */
static int p_waitpid(lua_State *L)
{
    pid_t pid = (pid_t)luaL_checkinteger(L, 1);
    int status, r;
    do r = waitpid(pid, &status, lua_toboolean(L, 2) ? WNOHANG : 0); while (r < 0 && errno == EINTR);
    if (r < 0) return fail_errno(L, "waitpid");
    if (r == 0) { lua_pushnil(L); return 1; }
    lua_pushinteger(L, r);
    if (WIFSIGNALED(status)) {
        lua_pushstring(L, "signal");
        lua_pushinteger(L, WTERMSIG(status));
    } else {
        lua_pushstring(L, "exit");
        lua_pushinteger(L, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    }
    return 3;
}

/* kill(pid): SIGTERM, to stop the workers of an interrupted run. */
static int p_kill(lua_State *L)
{
    pid_t pid = (pid_t)luaL_checkinteger(L, 1);
    lua_pushboolean(L, pid > 0 && kill(pid, SIGTERM) == 0);
    return 1;
}

/* _exit(code): a worker ends without running the parent's atexit handlers
 * or closing its Lua state (the parent's files and pipes are shared). */
static int p_exit(lua_State *L)
{
    int code = (int)luaL_optinteger(L, 1, 0);
    fflush(NULL);
    _exit(code);
    return 0;
}

static int p_ncpu(lua_State *L)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    lua_pushinteger(L, n > 0 ? n : 1);
    return 1;
}

/* The engine's OpenMP threads in this process (a worker sets 1). */
static int p_threads(lua_State *L)
{
    int n = (int)luaL_checkinteger(L, 1);
    luaL_argcheck(L, n >= 1, 1, "at least one thread");
#ifdef _OPENMP
    omp_set_num_threads(n);
#endif
    return 0;
}

/* open_append(path) -> fd: the result file, created if needed, every write
 * at its end. */
static int p_open_append(lua_State *L)
{
    const char *path = luaL_checkstring(L, 1);
    int fd = open(path, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) return fail_errno(L, path);
    lua_pushinteger(L, fd);
    return 1;
}

static int p_fsync(lua_State *L)
{
    if (fsync(checkfd(L, 1)) != 0) return fail_errno(L, "fsync");
    lua_pushboolean(L, 1);
    return 1;
}

/* fsync of a directory, so that a rename or a new file in it is durable. */
static int p_syncdir(lua_State *L)
{
    const char *path = luaL_checkstring(L, 1);
    int fd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return fail_errno(L, path);
    int rc = fsync(fd);
    close(fd);
    if (rc != 0 && errno != EINVAL) return fail_errno(L, path);
    lua_pushboolean(L, 1);
    return 1;
}

/* truncate(path, size): drops a torn last line before appending. */
static int p_truncate(lua_State *L)
{
    const char *path = luaL_checkstring(L, 1);
    lua_Integer size = luaL_checkinteger(L, 2);
    luaL_argcheck(L, size >= 0, 2, "negative size");
    if (truncate(path, (off_t)size) != 0) return fail_errno(L, path);
    lua_pushboolean(L, 1);
    return 1;
}

/* dir(path) -> sorted list of the names in it (no . and ..). */
static int p_dir(lua_State *L)
{
    const char *path = luaL_checkstring(L, 1);
    DIR *d = opendir(path);
    if (!d) return fail_errno(L, path);
    lua_newtable(L);
    int k = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
        lua_pushstring(L, e->d_name);
        lua_rawseti(L, -2, ++k);
    }
    closedir(d);
    lua_getglobal(L, "table");
    lua_getfield(L, -1, "sort");
    lua_pushvalue(L, -3);
    lua_call(L, 1, 0);
    lua_pop(L, 1);
    return 1;
}

/* mkdir(path) -> true, also when it exists as a directory. */
static int p_mkdir(lua_State *L)
{
    const char *path = luaL_checkstring(L, 1);
    struct stat st;
    if (mkdir(path, 0777) != 0 && !(errno == EEXIST && stat(path, &st) == 0 && S_ISDIR(st.st_mode)))
        return fail_errno(L, path);
    lua_pushboolean(L, 1);
    return 1;
}

static int p_realpath(lua_State *L)
{
    char *r = realpath(luaL_checkstring(L, 1), NULL);
    if (!r) return fail_errno(L, lua_tostring(L, 1));
    lua_pushstring(L, r);
    free(r);
    return 1;
}

static int p_getcwd(lua_State *L)
{
    char buf[PATH_MAX];
    if (!getcwd(buf, sizeof buf)) return fail_errno(L, "getcwd");
    lua_pushstring(L, buf);
    return 1;
}

void tt_l_proc_open(lua_State *L, int mod)
{
    static const luaL_Reg fns[] = {
        { "fork", p_fork }, { "pipe", p_pipe }, { "close", p_close }, { "write", p_write },
        { "read", p_read }, { "poll", p_poll }, { "waitpid", p_waitpid }, { "kill", p_kill },
        { "exit", p_exit }, { "ncpu", p_ncpu }, { "threads", p_threads },
        { "open_append", p_open_append }, { "fsync", p_fsync },
        { "syncdir", p_syncdir }, { "truncate", p_truncate }, { "dir", p_dir },
        { "mkdir", p_mkdir }, { "realpath", p_realpath }, { "getcwd", p_getcwd }, { NULL, NULL } };
    /* lua/ttail/study.lua: attach(mod, proc, study metatable, model metatable) */
    tt_l_require(L, "ttail.study");
    lua_getfield(L, -1, "attach");
    lua_pushvalue(L, mod);
    luaL_newlib(L, fns);
    tt_l_newclass(L, STUDY_MT, NULL, NULL);
    luaL_getmetatable(L, TT_MODEL_MT);
    lua_call(L, 4, 0);
    lua_pop(L, 1);
}
