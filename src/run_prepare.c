/*
 * run_prepare.c: the flow model's set-up (fl_model_prepare_watched) in the
 * background of a run, while the reading thread opens the output and reads
 * the first features (feature_batch.c holds them until the model is
 * ready). The set-up touches nothing of GDAL and nothing the reading thread
 * changes: only the model, which nobody reads until fl_run_await_model.
 * Its progress is the first FL_SETUP_SHARE of the run's, reported on the
 * reading thread (the caller's progress callback is called there only),
 * and a callback that says stop cancels it.
 */
#include "fl_parallel.h"
#include "fl_run_internal.h"

#include <cpl_error.h>
#include <cpl_multiproc.h>

/* How often a waiting reading thread looks at the set-up, and at least
 * how often it then calls the progress callback, moved or not, so that a
 * stop is seen (seconds). */
#define FL_SETUP_POLL 0.01
#define FL_SETUP_REPORT 1.0

static void prepare(void *ctx, size_t i, int thread)
{
    (void)i;
    (void)thread;
    run *r = ctx;
    r->prepare_status =
        fl_model_prepare_watched(r->model, r->n_threads, r->watch, &r->prepare_error);
    atomic_store(&r->prepare_done, 1);
}

/* Waits for the set-up; its status. */
static fl_status finish(run *r)
{
    fl_parallel_finish(r->prepare_task);
    r->prepare_task = NULL;
    r->prepare_pending = 0;
    fl_watch_free(r->watch);
    r->watch = NULL;
    return r->prepare_status;
}

int fl_run_prepare_start(run *r)
{
    r->prepare_status = FL_OK;
    atomic_init(&r->prepare_done, 0);
    if (fl_model_get_blend(r->model) != FL_BLEND_FLOW) {
        /* nothing to set up (the paper's blend): here and now */
        r->prepare_status = fl_model_prepare(r->model, r->n_threads, &r->prepare_error);
        r->prepare_pending = 1;
        return fl_run_await_model(r);
    }
    r->watch = fl_watch_new();
    r->prepare_pending = 1;
    if (r->watch)
        r->prepare_task = fl_parallel_start(1, 1, prepare, r);
    if (!r->prepare_task) /* no memory for a task: here and now */
        prepare(r, 0, 0);
    /* one thread asked for (GDAL_NUM_THREADS=1): nothing is read meanwhile */
    if (fl_parallel_threads(r->n_threads) == 1)
        return fl_run_await_model(r);
    return 1;
}

int fl_run_await_model(run *r)
{
    if (!r->prepare_pending)
        return 1;
    /* the set-up's progress while it runs (fl_run_progress says only what
     * moved, and once a while what did not); a stop cancels it */
    double since = 0.0;
    while (r->prepare_task && !atomic_load(&r->prepare_done)) {
        r->report_again = since >= FL_SETUP_REPORT;
        if (r->report_again)
            since = 0.0;
        if (!fl_run_progress(r, 0.0)) {
            fl_run_prepare_stop(r);
            return 0; /* said why: interrupted */
        }
        CPLSleep(FL_SETUP_POLL);
        since += FL_SETUP_POLL;
    }
    r->report_again = 0;
    if (finish(r) != FL_OK) {
        CPLError(CE_Failure, CPLE_AppDefined, "%s", r->prepare_error.message);
        return 0;
    }
    /* the set-up done: its share in full */
    if (r->setup_share > 0.0 && !fl_run_progress_at(r, r->setup_share))
        return 0;
    return fl_run_model_ready(r);
}

void fl_run_prepare_stop(run *r)
{
    if (!r->prepare_pending)
        return;
    fl_watch_cancel(r->watch); /* the run failed already: its end adds nothing */
    (void)finish(r);
}
