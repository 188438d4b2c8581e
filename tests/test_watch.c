/*
 * test_watch.c: a flow model's set-up watched from another thread
 * (fl_model_prepare_watched): its fraction only grows and ends near 1, a
 * cancel stops it with FL_ERR_CANCELLED and leaves the model unprepared,
 * also in the corridor's correction, its last part, and a model prepared
 * after a cancelled set-up maps as a fresh one.
 */
#include "fl_test.h"

#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <string.h>

/* An L-shaped route of 1.2 km (W0 8, W1 40): a set-up of some tenths of a
 * second, with close legs kept. */
static fl_model *route_model(void)
{
    fl_error err;
    fl_model *m = fl_model_new(-1000.0, -1000.0, 1000.0, 1000.0, &err);
    assert_non_null(m);
    const double x[3] = {-600.0, 0.0, 0.0}, y[3] = {0.0, 0.0, 600.0};
    assert_int_equal(fl_model_add_polyline(m, FL_FOCUS_ROUTE, x, sizeof x[0], y,
                                           sizeof y[0], 3, 8.0, 40.0, 40.0, NULL, &err),
                     FL_OK);
    assert_int_equal(fl_model_set_blend(m, FL_BLEND_FLOW, &err), FL_OK);
    assert_int_equal(fl_model_set_separate_legs(m, FL_LEGS_KEEP, &err), FL_OK);
    return m;
}

typedef struct setup {
    fl_model *model;
    fl_watch *watch;
    fl_status status;
    fl_error err;
    atomic_int done;
} setup;

static void *prepare(void *arg)
{
    setup *s = arg;
    s->status = fl_model_prepare_watched(s->model, 2, s->watch, &s->err);
    atomic_store(&s->done, 1);
    return NULL;
}

static void start(setup *s, pthread_t *thread)
{
    s->model = route_model();
    s->watch = fl_watch_new();
    assert_non_null(s->watch);
    atomic_init(&s->done, 0);
    assert_int_equal(pthread_create(thread, NULL, prepare, s), 0);
}

static void test_the_fraction_only_grows_and_ends_near_one(void **state)
{
    (void)state;
    setup s;
    pthread_t thread;
    start(&s, &thread);
    double last = 0.0;
    long seen = 0, distinct = 0;
    while (!atomic_load(&s.done)) {
        const double f = fl_watch_fraction(s.watch);
        assert_true(f >= last && f <= 1.0);
        distinct += f > last;
        last = f;
        seen++;
        sched_yield();
    }
    assert_int_equal(pthread_join(thread, NULL), 0);
    assert_int_equal(s.status, FL_OK);
    /* the stages were seen moving, and the last one (the repair) ends at 1 */
    assert_true(seen > 0);
    assert_true(distinct >= 5);
    assert_true(fl_watch_fraction(s.watch) >= 0.97);
    assert_true(fl_watch_fraction(s.watch) <= 1.0);
    fl_watch_free(s.watch);
    fl_model_free(s.model);
}

static void test_a_cancel_stops_the_set_up_and_leaves_the_model_unprepared(void **state)
{
    (void)state;
    setup s;
    pthread_t thread;
    start(&s, &thread);
    /* once the nodes' flow (from 0.40 of the set-up on) has started */
    while (!atomic_load(&s.done) && fl_watch_fraction(s.watch) < 0.45)
        sched_yield();
    fl_watch_cancel(s.watch);
    const double at = fl_watch_fraction(s.watch);
    assert_int_equal(pthread_join(thread, NULL), 0);
    assert_int_equal(s.status, FL_ERR_CANCELLED);
    assert_int_equal(s.err.status, FL_ERR_CANCELLED);
    assert_non_null(strstr(s.err.message, "cancelled"));
    assert_string_equal(fl_status_string(FL_ERR_CANCELLED), "cancelled");
    /* stopped within the tiles in flight: the fraction hardly moved on */
    assert_true(fl_watch_fraction(s.watch) < at + 0.1);
    /* unprepared: a flow model does not warp */
    double x = 10.0, y = 10.0;
    fl_error err;
    assert_int_not_equal(fl_warp_xy(s.model, &x, sizeof x, &y, sizeof y, 1, NULL, &err), FL_OK);
    /* prepared again, it maps as a model prepared at once */
    assert_int_equal(fl_model_prepare(s.model, 2, &err), FL_OK);
    fl_model *fresh = route_model();
    assert_int_equal(fl_model_prepare(fresh, 2, &err), FL_OK);
    for (int k = 0; k < 200; k++) {
        double ax = -500.0 + 5.0 * k, ay = 7.0 + 0.5 * k, bx = ax, by = ay;
        assert_int_equal(fl_warp_xy(s.model, &ax, sizeof ax, &ay, sizeof ay, 1, NULL, &err), FL_OK);
        assert_int_equal(fl_warp_xy(fresh, &bx, sizeof bx, &by, sizeof by, 1, NULL, &err), FL_OK);
        assert_true(ax == bx && ay == by);
    }
    fl_model_free(fresh);
    fl_watch_free(s.watch);
    fl_model_free(s.model);
}

/* The corridor's correction (flow_correct.c) takes the last 7 % of the
 * set-up, after the route's flow and its repair (0.93): a cancel while it
 * warps the old symbol's edge stops it there too. */
static void test_a_cancel_in_the_corridors_correction_stops_it(void **state)
{
    (void)state;
    setup s;
    pthread_t thread;
    start(&s, &thread);
    double f = 0.0;
    while (!atomic_load(&s.done) && !((f = fl_watch_fraction(s.watch)) > 0.9301 && f < 0.99))
        sched_yield();
    /* the correction's progress was seen, before its guard's last rounds */
    assert_true(f > 0.9301 && f < 0.99);
    fl_watch_cancel(s.watch);
    assert_int_equal(pthread_join(thread, NULL), 0);
    assert_int_equal(s.status, FL_ERR_CANCELLED);
    assert_non_null(strstr(s.err.message, "corridor's correction"));
    assert_true(fl_watch_fraction(s.watch) < 0.995);
    double x = 10.0, y = 10.0;
    fl_error err;
    assert_int_not_equal(fl_warp_xy(s.model, &x, sizeof x, &y, sizeof y, 1, NULL, &err), FL_OK);
    fl_watch_free(s.watch);
    fl_model_free(s.model);
}

static void test_a_watch_cancelled_before_stops_at_once(void **state)
{
    (void)state;
    fl_model *m = route_model();
    fl_watch *w = fl_watch_new();
    assert_non_null(w);
    fl_watch_cancel(w);
    fl_error err;
    assert_int_equal(fl_model_prepare_watched(m, 1, w, &err), FL_ERR_CANCELLED);
    assert_true(fl_watch_fraction(w) <= 0.01);
    fl_watch_free(w);
    /* a watch of nothing: NULL is accepted everywhere */
    fl_watch_cancel(NULL);
    assert_true(fl_watch_fraction(NULL) == 0.0);
    fl_watch_free(NULL);
    assert_int_equal(fl_model_prepare_watched(m, 1, NULL, &err), FL_OK);
    fl_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_fraction_only_grows_and_ends_near_one),
        cmocka_unit_test(test_a_cancel_stops_the_set_up_and_leaves_the_model_unprepared),
        cmocka_unit_test(test_a_cancel_in_the_corridors_correction_stops_it),
        cmocka_unit_test(test_a_watch_cancelled_before_stops_at_once),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
