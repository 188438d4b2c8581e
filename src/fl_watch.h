/*
 * fl_watch.h: the inside of an fl_watch (watch.c), the progress and
 * cancellation of a model's set-up. The thread that builds sets the
 * frame and the stages (one at a time, between its parallel loops); the
 * loops' threads count units and look at the cancel flag; any thread reads
 * the fraction or cancels. Not installed.
 */
#ifndef FL_WATCH_H
#define FL_WATCH_H

#include "focusline.h"

#include <stdatomic.h>

struct fl_watch {
    atomic_long published; /* the fraction in millionths, never decreasing */
    atomic_int cancelled;
    atomic_long done;      /* units of the current stage done */
    double lo, hi;         /* the current frame, absolute */
    double s0, s1;         /* the current stage, absolute */
    long units;            /* units of the current stage */
};

/* Every function here accepts NULL (and then does nothing, or says 0). */

/* The share [lo, hi] of the whole set-up that the stages from now on
 * divide among them; *lo and *hi receive the one before (to divide it
 * further, then put it back). Building thread only. */
void fl_watch_frame(fl_watch *w, double lo, double hi, double *old_lo,
                    double *old_hi);
/* The current frame in *lo, *hi ([0, 1] without a watch). Building
 * thread only. */
void fl_watch_get_frame(const fl_watch *w, double *lo, double *hi);
/* The next stage: [s0, s1] of the frame, in as many units as its first
 * loop declares (a stage without a loop is done when the next one
 * starts). Building thread only, between loops. */
void fl_watch_stage(fl_watch *w, double s0, double s1);
/* A loop of `units` units starts: the first loop of a stage spans it;
 * later loops of the stage only fill what is left. Building thread
 * only. */
void fl_watch_stage_units(fl_watch *w, long units);
/* One unit of the current stage done; from any of the loop's threads. */
void fl_watch_step(fl_watch *w);
/* Whether the set-up was asked to stop. */
int fl_watch_stopped(const fl_watch *w);

#endif /* FL_WATCH_H */
