/*
 * version.c: the library's version string.
 */
#include "focusline.h"

#define FL_STR2(x) #x
#define FL_STR(x) FL_STR2(x)

const char *fl_version(void)
{
    return FL_STR(FL_VERSION_MAJOR) "." FL_STR(FL_VERSION_MINOR) "." FL_STR(
        FL_VERSION_PATCH);
}
