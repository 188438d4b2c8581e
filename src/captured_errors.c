/*
 * captured_errors.c: GDAL's errors held while a call runs, so that its
 * caller can give one message of its own (naming its input) instead of
 * GDAL's and its own one after the other, and the warnings passed on
 * after it.
 */
#include "fl_ogr_internal.h"

#include <cpl_conv.h>

/* At most this many warnings are passed on. */
#define FL_CAPTURED_WARNINGS 20

static void CPL_STDCALL capture(CPLErr cls, CPLErrorNum no, const char *msg)
{
    fl_captured *c = CPLGetErrorHandlerUserData();
    if (cls == CE_Failure || cls == CE_Fatal) {
        CPLFree(c->failure);
        c->failure = CPLStrdup(msg);
        c->failure_no = no;
    } else if (cls == CE_Warning && CSLCount(c->warnings) < FL_CAPTURED_WARNINGS) {
        c->warnings = CSLAddString(c->warnings, msg);
    }
}

void fl_capture_push(fl_captured *c)
{
    c->failure_no = CPLE_None;
    c->failure = NULL;
    c->warnings = NULL;
    CPLPushErrorHandlerEx(capture, c);
}

void fl_capture_pop(fl_captured *c)
{
    CPLPopErrorHandler();
    for (char **w = c->warnings; w && *w; w++)
        CPLError(CE_Warning, CPLE_AppDefined, "%s", *w);
    CSLDestroy(c->warnings);
    c->warnings = NULL;
}

void fl_capture_clear(fl_captured *c)
{
    CPLFree(c->failure);
    c->failure = NULL;
    CSLDestroy(c->warnings);
    c->warnings = NULL;
}
