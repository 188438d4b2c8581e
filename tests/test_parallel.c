/*
 * test_parallel.c: the parallel loop (src/parallel.c, compiled in): every
 * item runs once, on a thread of its own number, and a loop started in the
 * background runs while the caller goes on.
 */
#define _POSIX_C_SOURCE 200809L /* nanosleep */

#include "fl_test.h"

#include "fl_parallel.h"

#include <stdatomic.h>
#include <stdlib.h>
#include <time.h>

#define N_ITEMS 20000

typedef struct counts {
    atomic_int runs[N_ITEMS];
    atomic_int max_thread;
    atomic_int go;         /* set by the caller once the start returned */
    atomic_int saw_go;     /* item 0 saw it while it ran */
} counts;

static void count(void *ctx, size_t i, int thread)
{
    counts *c = ctx;
    atomic_fetch_add(&c->runs[i], 1);
    int m = atomic_load(&c->max_thread);
    while (thread > m && !atomic_compare_exchange_weak(&c->max_thread, &m, thread))
        ;
}

/* Item 0 waits (at most 10 s) for the caller's signal: it only comes when
 * fl_parallel_start returned before the loop's end. */
static void wait_for_caller(void *ctx, size_t i, int thread)
{
    counts *c = ctx;
    if (i == 0) {
        const struct timespec pause = {0, 1000000};
        for (int k = 0; k < 10000 && !atomic_load(&c->go); k++)
            nanosleep(&pause, NULL);
        atomic_store(&c->saw_go, atomic_load(&c->go));
    }
    count(ctx, i, thread);
}

static void assert_each_ran_once(counts *c)
{
    for (size_t i = 0; i < N_ITEMS; i++)
        assert_int_equal(atomic_load(&c->runs[i]), 1);
}

static void test_loop_runs_every_item_once(void **state)
{
    (void)state;
    counts *c = calloc(1, sizeof *c);
    assert_non_null(c);
    fl_parallel_for_each_thread(N_ITEMS, 3, count, c);
    assert_each_ran_once(c);
    assert_true(atomic_load(&c->max_thread) <= 2);
    free(c);
}

static void test_background_loop_runs_while_the_caller_goes_on(void **state)
{
    (void)state;
    counts *c = calloc(1, sizeof *c);
    assert_non_null(c);
    fl_parallel_task *t = fl_parallel_start(N_ITEMS, 2, wait_for_caller, c);
    assert_non_null(t);
    atomic_store(&c->go, 1); /* the caller's own work */
    fl_parallel_finish(t);
    assert_int_equal(atomic_load(&c->saw_go), 1);
    assert_each_ran_once(c);
    /* its threads are 1 and 2, the finishing caller 0 */
    assert_true(atomic_load(&c->max_thread) <= 2);
    free(c);
}

static void test_finish_takes_what_is_left(void **state)
{
    (void)state;
    counts *c = calloc(1, sizeof *c);
    assert_non_null(c);
    fl_parallel_task *t = fl_parallel_start(0, 2, count, c); /* nothing to do */
    fl_parallel_finish(t);
    fl_parallel_finish(NULL);
    t = fl_parallel_start(N_ITEMS, 1, count, c);
    fl_parallel_finish(t);
    assert_each_ran_once(c);
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_loop_runs_every_item_once),
        cmocka_unit_test(test_background_loop_runs_while_the_caller_goes_on),
        cmocka_unit_test(test_finish_takes_what_is_left),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
