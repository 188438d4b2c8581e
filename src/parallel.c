/*
 * parallel.c: a parallel loop over independent work items on POSIX
 * threads. Items are handed out one at a time from a shared counter, so
 * uneven items (tiles near and far from the route) balance themselves.
 */
#include "fl_flow.h"

#include <pthread.h>
#include <stdatomic.h>
#include <unistd.h>

typedef struct loop {
    void (*fn)(void *ctx, size_t i);
    void *ctx;
    size_t n;
    atomic_size_t next;
} loop;

static void *worker(void *arg)
{
    loop *l = arg;
    for (;;) {
        const size_t i = atomic_fetch_add(&l->next, 1);
        if (i >= l->n)
            break;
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

void fl_parallel_for(size_t n, int n_threads, void (*fn)(void *ctx, size_t i),
                     void *ctx)
{
    loop l = {.fn = fn, .ctx = ctx, .n = n};
    atomic_init(&l.next, 0);
    int want = fl_parallel_threads(n_threads);
    if ((size_t)want > n)
        want = (int)n;
    pthread_t th[64];
    int started = 0;
    for (int t = 1; t < want; t++) {
        if (pthread_create(&th[started], NULL, worker, &l) != 0)
            break; /* fewer threads: the others share the work */
        started++;
    }
    worker(&l);
    for (int t = 0; t < started; t++)
        pthread_join(th[t], NULL);
}
