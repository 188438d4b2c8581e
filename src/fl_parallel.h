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
/* The number of threads n_threads asks for (0: one per online core), at
 * most 64. */
int fl_parallel_threads(int n_threads);

#endif /* FL_PARALLEL_H */
