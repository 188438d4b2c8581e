/*
 * test_flow_memo.c: the memo of exact integrations (src/flow_memo.c) gives
 * back exactly what was put for exactly the same coordinates, nothing for
 * any other, never a value of another point when slots are reused, and
 * stays consistent under threads.
 */
#include "fl_test.h"

#include "fl_flow.h"

#include <pthread.h>
#include <stdlib.h>

/* A value that only this point has. */
static void value_of(double x, double y, double *dx, double *dy)
{
    *dx = 0.5 * x - y + 0.125;
    *dy = x * 1e-3 + 7.0 * y;
}

static void test_a_point_put_is_given_back_bit_for_bit(void **state)
{
    (void)state;
    fl_flow_memo *m = fl_flow_memo_new(0);
    assert_non_null(m);
    double dx = 1.0, dy = 1.0;
    assert_int_equal(fl_flow_memo_get(m, 691644.5, 5334169.25, &dx, &dy), 0);
    fl_flow_memo_put(m, 691644.5, 5334169.25, 0.1 + 0.2, -1.0 / 3.0);
    assert_int_equal(fl_flow_memo_get(m, 691644.5, 5334169.25, &dx, &dy), 1);
    assert_true(dx == 0.1 + 0.2);
    assert_true(dy == -1.0 / 3.0);
    /* the next double, the coordinates swapped, and -0.0 against 0.0
     * are other points */
    assert_int_equal(
        fl_flow_memo_get(m, nextafter(691644.5, 1e9), 5334169.25, &dx, &dy), 0);
    assert_int_equal(fl_flow_memo_get(m, 5334169.25, 691644.5, &dx, &dy), 0);
    fl_flow_memo_put(m, 0.0, 2.0, 3.0, 4.0);
    assert_int_equal(fl_flow_memo_get(m, -0.0, 2.0, &dx, &dy), 0);
    assert_int_equal(fl_flow_memo_get(m, 0.0, 2.0, &dx, &dy), 1);
    assert_true(dx == 3.0 && dy == 4.0);
    /* a point put again keeps the newer value */
    fl_flow_memo_put(m, 0.0, 2.0, 5.0, 6.0);
    assert_int_equal(fl_flow_memo_get(m, 0.0, 2.0, &dx, &dy), 1);
    assert_true(dx == 5.0 && dy == 6.0);
    fl_flow_memo_free(m);
    fl_flow_memo_free(NULL);
}

static void test_reused_slots_never_give_another_points_value(void **state)
{
    (void)state;
    /* the smallest memo (4,096 slots) and 25 times as many points */
    fl_flow_memo *m = fl_flow_memo_new(1);
    assert_non_null(m);
    const size_t n = 100000;
    for (size_t i = 0; i < n; i++) {
        const double x = 1000.0 + 0.1 * (double)(i % 317), y = 2000.0 + 0.1 * (double)(i / 317);
        double dx, dy;
        value_of(x, y, &dx, &dy);
        fl_flow_memo_put(m, x, y, dx, dy);
        /* the point just put is there */
        double gx, gy;
        assert_int_equal(fl_flow_memo_get(m, x, y, &gx, &gy), 1);
        assert_true(gx == dx && gy == dy);
    }
    size_t hits = 0;
    for (size_t i = 0; i < n; i++) {
        const double x = 1000.0 + 0.1 * (double)(i % 317), y = 2000.0 + 0.1 * (double)(i / 317);
        double dx, dy, gx, gy;
        value_of(x, y, &dx, &dy);
        if (fl_flow_memo_get(m, x, y, &gx, &gy)) {
            hits++;
            assert_true(gx == dx && gy == dy);
        }
    }
    /* no more points than slots are kept, and most slots hold one */
    assert_true(hits <= 4096);
    assert_true(hits > 2000);
    fl_flow_memo_free(m);
}

#define N_THREADS 4
#define N_KEYS 20000

typedef struct job {
    fl_flow_memo *memo;
    int seed;
    size_t wrong, hits;
} job;

static void *hammer(void *arg)
{
    job *j = arg;
    unsigned r = (unsigned)j->seed;
    for (int k = 0; k < 200000; k++) {
        r = r * 1103515245u + 12345u;
        const size_t i = (r >> 8) % N_KEYS;
        const double x = 1.0 + (double)i * 0.37, y = -5.0 - (double)i * 0.11;
        double dx, dy, gx, gy;
        value_of(x, y, &dx, &dy);
        if (k % 3 == 0) {
            fl_flow_memo_put(j->memo, x, y, dx, dy);
        } else if (fl_flow_memo_get(j->memo, x, y, &gx, &gy)) {
            j->hits++;
            j->wrong += !(gx == dx && gy == dy);
        }
    }
    return NULL;
}

static void test_threads_read_and_write_the_memo_at_once(void **state)
{
    (void)state;
    fl_flow_memo *m = fl_flow_memo_new(1u << 14);
    assert_non_null(m);
    job jobs[N_THREADS];
    pthread_t threads[N_THREADS];
    for (int t = 0; t < N_THREADS; t++) {
        jobs[t] = (job){m, t + 1, 0, 0};
        assert_int_equal(pthread_create(&threads[t], NULL, hammer, &jobs[t]), 0);
    }
    size_t hits = 0;
    for (int t = 0; t < N_THREADS; t++) {
        assert_int_equal(pthread_join(threads[t], NULL), 0);
        assert_int_equal(jobs[t].wrong, 0);
        hits += jobs[t].hits;
    }
    assert_true(hits > 0);
    fl_flow_memo_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_point_put_is_given_back_bit_for_bit),
        cmocka_unit_test(test_reused_slots_never_give_another_points_value),
        cmocka_unit_test(test_threads_read_and_write_the_memo_at_once),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
