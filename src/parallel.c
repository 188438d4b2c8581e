/*
 * parallel.c: a parallel loop over independent work items on POSIX
 * threads. Items are handed out one at a time from a shared counter, so
 * uneven items (tiles near and far from the route) balance themselves.
 * A loop either runs to its end before the call returns, or is started in
 * the background and finished later, the caller doing other work (reading
 * and writing) meanwhile and then taking what is left.
 */
#include "fl_parallel.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <unistd.h>

typedef struct loop {
    void (*fn)(void *ctx, size_t i);
    void (*fn_t)(void *ctx, size_t i, int thread);
    void *ctx;
    size_t n;
    atomic_size_t next;
} loop;

typedef struct seat {
    loop *l;
    int thread;
} seat;

static void *worker(void *arg)
{
    const seat *s = arg;
    loop *l = s->l;
    for (;;) {
        const size_t i = atomic_fetch_add(&l->next, 1);
        if (i >= l->n)
            break;
        if (l->fn_t)
            l->fn_t(l->ctx, i, s->thread);
        else
            l->fn(l->ctx, i);
    }
    return NULL;
}

int fl_parallel_threads(int n_threads)
{
    if (n_threads > 0)
        return n_threads > 64 ? 64 : n_threads;
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    return cores < 1 ? 1 : (cores > 64 ? 64 : (int)cores);
}

/* A loop and the threads that run it besides the caller. */
struct fl_parallel_task {
    loop l;
    pthread_t th[64];
    seat seats[64];
    int started;
};

/* Starts `threads` threads on t's loop (at most one per item), numbered
 * 1, 2, ...; fewer when a thread cannot start (the others share its work). */
static void start_threads(fl_parallel_task *t, int threads)
{
    atomic_init(&t->l.next, 0);
    if ((size_t)threads > t->l.n)
        threads = (int)t->l.n;
    t->started = 0;
    for (int k = 0; k < threads; k++) {
        t->seats[t->started] = (seat){&t->l, t->started + 1};
        if (pthread_create(&t->th[t->started], NULL, worker,
                           &t->seats[t->started]) != 0)
            break;
        t->started++;
    }
}

/* The caller takes what is left (as thread 0), then waits for the others. */
static void finish_threads(fl_parallel_task *t)
{
    const seat self = {&t->l, 0};
    worker((void *)&self);
    for (int k = 0; k < t->started; k++)
        pthread_join(t->th[k], NULL);
}

static void run_loop(fl_parallel_task *t, int n_threads)
{
    start_threads(t, fl_parallel_threads(n_threads) - 1);
    finish_threads(t);
}

void fl_parallel_for(size_t n, int n_threads, void (*fn)(void *ctx, size_t i),
                     void *ctx)
{
    fl_parallel_task t = {.l = {.fn = fn, .ctx = ctx, .n = n}};
    run_loop(&t, n_threads);
}

void fl_parallel_for_each_thread(size_t n, int n_threads,
                                 void (*fn)(void *ctx, size_t i, int thread),
                                 void *ctx)
{
    fl_parallel_task t = {.l = {.fn_t = fn, .ctx = ctx, .n = n}};
    run_loop(&t, n_threads);
}

/* A loop running in the background: the same, the caller's share taken
 * later. */
fl_parallel_task *fl_parallel_start(size_t n, int n_threads,
                                    void (*fn)(void *ctx, size_t i, int thread),
                                    void *ctx)
{
    fl_parallel_task *t = malloc(sizeof *t);
    if (!t)
        return NULL;
    t->l = (loop){.fn_t = fn, .ctx = ctx, .n = n};
    start_threads(t, fl_parallel_threads(n_threads));
    return t;
}

void fl_parallel_finish(fl_parallel_task *t)
{
    if (!t)
        return;
    finish_threads(t);
    free(t);
}
