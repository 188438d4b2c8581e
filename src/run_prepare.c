/*
 * run_prepare.c: the model's set-up (fl_model_prepare) in the background
 * of a run, while the reading thread opens the output and reads the first
 * features (feature_batch.c holds them until the model is ready). The
 * set-up touches nothing of GDAL and nothing the reading thread changes:
 * only the model, which nobody reads until fl_run_await_model.
 */
#include "fl_parallel.h"
#include "fl_run_internal.h"

#include <cpl_error.h>

static void prepare(void *ctx, size_t i, int thread)
{
    (void)i;
    (void)thread;
    run *r = ctx;
    r->prepare_status = fl_model_prepare(r->model, r->n_threads, &r->prepare_error);
}

int fl_run_prepare_start(run *r)
{
    r->prepare_status = FL_OK;
    r->prepare_pending = 1;
    /* one thread asked for (GDAL_NUM_THREADS=1): here and now, as the
     * rest of the run */
    if (fl_parallel_threads(r->n_threads) > 1)
        r->prepare_task = fl_parallel_start(1, 1, prepare, r);
    if (!r->prepare_task) {
        prepare(r, 0, 0);
        return fl_run_await_model(r);
    }
    return 1;
}

/* Waits for the set-up; its status. */
static fl_status finish(run *r)
{
    fl_parallel_finish(r->prepare_task);
    r->prepare_task = NULL;
    r->prepare_pending = 0;
    return r->prepare_status;
}

int fl_run_await_model(run *r)
{
    if (!r->prepare_pending)
        return 1;
    if (finish(r) != FL_OK) {
        CPLError(CE_Failure, CPLE_AppDefined, "%s", r->prepare_error.message);
        return 0;
    }
    return fl_run_model_ready(r);
}

void fl_run_prepare_stop(run *r)
{
    if (r->prepare_pending)
        (void)finish(r); /* the run failed already: its status adds nothing */
}
