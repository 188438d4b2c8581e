/*
 * stop_signals.h: Ctrl-C (SIGINT), SIGTERM and SIGHUP stop a run of
 * ogrfocusline the way a progress callback that says stop does, so that
 * the run cleans up: nothing is left of the output it was writing, and an
 * existing output stays as it was. A second signal ends the process at
 * once (exit status 128 + its number).
 *
 * The signals are blocked in every thread (call fl_stop_signals_new before
 * any other thread is started, they inherit the mask) and taken by a thread
 * of its own with sigwait, which only sets a flag: no handler runs on an
 * interrupted thread and there is no global state.
 */
#ifndef FL_STOP_SIGNALS_H
#define FL_STOP_SIGNALS_H

#include <cpl_progress.h>

typedef struct fl_stop_signals fl_stop_signals;

/* Blocks the signals and starts the thread that takes them. Returns NULL
 * (and leaves the signals as they were) when that fails; the caller owns
 * the result and frees it with fl_stop_signals_free. */
fl_stop_signals *fl_stop_signals_new(void);

/* Progress through the callback inner (may be NULL) with inner_arg, both
 * the caller's, kept until fl_stop_signals_free. */
void fl_stop_signals_set_progress(fl_stop_signals *s, GDALProgressFunc inner,
                                  void *inner_arg);

/* A GDAL progress callback, arg an fl_stop_signals: calls the inner one
 * (fl_stop_signals_set_progress) and returns FALSE once a signal came. */
int CPL_STDCALL fl_stop_signals_progress(double fraction, const char *message,
                                         void *arg);

/* The signal that came (SIGINT, SIGTERM, SIGHUP), or 0; s may be NULL. */
int fl_stop_signals_received(const fl_stop_signals *s);

/* Stops the thread, unblocks the signals and frees s (NULL is accepted). */
void fl_stop_signals_free(fl_stop_signals *s);

#endif /* FL_STOP_SIGNALS_H */
