/*
 * watch.c: the progress and cancellation of a model's set-up
 * (fl_model_prepare_watched), shared between the threads that build and
 * any thread that watches. The fraction only grows: a stage that ends
 * early (a loop cancelled, a frame divided again) leaves it where it was.
 */
#include "fl_watch.h"

#include <stdlib.h>

fl_watch *fl_watch_new(void)
{
    fl_watch *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    atomic_init(&w->published, 0);
    atomic_init(&w->cancelled, 0);
    atomic_init(&w->done, 0);
    w->lo = 0.0;
    w->hi = 1.0;
    w->s0 = w->s1 = 0.0;
    w->units = 0;
    return w;
}

void fl_watch_free(fl_watch *w)
{
    free(w);
}

double fl_watch_fraction(const fl_watch *w)
{
    return w ? (double)atomic_load(&((fl_watch *)w)->published) / 1e6 : 0.0;
}

void fl_watch_cancel(fl_watch *w)
{
    if (w)
        atomic_store(&w->cancelled, 1);
}

/* Raises the published fraction to f (never lowers it). */
static void publish(fl_watch *w, double f)
{
    const long want = (long)(f < 0.0 ? 0.0 : (f > 1.0 ? 1e6 : f * 1e6));
    long now = atomic_load(&w->published);
    while (now < want && !atomic_compare_exchange_weak(&w->published, &now, want))
        ;
}

void fl_watch_frame(fl_watch *w, double lo, double hi, double *old_lo,
                    double *old_hi)
{
    if (!w)
        return;
    if (old_lo)
        *old_lo = w->lo;
    if (old_hi)
        *old_hi = w->hi;
    w->lo = lo;
    w->hi = hi;
}

void fl_watch_get_frame(const fl_watch *w, double *lo, double *hi)
{
    *lo = w ? w->lo : 0.0;
    *hi = w ? w->hi : 1.0;
}

void fl_watch_stage(fl_watch *w, double s0, double s1)
{
    if (!w || fl_watch_stopped(w))
        return; /* what is cancelled does not go on */
    w->s0 = w->lo + (w->hi - w->lo) * s0;
    w->s1 = w->lo + (w->hi - w->lo) * s1;
    w->units = 0;
    atomic_store(&w->done, 0);
    publish(w, w->s0);
}

void fl_watch_stage_units(fl_watch *w, long units)
{
    if (w && w->units == 0 && units > 0) {
        w->units = units;
        atomic_store(&w->done, 0);
    }
}

void fl_watch_step(fl_watch *w)
{
    if (!w || w->units <= 0)
        return;
    long done = atomic_fetch_add(&w->done, 1) + 1;
    if (done > w->units)
        done = w->units; /* a later loop of the stage: it is full */
    publish(w, w->s0 + (w->s1 - w->s0) * (double)done / (double)w->units);
}

int fl_watch_stopped(const fl_watch *w)
{
    return w && atomic_load(&((fl_watch *)w)->cancelled);
}
