/*
 * stop_signals.c: SIGINT, SIGTERM and SIGHUP stop a run (stop_signals.h).
 */
/* sigwait, pthread_sigmask and pthread_kill are POSIX, not C11 */
#define _POSIX_C_SOURCE 200809L
#include "stop_signals.h"

#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <unistd.h>

struct fl_stop_signals {
    pthread_t thread;
    sigset_t set;      /* the signals taken, and SIGUSR1 to end the thread */
    sigset_t before;   /* the mask before, restored by fl_stop_signals_free */
    atomic_int signal; /* the first signal taken, or 0 */
    atomic_int closing;
    GDALProgressFunc inner;
    void *inner_arg;
};

static void *take_signals(void *arg)
{
    fl_stop_signals *s = arg;
    for (;;) {
        int sig = 0;
        if (sigwait(&s->set, &sig) != 0)
            continue;
        if (sig == SIGUSR1) {
            if (atomic_load(&s->closing))
                return NULL;
            continue; /* not ours */
        }
        int none = 0;
        if (!atomic_compare_exchange_strong(&s->signal, &none, sig))
            _exit(128 + sig); /* the second: at once */
    }
}

fl_stop_signals *fl_stop_signals_new(void)
{
    fl_stop_signals *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    sigemptyset(&s->set);
    sigaddset(&s->set, SIGINT);
    sigaddset(&s->set, SIGTERM);
    sigaddset(&s->set, SIGHUP);
    sigaddset(&s->set, SIGUSR1);
    atomic_init(&s->signal, 0);
    atomic_init(&s->closing, 0);
    if (pthread_sigmask(SIG_BLOCK, &s->set, &s->before) != 0) {
        free(s);
        return NULL;
    }
    if (pthread_create(&s->thread, NULL, take_signals, s) != 0) {
        pthread_sigmask(SIG_SETMASK, &s->before, NULL);
        free(s);
        return NULL;
    }
    return s;
}

void fl_stop_signals_set_progress(fl_stop_signals *s, GDALProgressFunc inner,
                                  void *inner_arg)
{
    s->inner = inner;
    s->inner_arg = inner_arg;
}

int CPL_STDCALL fl_stop_signals_progress(double fraction, const char *message,
                                         void *arg)
{
    fl_stop_signals *s = arg;
    if (s->inner && !s->inner(fraction, message, s->inner_arg))
        return FALSE;
    return atomic_load(&s->signal) == 0;
}

int fl_stop_signals_received(const fl_stop_signals *s)
{
    return s ? atomic_load(&s->signal) : 0;
}

void fl_stop_signals_free(fl_stop_signals *s)
{
    if (!s)
        return;
    atomic_store(&s->closing, 1);
    pthread_kill(s->thread, SIGUSR1);
    pthread_join(s->thread, NULL);
    /* a signal that comes from here on takes its default action */
    pthread_sigmask(SIG_SETMASK, &s->before, NULL);
    free(s);
}
