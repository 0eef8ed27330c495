/* The terminal watcher of watch.h: a thread over poll(2), the window size
 * from TIOCGWINSZ, and a pipe the caller writes to stop it. */
#include <errno.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>
#include "watch.h"

struct tt_watch {
    int pipe[2];            /* the caller writes to stop the watcher */
    int fired;              /* set by the watcher: it raised the interrupt */
    int started;
    pthread_t th;
    unsigned short rows, cols;
    char pre[64], post[16]; /* move to the mark and back */
};

void tt_watch_winsize(unsigned short *rows, unsigned short *cols)
{
    struct winsize ws;
    *rows = *cols = 0;
    if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0) { *rows = ws.ws_row; *cols = ws.ws_col; }
}

static void put_all(const char *s, size_t n)
{
    while (n > 0) {
        ssize_t w = write(STDOUT_FILENO, s, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return;
        s += w;
        n -= (size_t)w;
    }
}

static void *watcher(void *arg)
{
    tt_watch *w = arg;
    static const char frames[] = "|/-\\";
    for (int tick = 0;; tick++) {
        struct pollfd p[2] = { { STDIN_FILENO, POLLIN, 0 }, { w->pipe[0], POLLIN, 0 } };
        int n = poll(p, 2, 120);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 || (p[1].revents & (POLLIN | POLLHUP))) return NULL;
        unsigned short r, c;
        tt_watch_winsize(&r, &c);
        if ((p[0].revents & (POLLIN | POLLHUP | POLLERR)) || r != w->rows || c != w->cols) {
            w->fired = 1;
            tt_interrupt_raise();
            /* Wait for the caller to stop us; nothing more to draw. */
            struct pollfd q = { w->pipe[0], POLLIN, 0 };
            while (poll(&q, 1, -1) < 0 && errno == EINTR) {}
            return NULL;
        }
        if (w->pre[0]) {
            char buf[96];
            int len = snprintf(buf, sizeof buf, "%s%c%s", w->pre, frames[tick % 4], w->post);
            if (len > 0 && (size_t)len < sizeof buf) put_all(buf, (size_t)len);
        }
    }
}

int tt_watch_start(tt_watch **out, const char *pre, const char *post, tt_err *err)
{
    *out = NULL;
    tt_watch *w = calloc(1, sizeof *w);
    if (!w) return TT_ERR(err, TT_ENOMEM, "out of memory");
    if (strlen(pre) < sizeof w->pre && strlen(post) < sizeof w->post) {
        memcpy(w->pre, pre, strlen(pre) + 1);
        memcpy(w->post, post, strlen(post) + 1);
    }
    tt_watch_winsize(&w->rows, &w->cols);
    if (pipe(w->pipe) != 0) {
        int e = errno;
        free(w);
        return TT_ERR(err, TT_EIO, "%s", strerror(e));
    }
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    w->started = pthread_create(&w->th, NULL, watcher, w) == 0;
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    *out = w;
    return TT_OK;
}

int tt_watch_stop(tt_watch *w)
{
    if (!w) return 0;
    if (w->started) {
        ssize_t rc;
        do rc = write(w->pipe[1], "x", 1); while (rc < 0 && errno == EINTR);
        pthread_join(w->th, NULL);
    }
    close(w->pipe[0]);
    close(w->pipe[1]);
    int fired = w->fired;
    if (fired) tt_interrupt_clear();
    free(w);
    return fired;
}
