/*
 * error.c: status codes and the caller-owned error record.
 */
#include "fl_internal.h"

#include <stdio.h>

fl_status fl_set_error(fl_error *err, fl_status status, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->status = status;
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return status;
}

const char *fl_status_string(fl_status status)
{
    switch (status) {
    case FL_OK:
        return "success";
    case FL_ERR_INVALID_ARGUMENT:
        return "invalid argument";
    case FL_ERR_NON_FINITE:
        return "non-finite value";
    case FL_ERR_NO_MEMORY:
        return "out of memory";
    case FL_ERR_CANCELLED:
        return "cancelled";
    }
    return "unknown status";
}
