/*
 * fl_parallel.h: a parallel loop on POSIX threads (parallel.c). Not
 * installed.
 */
#ifndef FL_PARALLEL_H
#define FL_PARALLEL_H

#include <stddef.h>

/* Runs fn(ctx, i) for every i in [0, n) on up to n_threads threads (0: one
 * per online core), the calling thread included; when a thread cannot
 * start, the others do its share. */
void fl_parallel_for(size_t n, int n_threads,
                     void (*fn)(void *ctx, size_t i), void *ctx);
/* The same, fn also told which thread runs it: 0 <= thread <
 * fl_parallel_threads(n_threads), one thread per value (for scratch space
 * of its own). */
void fl_parallel_for_each_thread(size_t n, int n_threads,
                                 void (*fn)(void *ctx, size_t i, int thread),
                                 void *ctx);
/* A loop started in the background (fl_parallel_start), finished by
 * fl_parallel_finish. */
typedef struct fl_parallel_task fl_parallel_task;
/* Starts fn(ctx, i, thread) for every i in [0, n) on up to
 * fl_parallel_threads(n_threads) threads of its own (thread 1, 2, ...) and
 * returns at once; fn must not touch what the caller changes meanwhile.
 * The caller owns the task and passes it to fl_parallel_finish; NULL when
 * out of memory (nothing started: the caller runs the loop itself). */
fl_parallel_task *fl_parallel_start(size_t n, int n_threads,
                                    void (*fn)(void *ctx, size_t i, int thread),
                                    void *ctx);
/* Runs what is left of t's items on the calling thread (thread 0), waits
 * for its threads and frees t. Accepts NULL. */
void fl_parallel_finish(fl_parallel_task *t);
/* The number of threads n_threads asks for (0: one per online core), at
 * most 64. */
int fl_parallel_threads(int n_threads);

#endif /* FL_PARALLEL_H */
