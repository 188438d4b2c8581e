/*
 * test_threads.c: one model, warped from several threads at once, gives
 * exactly the single-threaded result (the model is read-only once built).
 */
#include "fl_test.h"

#include <pthread.h>
#include <stdlib.h>

#define N_POINTS 20000
#define N_THREADS 4

typedef struct job {
    const fl_model *model;
    double xy[2 * N_POINTS];
    fl_path path;
    size_t path_n;
} job;

static void fill(double *xy)
{
    for (size_t i = 0; i < N_POINTS; i++) {
        xy[2 * i] = 1.0 + (double)(i % 199) * 5.0;
        xy[2 * i + 1] = 1.0 + (double)(i / 199) * 9.9;
    }
}

static void *run(void *arg)
{
    job *j = arg;
    fill(j->xy);
    fl_warp_xy(j->model, &j->xy[0], 2 * sizeof(double), &j->xy[1], 2 * sizeof(double),
               N_POINTS, NULL, NULL);
    const double x[2] = {0.5, 999.5}, y[2] = {480.0, 520.0};
    fl_path_init(&j->path);
    fl_warp_densify(j->model, x, sizeof x[0], y, sizeof y[0], 2, 0.01, 0, &j->path, NULL,
                    NULL);
    j->path_n = j->path.n;
    return NULL;
}

static void test_concurrent_warps_equal_a_single_warp(void **state)
{
    (void)state;
    fl_error err;
    fl_model *m = fl_model_new(0.0, 0.0, 1000.0, 1000.0, &err);
    const double rx[] = {100.0, 500.0, 520.0, 900.0}, ry[] = {500.0, 500.0, 800.0, 820.0};
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, rx, sizeof rx[0], ry,
                                           sizeof ry[0], 4, 8.0, 40.0, 40.0, NULL, &err),
                     FL_OK);
    assert_int_equal(fl_model_add_focus_point(m, 300.0, 300.0, 10.0, 30.0, &err), FL_OK);

    job *jobs = calloc(N_THREADS + 1, sizeof *jobs);
    assert_non_null(jobs);
    for (int t = 0; t <= N_THREADS; t++)
        jobs[t].model = m;
    run(&jobs[N_THREADS]); /* the single-threaded reference */
    pthread_t threads[N_THREADS];
    for (int t = 0; t < N_THREADS; t++)
        assert_int_equal(pthread_create(&threads[t], NULL, run, &jobs[t]), 0);
    for (int t = 0; t < N_THREADS; t++)
        assert_int_equal(pthread_join(threads[t], NULL), 0);
    const job *ref = &jobs[N_THREADS];
    size_t moved = 0;
    double orig[2 * N_POINTS];
    fill(orig);
    for (size_t i = 0; i < 2 * N_POINTS; i++)
        moved += ref->xy[i] != orig[i];
    assert_true(moved > N_POINTS / 2);
    for (int t = 0; t < N_THREADS; t++) {
        assert_memory_equal(jobs[t].xy, ref->xy, sizeof ref->xy);
        assert_int_equal(jobs[t].path_n, ref->path_n);
        assert_memory_equal(jobs[t].path.x, ref->path.x, ref->path_n * sizeof(double));
        assert_memory_equal(jobs[t].path.y, ref->path.y, ref->path_n * sizeof(double));
    }
    for (int t = 0; t <= N_THREADS; t++)
        fl_path_free(&jobs[t].path);
    free(jobs);
    fl_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_concurrent_warps_equal_a_single_warp),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
